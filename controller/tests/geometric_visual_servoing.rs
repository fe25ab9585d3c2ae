//! The geometric visual-servoing fixture on M2, on the follow-up's VIII-F scene: a circular
//! test-tube holder, eight slots 45° apart on a 8 cm circle about a vertical axis, each detected
//! precisely, the gating of its M2 example (l = (0.1 rad, 0.05 m, 0.2 m), a 0.2 rad dead zone
//! along the angle). The expected wrenches are worked by hand from the geometry: the stiffness
//! along the angle and the radius times the offset, turned into tangential and radial forces by
//! the radius; nothing along the holder's axis (the insertion, left to the operator).

// A test or benchmark: its failure is its panic.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use std::f64::consts::{FRAC_PI_4, PI};

use nalgebra::{Matrix6, Vector3, Vector6};
use proptest::prelude::*;
use vfbench_controller::framework::{
    cylindrical_jacobian, detection_on_cylinder, AdditionalExpertParams, CylindricalChart, CylindricalVisualServoing,
    GeometricGatingParams, ManifoldExpert,
};
use vfbench_controller::gaussian::Gaussian;
use vfbench_controller::manifold::{Cov6, Pose, Quat};
use vfbench_controller::stiffness::StiffnessParams;

const RADIUS_M: f64 = 0.08;
/// The angle's stiffness: 1500 N/m at the slots' radius, (0.08 m)² · 1500 N/m.
const K_ANGLE_N_M_PER_RAD: f64 = 9.6;

fn holder() -> Pose {
    Pose::new(Vector3::new(0.4, -0.2, 0.05), Quat::from_axis_angle(&Vector3::z(), 0.3))
}

/// The world pose at holder angle θ, radius r, height z, tube axis down, q_M2 fixed.
fn at(theta: f64, r: f64, z: f64) -> Pose {
    let local = Pose::new(
        Vector3::new(r * theta.cos(), r * theta.sin(), z),
        Quat::from_axis_angle(&Vector3::z(), theta) * Quat::from_axis_angle(&Vector3::x(), PI),
    );
    holder().compose(&local)
}

/// The slots at `offset` + k·45°, detected with 0.1 mm and 0.1 mrad.
fn slots(offset: f64) -> Vec<Gaussian> {
    (0..8).map(|k| Gaussian::new(at(offset + f64::from(k) * FRAC_PI_4, RADIUS_M, 0.0), Cov6::identity() * 1e-8)).collect()
}

fn fixture() -> CylindricalVisualServoing {
    CylindricalVisualServoing {
        world_from_fixture: holder(),
        gating: GeometricGatingParams::test_tube_holder(),
        stiffness: StiffnessParams {
            k_full: Matrix6::from_diagonal(&Vector6::new(K_ANGLE_N_M_PER_RAD, 1500.0, 1500.0, 20.0, 20.0, 20.0)),
            zero_row: Some(2),
            ..Default::default()
        },
    }
}

fn world_wrench(f: &CylindricalVisualServoing, x: &Pose, detections: &[Gaussian], target: Option<&Pose>) -> Vector6<f64> {
    f.expert(x, detections, target).unwrap().unwrap().to_world().unwrap().wrench
}

/// The force a slot at θ_s exerts on x at θ_s + dθ, radius r: −k_θ dθ / r along θ̂ and
/// −1500 (r − 0.08) along r̂, in the world.
fn expected_force(theta_x: f64, d_theta: f64, r: f64) -> Vector3<f64> {
    let (radial, tangential) = (Vector3::new(theta_x.cos(), theta_x.sin(), 0.0), Vector3::new(-theta_x.sin(), theta_x.cos(), 0.0));
    holder().rotation.rotate(&(tangential * (-K_ANGLE_N_M_PER_RAD * d_theta / r) + radial * (-1500.0 * (r - RADIUS_M))))
}

#[test]
fn near_a_slot_the_fixture_pulls_towards_it_along_the_angle_and_the_radius_and_not_along_the_axis() {
    let f = fixture();
    // Beside slot 2, and beside slot 0 of a holder turned so that it sits on the chart's cut at
    // ±π: 0.05 rad past it across the cut.
    for (offset, theta_x) in [(0.0, 2.0 * FRAC_PI_4 + 0.05), (PI, -PI + 0.05)] {
        let x = at(theta_x, 0.085, 0.03);
        let w = world_wrench(&f, &x, &slots(offset), None);
        let expected = expected_force(theta_x, 0.05, 0.085);
        assert!((w.fixed_rows::<3>(0) - expected).norm() < 1e-3 * expected.norm(), "θ = {theta_x}: {w}, expected {expected}");
        assert!(w.fixed_rows::<3>(3).norm() < 1e-6, "no torque: the tube is aligned on M2 ({w})");
    }
}

#[test]
fn half_way_between_two_slots_they_weigh_the_same() {
    let f = fixture();
    let x = at(2.5 * FRAC_PI_4, 0.08, 0.03);
    let expert = f.expert(&x, &slots(0.0), None).unwrap().unwrap();
    // The pull of the two cancels along the angle: no tangential force.
    let w = expert.to_world().unwrap().wrench;
    let tangential = holder().rotation.rotate(&Vector3::new(-(2.5 * FRAC_PI_4).sin(), (2.5 * FRAC_PI_4).cos(), 0.0));
    assert!(w.fixed_rows::<3>(0).dot(&tangential).abs() < 1e-6, "{w}");
    // The moment-matched covariance spans both slots: variance along the angle (π/8)².
    assert!((expert.cov[(0, 0)] - (PI / 8.0).powi(2)).abs() < 1e-3 * (PI / 8.0).powi(2), "{}", expert.cov);
}

#[test]
fn far_from_the_expected_target_the_additional_expert_takes_the_weight_and_the_stiffness_goes() {
    let mut f = fixture();
    f.gating.additional = Some(AdditionalExpertParams {
        lengths: Vector6::new(0.0, 0.02, 0.02, 0.0, 0.0, 0.0),
        dead_lengths: Vector6::new(0.0, 1.0, 1.0, 0.0, 0.0, 0.0),
        dead_radius: 0.05,
        cov: Cov6::identity(),
    });
    // 3 cm above the slot, within the additional expert's 5 cm dead zone: it weighs nothing.
    let x = at(2.0 * FRAC_PI_4 + 0.05, 0.085, 0.03);
    let near = world_wrench(&f, &x, &slots(0.0), Some(&at(2.0 * FRAC_PI_4, RADIUS_M, 0.0)));
    // The target 20 cm up: 12 cm past the dead zone, six lengths; it weighs as much as the slot,
    // its covariance of 1 enters the mixture, the precision falls below κ: no stiffness.
    let far = world_wrench(&f, &x, &slots(0.0), Some(&at(2.0 * FRAC_PI_4, RADIUS_M, 0.2)));
    assert!((near.fixed_rows::<3>(0) - expected_force(2.0 * FRAC_PI_4 + 0.05, 0.05, 0.085)).norm() < 0.05 * near.norm(), "{near}");
    assert!(far.norm() < 1e-2 * near.norm(), "far {far} against near {near}");
}

proptest! {
    /// A detection's covariance put on M2 and carried back by (12) and (14) is the one it had.
    #[test]
    fn a_detection_carried_onto_m2_and_back_keeps_its_covariance(
        theta in -PI..PI, r in 0.03f64..0.15, entries in proptest::collection::vec(-1.0f64..1.0, 36),
    ) {
        let a = Matrix6::from_column_slice(&entries);
        let cov = 1e-4 * (a * a.transpose() + 0.1 * Matrix6::identity());
        let detection = Gaussian::new(at(theta, r, 0.0), cov);
        let chart = CylindricalChart::new(holder(), theta - 0.2);
        let on_m2 = detection_on_cylinder(&chart, &detection).unwrap();
        let back = ManifoldExpert {
            wrench: Vector6::zeros(),
            cov: on_m2.cov,
            jacobian: cylindrical_jacobian(&chart.fixture_from_world(&detection.mean)),
            world_from_fixture: holder().rotation,
        }
        .to_world()
        .unwrap()
        .cov;
        prop_assert!((back - cov).norm() < 1e-9 * cov.norm(), "{back}\nagainst {cov}");
    }

    /// VII-B 1: whatever the offset, nothing along the holder's axis (the insertion).
    #[test]
    fn the_fixture_never_pushes_along_the_insertion_axis(
        theta in -PI..PI, r in 0.03f64..0.15, z in -0.05f64..0.2, turn in (-0.3f64..0.3, -0.3f64..0.3, -0.3f64..0.3),
    ) {
        let base = at(theta, r, z);
        let x = Pose::new(base.position, base.rotation * Quat::exp(&(0.5 * Vector3::new(turn.0, turn.1, turn.2))));
        let w = world_wrench(&fixture(), &x, &slots(0.1), None);
        let axis = holder().rotation.rotate(&Vector3::z());
        prop_assert!(w.fixed_rows::<3>(0).dot(&axis).abs() < 1e-9 * (1.0 + w.norm()), "{w}");
    }
}
