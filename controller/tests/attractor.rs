//! The trajectory fixture's covariance-aware attractor (the follow-up's (60)–(61)) and the
//! geometry-aware gating (39), (40), (62)–(67): hand-computed cases and the orthogonality that
//! (61) promises.

// A test or benchmark: its failure is its panic.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use nalgebra::{Matrix6, Vector3, Vector6};
use proptest::prelude::*;
use vfbench_controller::framework::interpolated_attractor;
use vfbench_controller::manifold::{Pose, Quat};

#[test]
fn the_attractor_is_the_projection_under_the_identity_and_leans_to_the_precise_axis_otherwise() {
    let a = Pose::new(Vector3::zeros(), Quat::IDENTITY);
    let b = Pose::new(Vector3::new(1.0, 0.0, 0.0), Quat::IDENTITY);
    let x = Pose::new(Vector3::new(0.3, 0.2, 0.0), Quat::IDENTITY);
    let (p, nu) = interpolated_attractor(&a, &b, &Matrix6::identity(), &x);
    assert!((nu - 0.3).abs() < 1e-12 && (p.position - Vector3::new(0.3, 0.0, 0.0)).norm() < 1e-12);
    // Along the diagonal (1, 1, 0) with y a hundred times more precise than x, from (1, 0, 0):
    // ν = (1·1·1 + 0) / (1 + 100) by hand, not the Euclidean ½.
    let b = Pose::new(Vector3::new(1.0, 1.0, 0.0), Quat::IDENTITY);
    let x = Pose::new(Vector3::new(1.0, 0.0, 0.0), Quat::IDENTITY);
    let precision = Matrix6::from_diagonal(&Vector6::new(1.0, 100.0, 1.0, 1.0, 1.0, 1.0));
    let (_, nu) = interpolated_attractor(&a, &b, &precision, &x);
    assert!((nu - 1.0 / 101.0).abs() < 1e-12, "{nu}");
    // Beyond the ends ν is clamped; coincident samples give the first.
    let far = Pose::new(Vector3::new(5.0, 5.0, 0.0), Quat::IDENTITY);
    assert_eq!(interpolated_attractor(&a, &b, &Matrix6::identity(), &far).1, 1.0);
    assert_eq!(interpolated_attractor(&a, &a, &Matrix6::identity(), &far), (a, 0.0));
}

proptest! {
    /// Inside (0, 1) the residual Log_{μ_j}(x_ee) − ν Δ is Σ⁻¹-orthogonal to Δ: the spring of
    /// the fixture pulls only across the trajectory.
    #[test]
    fn the_residual_is_orthogonal_to_the_trajectory_under_the_precision(
        step in (-0.2f64..0.2, -0.2f64..0.2, -0.2f64..0.2), turn in (-0.3f64..0.3, -0.3f64..0.3, -0.3f64..0.3),
        ee in (-0.3f64..0.3, -0.3f64..0.3, -0.3f64..0.3), entries in proptest::collection::vec(-1.0f64..1.0, 36),
    ) {
        let a = Pose::new(Vector3::new(0.1, -0.2, 0.3), Quat::from_axis_angle(&Vector3::new(1.0, 2.0, 3.0), 0.7));
        let b = a.exp(&Vector6::new(step.0, step.1, step.2, turn.0, turn.1, turn.2));
        let x = a.exp(&Vector6::new(ee.0, ee.1, ee.2, 0.5 * turn.0, 0.1, -0.1));
        let m = Matrix6::from_column_slice(&entries);
        let precision = m * m.transpose() + Matrix6::identity() * 0.1;
        let (p, nu) = interpolated_attractor(&a, &b, &precision, &x);
        prop_assume!(nu > 1e-6 && nu < 1.0 - 1e-6);
        let delta = a.log(&b);
        let residual = a.log(&x) - delta * nu;
        prop_assert!((residual.transpose() * precision * delta)[(0, 0)].abs() < 1e-9 * (1.0 + delta.norm() * residual.norm()));
        // x_PB lies on the geodesic from μ_j to μ_{j+1}, ν of the way.
        prop_assert!((a.log(&p) - delta * nu).norm() < 1e-9);
    }
}
