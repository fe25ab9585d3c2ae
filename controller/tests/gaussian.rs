//! MLE (5)–(6) against samples of a known Gaussian; density (4) analytic values.

// A test or benchmark: its failure is its panic.
#![allow(clippy::unwrap_used, clippy::expect_used)]

mod common;

use nalgebra::{Matrix6, Vector3, Vector6};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, StandardNormal};
use vfbench_controller::error::ControllerError;
use vfbench_controller::gaussian::{Gaussian, MleSettings};
use vfbench_controller::manifold::{Cov6, Pose, Quat, Tangent};

fn sample(g: &Gaussian, n: usize, seed: u64) -> Vec<Pose> {
    let l = g.cov.cholesky().unwrap().l();
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    (0..n)
        .map(|_| {
            let z = Vector6::from_fn(|_, _| StandardNormal.sample(&mut rng));
            g.mean.exp(&(l * z))
        })
        .collect()
}

#[test]
fn mle_recovers_mean_and_covariance_within_sampling_error() {
    let mean = Pose::new(Vector3::new(0.55, -0.02, 0.03), Quat::from_axis_angle(&Vector3::new(0.3, -0.2, 1.0), 2.8));
    // Correlated covariance: 1–3 mm in position, 1–3° (half-angle 0.009–0.026) in rotation.
    let a = Matrix6::from_fn(|i, j| {
        if i == j {
            [1e-3, 2e-3, 3e-3, 0.01, 0.015, 0.025][i]
        } else if j < i {
            2e-4 * ((i + j) % 3) as f64
        } else {
            0.0
        }
    });
    let cov: Cov6 = a * a.transpose();
    let truth = Gaussian::new(mean, cov);
    let n = 20_000;
    let samples = sample(&truth, n, 11);
    let settings = MleSettings { min_variance: [0.0; 6], ..Default::default() };
    let est = Gaussian::mle(&samples, &settings).unwrap();
    assert!(est.iterations < 20);
    let g = est.gaussian;
    // Mean: each tangent coordinate of the error within 4 standard errors σ_i/√N.
    let err: Tangent = truth.mean.log(&g.mean);
    for i in 0..6 {
        let se = (cov[(i, i)] / n as f64).sqrt();
        assert!(err[i].abs() < 4.0 * se, "mean coordinate {i}: error {:.2e}, 4 SE {:.2e}", err[i], 4.0 * se);
    }
    // Covariance: entry (i, j) has standard error sqrt((Σii Σjj + Σij²)/N) for Gaussian data.
    // The tangent of the estimate differs from the truth's by a transport of order ‖err‖, far
    // below that error.
    for i in 0..6 {
        for j in 0..6 {
            let se = ((cov[(i, i)] * cov[(j, j)] + cov[(i, j)].powi(2)) / n as f64).sqrt();
            assert!(
                (g.cov[(i, j)] - cov[(i, j)]).abs() < 5.0 * se,
                "cov ({i},{j}): {:.3e} vs {:.3e} (5 SE {:.1e})",
                g.cov[(i, j)],
                cov[(i, j)],
                5.0 * se
            );
        }
    }
}

#[test]
fn mle_near_the_antipode_is_consistent() {
    // Samples straddling w = 0 (rotations near 180°): q and −q must not split the estimate.
    let mean = Pose::new(Vector3::zeros(), Quat::from_axis_angle(&Vector3::z(), std::f64::consts::PI));
    let truth = Gaussian::new(mean, Cov6::identity() * 1e-4);
    let mut samples = sample(&truth, 2000, 5);
    for (i, s) in samples.iter_mut().enumerate() {
        if i % 2 == 0 {
            s.rotation = s.rotation.neg();
        }
    }
    let g = Gaussian::mle(&samples, &MleSettings::default()).unwrap().gaussian;
    assert!(g.mean.rotation.dot(&mean.rotation).abs() > 1.0 - 1e-5);
    for i in 3..6 {
        assert!((g.cov[(i, i)] - 1e-4).abs() < 2e-5, "rotation variance {:.3e}", g.cov[(i, i)]);
    }
}

#[test]
fn single_sample_and_rank_deficient_samples_are_regularised() {
    let p = Pose::new(Vector3::new(0.1, 0.2, 0.3), Quat::IDENTITY);
    let s = MleSettings::default();
    let one = Gaussian::mle(&[p], &s).unwrap().gaussian;
    assert_eq!(one.mean, p);
    assert_eq!(one.cov, Cov6::from_diagonal(&Vector6::from_column_slice(&s.min_variance)));
    // All samples on a line: (6) is rank one, the regularisation makes it invertible.
    let line: Vec<Pose> = (0..7).map(|i| Pose::new(Vector3::new(0.001 * i as f64, 0.0, 0.0), Quat::IDENTITY)).collect();
    let g = Gaussian::mle(&line, &s).unwrap().gaussian;
    assert!(g.cov.cholesky().is_some());
}

#[test]
fn bad_samples_give_errors() {
    assert_eq!(Gaussian::mle(&[], &MleSettings::default()).err(), Some(ControllerError::NoSamples));
    let bad = Pose::new(Vector3::new(f64::NAN, 0.0, 0.0), Quat::IDENTITY);
    assert!(matches!(Gaussian::mle(&[bad], &MleSettings::default()), Err(ControllerError::NonFinite(_))));
    // A cap of one iteration cannot converge on spread samples: a clear error, not a guess.
    let spread: Vec<Pose> = (0..5).map(|i| Pose::new(Vector3::zeros(), Quat::from_axis_angle(&Vector3::z(), 0.3 * i as f64))).collect();
    let s = MleSettings { max_iterations: 1, ..Default::default() };
    assert!(matches!(Gaussian::mle(&spread, &s), Err(ControllerError::NotConverged { iterations: 1, .. })));
}

#[test]
fn density_matches_the_closed_form() {
    let cov = Cov6::from_diagonal(&Vector6::new(1e-6, 4e-6, 9e-6, 1e-4, 1e-4, 4e-4));
    let g = Gaussian::new(Pose::new(Vector3::new(1.0, 2.0, 3.0), Quat::from_axis_angle(&Vector3::x(), 0.4)), cov);
    let det: f64 = cov.diagonal().iter().product();
    let peak = 1.0 / ((2.0 * std::f64::consts::PI).powi(6) * det).sqrt();
    assert!((g.density(&g.mean).unwrap() / peak - 1.0).abs() < 1e-12);
    // One standard deviation along x: factor exp(−½).
    let x = g.mean.exp(&Tangent::new(1e-3, 0.0, 0.0, 0.0, 0.0, 0.0));
    assert!((g.density(&x).unwrap() / peak - (-0.5f64).exp()).abs() < 1e-12);
    // Not positive definite: an error.
    assert!(Gaussian::new(g.mean, Cov6::zeros()).density(&x).is_err());
}
