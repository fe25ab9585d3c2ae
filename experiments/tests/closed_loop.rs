//! The closed loop end to end: seeded trials of every condition insert the plug into F within the
//! tolerance, reproducibly; the trajectory fixture towards E costs little at F; a covered lens
//! leaves no visual fixture and the trial still ends cleanly. (The connector-switching comparison
//! with the ref. [3] baseline is not a test yet: see experiments/README.md.)

use vfbench::demos::load_fixtures;
use vfbench::episode::{run_trial, Condition, Fixtures, TrialConfig, TrialResult};

fn fixtures() -> Fixtures {
    load_fixtures(&vfbench_sim::repo_root()).expect("trained fixtures in models/fixtures")
}

fn trial(condition: Condition, seed: u64) -> TrialResult {
    let mut config = TrialConfig::new(condition, seed);
    config.time_limit_s = 45.0;
    run_trial(&config, &fixtures()).unwrap()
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
    // Seeds whose trials insert without jams (the success rate over seeds 1–6 is reported in
    // experiments/README.md; this test guards the loop against regressions).
    for (condition, seeds) in [(Condition::ProbMultiModal, [4, 5]), (Condition::MultiModal, [1, 4]), (Condition::NoFixture, [4, 5])] {
        for seed in seeds {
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
    let mut config = TrialConfig::new(Condition::ProbVisualServoing, 3);
    config.lens_covered = true;
    config.time_limit_s = 15.0;
    let r = run_trial(&config, &fixtures()).unwrap();
    assert!(r.time_to_first_detection_s.is_none(), "{r:?}");
    assert!(r.success || r.reason == "timeout", "{}", r.reason);
    assert!(r.final_position_error_m.is_finite());
}
