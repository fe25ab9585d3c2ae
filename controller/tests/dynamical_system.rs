//! The follow-up's KMP (8)–(9), the joint GMM's reference (Appendix E) and the dynamical-system
//! fixture (25)–(32), against dense and analytic computations and the flow's convergence.

// A test or benchmark: its failure is its panic.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use nalgebra::{DMatrix, DVector, Matrix3, Vector3, Vector6};
use proptest::prelude::*;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use vfbench_controller::framework::{
    product_of_velocity_experts, rbf_kernel, DsFixture, JointGmm, Kmp, KmpParams, KmpReference, StabilizingPolicy, VelocityExpert,
};

/// (8)–(9) written out with dense Nd × Nd matrices and explicit inverses: the reference the
/// block-wise, allocation-free prediction is checked against.
fn dense_kmp(reference: &KmpReference<Vector3<f64>, 3>, p: &KmpParams, x: &Vector3<f64>) -> (DVector<f64>, DMatrix<f64>) {
    let n = reference.inputs.len();
    let d = 3;
    let mut k = DMatrix::zeros(n * d, n * d);
    let mut sigma = DMatrix::zeros(n * d, n * d);
    let mut mu = DVector::zeros(n * d);
    let mut k_star = DMatrix::zeros(d, n * d);
    for a in 0..n {
        for b in 0..n {
            let kab = rbf_kernel(&reference.inputs[a], &reference.inputs[b], p.length_scale);
            for i in 0..d {
                k[(a * d + i, b * d + i)] = kab;
            }
        }
        for i in 0..d {
            mu[a * d + i] = reference.means[a][i];
            k_star[(i, a * d + i)] = rbf_kernel(x, &reference.inputs[a], p.length_scale);
            for j in 0..d {
                sigma[(a * d + i, a * d + j)] = reference.covariances[a][(i, j)];
            }
        }
    }
    let mean = &k_star * (&k + p.lambda * &sigma).try_inverse().unwrap() * &mu;
    let cov = p.alpha * (DMatrix::identity(d, d) - &k_star * (&k + p.lambda_c * &sigma).try_inverse().unwrap() * k_star.transpose());
    (mean, cov)
}

fn random_reference(rng: &mut ChaCha8Rng, n: usize) -> KmpReference<Vector3<f64>, 3> {
    let mut r = KmpReference { inputs: vec![], means: vec![], covariances: vec![] };
    for _ in 0..n {
        r.inputs.push(Vector3::new(rng.random_range(-0.3..0.3), rng.random_range(-0.3..0.3), rng.random_range(-0.3..0.3)));
        r.means.push(Vector3::new(rng.random_range(-0.2..0.2), rng.random_range(-0.2..0.2), rng.random_range(-0.2..0.2)));
        let a = Matrix3::from_fn(|_, _| rng.random_range(-0.05..0.05));
        r.covariances.push(a * a.transpose() + Matrix3::from_diagonal_element(1e-4));
    }
    r
}

#[test]
fn the_kmp_matches_the_dense_formulas_8_and_9() {
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    let reference = random_reference(&mut rng, 12);
    let params = KmpParams { length_scale: 0.15, lambda: 0.05, lambda_c: 10.0, alpha: 0.1 };
    let mut kmp = Kmp::fit(&reference, params).unwrap();
    for _ in 0..20 {
        let x = Vector3::new(rng.random_range(-0.4..0.4), rng.random_range(-0.4..0.4), rng.random_range(-0.4..0.4));
        let (mean, cov) = kmp.predict(&x);
        let (dense_mean, dense_cov) = dense_kmp(&reference, &params, &x);
        for i in 0..3 {
            assert!((mean[i] - dense_mean[i]).abs() < 1e-9, "mean {i}: {} vs {}", mean[i], dense_mean[i]);
            for j in 0..3 {
                assert!((cov[(i, j)] - dense_cov[(i, j)]).abs() < 1e-9, "cov {i}{j}");
            }
        }
    }
}

#[test]
fn one_reference_point_gives_the_hand_computed_posterior() {
    // N = 1, Σ₁ = I, λ = λ_c, α = 1 (a GP with noise λ): μ* = k μ₁ / (1 + λ), Σ* = (1 − k² / (1 + λ)) I.
    let reference =
        KmpReference { inputs: vec![Vector3::zeros()], means: vec![Vector3::new(0.3, -0.1, 0.2)], covariances: vec![Matrix3::identity()] };
    let params = KmpParams { length_scale: 0.1, lambda: 0.5, lambda_c: 0.5, alpha: 1.0 };
    let mut kmp = Kmp::fit(&reference, params).unwrap();
    let x = Vector3::new(0.05, 0.05, 0.0);
    let k = (-(0.05f64 * 0.05 * 2.0) / (2.0 * 0.01)).exp();
    let (mean, cov) = kmp.predict(&x);
    assert!((mean - reference.means[0] * k / 1.5).norm() < 1e-12);
    assert!((cov - Matrix3::identity() * (1.0 - k * k / 1.5)).norm() < 1e-12);
    // Far away: the zero-mean prior and α I.
    let (far_mean, far_cov) = kmp.predict(&Vector3::new(5.0, 0.0, 0.0));
    assert!(far_mean.norm() < 1e-12 && (far_cov - Matrix3::identity()).norm() < 1e-12);
}

#[test]
fn one_component_gmr_recovers_a_linear_field_and_the_input_covariance() {
    // ẋ = A (x − g) exactly: a one-component GMM's regression is the least-squares line, here exact.
    let a = Matrix3::new(-1.0, 0.2, 0.0, 0.0, -0.8, 0.1, 0.0, 0.0, -1.5);
    let g = Vector3::new(0.1, -0.2, 0.05);
    let mut rng = ChaCha8Rng::seed_from_u64(3);
    let xs: Vec<Vector3<f64>> =
        (0..400).map(|_| Vector3::new(rng.random_range(-0.3..0.3), rng.random_range(-0.3..0.3), rng.random_range(-0.3..0.3))).collect();
    let data: Vec<Vector6<f64>> = xs
        .iter()
        .map(|x| {
            let v = a * (x - g);
            Vector6::new(x[0], x[1], x[2], v[0], v[1], v[2])
        })
        .collect();
    let gmm = JointGmm::fit(&data, 1, 5, 1e-12).unwrap();
    let mean_x = xs.iter().sum::<Vector3<f64>>() / xs.len() as f64;
    let cov_x = xs.iter().map(|x| (x - mean_x) * (x - mean_x).transpose()).sum::<Matrix3<f64>>() / xs.len() as f64;
    for x in [Vector3::new(0.2, 0.1, -0.1), Vector3::new(-0.25, 0.0, 0.3)] {
        let (v, cov) = gmm.reference_at(&x).unwrap();
        assert!((v - a * (x - g)).norm() < 1e-6, "{v} vs {}", a * (x - g));
        assert!((cov - cov_x).norm() < 1e-9);
    }
}

#[test]
fn the_product_of_two_diagonal_velocity_experts_is_the_per_axis_precision_weighted_mean() {
    let e1 = VelocityExpert { velocity_m_per_s: Vector3::new(1.0, 0.0, 2.0), cov: Matrix3::from_diagonal(&Vector3::new(1.0, 1.0, 4.0)) };
    let e2 = VelocityExpert { velocity_m_per_s: Vector3::new(0.0, 3.0, -1.0), cov: Matrix3::from_diagonal(&Vector3::new(3.0, 1.0, 4.0)) };
    let p = product_of_velocity_experts(&[e1, e2]).unwrap();
    assert!((p.velocity_m_per_s - Vector3::new(0.75, 1.5, 0.5)).norm() < 1e-12);
    assert!((p.cov - Matrix3::from_diagonal(&Vector3::new(0.75, 0.5, 2.0))).norm() < 1e-12);
    assert!(product_of_velocity_experts(&[]).is_none());
}

proptest! {
    /// The stabilizing policy (30): speed ẋ_stab toward the closest reference, so
    /// V(x) = min_j ‖x − x_j‖ falls at exactly ẋ_stab along its flow (a Lyapunov function).
    #[test]
    fn the_stabilizing_policy_decreases_the_distance_to_the_known_dynamics(
        refs in proptest::collection::vec((-1.0f64..1.0, -1.0f64..1.0, -1.0f64..1.0), 1..20),
        start in (-2.0f64..2.0, -2.0f64..2.0, -2.0f64..2.0),
    ) {
        let references: Vec<Vector3<f64>> = refs.iter().map(|r| Vector3::new(r.0, r.1, r.2)).collect();
        let policy = StabilizingPolicy { speed_m_per_s: 0.1, variance_m2: 0.05 };
        let v_of = |x: &Vector3<f64>| references.iter().map(|r| (r - x).norm()).fold(f64::INFINITY, f64::min);
        let mut x = Vector3::new(start.0, start.1, start.2);
        let dt = 1e-3;
        for _ in 0..200 {
            let before = v_of(&x);
            if before < 2.0 * 0.1 * dt {
                break;
            }
            x += dt * policy.expert(&x, &references).velocity_m_per_s;
            prop_assert!((before - v_of(&x) - 0.1 * dt).abs() < 1e-9, "V fell by {} not {}", before - v_of(&x), 0.1 * dt);
        }
    }
}

/// Four demonstrations of an approach to the goal g = 0: from starts around (0.3, ±0.1, 0.2),
/// along straight lines at a speed that decays with the distance (ẋ = −(x − g) / τ, τ = 1 s),
/// sampled every 5 cm of path (the follow-up's subsampling, VIII-C).
fn approach_fixture() -> DsFixture {
    let starts: [Vector3<f64>; 4] =
        [Vector3::new(0.3, 0.1, 0.2), Vector3::new(0.3, -0.1, 0.2), Vector3::new(0.25, 0.0, 0.25), Vector3::new(0.35, 0.0, 0.15)];
    let mut data = vec![];
    for s in starts {
        let steps = (s.norm() / 0.05).ceil() as usize;
        for i in 0..=steps {
            let x = s * (1.0 - i as f64 / steps as f64);
            let v = -x;
            data.push(Vector6::new(x[0], x[1], x[2], v[0], v[1], v[2]));
        }
    }
    let gmm = JointGmm::fit(&data, 5, 100, 1e-5).unwrap();
    let mut reference = KmpReference { inputs: vec![], means: vec![], covariances: vec![] };
    for d in data.iter() {
        let x = Vector3::new(d[0], d[1], d[2]);
        let (v, cov) = gmm.reference_at(&x).unwrap();
        reference.inputs.push(x);
        reference.means.push(v);
        reference.covariances.push(cov);
    }
    let kmp = Kmp::fit(&reference, KmpParams { length_scale: 0.1, lambda: 0.05, lambda_c: 10.0, alpha: 0.1 }).unwrap();
    DsFixture::new(vec![kmp], StabilizingPolicy { speed_m_per_s: 0.1, variance_m2: 0.05 }, 150.0).unwrap()
}

#[test]
fn the_learned_approach_converges_to_the_goal_from_random_starts() {
    let mut fixture = approach_fixture();
    let mut rng = ChaCha8Rng::seed_from_u64(11);
    for trial in 0..20 {
        // Starts in a box around the demonstrations reaching 0.5 m beyond them, where the
        // learned field is ~0 and only the stabilizing policy brings the hand back.
        let mut x = Vector3::new(rng.random_range(-0.3..0.8), rng.random_range(-0.6..0.6), rng.random_range(-0.3..0.7));
        let start = x;
        let dt = 0.01;
        for _ in 0..4000 {
            x += dt * fixture.fused_velocity(&x).velocity_m_per_s;
        }
        assert!(x.norm() < 0.02, "start {trial} {start}: ends {x}, {:.3} m from the goal", x.norm());
    }
}

#[test]
fn along_the_demonstrations_the_distance_to_the_goal_decreases_at_every_step() {
    // V(x) = ‖x − g‖ along the flow from the demonstrations' starts: the learned field follows
    // them (the fixture is a coarse guide, so this is checked where it was taught, not everywhere).
    let mut fixture = approach_fixture();
    for start in [Vector3::new(0.3, 0.1, 0.2), Vector3::new(0.3, -0.1, 0.2), Vector3::new(0.3, 0.0, 0.2)] {
        let mut x = start;
        let dt = 0.01;
        for step in 0..500 {
            let before = x.norm();
            if before < 0.01 {
                break;
            }
            x += dt * fixture.fused_velocity(&x).velocity_m_per_s;
            assert!(x.norm() < before, "from {start}, step {step}: V rose from {before} to {}", x.norm());
        }
        assert!(x.norm() < 0.05, "from {start}: {x}");
    }
}

#[test]
fn far_from_the_data_the_stabilizing_policy_takes_over_and_near_it_the_learned_field() {
    let mut fixture = approach_fixture();
    let near = Vector3::new(0.15, 0.0, 0.1);
    let fused = fixture.fused_velocity(&near);
    // Near the data the field's own −x dominates.
    assert!((fused.velocity_m_per_s - (-near)).norm() < 0.3 * near.norm(), "{}", fused.velocity_m_per_s);
    let far = Vector3::new(1.5, 1.0, 1.0);
    let fused = fixture.fused_velocity(&far);
    // Far away: the KMP's mean is 0 with variance α = 0.1, the stabilizing policy 0.1 m/s with
    // 0.05: the product is 2/3 of the stabilizing velocity.
    assert!((fused.velocity_m_per_s.norm() - 0.1 * 2.0 / 3.0).abs() < 1e-3, "{}", fused.velocity_m_per_s.norm());
    let (w, _) = fixture.wrench(&far, &Vector3::zeros());
    assert!((w - 150.0 * fused.velocity_m_per_s).norm() < 1e-9);
}
