//! The closed loop end to end: seeded trials of every condition insert the plug into F within the
//! tolerance, reproducibly; the trajectory fixture towards E costs little at F; a covered lens
//! leaves no visual fixture and the trial still ends cleanly; the probabilistic fixtures let the
//! operator switch to another connector while the ref. [3] baseline pulls it back to F.
//!
//! The trials here use a short alignment dwell (2 s instead of the calibrated mean) to keep the
//! suite fast; the dwell only delays the insertion, the loop is the same.

use vfbench::demos::load_fixtures;
use vfbench::episode::{run_trial, Condition, Fixtures, TrialConfig, TrialResult};

fn fixtures() -> Fixtures {
    load_fixtures(&vfbench_sim::repo_root()).expect("trained fixtures in models/fixtures")
}

fn config(condition: Condition, seed: u64) -> TrialConfig {
    let mut config = TrialConfig::new(condition, seed);
    config.time_limit_s = 45.0;
    config.calibration.align_dwell_s = 2.0;
    config
}

fn trial(condition: Condition, seed: u64) -> TrialResult {
    run_trial(&config(condition, seed), &fixtures()).unwrap()
}

fn assert_inserted(r: &TrialResult) {
    assert!(r.success, "{:?} seed {}: {}", r.condition, r.seed, r.reason);
    assert!(r.final_position_error_m < 0.7e-3 && r.final_angle_error_deg < 4.0, "{r:?}");
    assert!(r.manipulation_time_s.unwrap() > 1.0);
}

#[test]
fn a_seeded_visual_servoing_trial_inserts_and_is_reproducible() {
    let a = trial(Condition::ProbVisualServoing, 1);
    assert_inserted(&a);
    assert!(a.time_to_first_detection_s.is_some());
    let b = trial(Condition::ProbVisualServoing, 1);
    // Same seed, same numbers (wall-clock costs aside).
    assert_eq!(a.manipulation_time_s, b.manipulation_time_s);
    assert_eq!(a.final_position_error_m, b.final_position_error_m);
    assert_eq!(a.effort_n_s, b.effort_n_s);
    assert_eq!(a.peak_contact_force_n, b.peak_contact_force_n);
    assert_eq!(a.jams, b.jams);
}

#[test]
fn every_condition_inserts_in_seeded_trials() {
    // Two seeds per condition (success rates over many seeds are the study's; this test guards
    // the loop against regressions). Without a fixture the operator needs retries and seldom
    // inserts within 45 s (1 of seeds 1–8): the floor is checked on the seed that does.
    for (condition, seeds) in [
        (Condition::ProbMultiModal, &[1, 2][..]),
        (Condition::ProbVisualServoing, &[2, 3][..]),
        (Condition::MultiModal, &[1, 2][..]),
        (Condition::NoFixture, &[7][..]),
    ] {
        for &seed in seeds {
            assert_inserted(&trial(condition, seed));
        }
    }
}

#[test]
fn the_trajectory_fixture_costs_little_at_the_target() {
    // Section VI-D: the fixture towards E, 3 cm off the target F, adds little force at F.
    let r = trial(Condition::ProbMultiModal, 5);
    assert_inserted(&r);
    let f = r.trajectory_force_at_target_n.expect("measured near the target");
    assert!(f < 0.5, "trajectory fixture adds {f:.3} N at the target");
}

#[test]
fn a_covered_lens_leaves_no_visual_fixture_and_the_trial_ends_cleanly() {
    let mut config = config(Condition::ProbVisualServoing, 3);
    config.lens_covered = true;
    config.time_limit_s = 15.0;
    let r = run_trial(&config, &fixtures()).unwrap();
    assert!(r.time_to_first_detection_s.is_none(), "{r:?}");
    assert!(r.success || r.reason == "timeout", "{}", r.reason);
    assert!(r.final_position_error_m.is_finite());
}

/// The paper's flexibility claim (Table I, VI-D): 5 s into the trial the operator decides on the
/// connector A (front-left → back-left, 48 mm away) instead of F. The probabilistic fixtures
/// follow (the MoE gates to the connector the tool is nearest); the ref. [3] baseline keeps
/// pulling towards its programmed F, so the plug never reaches A and ends displaced towards F.
#[test]
fn the_probabilistic_fixtures_let_the_operator_switch_connectors_and_the_baseline_does_not() {
    let sim = vfbench_sim::Sim::load(&vfbench_sim::default_scene_path()).unwrap();
    let site = |l: &str| sim.site_pose(sim.site(l).unwrap()).translation.vector.xy();
    let (a, f) = (site("socket_A"), site("socket_F"));
    let switched = |condition| {
        let mut c = config(condition, 2);
        c.switch_to = Some((5.0, 'A'));
        c.time_limit_s = 40.0;
        run_trial(&c, &fixtures()).unwrap()
    };
    for condition in [Condition::ProbMultiModal, Condition::ProbVisualServoing] {
        let r = switched(condition);
        assert_inserted(&r);
    }
    let r = switched(Condition::MultiModal);
    assert!(!r.success, "the baseline let the operator insert into A: {r:?}");
    let tip = nalgebra::Vector2::new(r.final_tip_xy_m[0], r.final_tip_xy_m[1]);
    let towards_f = (tip - a).dot(&(f - a).normalize());
    assert!(towards_f > 5e-3, "the plug ended {:.1} mm from A towards F", towards_f * 1e3);
}
