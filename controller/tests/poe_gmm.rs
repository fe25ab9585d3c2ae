//! Product of experts (16), the Section VI-D check, EM and GMR on R¹ × R³ × S³, and the
//! trajectory fixture.

// A test or benchmark: its failure is its panic.
#![allow(clippy::unwrap_used, clippy::expect_used)]

mod common;

use common::down_pose;
use nalgebra::{Vector3, Vector6};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, Normal};
use vfbench_controller::fixture::{ControllerParams, VirtualFixtureController};
use vfbench_controller::gaussian::Gaussian;
use vfbench_controller::gmm::{EmSettings, Gmm, TimedPose};
use vfbench_controller::manifold::{Cov6, Pose, Quat};
use vfbench_controller::mixture::MeanSettings;
use vfbench_controller::moe::MoeParams;
use vfbench_controller::poe::{product_of_experts, WrenchExpert, POE_EPSILON};
use vfbench_controller::trajectory::TrajectoryFixture;

#[test]
fn two_identical_experts_give_the_same_wrench_with_half_the_covariance() {
    let w = Vector6::new(1.0, -2.0, 0.5, 0.1, 0.0, -0.2);
    let cov = Cov6::from_diagonal(&Vector6::new(1e-4, 2e-4, 3e-4, 1e-2, 1e-2, 2e-2));
    let fused = product_of_experts(&[WrenchExpert { wrench: w, cov }, WrenchExpert { wrench: w, cov }], POE_EPSILON).unwrap().unwrap();
    assert!((fused.wrench - w).norm() < 1e-9);
    assert!((fused.cov - cov / 2.0).norm() < 1e-9 * cov.norm());
}

#[test]
fn a_wide_expert_barely_moves_a_narrow_one() {
    let narrow = WrenchExpert { wrench: Vector6::new(1.0, 0.0, 0.0, 0.0, 0.0, 0.0), cov: Cov6::identity() * 1e-6 };
    let wide = WrenchExpert { wrench: Vector6::new(-5.0, 3.0, 0.0, 0.0, 0.0, 1.0), cov: Cov6::identity() * 1e-2 };
    let fused = product_of_experts(&[narrow, wide], POE_EPSILON).unwrap().unwrap();
    // Exactly (Σn⁻¹ wn + Σw⁻¹ ww)/(Σn⁻¹ + Σw⁻¹) per axis: a shift of 1e-4 of the difference.
    let expected = (narrow.wrench * 1e6 + wide.wrench * 1e2) / (1e6 + 1e2);
    assert!((fused.wrench - expected).norm() < 1e-7);
    assert!((fused.wrench - narrow.wrench).norm() < 1e-3);
    assert!(product_of_experts(&[], POE_EPSILON).unwrap().is_none());
}

/// Section VI-D: at the precisely detected target (< 1 mm), a trajectory fixture 3 cm off with a
/// covariance four orders of magnitude larger adds a small force. The printed figures are the
/// ones reported in controller/README.md.
#[test]
fn section_vi_d_wrong_trajectory_costs_little_at_the_target() {
    let target = down_pose(-0.03, -0.024, 0.0, std::f64::consts::FRAC_PI_2);
    let vs_cov = Cov6::identity() * 1e-8; // 0.1 mm, 1 mrad: a close detection
    let pb_cov = vs_cov * 1e4; // four orders of magnitude larger
    let pb_mean = Pose::new(target.position + Vector3::new(0.03, 0.0, 0.0), target.rotation);
    let traj = TrajectoryFixture::from_samples(vec![
        Gaussian::new(Pose::new(pb_mean.position + Vector3::new(0.0, 0.0, 0.2), pb_mean.rotation), pb_cov),
        Gaussian::new(pb_mean, pb_cov),
    ])
    .unwrap();
    let mut report = Vec::new();
    for k_pb in [300.0, 1e3, 1e4] {
        let mut params = ControllerParams { moe: MoeParams { init_expert: None, ..Default::default() }, ..Default::default() };
        params.k_trajectory = nalgebra::Matrix6::from_diagonal(&Vector6::new(k_pb, k_pb, k_pb, 5.0, 5.0, 5.0));
        let ctl = VirtualFixtureController::new(params).unwrap();
        let out = ctl.tick(&target, &[Gaussian::new(target, vs_cov)], None, Some(&traj)).unwrap();
        let force = out.wrench_world.fixed_rows::<3>(0).norm();
        let alone = out.wrench_pb_world.fixed_rows::<3>(0).norm();
        // The product weights the trajectory's wrench by Σ_VS/(Σ_VS + Σ_PB) = 1/(1 + 1e4).
        assert!((force - alone / (1.0 + 1e4)).abs() < 1e-4 * force, "K_PB {k_pb}: {force} vs {alone}");
        report.push((k_pb, alone, force));
    }
    for (k, alone, fused) in &report {
        println!("K_PB = {k:>6} N/m: trajectory fixture alone {alone:.3} N, added at the target after the PoE {fused:.5} N");
    }
    // The paper's 0.03 N corresponds to K_PB ≈ 1e4 N/m under these covariances.
    assert!((report[2].2 - 0.03).abs() < 0.001);
}

fn reference_pose(t: f64) -> Pose {
    // A 3D approach: 10 cm along x, a sideways bulge, 15 cm down, and a yaw of 0.5 rad.
    let p = Vector3::new(0.1 * t, 0.05 * (std::f64::consts::PI * t).sin(), 0.2 - 0.15 * t);
    Pose::new(p, Quat::from_axis_angle(&Vector3::z(), 0.5 * t) * Quat::from_axis_angle(&Vector3::x(), std::f64::consts::PI))
}

fn demonstrations(n_traj: usize, n_points: usize, seed: u64) -> Vec<TimedPose> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let noise_p = Normal::new(0.0, 0.002).unwrap();
    let noise_r = Normal::new(0.0, 0.01).unwrap();
    let mut out = Vec::new();
    for _ in 0..n_traj {
        for i in 0..n_points {
            let t = i as f64 / (n_points - 1) as f64;
            let base = reference_pose(t);
            let u = nalgebra::Vector6::new(
                noise_p.sample(&mut rng),
                noise_p.sample(&mut rng),
                noise_p.sample(&mut rng),
                noise_r.sample(&mut rng),
                noise_r.sample(&mut rng),
                noise_r.sample(&mut rng),
            );
            out.push(TimedPose { t, pose: base.exp(&u) });
        }
    }
    out
}

#[test]
fn em_log_likelihood_never_decreases() {
    let data = demonstrations(20, 50, 1);
    for k in [3, 6, 10] {
        let (_, report) = Gmm::fit(&data, k, &EmSettings::default()).unwrap();
        assert!(report.log_likelihood.len() > 2);
        for w in report.log_likelihood.windows(2) {
            assert!(w[1] >= w[0] - 1e-9 * w[0].abs(), "K = {k}: LL fell from {} to {}", w[0], w[1]);
        }
    }
}

#[test]
fn gmr_recovers_the_demonstrated_trajectory() {
    let data = demonstrations(30, 60, 2);
    let (gmm, report) = Gmm::fit(&data, 8, &EmSettings::default()).unwrap();
    assert!(report.converged);
    let mut worst = (0.0f64, 0.0f64);
    for i in 0..=50 {
        let t = i as f64 / 50.0;
        let g = gmm.condition(t, &MeanSettings::default()).unwrap();
        let truth = reference_pose(t);
        worst.0 = worst.0.max((g.mean.position - truth.position).norm());
        worst.1 = worst.1.max((g.mean.rotation.inv() * truth.rotation).angle());
        assert!(g.cov.cholesky().is_some());
    }
    // 8 Gaussians on a curved path: within 3 mm and 1.5° of the generating trajectory.
    assert!(worst.0 < 3e-3, "position error {:.2} mm", worst.0 * 1e3);
    assert!(worst.1 < 1.5f64.to_radians(), "rotation error {:.2} deg", worst.1.to_degrees());
    // Round trip through the stored text form.
    let again = Gmm::from_text(&gmm.to_text()).unwrap();
    let a = gmm.condition(0.37, &MeanSettings::default()).unwrap();
    let b = again.condition(0.37, &MeanSettings::default()).unwrap();
    assert!((a.mean.position - b.mean.position).norm() < 1e-9);
}

/// Each malformed line of a `.gmm` is refused with what is wrong and where.
#[test]
fn a_malformed_gmm_line_is_refused_with_its_line_and_field() {
    let data = demonstrations(10, 30, 2);
    let (gmm, _) = Gmm::fit(&data, 3, &EmSettings::default()).unwrap();
    assert!(Gmm::from_text("").is_err());
    let good = gmm.to_text().lines().nth(1).unwrap().to_string();
    let fields: Vec<&str> = good.split_whitespace().collect();
    let with = |i: usize, v: &str| {
        let mut f = fields.clone();
        f[i] = v;
        format!("{}\n", f.join(" "))
    };
    let message = |text: &str| match Gmm::from_text(text) {
        Err(vfbench_controller::error::ControllerError::GmmFit(m)) => m,
        other => panic!("expected a GmmFit error, got {other:?}"),
    };
    assert!(message("0 1 2").contains("line 1: expected 58 numbers (prior, t, 3 position, 4 quaternion, 49 covariance), found 3"));
    assert!(message(&with(3, "NaN")).contains("line 1: number 4 is not finite"));
    assert!(message(&with(5, "5")).contains("the quaternion (numbers 6-9) has norm"));
    assert!(message(&with(0, "0")).contains("the prior (number 1) must be positive"));
    assert!(message(&with(9, "-1")).contains("covariance not positive definite"));
}

#[test]
fn trajectory_fixture_interpolates_between_the_two_nearest_samples() {
    let data = demonstrations(20, 50, 3);
    let (gmm, _) = Gmm::fit(&data, 6, &EmSettings::default()).unwrap();
    let fixture = TrajectoryFixture::from_gmm(&gmm, 100, (0.0, 1.0), &MeanSettings::default()).unwrap();
    let s = fixture.samples();
    // On a sample: that sample.
    let e = fixture.expert(&s[40].mean).unwrap();
    assert!((e.mean.position - s[40].mean.position).norm() < 1e-9);
    // Half-way between two neighbours: the geodesic midpoint.
    let mid = vfbench_controller::manifold::interpolate(&s[40].mean, &s[41].mean, 0.5);
    let e = fixture.expert(&mid).unwrap();
    assert!((e.mean.position - mid.position).norm() < 1e-6);
    assert!((e.mean.rotation.inv() * mid.rotation).angle() < 1e-6);
    // Off the path by 2 cm: the expert is a point of the path at most as far as mid, and it
    // lies on the sampled polyline (within the chord sag of 1 mm).
    let off = Pose::new(mid.position + Vector3::new(0.0, 0.0, 0.02), mid.rotation);
    let e = fixture.expert(&off).unwrap();
    assert!((e.mean.position - off.position).norm() <= 0.02 + 1e-9);
    let on_polyline = s.windows(2).any(|w| {
        let (a, b) = (w[0].mean.position, w[1].mean.position);
        let ab = b - a;
        let t = ((e.mean.position - a).dot(&ab) / ab.norm_squared()).clamp(0.0, 1.0);
        (a + t * ab - e.mean.position).norm() < 1e-3
    });
    assert!(on_polyline);
}
