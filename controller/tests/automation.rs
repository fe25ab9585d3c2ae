//! The automated trajectory fixture (the follow-up's (35)–(36)) against analytic cases: a
//! straight trajectory's direction is its own, the automation term is the velocity controller
//! (32) of it, nothing is added at the end, and a point carried by it and the fixture's
//! spring along a curved trajectory arrives at its end (random starts, property test).

// A test or benchmark: its failure is its panic.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use nalgebra::{Matrix6, Vector3};
use proptest::prelude::*;
use vfbench_controller::framework::{automation_direction, automation_wrench};
use vfbench_controller::manifold::{Pose, Quat};
use vfbench_controller::trajectory::TrajectoryFixture;
use vfbench_controller::Gaussian;

fn at(p: Vector3<f64>) -> Pose {
    Pose::new(p, Quat::IDENTITY)
}

fn fixture(points: impl Iterator<Item = Vector3<f64>>) -> TrajectoryFixture {
    TrajectoryFixture::from_samples(points.map(|p| Gaussian::new(at(p), Matrix6::from_diagonal_element(1e-4))).collect()).unwrap()
}

/// Straight down from 0.3 m to 0.1 m in 21 samples.
fn descent() -> TrajectoryFixture {
    fixture((0..=20).map(|i| Vector3::new(0.5, 0.0, 0.3 - 0.01 * f64::from(i))))
}

/// A quarter circle of radius 0.1 m from (0.6, 0, 0.2) down to (0.5, 0, 0.1), 40 samples.
fn arc() -> TrajectoryFixture {
    fixture((0..40).map(|i| {
        let phi = std::f64::consts::FRAC_PI_2 * f64::from(i) / 39.0;
        Vector3::new(0.5 + 0.1 * phi.cos(), 0.0, 0.2 - 0.1 * phi.sin())
    }))
}

#[test]
fn on_a_straight_trajectory_the_direction_is_its_own_and_none_at_its_end() {
    let down = Vector3::new(0.0, 0.0, -1.0);
    let traj = descent();
    for z in [0.35, 0.3, 0.255, 0.2, 0.123, 0.105] {
        // Beside the trajectory (1 cm in y): the direction is the trajectory's, not towards it.
        let d = automation_direction(&traj, &at(Vector3::new(0.5, 0.01, z))).unwrap().unwrap();
        assert!((d - down).norm() < 1e-12, "z {z}: {d}");
    }
    for z in [0.1, 0.09, 0.0] {
        assert_eq!(automation_direction(&traj, &at(Vector3::new(0.5, 0.0, z))).unwrap(), None, "z {z}");
    }
}

#[test]
fn the_automation_term_is_the_velocity_controller_of_the_direction() {
    let traj = descent();
    let v = Vector3::new(0.01, -0.02, -0.03);
    let w = automation_wrench(&traj, &at(Vector3::new(0.5, 0.0, 0.2)), &v, 0.05, 150.0).unwrap();
    // 150 (0.05 (0, 0, −1) − v) = (−1.5, 3, −3) N.
    assert!((w - Vector3::new(-1.5, 3.0, -3.0)).norm() < 1e-12, "{w}");
    // At the end nothing is added, whatever the velocity.
    assert_eq!(automation_wrench(&traj, &at(Vector3::new(0.5, 0.0, 0.05)), &v, 0.05, 150.0).unwrap(), Vector3::zeros());
    assert!(automation_direction(&traj, &at(Vector3::new(f64::NAN, 0.0, 0.2))).is_err());
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(32))]

    /// ẋ = ẋ_aut δ̃ + k (μ_PB − x) (the automation and the spring over a damping, k = 5 /s),
    /// integrated for 10 s at 1 ms from a start within 2 cm of the arc's first sample: the point
    /// ends within 1 mm of the arc's last sample (the arc is ~16 cm long; at 5 cm/s that is 3 s).
    #[test]
    fn the_automated_fixture_carries_a_point_to_the_trajectorys_end(dx in -0.02..0.02f64, dy in -0.02..0.02f64, dz in -0.02..0.02f64) {
        let traj = arc();
        let end = traj.samples()[39].mean.position;
        let mut x = Vector3::new(0.6 + dx, dy, 0.2 + dz);
        for _ in 0..10_000 {
            let pose = at(x);
            let push = automation_direction(&traj, &pose).unwrap().map_or(Vector3::zeros(), |d| 0.05 * d);
            let pull = 5.0 * (traj.expert(&pose).unwrap().mean.position - x);
            x += (push + pull) * 1e-3;
        }
        prop_assert!((x - end).norm() < 1e-3, "ends {:.2} mm from the end", (x - end).norm() * 1e3);
    }
}
