//! S¹ and S² (Exp/Log axioms, property tests), the cylindrical and spherical poses of the
//! follow-up's Appendix H (round trips) and its manifold Jacobians (74)–(78) against central
//! finite differences of the conversions, an outside computation of the same derivative.

// A test or benchmark: its failure is its panic.
#![allow(clippy::unwrap_used, clippy::expect_used)]

mod common;

use common::quat_strategy;
use nalgebra::{Matrix6, Vector3, Vector6};
use proptest::prelude::*;
use vfbench_controller::framework::{
    align_rotation, cylindrical_jacobian, sphere_exp, sphere_log, spherical_coupling_as_printed, spherical_jacobian, Circle,
    CylindricalPose, SphericalPose,
};
use vfbench_controller::manifold::{Pose, Quat};

fn unit(v: (f64, f64, f64)) -> Vector3<f64> {
    Vector3::new(v.0, v.1, v.2).normalize()
}

fn direction() -> impl Strategy<Value = Vector3<f64>> {
    (-1.0f64..1.0, -1.0f64..1.0, -1.0f64..1.0).prop_filter("not too small", |v| v.0 * v.0 + v.1 * v.1 + v.2 * v.2 > 1e-2).prop_map(unit)
}

/// The pose after moving for `h` seconds at twist [ṗ (world); ω (body)].
fn moved(x: &Pose, twist: &Vector6<f64>, h: f64) -> Pose {
    let w = Vector3::new(twist[3], twist[4], twist[5]);
    // Quat::exp takes the half-angle tangent: a body turn of ω h is Exp(ω h / 2).
    Pose::new(x.position + h * Vector3::new(twist[0], twist[1], twist[2]), x.rotation * Quat::exp(&(w * (0.5 * h))))
}

/// The body angular velocity that takes rotation a to b in time `dt`.
fn body_rate(a: &Quat, b: &Quat, dt: f64) -> Vector3<f64> {
    (a.inv() * *b).log() * (2.0 / dt)
}

proptest! {
    #[test]
    fn circle_exp_and_log_invert_each_other(a in -10.0f64..10.0, u in -3.1f64..3.1, b in -10.0f64..10.0) {
        let (a, b) = (Circle::from_angle(a), Circle::from_angle(b));
        prop_assert!(a.log(&a).abs() < 1e-15);
        prop_assert!((a.log(&a.exp(u)) - u).abs() < 1e-12);
        let back = a.exp(a.log(&b));
        prop_assert!((back.cos - b.cos).abs() < 1e-12 && (back.sin - b.sin).abs() < 1e-12);
        prop_assert!((a.log(&b) + b.log(&a)).abs() < 1e-12 || (a.log(&b).abs() - std::f64::consts::PI).abs() < 1e-9);
    }

    #[test]
    fn sphere_exp_and_log_invert_each_other(p in direction(), q in direction(), v in (-1.0f64..1.0, -1.0f64..1.0, -1.0f64..1.0)) {
        // Log_p(q) is tangent at p, as long as the geodesic distance, and Exp takes it back to q.
        let u = sphere_log(&p, &q);
        prop_assert!(u.dot(&p).abs() < 1e-12);
        prop_assert!((u.norm() - p.dot(&q).clamp(-1.0, 1.0).acos()).abs() < 1e-9);
        if p.dot(&q) > -0.999 {
            prop_assert!((sphere_exp(&p, &u) - q).norm() < 1e-9);
        }
        // A tangent shorter than π comes back from Exp through Log.
        let t = Vector3::new(v.0, v.1, v.2);
        let t = t - p * p.dot(&t);
        prop_assert!((sphere_log(&p, &sphere_exp(&p, &t)) - t).norm() < 1e-9);
        prop_assert!(sphere_log(&p, &p).norm() < 1e-15);
    }

    #[test]
    fn the_conversions_of_appendix_h_round_trip(p in (-1.0f64..1.0, -1.0f64..1.0, -1.0f64..1.0), q in quat_strategy()) {
        let x = Pose::new(Vector3::new(p.0, p.1, p.2), q);
        prop_assume!(x.position.xy().norm() > 1e-3);
        for back in [CylindricalPose::from_cartesian(&x).to_cartesian(), SphericalPose::from_cartesian(&x).to_cartesian()] {
            prop_assert!((back.position - x.position).norm() < 1e-12);
            prop_assert!((back.rotation.dot(&x.rotation).abs() - 1.0).abs() < 1e-12);
        }
        // The align rotation takes ẑ to the direction.
        let s = x.position.normalize();
        prop_assert!((align_rotation(&s).rotate(&Vector3::z()) - s).norm() < 1e-12);
    }

    /// (74)–(76): ẋ_M2 = J ẋ_M1 against the central difference of the conversion (68)–(69).
    #[test]
    fn the_cylindrical_jacobian_is_the_derivative_of_the_conversion(
        p in (-1.0f64..1.0, -1.0f64..1.0, -1.0f64..1.0), q in quat_strategy(), t in proptest::collection::vec(-1.0f64..1.0, 6),
    ) {
        let x = Pose::new(Vector3::new(p.0, p.1, p.2), q);
        prop_assume!(x.position.xy().norm() > 0.1);
        let twist = Vector6::from_column_slice(&t);
        let h = 1e-6;
        let (a, b) = (CylindricalPose::from_cartesian(&moved(&x, &twist, -h)), CylindricalPose::from_cartesian(&moved(&x, &twist, h)));
        let fd = Vector6::from_iterator(
            [a.angle.log(&b.angle) / (2.0 * h), (b.radius_m - a.radius_m) / (2.0 * h), (b.z_m - a.z_m) / (2.0 * h)]
                .into_iter()
                .chain(body_rate(&a.rotation, &b.rotation, 2.0 * h).iter().copied()),
        );
        let j = cylindrical_jacobian(&x) * twist;
        prop_assert!((j - fd).norm() < 1e-6 * (1.0 + fd.norm()), "J ẋ = {j}, finite difference {fd}");
    }

    /// (77) and the exact coupling against the central difference of (71)–(72); (78) as printed
    /// agrees for a motion in the meridian plane.
    #[test]
    fn the_spherical_jacobian_is_the_derivative_of_the_conversion(
        p in (-1.0f64..1.0, -1.0f64..1.0, -1.0f64..1.0), q in quat_strategy(), t in proptest::collection::vec(-1.0f64..1.0, 6),
    ) {
        let x = Pose::new(Vector3::new(p.0, p.1, p.2), q);
        prop_assume!(x.position.norm() > 0.1 && x.position.normalize().z > -0.9);
        let twist = Vector6::from_column_slice(&t);
        let j = spherical_jacobian(&x);
        let fd = spherical_difference(&x, &twist);
        prop_assert!((j * twist - fd).norm() < 1e-6 * (1.0 + fd.norm()), "J ẋ = {}, finite difference {fd}", j * twist);
        // A meridian motion: ṗ in the plane of ẑ and s, so s × ṗ ⊥ ẑ and the twist vanishes.
        let s = x.position.normalize();
        let meridian = s * t[0] + (Vector3::z() - s * s.z) * t[1];
        let m_twist = Vector6::new(meridian.x, meridian.y, meridian.z, t[3], t[4], t[5]);
        let printed = spherical_coupling_as_printed(&x) * meridian + Vector3::new(t[3], t[4], t[5]);
        let fd = spherical_difference(&x, &m_twist);
        prop_assert!((printed - fd.fixed_rows::<3>(3)).norm() < 1e-6 * (1.0 + fd.norm()));
    }
}

/// The central difference of the M3 velocity [u̇ (R_align's x, y at x); ṙ; ω_M3].
fn spherical_difference(x: &Pose, twist: &Vector6<f64>) -> Vector6<f64> {
    let h = 1e-6;
    let (a, b) = (SphericalPose::from_cartesian(&moved(x, twist, -h)), SphericalPose::from_cartesian(&moved(x, twist, h)));
    let s_dot = (b.direction - a.direction) / (2.0 * h);
    let on_align = align_rotation(&SphericalPose::from_cartesian(x).direction).to_rotation_matrix().transpose() * s_dot;
    let w = body_rate(&a.rotation, &b.rotation, 2.0 * h);
    Vector6::new(on_align.x, on_align.y, (b.radius_m - a.radius_m) / (2.0 * h), w.x, w.y, w.z)
}

#[test]
fn off_the_meridian_the_printed_coupling_78_misses_the_align_frames_twist() {
    // s tilted 60° from ẑ, moving along the parallel (east): (78) differs from the derivative.
    let x = Pose::new(Vector3::new(0.3 * 3f64.sqrt() / 2.0, 0.0, 0.15), Quat::IDENTITY);
    let twist = Vector6::new(0.0, 0.1, 0.0, 0.0, 0.0, 0.0);
    let fd = spherical_difference(&x, &twist);
    let printed = spherical_coupling_as_printed(&x) * Vector3::new(0.0, 0.1, 0.0);
    let exact: Matrix6<f64> = spherical_jacobian(&x);
    assert!(((exact * twist).fixed_rows::<3>(3) - fd.fixed_rows::<3>(3)).norm() < 1e-7);
    assert!((printed - fd.fixed_rows::<3>(3)).norm() > 0.05, "printed {printed}, derivative {}", fd.fixed_rows::<3>(3));
}
