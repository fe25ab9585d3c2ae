//! The product (16) is exact for one expert and accurate for two up to the conditioning the
//! pipeline produces; every covariance the tick receives is checked by one rule; parameters
//! are validated; and a fuzz of the whole tick never yields a NaN, a panic or an unbounded
//! wrench.
//!
//! References are computed outside the code under test: in the eigenbasis shared by the
//! experts' covariances the product is a per-axis weighted mean, evaluated here in scalars.

// A test or benchmark: its failure is its panic.
#![allow(clippy::unwrap_used, clippy::expect_used)]

mod common;

use common::down_pose;
use nalgebra::{Matrix6, Vector3, Vector6};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use vfbench_controller::error::ControllerError;
use vfbench_controller::fixture::{ControllerParams, VirtualFixtureController};
use vfbench_controller::gaussian::Gaussian;
use vfbench_controller::manifold::{Cov6, Pose, Quat};
use vfbench_controller::moe::MoeParams;
use vfbench_controller::poe::{product_of_experts, WrenchExpert, POE_EPSILON};
use vfbench_controller::trajectory::TrajectoryFixture;

/// A random orthogonal 6×6 matrix (QR of a Gaussian matrix).
fn random_rotation(rng: &mut ChaCha8Rng) -> Matrix6<f64> {
    let a = Matrix6::from_fn(|_, _| rng.random_range(-1.0..1.0));
    a.qr().q()
}

/// Q diag(d) Qᵀ, symmetrised.
fn cov_in_basis(q: &Matrix6<f64>, d: &Vector6<f64>) -> Cov6 {
    let c = q * Matrix6::from_diagonal(d) * q.transpose();
    0.5 * (c + c.transpose())
}

/// log-uniform variances spanning `decades` orders of magnitude below 1.
fn spread_variances(rng: &mut ChaCha8Rng, decades: f64) -> Vector6<f64> {
    let mut d = Vector6::from_fn(|_, _| 10f64.powf(-rng.random_range(0.0..decades)));
    d[0] = 1.0;
    d[5] = 10f64.powf(-decades);
    d
}

#[test]
fn one_expert_is_returned_exactly_whatever_its_conditioning() {
    let mut rng = ChaCha8Rng::seed_from_u64(1);
    for decades in [2.0, 8.0, 12.0, 15.0] {
        for _ in 0..200 {
            let q = random_rotation(&mut rng);
            let cov = cov_in_basis(&q, &spread_variances(&mut rng, decades));
            let w = Vector6::from_fn(|_, _| rng.random_range(-50.0..50.0));
            let fused = product_of_experts(&[WrenchExpert { wrench: w, cov }], POE_EPSILON).unwrap().unwrap();
            assert_eq!(fused.wrench, w, "cond 1e{decades}");
            assert_eq!(fused.cov, cov);
        }
    }
}

/// The tick with one visual expert (P = 1): the fused wrench is the visual one, bit for bit,
/// including along the zero-stiffness axis; with cond(Σ) = 1e12 the old information-form
/// solve missed it by tens of newtons.
#[test]
fn p1_tick_fuses_to_the_visual_wrench_exactly() {
    let mut rng = ChaCha8Rng::seed_from_u64(2);
    let params = ControllerParams {
        moe: MoeParams { init_expert: None, ..Default::default() },
        max_force_n: 1e9,
        max_torque_nm: 1e9,
        ..Default::default()
    };
    let ctl = VirtualFixtureController::new(params).unwrap();
    for decades in [4.0, 8.0, 12.0] {
        for _ in 0..100 {
            let target = down_pose(rng.random_range(-0.05..0.05), rng.random_range(-0.05..0.05), 0.0, rng.random_range(-1.0..1.0));
            let x_ee = Pose::new(
                target.position + Vector3::new(rng.random_range(-0.01..0.01), rng.random_range(-0.01..0.01), 0.02),
                target.rotation,
            );
            let q = random_rotation(&mut rng);
            let cov = cov_in_basis(&q, &(spread_variances(&mut rng, decades) * 1e-4));
            let out = ctl.tick(&x_ee, &[Gaussian::new(target, cov)], None, None).unwrap();
            assert_eq!(out.wrench_world, out.wrench_vs_world, "cond 1e{decades}");
        }
    }
}

/// Two experts in a shared eigenbasis: the exact product is the per-axis precision-weighted
/// mean. Axis-aligned covariances (the case of units and of a zero-stiffness axis) are fused
/// to rounding whatever their spread (equilibration); rotated ones lose accuracy with
/// cond(Σ_j) as any solver must, and stay within 1e-6 of the wrench scale for cond ≤ 1e8,
/// the conditioning the pipeline produces (MLE floor 1e-8 m² against the initialization
/// expert's 1 m²).
#[test]
fn two_experts_fuse_accurately_up_to_the_pipelines_conditioning() {
    let mut rng = ChaCha8Rng::seed_from_u64(3);
    let mut worst = [0.0f64; 2];
    for (case, (decades, rotated, bound)) in [(14.0, false, 1e-12), (8.0, true, 1e-6)].into_iter().enumerate() {
        for _ in 0..500 {
            let q = if rotated { random_rotation(&mut rng) } else { Matrix6::identity() };
            let (d1, d2) = (spread_variances(&mut rng, decades), spread_variances(&mut rng, decades));
            let (w1, w2) = (Vector6::from_fn(|_, _| rng.random_range(-50.0..50.0)), Vector6::from_fn(|_, _| rng.random_range(-50.0..50.0)));
            let experts =
                [WrenchExpert { wrench: w1, cov: cov_in_basis(&q, &d1) }, WrenchExpert { wrench: w2, cov: cov_in_basis(&q, &d2) }];
            let fused = product_of_experts(&experts, 0.0).unwrap().unwrap();
            let (a1, a2) = (q.transpose() * w1, q.transpose() * w2);
            let exact_in_basis = Vector6::from_fn(|i, _| (a1[i] / d1[i] + a2[i] / d2[i]) / (1.0 / d1[i] + 1.0 / d2[i]));
            let exact = q * exact_in_basis;
            let scale = w1.norm().max(w2.norm());
            let err = (fused.wrench - exact).norm() / scale;
            worst[case] = worst[case].max(err);
            assert!(err <= bound, "case {case}: relative error {err:e} > {bound:e}");
        }
    }
    println!("worst relative error: axis-aligned cond 1e14 {:e}; rotated cond 1e8 {:e}", worst[0], worst[1]);
}

/// The loop's wrench-only product is the full product's wrench to the bit, for one expert and
/// for several, and the tick's Σ̂ (computed when asked) is the full product's.
#[test]
fn the_wrench_alone_is_the_full_products_wrench() {
    use vfbench_controller::poe::{regularized_precision, InformationSum};
    let mut rng = ChaCha8Rng::seed_from_u64(5);
    for n in 1..=3 {
        for _ in 0..200 {
            let mut sum = InformationSum::default();
            for _ in 0..n {
                let cov = cov_in_basis(&random_rotation(&mut rng), &spread_variances(&mut rng, 8.0));
                let w = Vector6::from_fn(|_, _| rng.random_range(-50.0..50.0));
                sum.add(&w, &regularized_precision(&cov, POE_EPSILON).unwrap(), &cov);
            }
            let full = sum.fuse().unwrap().unwrap();
            assert_eq!(sum.fused_wrench().unwrap().unwrap(), full.wrench);
        }
    }
    assert_eq!(InformationSum::default().fused_wrench().unwrap(), None);
    // In the tick: P = 2 near a connector.
    let x = down_pose(0.01, 0.0, 0.05, 0.0);
    let expert = Gaussian { mean: down_pose(0.0, 0.0, 0.0, 0.0), cov: Cov6::identity() * 1e-6 };
    let trajectory = TrajectoryFixture::from_samples(vec![
        Gaussian { mean: down_pose(0.0, 0.0, 0.2, 0.0), cov: Cov6::identity() * 1e-4 },
        Gaussian { mean: down_pose(0.0, 0.0, 0.0, 0.0), cov: Cov6::identity() * 1e-4 },
    ])
    .unwrap();
    let controller = VirtualFixtureController::new(ControllerParams::default()).unwrap();
    let out = controller.tick(&x, &[expert], None, Some(&trajectory)).unwrap();
    let full = out.product.unwrap().fuse().unwrap().unwrap();
    assert_eq!(out.fused_cov(), Some(full.cov));
    assert!(out.fused_cov().unwrap().cholesky().is_some());
}

#[test]
fn every_covariance_obeys_one_rule() {
    let target = down_pose(0.0, 0.0, 0.0, 0.0);
    let ctl = VirtualFixtureController::new(ControllerParams::default()).unwrap();
    // An indefinite expert covariance that a mixture with a broad expert would hide.
    let mut indefinite = Cov6::identity() * 1e-4;
    indefinite[(0, 0)] = -1e-6;
    let broad = Gaussian::new(target, Cov6::identity());
    match ctl.tick(&target, &[Gaussian::new(target, indefinite), broad], Some(&target), None) {
        Err(ControllerError::NotPositiveDefinite(what)) => assert!(what.contains("expert")),
        other => panic!("expected NotPositiveDefinite, got {other:?}"),
    }
    let mut asymmetric = Cov6::identity() * 1e-4;
    asymmetric[(0, 1)] = 5e-5;
    assert!(matches!(ctl.tick(&target, &[Gaussian::new(target, asymmetric)], None, None), Err(ControllerError::NotSymmetric { .. })));
    // The trajectory samples follow the same rule.
    let good = Gaussian::new(target, Cov6::identity() * 1e-4);
    let bad = Gaussian::new(Pose::new(target.position + Vector3::new(0.0, 0.0, 0.1), target.rotation), indefinite);
    assert!(matches!(TrajectoryFixture::from_samples(vec![good, bad]), Err(ControllerError::NotPositiveDefinite(_))));
    let zero_q = Gaussian::new(Pose { position: Vector3::zeros(), rotation: Quat { w: 0.0, x: 0.0, y: 0.0, z: 0.0 } }, Cov6::identity());
    assert!(matches!(TrajectoryFixture::from_samples(vec![good, zero_q]), Err(ControllerError::NotUnitQuaternion { .. })));
}

#[test]
fn bad_parameters_are_refused_by_name() {
    type Spoil = Box<dyn Fn(&mut ControllerParams)>;
    let cases: Vec<(&str, Spoil)> = vec![
        ("stiffness.kappa", Box::new(|p| p.stiffness.kappa = f64::NAN)),
        ("stiffness.eta", Box::new(|p| p.stiffness.eta = -1.0)),
        ("stiffness.k_full", Box::new(|p| p.stiffness.k_full[(0, 0)] = f64::INFINITY)),
        ("k_trajectory", Box::new(|p| p.k_trajectory[(1, 1)] = f64::NAN)),
        ("covariance_epsilon", Box::new(|p| p.covariance_epsilon = 1e-3)),
        ("covariance_epsilon", Box::new(|p| p.covariance_epsilon = -1e-14)),
        ("max_force_n/max_torque_nm", Box::new(|p| p.max_force_n = f64::NAN)),
        ("gating_lengths", Box::new(|p| p.moe.gating_lengths[0] = 0.0)),
    ];
    for (name, spoil) in cases {
        let mut p = ControllerParams::default();
        spoil(&mut p);
        match VirtualFixtureController::new(p) {
            Err(ControllerError::InvalidParameter { name: got, .. }) => assert_eq!(got, name),
            other => panic!("{name}: expected InvalidParameter, got {other:?}"),
        }
    }
    let b = vfbench_controller::baseline::BaselineParams { d_near_m: 0.2, ..Default::default() };
    let x = down_pose(0.0, 0.0, 0.0, 0.0);
    assert!(matches!(vfbench_controller::baseline::baseline_wrench(&x, Some(&x), None, &b), Err(ControllerError::InvalidParameter { .. })));
}

/// Ticks with random experts (0–8, some degenerate, some with a spread of 12 decades in their
/// variances), random poses near and far, with and without a trajectory fixture: every tick
/// returns a finite wrench within the bound or a typed error, never a panic. VFBENCH_FUZZ_TICKS
/// sets the count (default 100 000; results/bench/controller_fuzz.md records a run of 10⁶).
#[test]
fn fuzz_the_tick() {
    let ticks: usize = std::env::var("VFBENCH_FUZZ_TICKS").ok().and_then(|v| v.parse().ok()).unwrap_or(100_000);
    let mut rng = ChaCha8Rng::seed_from_u64(4);
    let params = ControllerParams::default();
    let ctl = VirtualFixtureController::new(params).unwrap();
    let traj = TrajectoryFixture::from_samples(
        (0..10).map(|i| Gaussian::new(down_pose(0.0, 0.0, 0.3 - 0.03 * i as f64, 0.0), Cov6::identity() * 1e-4)).collect(),
    )
    .unwrap();
    let (mut ok, mut errors) = (0usize, 0usize);
    for _ in 0..ticks {
        let n = rng.random_range(0..=8);
        let experts: Vec<Gaussian> = (0..n)
            .map(|_| {
                let mean = down_pose(
                    rng.random_range(-0.1..0.1),
                    rng.random_range(-0.1..0.1),
                    rng.random_range(-0.01..0.01),
                    rng.random_range(-3.2..3.2),
                );
                let q = random_rotation(&mut rng);
                let (decades, scale) = (rng.random_range(0.0..12.0), 10f64.powf(-rng.random_range(0.0..6.0)));
                let mut cov = cov_in_basis(&q, &(spread_variances(&mut rng, decades) * scale));
                if rng.random_bool(0.02) {
                    cov[(2, 2)] = -cov[(2, 2)];
                }
                if rng.random_bool(0.01) {
                    cov[(0, 0)] = f64::NAN;
                }
                Gaussian::new(mean, cov)
            })
            .collect();
        let x_ee = Pose::new(
            Vector3::new(rng.random_range(-0.3..0.3), rng.random_range(-0.3..0.3), rng.random_range(-0.05..0.4)),
            Quat::from_axis_angle(
                &Vector3::new(rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0)),
                rng.random_range(0.0..6.3),
            ),
        );
        let target = down_pose(0.0, 0.0, 0.0, 0.0);
        let with_traj = rng.random_bool(0.5);
        match ctl.tick(&x_ee, &experts, rng.random_bool(0.5).then_some(&target), with_traj.then_some(&traj)) {
            Ok(out) => {
                let w = out.wrench_world;
                assert!(w.iter().all(|v| v.is_finite()), "non-finite wrench {w:?}");
                assert!(w.fixed_rows::<3>(0).norm() <= params.max_force_n * (1.0 + 1e-12));
                assert!(w.fixed_rows::<3>(3).norm() <= params.max_torque_nm * (1.0 + 1e-12));
                ok += 1;
            }
            Err(_) => errors += 1,
        }
    }
    println!("{ticks} ticks: {ok} wrenches, {errors} typed errors");
    assert!(ok > ticks / 2, "most random ticks are well-formed: {ok} of {ticks}");
}

/// The tick's written-out 6×6 positive-definiteness test agrees with nalgebra's Cholesky on
/// random symmetric matrices, definite, semi-definite and indefinite.
#[test]
fn the_definiteness_test_agrees_with_nalgebra() {
    use vfbench_controller::fixture::is_positive_definite;
    let mut rng = ChaCha8Rng::seed_from_u64(5);
    let mut seen = [0usize; 2];
    for _ in 0..20_000 {
        let q = random_rotation(&mut rng);
        let d =
            Vector6::from_fn(
                |_, _| if rng.random_bool(0.15) { -rng.random_range(0.0..1.0) } else { 10f64.powf(-rng.random_range(0.0..10.0)) },
            );
        let m = cov_in_basis(&q, &d);
        let ours = is_positive_definite(&m);
        assert_eq!(ours, m.cholesky().is_some(), "{m}");
        seen[ours as usize] += 1;
    }
    assert!(seen[0] > 1000 && seen[1] > 1000, "{seen:?}");
    assert!(!is_positive_definite(&Cov6::zeros()));
    assert!(!is_positive_definite(&(Cov6::identity() * f64::NAN)));
}

/// Experts checked once: invalid ones are refused and counted, valid ones kept in order, and the
/// checked tick gives the plain tick's output bit for bit.
#[test]
fn checked_experts_refuse_what_the_tick_would_refuse() {
    use vfbench_controller::fixture::CheckedExperts;
    let target = down_pose(0.01, -0.02, 0.0, 0.3);
    let good = Gaussian::new(target, Cov6::identity() * 1e-6);
    let other = Gaussian::new(down_pose(-0.02, 0.01, 0.0, 0.0), Cov6::identity() * 2e-6);
    let mut indefinite = Cov6::identity() * 1e-6;
    indefinite[(4, 4)] = -1e-9;
    let bad_cov = Gaussian::new(target, indefinite);
    let bad_q = Gaussian::new(Pose { position: Vector3::zeros(), rotation: Quat { w: 0.5, x: 0.0, y: 0.0, z: 0.0 } }, Cov6::identity());
    let mut checked = CheckedExperts::new();
    assert_eq!(checked.replace([good, bad_cov, other, bad_q]), 2);
    assert_eq!(checked.as_slice(), &[good, other]);
    let ctl = VirtualFixtureController::new(ControllerParams::default()).unwrap();
    let x_ee = Pose::new(target.position + Vector3::new(0.004, -0.003, 0.02), target.rotation);
    let plain = ctl.tick(&x_ee, &[good, other], Some(&target), None).unwrap();
    assert_eq!(ctl.tick_checked(&x_ee, &checked, Some(&target), None).unwrap(), plain);
    assert!(ctl.tick(&x_ee, &[good, bad_cov], None, None).is_err());
}
