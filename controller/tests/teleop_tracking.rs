//! Teleoperation coupling (1)–(2), τ = Jᵀw, the ref. [3] baseline, and connector tracking.

// A test or benchmark: its failure is its panic.
#![allow(clippy::unwrap_used, clippy::expect_used)]

mod common;

use common::down_pose;
use nalgebra::{SMatrix, SVector, Vector3, Vector6};
use vfbench_controller::baseline::{baseline_wrench, smoothstep, vision_weight, BaselineParams};
use vfbench_controller::gaussian::Gaussian;
use vfbench_controller::manifold::{Cov6, Pose, Quat};
use vfbench_controller::teleop::{couple, displacement, joint_torques, FrameMap, TeleopParams};
use vfbench_controller::tracking::{Tracker, TrackerParams};

fn frames() -> FrameMap {
    // The input device's world is the remote world shifted by 1.5 m along y and turned by 90°.
    FrameMap {
        remote_from_input: Pose::new(Vector3::new(0.0, -1.5, 0.0), Quat::from_axis_angle(&Vector3::z(), std::f64::consts::FRAC_PI_2)),
    }
}

#[test]
fn coupling_is_a_spring_between_the_two_end_effectors() {
    let p = TeleopParams::default();
    let f = frames();
    let remote = down_pose(0.5, 0.0, 0.2, 0.0);
    // The input end effector placed so that it maps 1 cm beyond the remote one along x.
    let target_in_remote = Pose::new(remote.position + Vector3::new(0.01, 0.0, 0.0), remote.rotation);
    let input = f.remote_from_input.inverse().compose(&target_in_remote);
    let w = couple(&p, &f, &remote, &Vector6::zeros(), &input, &Vector6::zeros(), &Vector6::zeros()).unwrap();
    assert!((w.remote - Vector6::new(10.0, 0.0, 0.0, 0.0, 0.0, 0.0)).norm() < 1e-9, "{}", w.remote);
    // (2): the input feels −α Ad w_remote, i.e. −10 N along the remote x, which is the input's −y
    // after the 90° turn... expressed in the input world: R_ri^T (−10, 0, 0) = (0, 10, 0).
    assert!((w.input - Vector6::new(0.0, 10.0, 0.0, 0.0, 0.0, 0.0)).norm() < 1e-9, "{}", w.input);
    // The fixture wrench adds on the remote side only; the input feels the coupling spring.
    let vf = Vector6::new(0.0, 0.0, 0.0, 0.0, 0.0, 0.1);
    let w2 = couple(&p, &f, &remote, &Vector6::zeros(), &input, &Vector6::zeros(), &vf).unwrap();
    assert!((w2.remote - w.remote - vf).norm() < 1e-12);
    assert!((w2.input - w.input).norm() < 1e-12);
    // A rotation offset gives a restoring torque with the full angle: 15 N·m/rad × 0.1 rad.
    let rotated = Pose::new(remote.position, Quat::from_axis_angle(&Vector3::z(), 0.1) * remote.rotation);
    let d = displacement(&remote, &rotated);
    assert!((d - Vector6::new(0.0, 0.0, 0.0, 0.0, 0.0, 0.1)).norm() < 1e-12, "{d}");
    // Bad input is refused.
    let nan = Pose::new(Vector3::new(f64::NAN, 0.0, 0.0), Quat::IDENTITY);
    assert!(couple(&p, &f, &nan, &Vector6::zeros(), &input, &Vector6::zeros(), &Vector6::zeros()).is_err());
}

/// At the remote's free-space equilibrium (coupling balances the fixture) the default feedback
/// lets the hand feel the fixture, Ad_ir w_VF; the literal reading of (2) feels nothing.
#[test]
fn the_hand_feels_the_fixture_at_equilibrium_with_coupling_feedback() {
    use vfbench_controller::teleop::Feedback;
    let f = frames();
    let remote = down_pose(0.5, 0.0, 0.2, 0.0);
    // A fixture pulling the remote 3 N along +x has displaced it until the spring (1000 N/m)
    // pulls back 3 N: the input maps 3 mm behind it along −x.
    let vf = Vector6::new(3.0, 0.0, 0.0, 0.0, 0.0, 0.0);
    let target_in_remote = Pose::new(remote.position - Vector3::new(0.003, 0.0, 0.0), remote.rotation);
    let input = f.remote_from_input.inverse().compose(&target_in_remote);
    let coupling = TeleopParams::default();
    let w = couple(&coupling, &f, &remote, &Vector6::zeros(), &input, &Vector6::zeros(), &vf).unwrap();
    assert!(w.remote.norm() < 1e-9, "equilibrium: {}", w.remote);
    // Ad_ir of (3, 0, 0) in the remote world: R_ri^T (3, 0, 0) = (0, −3, 0) in the input world.
    assert!((w.input - Vector6::new(0.0, -3.0, 0.0, 0.0, 0.0, 0.0)).norm() < 1e-9, "{}", w.input);
    let literal = TeleopParams { feedback: Feedback::RemoteWrench, ..coupling };
    let w = couple(&literal, &f, &remote, &Vector6::zeros(), &input, &Vector6::zeros(), &vf).unwrap();
    assert!(w.input.norm() < 1e-9, "{}", w.input);
}

#[test]
fn joint_torques_are_the_jacobian_transpose_plus_null_space_damping() {
    // A generic full-rank Jacobian (pseudo-random entries; rows of sin(a + c·k) would be rank 2).
    let j = SMatrix::<f64, 6, 7>::from_fn(|r, c| (((r * 7 + c) as f64 * 12.9898).sin() * 43758.5453).fract() - 0.5);
    let w = Vector6::new(1.0, -2.0, 3.0, 0.1, 0.2, -0.3);
    let qd = SVector::<f64, 7>::from_fn(|i, _| 0.1 * i as f64 - 0.3);
    assert!((joint_torques(&j, &w, &qd, 0.0) - j.transpose() * w).norm() < 1e-12);
    let with_damping = joint_torques(&j, &w, &qd, 2.0);
    // The damping part produces no end-effector wrench: J (J J^T)^-1 J (τ_null) ... equivalently
    // the difference lies in the null space of J⁺ᵀ, i.e. (J Jᵀ)⁻¹ J Δτ = 0.
    let dtau = with_damping - j.transpose() * w;
    let jjt_inv = (j * j.transpose()).try_inverse().unwrap();
    assert!((jjt_inv * j * dtau).norm() < 1e-6, "{}", (jjt_inv * j * dtau).norm());
    assert!(dtau.norm() > 0.0);
}

#[test]
fn baseline_hands_over_smoothly_from_trajectory_to_vision() {
    let p = BaselineParams::default();
    assert_eq!(smoothstep(-1.0), 0.0);
    assert_eq!(smoothstep(2.0), 1.0);
    assert_eq!(vision_weight(0.0, &p), 1.0);
    assert_eq!(vision_weight(0.5, &p), 0.0);
    // Continuous and monotone in distance.
    let mut prev = 1.0;
    for i in 0..=200 {
        let w = vision_weight(i as f64 * 0.001, &p);
        assert!(w <= prev + 1e-15 && (prev - w) < 0.03);
        prev = w;
    }
    let vision = down_pose(-0.03, -0.024, 0.0, 0.0);
    let traj = down_pose(0.0, -0.024, 0.0, 0.0);
    let near = Pose::new(vision.position + Vector3::new(0.0, 0.0, 0.01), vision.rotation);
    let w = baseline_wrench(&near, Some(&vision), Some(&traj), &p).unwrap();
    assert!(w.fixed_rows::<3>(0).norm() < 1e-9, "at the vision target (z free) no force: {w}");
    let far = Pose::new(vision.position + Vector3::new(0.0, 0.0, 0.3), vision.rotation);
    let w = baseline_wrench(&far, Some(&vision), Some(&traj), &p).unwrap();
    assert!((w[0] - 300.0 * 0.03).abs() < 1e-9, "far: trajectory only, {w}");
    assert_eq!(baseline_wrench(&far, None, None, &p).unwrap(), Vector6::zeros());
}

fn meas(x: f64, y: f64, yaw: f64, sd_m: f64) -> Gaussian {
    let mut cov = Cov6::identity() * 1e-6;
    for i in 0..3 {
        cov[(i, i)] = sd_m * sd_m;
    }
    Gaussian::new(down_pose(x, y, 0.0, yaw), cov)
}

#[test]
fn tracks_fuse_repeated_measurements_and_appear_and_disappear() {
    let params = TrackerParams { max_missed: 3, process_noise: Cov6::zeros(), ..Default::default() };
    let mut tr = Tracker::new(params);
    let s = tr.update(&[meas(0.0, 0.0, 0.0, 1e-3), meas(0.03, 0.0, 0.0, 1e-3)]);
    assert_eq!((s.created, s.associated), (2, 0));
    // Two more frames: associated, fused: variance halves then thirds (equal measurement noise).
    tr.update(&[meas(0.0005, 0.0, 0.0, 1e-3), meas(0.03, 0.0, 0.0, 1e-3)]);
    let s = tr.update(&[meas(-0.0005, 0.0, 0.0, 1e-3), meas(0.03, 0.0, 0.0, 1e-3)]);
    assert_eq!((s.created, s.associated), (0, 2));
    let t0 = tr.tracks()[0];
    assert_eq!((t0.id, t0.hits), (0, 3));
    assert!((t0.gaussian.cov[(0, 0)] - 1e-6 / 3.0).abs() < 1e-12, "{}", t0.gaussian.cov[(0, 0)]);
    assert!(t0.gaussian.mean.position.x.abs() < 1e-9, "the fused mean averages the measurements");
    // The second connector leaves the view: after 3 missed frames its track is gone.
    for _ in 0..2 {
        tr.update(&[meas(0.0, 0.0, 0.0, 1e-3)]);
        assert_eq!(tr.tracks().len(), 2);
    }
    let s = tr.update(&[meas(0.0, 0.0, 0.0, 1e-3)]);
    assert_eq!((s.removed, tr.tracks().len()), (1, 1));
    // A measurement turned by 180° at the same place is a different connector.
    let s = tr.update(&[meas(0.0, 0.0, std::f64::consts::PI, 1e-3)]);
    assert_eq!(s.created, 1);
    assert_eq!(tr.tracks().iter().map(|t| t.id).collect::<Vec<_>>(), vec![0, 2]);
    // Out of view, a track survives misses until max_unseen.
    let mut tr2 = Tracker::new(TrackerParams { max_missed: 2, max_unseen: 5, ..Default::default() });
    tr2.update(&[meas(0.0, 0.0, 0.0, 1e-3)]);
    for _ in 0..4 {
        tr2.update_with_visibility(&[], |_| false);
        assert_eq!(tr2.tracks().len(), 1);
    }
    tr2.update_with_visibility(&[], |_| false);
    assert!(tr2.tracks().is_empty());
    // Garbage is rejected, not tracked.
    let mut bad = meas(0.0, 0.0, 0.0, 1e-3);
    bad.cov[(0, 0)] = f64::NAN;
    assert_eq!(tr.update(&[bad]).rejected, 1);
}
