//! Axioms of the R³ × S³ operations (property tests) and the transport's geometry.

// A test or benchmark: its failure is its panic.
#![allow(clippy::unwrap_used, clippy::expect_used)]

mod common;

use approx::assert_relative_eq;
use common::*;
use nalgebra::{Matrix6, Vector3, Vector6};
use proptest::prelude::*;
use vfbench_controller::gaussian::Gaussian;
use vfbench_controller::manifold::{transport, transport_cov, transport_matrix, transport_rotation, Cov6, Pose, Quat, Tangent};

proptest! {
    #![proptest_config(ProptestConfig::with_cases(500))]

    #[test]
    fn exp_of_log_returns_the_point(g in pose_strategy(), x in pose_strategy()) {
        let back = g.exp(&g.log(&x));
        prop_assert!((back.position - x.position).norm() < 1e-12);
        // The wrap of footnote 1: the same rotation, possibly the antipodal quaternion.
        prop_assert!(same_rotation(&back.rotation, &x.rotation, 1e-12));
        if (g.rotation.inv() * x.rotation).w >= 0.0 {
            prop_assert!((back.rotation.as_vector() - x.rotation.as_vector()).norm() < 1e-12);
        }
    }

    #[test]
    fn log_at_itself_is_zero(g in pose_strategy()) {
        prop_assert!(g.log(&g).norm() < 1e-15);
    }

    #[test]
    fn log_of_the_antipode_is_zero(q in quat_strategy()) {
        let g = Pose::new(Vector3::zeros(), q);
        let x = Pose::new(Vector3::zeros(), q.neg());
        prop_assert!(g.log(&x).norm() < 1e-12);
        prop_assert!(q.neg().log().iter().zip(q.log().iter()).all(|(a, b)| (a - b).abs() < 1e-12));
    }

    #[test]
    fn q_and_minus_q_are_the_same_rotation(q in quat_strategy(), v in (-1.0f64..1.0, -1.0f64..1.0, -1.0f64..1.0)) {
        let v = Vector3::new(v.0, v.1, v.2);
        prop_assert!((q.rotate(&v) - q.neg().rotate(&v)).norm() < 1e-12);
    }

    #[test]
    fn log_is_finite_and_bounded(q in quat_strategy()) {
        let l = q.log();
        prop_assert!(l.iter().all(|v| v.is_finite()));
        // With the wrap, the half angle is at most π/2.
        prop_assert!(l.norm() <= std::f64::consts::FRAC_PI_2 + 1e-12);
    }

    #[test]
    fn transport_keeps_covariances_spd_and_is_undone_by_the_reverse(g in pose_strategy(), h in pose_strategy(), seed in 0u64..1000) {
        let a = Matrix6::from_fn(|i, j| (((i * 7 + j * 3) as u64 + seed) % 11) as f64 / 11.0 - 0.5);
        let cov: Cov6 = a * a.transpose() + Cov6::identity() * 1e-3;
        let moved = transport_cov(&g, &h, &cov);
        prop_assert!(moved.cholesky().is_some());
        prop_assert!((moved - moved.transpose()).norm() < 1e-12);
        let back = transport_cov(&h, &g, &moved);
        prop_assert!((back - cov).norm() < 1e-9 * cov.norm());
        // An isometry: eigenvalues (trace, determinant) are preserved.
        prop_assert!((moved.trace() - cov.trace()).abs() < 1e-9 * cov.trace());
    }

    #[test]
    fn transport_by_blocks_equals_the_full_product_to_the_bit(g in pose_strategy(), h in pose_strategy(), seed in 0u64..1000) {
        // Any matrix (not only covariances), entries of many magnitudes: the block form must sum
        // the same products in the same order as A Σ Aᵀ with the full 6×6 A.
        let cov = Matrix6::from_fn(|i, j| {
            let k = ((i * 13 + j * 5) as u64 + seed * 7919) % 97;
            (k as f64 / 97.0 - 0.4) * 10f64.powi((k % 9) as i32 - 4)
        });
        let a = transport_matrix(&g, &h);
        let full = a * cov * a.transpose();
        let full = 0.5 * (full + full.transpose());
        let blocks = transport_cov(&g, &h, &cov);
        // `==` on f64: equal values, +0 and −0 alike.
        prop_assert!(blocks.iter().zip(full.iter()).all(|(x, y)| x == y), "{blocks} vs {full}");
    }

    #[test]
    fn transport_rotation_equals_its_formula_with_e_to_the_bit(g in quat_strategy(), h in quat_strategy()) {
        // A = Eᵀ Q(h)ᵀ R∥ Q(g) E evaluated literally, with the 4×3 selector E.
        let h = if g.dot(&h) < 0.0 { h.neg() } else { h };
        let log_gh = (g.inv() * h).log();
        let m = log_gh.norm();
        let e = nalgebra::SMatrix::<f64, 4, 3>::new(0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0);
        let r_par = if m < 1e-12 {
            nalgebra::Matrix4::identity()
        } else {
            let u = g.left_matrix() * nalgebra::Vector4::new(0.0, log_gh.x, log_gh.y, log_gh.z) / m;
            nalgebra::Matrix4::identity() - m.sin() * g.as_vector() * u.transpose() + (m.cos() - 1.0) * u * u.transpose()
        };
        let literal = e.transpose() * h.left_matrix().transpose() * r_par * g.left_matrix() * e;
        let a = transport_rotation(&g, &h);
        prop_assert!(a.iter().zip(literal.iter()).all(|(x, y)| x == y), "{a} vs {literal}");
    }

    #[test]
    fn transport_carries_the_geodesic_direction_to_its_end(g in quat_strategy(), h in quat_strategy()) {
        // Along the geodesic from g to h, the velocity Log_g(h) arrives at h as −Log_h(g).
        let a = transport_rotation(&g, &h);
        let v = (g.inv() * h).log();
        let w = (h.inv() * g).log();
        prop_assert!((a * v + w).norm() < 1e-9);
    }

    #[test]
    fn transport_preserves_lengths_of_vectors(g in pose_strategy(), h in pose_strategy(), u in (-1.0f64..1.0, -1.0f64..1.0, -1.0f64..1.0)) {
        let t = Tangent::new(0.0, 0.0, 0.0, u.0, u.1, u.2);
        prop_assert!((transport(&g, &h, &t).norm() - t.norm()).abs() < 1e-12);
    }
}

#[test]
fn no_nan_near_the_identity_or_at_antipodes() {
    for eps in [0.0, 1e-300, 1e-20, 1e-13, 1e-12, 1e-11, 1e-8] {
        for q in
            [Quat::new(1.0, eps, 0.0, 0.0), Quat::new(-1.0, 0.0, eps, 0.0), Quat::new(eps, 1.0, 0.0, 0.0), Quat::new(-eps, 0.0, 0.0, 1.0)]
        {
            let l = q.log();
            assert!(l.iter().all(|v| v.is_finite()), "{q:?} -> {l:?}");
            let back = Quat::exp(&l);
            assert!(same_rotation(&back, &q, 1e-12), "{q:?}");
        }
        let u = Vector3::new(eps, -eps, 0.0);
        assert!(Quat::exp(&u).is_finite());
    }
    // Transport between a quaternion and its antipode is the identity (same tangent coordinates).
    let g = Quat::from_axis_angle(&Vector3::new(1.0, 2.0, 3.0), 0.7);
    assert_relative_eq!(transport_rotation(&g, &g.neg()), nalgebra::Matrix3::identity(), epsilon = 1e-12);
}

#[test]
fn half_angle_convention() {
    // A rotation by θ about z has Log = (0, 0, θ/2).
    let q = Quat::from_axis_angle(&Vector3::z(), 1.2);
    assert_relative_eq!(q.log(), Vector3::new(0.0, 0.0, 0.6), epsilon = 1e-12);
    // 270° about z is the same rotation as −90°: the wrap gives the short way.
    let q = Quat::from_axis_angle(&Vector3::z(), 1.5 * std::f64::consts::PI);
    assert_relative_eq!(q.log(), Vector3::new(0.0, 0.0, -0.25 * std::f64::consts::PI), epsilon = 1e-12);
}

#[test]
fn right_compose_jacobian_matches_finite_differences() {
    let mu = Pose::new(Vector3::new(0.3, -0.1, 0.2), Quat::from_axis_angle(&Vector3::new(0.2, 1.0, -0.4), 0.9));
    let t = Pose::new(Vector3::new(0.01, -0.02, 0.097), Quat::from_axis_angle(&Vector3::new(1.0, 0.3, 0.0), 2.5));
    // Build J column by column from finite differences and compare with the covariance map.
    let base = mu.compose(&t);
    let h = 1e-7;
    let mut j_fd = Matrix6::zeros();
    for k in 0..6 {
        let mut u = Tangent::zeros();
        u[k] = h;
        let plus = mu.exp(&u).compose(&t);
        let minus = mu.exp(&(-u)).compose(&t);
        let d: Vector6<f64> = (base.log(&plus) - base.log(&minus)) / (2.0 * h);
        j_fd.set_column(k, &d);
    }
    let cov = Cov6::from_diagonal(&Vector6::new(1e-6, 2e-6, 3e-6, 1e-4, 2e-4, 3e-4));
    let g = Gaussian::new(mu, cov).right_compose(&t);
    assert_relative_eq!(g.mean.position, base.position, epsilon = 1e-15);
    assert_relative_eq!(g.cov, j_fd * cov * j_fd.transpose(), epsilon = 1e-10, max_relative = 1e-6);
}
