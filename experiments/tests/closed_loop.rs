//! The closed loop end to end (first slice of the closed-loop issue): a seeded trial of the
//! probabilistic visual-servoing condition inserts the plug into F, reproducibly; a covered lens
//! leaves no visual fixture and the trial still ends cleanly.

use vfbench::episode::{run_trial, Condition, Fixtures, TrialConfig};

fn no_trajectory() -> Fixtures {
    Fixtures { towards_e: None, towards_f: None }
}

#[test]
fn a_seeded_visual_servoing_trial_inserts_and_is_reproducible() {
    let config = TrialConfig::new(Condition::ProbVisualServoing, 1);
    let a = run_trial(&config, &no_trajectory()).unwrap();
    assert!(a.success, "{}: {a:?}", a.reason);
    assert!(a.final_position_error_m < 0.7e-3 && a.final_angle_error_deg < 4.0);
    assert!(a.manipulation_time_s.unwrap() > 1.0);
    assert!(a.time_to_first_detection_s.is_some());
    let b = run_trial(&config, &no_trajectory()).unwrap();
    // Same seed, same numbers (wall-clock costs aside).
    assert_eq!(a.manipulation_time_s, b.manipulation_time_s);
    assert_eq!(a.final_position_error_m, b.final_position_error_m);
    assert_eq!(a.effort_n_s, b.effort_n_s);
    assert_eq!(a.peak_contact_force_n, b.peak_contact_force_n);
    assert_eq!(a.jams, b.jams);
}

#[test]
fn a_covered_lens_leaves_no_visual_fixture_and_the_trial_ends_cleanly() {
    let mut config = TrialConfig::new(Condition::ProbVisualServoing, 3);
    config.lens_covered = true;
    config.time_limit_s = 15.0;
    let r = run_trial(&config, &no_trajectory()).unwrap();
    assert!(r.time_to_first_detection_s.is_none(), "{r:?}");
    assert!(r.success || r.reason == "timeout", "{}", r.reason);
    assert!(r.final_position_error_m.is_finite());
}
