//! The follow-up's designs (arXiv 2506.10239) in the closed loop: each inserts in the standard
//! scenario, with the operator's hand and with none (full automation), a missing velocity field
//! is refused with the command that makes it, the stored model reads back. (Where the learnt
//! field alone takes a hand is checked in `velocity_field.rs`.)

// A test or benchmark: its failure is its panic.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use vfbench_trial::demos::load_fixtures;
use vfbench_trial::episode::Episode;
use vfbench_trial::velocity_fields::{velocity_field_path_in, VelocityFieldModel};
use vfbench_trial::{run_trial, Condition, Fixtures, Outputs, TrialConfig};

fn config(condition: Condition, seed: u64) -> TrialConfig {
    let mut config = TrialConfig::new(condition, seed);
    config.settings.time_limit_s = 45.0;
    config
}

/// The standard scenario (target F, 45 s), seeds 2 and 3. No design here was tuned on any seed
/// (its numbers are (11)'s and the follow-up's). Seed 1's participant times out under the DS
/// designs with the plug held 0.1 mm from F's axis, aligning again and again on a perceived
/// offset of ~1 mm: the failure of six P = 1 trials of the committed study, a design's (or the
/// operator's) failure the study counts, not a fault of the loop.
#[test]
fn the_frameworks_designs_insert() {
    let fixtures = load_fixtures(&vfbench_sim::repo_root()).unwrap();
    for condition in Condition::FRAMEWORK {
        for seed in [2, 3] {
            let r = run_trial(&config(condition, seed), &fixtures, &Outputs::default()).unwrap().metrics;
            assert!(r.success, "{condition:?} seed {seed}: {}", r.reason);
            assert!(r.final_position_error_mm < 0.7 && r.final_angle_error_deg < 4.0, "{r:?}");
            assert_eq!((r.detector_errors, r.mle_errors, r.trajectory_errors, r.sim_warnings), (0, 0, 0, 0), "{r:?}");
        }
    }
}

#[test]
fn a_missing_velocity_field_is_an_error_naming_the_command() {
    let mut fixtures = load_fixtures(&vfbench_sim::repo_root()).unwrap();
    fixtures.velocity_field_towards_e = None;
    for condition in [Condition::FrameworkDsVisualServoing, Condition::FrameworkSemiAutomated] {
        let err = format!("{:#}", run_trial(&config(condition, 1), &fixtures, &Outputs::default()).unwrap_err());
        assert!(err.contains(&format!("condition {} needs the dynamical-system fixture towards E", condition.name())), "{err}");
        assert!(err.contains("vfbench train-fixture --velocity-field"), "{err}");
    }
    // The coupled MoE alone needs none.
    let r = run_trial(
        &config(Condition::FrameworkVisualServoing, 1),
        &Fixtures { velocity_field_towards_e: None, ..fixtures },
        &Outputs::default(),
    );
    assert!(r.is_ok());
}

#[test]
fn the_committed_model_reads_back_to_the_same_text_and_a_bad_line_is_named() {
    let path = velocity_field_path_in(&vfbench_sim::repo_root().join("models/fixtures"), 'E');
    let text = std::fs::read_to_string(&path).unwrap();
    let model = VelocityFieldModel::from_text(&text).unwrap();
    let body: String = text.lines().filter(|l| !l.starts_with('#')).map(|l| format!("{l}\n")).collect();
    assert_eq!(model.to_text(), body);
    let err = VelocityFieldModel::from_text("component 1 2 3\n").unwrap_err().to_string();
    assert!(err.contains("line 1") && err.contains("43 numbers"), "{err}");
}

/// The follow-up's full automation: nobody holds the input device (`Episode::release_handle`
/// from the first tick), target F, seeds 2 and 3. The DS fixture brings the plug down from the
/// start and the coupled MoE aligns it with the connector it detects nearest, which it then
/// enters: the trial inserts with no effort at all. Without the DS (the coupled MoE alone) the
/// plug is aligned above F but never comes down: the approach is the DS's. (The plug meets the
/// board at the demonstrations' approach speed with nothing to damp it: peak contact forces of
/// 175–365 N over seeds 2–6, against ~50 N with an operator's hand; a design for full automation
/// would slow the field near the board.)
#[test]
fn with_the_hand_off_the_dynamical_system_fixture_completes_the_approach() {
    let fixtures = load_fixtures(&vfbench_sim::repo_root()).unwrap();
    let hands_off = |condition: Condition, seed: u64| {
        let mut config = config(condition, seed);
        config.settings.time_limit_s = 10.0;
        let mut episode = Episode::new(&config, &fixtures, &Outputs::default()).unwrap();
        episode.release_handle();
        let end = episode.advance(u64::MAX).unwrap().unwrap();
        episode.finish(end).unwrap().metrics
    };
    for seed in [2, 3] {
        for condition in [Condition::FrameworkDsVisualServoing, Condition::FrameworkSemiAutomated] {
            let r = hands_off(condition, seed);
            assert!(r.success && r.sim_time_s < 6.0, "{condition:?} seed {seed}: {} after {} s", r.reason, r.sim_time_s);
            assert_eq!(r.effort_n_s, 0.0, "{condition:?} seed {seed}: nobody's hand, no effort");
            // The study's setting `trial.hands_off` is the same trial.
            let mut c = config(condition, seed);
            c.settings.time_limit_s = 10.0;
            c.settings.hands_off = true;
            let set = run_trial(&c, &fixtures, &Outputs::default()).unwrap().metrics;
            assert_eq!((set.success, set.sim_time_s, set.effort_n_s), (r.success, r.sim_time_s, r.effort_n_s));
            assert_eq!(set.final_position_error_mm, r.final_position_error_mm);
        }
        let r = hands_off(Condition::FrameworkVisualServoing, seed);
        assert!(!r.success && r.reason == "timeout", "seed {seed}: the coupled MoE alone {}", r.reason);
    }
}

/// A straight descent made here: 15 cm from the standard start (20 cm above the board centre)
/// down to 5 cm above it, in 31 samples with the start's orientation.
fn straight_descent() -> vfbench_controller::trajectory::TrajectoryFixture {
    use vfbench_controller::manifold::{Cov6, Pose, Quat};
    let (b, top) = (vfbench_sim::models::cubesat::BACKPLANE_POS_M, vfbench_sim::models::cubesat::BOARD_TOP_Z_M);
    let down = nalgebra::UnitQuaternion::from_axis_angle(&nalgebra::Vector3::z_axis(), std::f64::consts::FRAC_PI_2)
        * nalgebra::UnitQuaternion::from_axis_angle(&nalgebra::Vector3::x_axis(), std::f64::consts::PI);
    let q = down.quaternion();
    let rotation = Quat::new(q.w, q.i, q.j, q.k);
    let samples = (0..31)
        .map(|i| {
            let z = top + 0.2 - 0.005 * f64::from(i);
            vfbench_controller::Gaussian::new(Pose::new(nalgebra::Vector3::new(b[0], b[1], z), rotation), Cov6::identity() * 1e-4)
        })
        .collect();
    vfbench_controller::trajectory::TrajectoryFixture::from_samples(samples).unwrap()
}

/// The automated trajectory fixture (35)–(36) on that line, nobody's hand on the device: the
/// robot goes down the line and stops at its end. The references are computed here, not by the
/// design: a body pushed by D (ẋ_aut − ẋ) covers the 0.15 m at ẋ_aut after a lag of the order
/// of its mass over D (the arm's and the coupled device's few kilograms over 150 N·s/m: a
/// tenth of a second or so), so it arrives after L / ẋ_aut plus less than half a second, twice as
/// soon at twice the speed; a straight line has no curvature to cut, so the plug stays within a
/// millimetre of it; at the end the spring (3000 N/m) holds it within a millimetre.
#[test]
fn with_the_hand_off_the_automated_trajectory_fixture_follows_a_line_at_its_speed() {
    let fixtures = Fixtures { towards_f: Some(straight_descent()), ..Fixtures::default() };
    let line = fixtures.towards_f.as_ref().unwrap();
    let end = line.samples().last().unwrap().mean.position;
    let arrival = |speed: f64| {
        let mut config = config(Condition::FrameworkAutomatedTrajectory, 1);
        config.settings.time_limit_s = 12.0;
        config.settings.start_spread_m = 0.0;
        config.settings.designs.automated_trajectory.speed_m_per_s = speed;
        let mut episode = Episode::new(&config, &fixtures, &Outputs::default()).unwrap();
        episode.release_handle();
        let board = episode.expected_target().position;
        let (mut arrived, mut worst_m) = (None, 0.0f64);
        for _ in 0..episode.ticks_allowed() {
            assert!(episode.tick().unwrap().is_none(), "the plug touched nothing");
            let v = episode.view();
            let p = board + nalgebra::Vector3::from(v.tool_from_board_m);
            worst_m = worst_m.max((p.xy() - end.xy()).norm());
            if arrived.is_none() && p.z <= end.z + 1e-4 {
                arrived = Some(v.t_s);
            }
            if arrived.is_some_and(|t| v.t_s > t + 1.0) {
                assert!((p - end).norm() < 1e-3, "at {speed} m/s the plug rests {:.2} mm from the end", (p - end).norm() * 1e3);
                break;
            }
        }
        assert!(worst_m < 1e-3, "at {speed} m/s the plug left the line by {:.2} mm", worst_m * 1e3);
        arrived.unwrap_or_else(|| panic!("at {speed} m/s the plug never reached the end"))
    };
    let (slow, fast) = (arrival(0.025), arrival(0.05));
    assert!(slow > 0.15 / 0.025 && slow < 0.15 / 0.025 + 0.5, "at 0.025 m/s: {slow} s");
    assert!(fast > 0.15 / 0.05 && fast < 0.15 / 0.05 + 0.5, "at 0.05 m/s: {fast} s");
}

/// The follow-up's levels switched within one trial: the operator drives the semi-automated
/// design for the first second, then lets go (full automation) and the fixtures finish the
/// insertion. Letting go removes the hand's force at once, so the tool's acceleration steps,
/// but its velocity does not jump: its largest change in one tick after the switch is no
/// larger than the largest the operator's own hand made before it.
#[test]
fn letting_go_mid_approach_hands_the_trial_to_the_fixtures_without_a_jump() {
    let fixtures = load_fixtures(&vfbench_sim::repo_root()).unwrap();
    let mut c = config(Condition::FrameworkSemiAutomated, 2);
    c.settings.time_limit_s = 10.0;
    let mut episode = Episode::new(&c, &fixtures, &Outputs::default()).unwrap();
    let (mut last_v, mut before, mut after, mut switched) = (None::<nalgebra::Vector3<f64>>, 0.0f64, 0.0f64, None);
    let mut end = None;
    for _ in 0..episode.ticks_allowed() {
        if let Some(e) = episode.tick().unwrap() {
            end = Some(e);
            break;
        }
        let view = episode.view();
        let v = nalgebra::Vector3::from(view.tool_velocity_m_per_s);
        if let Some(last) = last_v {
            let step = (v - last).norm();
            match switched {
                None => before = before.max(step),
                Some(t) if view.t_s < t + 0.05 => after = after.max(step),
                Some(_) => {}
            }
        }
        last_v = Some(v);
        if switched.is_none() && view.t_s >= 1.0 {
            assert!(nalgebra::Vector3::from(view.hand_force_n).norm() > 0.1, "the operator was not driving at the switch");
            episode.release_handle();
            switched = Some(view.t_s);
        }
    }
    let r = episode.finish(end.expect("the trial ended before its time limit")).unwrap().metrics;
    assert!(r.success, "after letting go: {}", r.reason);
    assert!(after <= before, "velocity change per tick after letting go {after} m/s, the hand's own up to {before} m/s");
}
