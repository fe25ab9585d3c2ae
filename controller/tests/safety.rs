//! Whatever the input, a tick returns a finite, bounded wrench or a typed error; it never panics.

// A test or benchmark: its failure is its panic.
#![allow(clippy::unwrap_used, clippy::expect_used)]

mod common;

use common::*;
use nalgebra::{Matrix6, Vector3};
use proptest::prelude::*;
use vfbench_controller::fixture::{ControllerParams, VirtualFixtureController};
use vfbench_controller::gaussian::Gaussian;
use vfbench_controller::manifold::{Cov6, Pose, Quat};
use vfbench_controller::trajectory::TrajectoryFixture;

fn nasty_f64() -> impl Strategy<Value = f64> {
    prop_oneof![
        8 => -1.0f64..1.0,
        1 => Just(f64::NAN),
        1 => Just(f64::INFINITY),
        1 => Just(-1e300),
        1 => Just(0.0),
    ]
}

fn nasty_pose() -> impl Strategy<Value = Pose> {
    prop_oneof![
        6 => pose_strategy(),
        1 => (nasty_f64(), nasty_f64(), nasty_f64(), nasty_f64()).prop_map(|(a, b, c, d)| Pose { position: Vector3::new(a, b, c), rotation: Quat { w: d, x: a, y: b, z: c } }),
    ]
}

fn nasty_cov() -> impl Strategy<Value = Cov6> {
    prop_oneof![
        4 => (1e-10f64..1e-2).prop_map(|v| Cov6::identity() * v),
        1 => Just(Cov6::zeros()),
        1 => Just(-Cov6::identity()),
        1 => Just(Cov6::identity() * f64::NAN),
        1 => Just(Cov6::identity() * 1e300),
        1 => proptest::collection::vec(-1.0f64..1.0, 36).prop_map(|v| Matrix6::from_column_slice(&v)),
    ]
}

fn nasty_expert() -> impl Strategy<Value = Gaussian> {
    (nasty_pose(), nasty_cov()).prop_map(|(m, c)| Gaussian::new(m, c))
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(400))]

    #[test]
    fn tick_is_finite_and_bounded_or_an_error(
        x_ee in nasty_pose(),
        experts in proptest::collection::vec(nasty_expert(), 0..40),
        target in proptest::option::of(nasty_pose()),
        traj in proptest::option::of(proptest::collection::vec(nasty_expert(), 2..5)),
        antipodal in any::<bool>(),
    ) {
        let params = ControllerParams::default();
        let ctl = VirtualFixtureController::new(params).unwrap();
        let mut experts = experts;
        if antipodal && !experts.is_empty() {
            // Add the same expert with −q: the same rotation.
            let mut twin = experts[0];
            twin.mean.rotation = twin.mean.rotation.neg();
            experts.push(twin);
        }
        let fixture = traj.and_then(|t| TrajectoryFixture::from_samples(t).ok());
        // An error is an allowed answer; a wrench must be finite and bounded.
        if let Ok(out) = ctl.tick(&x_ee, &experts, target.as_ref(), fixture.as_ref()) {
            let w = out.wrench_world;
            prop_assert!(w.iter().all(|v| v.is_finite()), "{w}");
            prop_assert!(w.fixed_rows::<3>(0).norm() <= params.max_force_n + 1e-9);
            prop_assert!(w.fixed_rows::<3>(3).norm() <= params.max_torque_nm + 1e-9);
        }
    }
}

#[test]
fn no_experts_and_no_trajectory_give_zero_wrench() {
    let ctl = VirtualFixtureController::new(ControllerParams::default()).unwrap();
    let out = ctl.tick(&down_pose(0.0, 0.0, 0.1, 0.0), &[], None, None).unwrap();
    assert_eq!(out.wrench_world, nalgebra::Vector6::zeros());
    assert!(out.fused_cov().is_none() && out.product.is_none() && out.moe.is_none());
}

#[test]
fn a_nan_end_effector_is_an_error() {
    use vfbench_controller::ControllerError;
    let ctl = VirtualFixtureController::new(ControllerParams::default()).unwrap();
    let nan = Pose::new(Vector3::new(f64::NAN, 0.0, 0.0), Quat::IDENTITY);
    let r = ctl.tick(&nan, &[], None, None);
    assert!(matches!(r, Err(ControllerError::NonFinite("end-effector pose"))), "{r:?}");
}

/// Zero or non-unit quaternions are refused with a typed error, not turned into a wrong wrench.
#[test]
fn non_unit_quaternions_are_typed_errors() {
    use vfbench_controller::ControllerError;
    let ctl = VirtualFixtureController::new(ControllerParams::default()).unwrap();
    let good = down_pose(0.0, 0.0, 0.0, 0.0);
    let expert = Gaussian::new(down_pose(0.01, 0.0, 0.0, 0.0), Cov6::identity() * 1e-6);
    assert!(ctl.tick(&good, &[expert], None, None).is_ok());
    for q in [Quat { w: 0.0, x: 0.0, y: 0.0, z: 0.0 }, Quat { w: 2.0, x: 0.0, y: 0.0, z: 0.0 }, Quat { w: 0.99, x: 0.0, y: 0.0, z: 0.0 }] {
        let bad = Pose::new(good.position, q);
        let r = ctl.tick(&bad, &[expert], None, None);
        assert!(matches!(r, Err(ControllerError::NotUnitQuaternion { what: "the end-effector rotation", .. })), "ee {q:?}: {r:?}");
        let mut bad_expert = expert;
        bad_expert.mean.rotation = q;
        let r = ctl.tick(&good, &[bad_expert], None, None);
        assert!(matches!(r, Err(ControllerError::NotUnitQuaternion { what: "an expert's mean rotation", .. })), "expert {q:?}: {r:?}");
        let r = ctl.tick(&good, &[expert], Some(&bad), None);
        assert!(matches!(r, Err(ControllerError::NotUnitQuaternion { what: "the expected target's rotation", .. })), "target {q:?}: {r:?}");
    }
}

#[test]
fn the_bound_caps_a_far_stiff_attractor() {
    let params = ControllerParams { max_force_n: 5.0, ..Default::default() };
    let ctl = VirtualFixtureController::new(params).unwrap();
    let expert = Gaussian::new(down_pose(0.1, 0.0, 0.0, 0.0), Cov6::identity() * 1e-9);
    let mut moe = params.moe;
    moe.init_expert = None;
    let ctl2 = VirtualFixtureController::new(ControllerParams { moe, ..params }).unwrap();
    for c in [ctl, ctl2] {
        let out = c.tick(&down_pose(0.0, 0.0, 0.0, 0.0), &[expert], None, None).unwrap();
        assert!(out.saturated);
        assert!((out.wrench_world.fixed_rows::<3>(0).norm() - 5.0).abs() < 1e-9);
    }
}
