//! The closed loop end to end: seeded trials of every condition insert the plug into F within the
//! tolerance, reproducibly; the trajectory fixture towards E costs little at F; a covered lens
//! leaves no visual fixture and the trial still ends cleanly; the probabilistic fixtures let the
//! operator switch to another connector while the ref. [3] baseline pulls it back to F.
//!
//! The trials use the calibrated operator with a 45 s limit.

// A test or benchmark: its failure is its panic.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use vfbench_trial::demos::load_fixtures;
use vfbench_trial::{run_trial, Condition, Fixtures, Metrics, Outputs, TrialConfig};

fn fixtures() -> Fixtures {
    load_fixtures(&vfbench_sim::repo_root()).expect("trained fixtures in models/fixtures")
}

fn config(condition: Condition, seed: u64) -> TrialConfig {
    let mut config = TrialConfig::new(condition, seed);
    config.settings.time_limit_s = 45.0;
    config
}

fn run(config: &TrialConfig) -> Metrics {
    run_trial(config, &fixtures(), &Outputs::default()).unwrap().metrics
}

fn trial(condition: Condition, seed: u64) -> Metrics {
    run(&config(condition, seed))
}

fn assert_inserted(condition: Condition, seed: u64, r: &Metrics) {
    assert!(r.success, "{condition:?} seed {seed}: {}", r.reason);
    assert!(r.final_position_error_mm < 0.7 && r.final_angle_error_deg < 4.0, "{r:?}");
    assert!(r.manipulation_time_s.unwrap() > 1.0);
    assert_eq!((r.detector_errors, r.mle_errors, r.trajectory_errors, r.sim_warnings), (0, 0, 0, 0), "{r:?}");
    // Every tick is in one phase: the phase times add up to the trial (to rounding over ~1e4 ticks).
    let p = r.phase_time_s;
    let sum = p.approach + p.align + p.insert + p.back_off + p.holding;
    assert!((sum - r.sim_time_s).abs() < 1e-6, "{p:?} sums to {sum}, trial {} s", r.sim_time_s);
    assert!(p.approach > 0.5 && p.align > 0.0 && p.insert > 0.0, "{p:?}");
}

#[test]
fn a_seeded_visual_servoing_trial_inserts_and_is_reproducible() {
    let a = trial(Condition::ProbVisualServoing, 1);
    assert_inserted(Condition::ProbVisualServoing, 1, &a);
    assert!(a.time_to_first_detection_s.is_some());
    let b = trial(Condition::ProbVisualServoing, 1);
    // Same seed, same numbers (wall-clock costs aside).
    assert_eq!(a, b);
}

#[test]
fn every_condition_inserts_in_seeded_trials() {
    // Two seeds per condition (success rates over many seeds are the study's; this test guards
    // the loop against regressions). Without a fixture the alignment's corrections are larger
    // and slower (results/study/README.md): that trial gets the study's 90 s.
    for (condition, seeds) in [
        (Condition::ProbMultiModal, &[1, 2][..]),
        (Condition::ProbVisualServoing, &[2, 3][..]),
        (Condition::MultiModal, &[1, 2][..]),
        (Condition::NoFixture, &[7][..]),
    ] {
        for &seed in seeds {
            let mut c = config(condition, seed);
            if condition == Condition::NoFixture {
                c.settings.time_limit_s = 90.0;
            }
            let r = run(&c);
            assert_inserted(condition, seed, &r);
            // Without a fixture no fixture force points anywhere; the others' is measured.
            let impulse = r.false_fixture_impulse_n_s.expect("measured");
            assert!(impulse >= 0.0 && (condition != Condition::NoFixture || impulse == 0.0), "{condition:?}: {impulse}");
        }
    }
}

#[test]
fn the_trajectory_fixture_costs_little_at_the_target() {
    // Section VI-D: the fixture towards E, 3 cm off the target F, adds little force at F.
    let r = trial(Condition::ProbMultiModal, 5);
    assert_inserted(Condition::ProbMultiModal, 5, &r);
    let f = r.trajectory_force_at_target_n.expect("measured near the target");
    assert!(f < 0.5, "trajectory fixture adds {f:.3} N at the target");
}

#[test]
fn a_covered_lens_leaves_no_visual_fixture_and_the_trial_ends_cleanly() {
    let mut config = config(Condition::ProbVisualServoing, 3);
    config.settings.lens_covered = true;
    config.settings.time_limit_s = 15.0;
    let outputs = Outputs { record_forces: true, ..Outputs::default() };
    let result = run_trial(&config, &fixtures(), &outputs).unwrap();
    let r = &result.metrics;
    assert!(r.time_to_first_detection_s.is_none(), "{r:?}");
    // Nothing detected, so no visual fixture acts at any instant: the fused force is zero.
    assert!(!result.forces.is_empty());
    let pulled: Vec<_> = result.forces.iter().filter(|f| f.fused_n != 0.0 || f.visual_n.is_some_and(|v| v != 0.0)).collect();
    assert!(pulled.is_empty(), "{} samples with a fixture force, first {:?}", pulled.len(), pulled.first());
    // It ends by the person's own doing: inserted or out of time, never an error or a bound.
    assert!(matches!(r.reason.as_str(), "inserted" | "timeout"), "{}", r.reason);
    assert!(r.final_position_error_mm.is_finite());
    // A black frame is "nothing found", not a detector error.
    assert_eq!(r.detector_errors, 0);
}

/// The paper's flexibility claim (Table I, VI-C): the operator sets out for F and, once above it
/// and aligning, decides on the connector A (48 mm away) instead, as the paper's users switched
/// near the board. The probabilistic visual-servoing fixture follows (the MoE gates to the
/// connector the tool is nearest); the ref. [3] baseline keeps pulling towards its programmed F,
/// so the plug never reaches A and ends displaced towards F. (P = 2 inserts after most such
/// switches, not all: results/flexibility/.)
#[test]
fn the_probabilistic_fixture_lets_the_operator_switch_near_the_board_and_the_baseline_does_not() {
    let sim = vfbench_sim::Sim::load(vfbench_sim::default_scene_path()).unwrap();
    let site = |l: &str| sim.site_pose(sim.site(l).unwrap()).unwrap().translation.vector.xy();
    let (a, f) = (site("socket_A"), site("socket_F"));
    let switched = |condition| {
        let mut c = config(condition, 2);
        c.settings.switch_to = Some((0.0, 'A'));
        c.settings.switch_trigger = vfbench_trial::config::SwitchTrigger::Arrival;
        c.settings.time_limit_s = 60.0;
        run(&c)
    };
    let r = switched(Condition::ProbVisualServoing);
    assert_inserted(Condition::ProbVisualServoing, 2, &r);
    // The switch came near the board: after the plug first came within 10 cm of it.
    let (start, at) = (r.manipulation_start_s.expect("reached the board"), r.switched_at_s.expect("switched"));
    assert!(at > start, "switched at {at} s, before the manipulation began at {start} s");
    assert!(r.time_after_switch_s().is_some_and(|t| t > 0.0 && t < 60.0 - at));
    let followed = r.false_fixture_impulse_n_s.expect("measured");
    let r = switched(Condition::MultiModal);
    assert!(!r.success, "the baseline let the operator insert into A: {r:?}");
    // The baseline's fixture kept pulling towards F, the old target: the false-fixture impulse
    // measures it (P = 1's followed the operator to A).
    let held_back = r.false_fixture_impulse_n_s.expect("measured");
    eprintln!("false-fixture impulse: P = 1 {followed:.2} N·s, ref. [3] {held_back:.2} N·s");
    assert!(held_back > 10.0 * followed.max(0.1), "ref. [3] {held_back} N·s against P = 1's {followed} N·s");
    assert!(r.switched_at_s.is_some(), "the operator never arrived above F to switch: {r:?}");
    let tip = nalgebra::Vector2::new(r.final_tip_xy_m[0], r.final_tip_xy_m[1]);
    let towards_f = (tip - a).dot(&(f - a).normalize());
    assert!(towards_f > 5e-3, "the plug ended {:.1} mm from A towards F", towards_f * 1e3);
}

/// The literature's designs registered beside the paper's insert in the standard scenario
/// (target F, 45 s): the constant-stiffness ablation, ref. [7]'s hard switch, ref. [2]'s
/// library of trajectory fixtures and ref. [15]'s scaled sum (trial/README.md), for two seeds
/// each. (Under operator v3, the default, trial seed 2's participant times out with the
/// constant-stiffness ablation: a design's failure, which the designs study counts, not a
/// regression of the loop; so the seeds are 1 and 3.)
#[test]
fn every_registered_design_inserts() {
    for condition in [Condition::ConstantStiffness, Condition::HardSwitch, Condition::LikelihoodLibrary, Condition::ScaledSum] {
        for seed in [1, 3] {
            let r = trial(condition, seed);
            assert_inserted(condition, seed, &r);
        }
    }
}

/// A condition whose trajectory fixture is not trained is refused, not run as another one.
#[test]
fn a_missing_trajectory_fixture_is_an_error_not_another_condition() {
    let none = Fixtures::default();
    for (condition, target) in [(Condition::ProbMultiModal, 'E'), (Condition::MultiModal, 'F')] {
        let err = format!("{:#}", run_trial(&config(condition, 1), &none, &Outputs::default()).unwrap_err());
        // The condition, the file it needs and the command that makes it.
        let expected = format!(
            "condition {} needs the trajectory fixture towards {target} (models/fixtures/trajectory_towards_{target}.gmm); run `vfbench train-fixture`",
            condition.name()
        );
        assert!(err.contains(&expected), "{err}");
    }
    // The conditions without one still run.
    let mut c = config(Condition::ProbVisualServoing, 1);
    c.settings.time_limit_s = 0.5;
    assert!(run_trial(&c, &none, &Outputs::default()).is_ok());
}

/// A trajectory fixture file that is there but cannot be read as one is an error naming the file
/// and the line, never a trial run without it.
#[test]
fn an_unreadable_trajectory_fixture_names_the_file_and_the_line() {
    let dir = std::env::temp_dir().join(format!("vfbench-unreadable-gmm-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("trajectory_towards_E.gmm");
    std::fs::write(&path, "0.5 0.1 0.2\n").unwrap();
    let err = vfbench_trial::demos::load_fixtures_from(&dir).err().map(|e| format!("{e:#}")).expect("an error");
    assert!(err.contains(&format!("parsing {}", path.display())), "{err}");
    assert!(err.contains("line 1: expected 58 numbers"), "{err}");
    // Bytes that are not text: the reading is refused with the file's name.
    std::fs::write(&path, [0xff_u8, 0xfe, 0x00]).unwrap();
    let err = vfbench_trial::demos::load_fixtures_from(&dir).err().map(|e| format!("{e:#}")).expect("an error");
    assert!(err.contains(&format!("reading {}", path.display())), "{err}");
    let _ = std::fs::remove_dir_all(&dir);
}

/// What is observed of a trial does not change it: the same metrics with the forces and the
/// path kept, and with the trace on.
#[test]
fn keeping_forces_paths_and_traces_changes_no_number() {
    let mut c = config(Condition::ProbMultiModal, 3);
    c.settings.time_limit_s = 6.0;
    let plain = run_trial(&c, &fixtures(), &Outputs::default()).unwrap();
    let kept =
        run_trial(&c, &fixtures(), &Outputs { record_forces: true, record_path: true, trace: true, rrd_path: None, rrd_until_s: None })
            .unwrap();
    assert_eq!(plain.metrics, kept.metrics);
    assert!(plain.forces.is_empty() && plain.path.is_empty());
    // Forces every 10 ms of the trial; the path every 10 ms of the approach, whose length the
    // phase-time metric gives independently.
    let expected = kept.metrics.sim_time_s * 100.0;
    assert!((kept.forces.len() as f64 - expected).abs() <= 1.0, "{} force samples in {} s", kept.forces.len(), kept.metrics.sim_time_s);
    let approach = kept.metrics.phase_time_s.approach * 100.0;
    assert!(
        !kept.path.is_empty() && (kept.path.len() as f64 - approach).abs() <= 1.0,
        "{} path samples, approach {approach}",
        kept.path.len()
    );
    assert!(kept.forces.iter().all(|f| f.visual_n.is_some() && f.trajectory_n.is_some()));
}

/// Corrupted detections at stated rates: every frame missed is a covered lens to the fixtures;
/// a phantom in every frame is seen even through a covered lens; zero rates change no number.
#[test]
fn corruption_drops_frames_and_adds_phantoms_at_its_rates_and_zero_changes_nothing() {
    let short = |corruption: vfbench_trial::config::Corruption, lens_covered: bool| {
        let mut c = config(Condition::ProbVisualServoing, 4);
        c.settings.time_limit_s = 1.0;
        c.settings.lens_covered = lens_covered;
        c.settings.corruption = corruption;
        run(&c)
    };
    let none = vfbench_trial::config::Corruption::default();
    let plain = short(none, false);
    assert!(plain.time_to_first_detection_s.is_some());
    let explicit_zero = vfbench_trial::config::Corruption { missed_frame_rate: 0.0, false_positive_rate: 0.0 };
    assert_eq!(short(explicit_zero, false), plain);
    let all_missed = short(vfbench_trial::config::Corruption { missed_frame_rate: 1.0, ..none }, false);
    assert_eq!(all_missed.time_to_first_detection_s, None, "{all_missed:?}");
    let phantoms = short(vfbench_trial::config::Corruption { false_positive_rate: 1.0, ..none }, true);
    assert!(phantoms.time_to_first_detection_s.is_some_and(|t| t < 0.1), "{phantoms:?}");
}

/// A calibration error of the camera model moves what the detector reports: with the board
/// believed 2 mm higher the tracked connectors' estimates move, and without error nothing changes.
#[test]
fn a_camera_calibration_error_moves_the_estimates_and_none_changes_nothing() {
    let run_for = |error: vfbench_trial::config::CalibrationError| {
        let mut c = config(Condition::ProbVisualServoing, 5);
        c.settings.time_limit_s = 12.0;
        c.settings.camera_calibration_error = error;
        run(&c)
    };
    let exact = run_for(vfbench_trial::config::CalibrationError::default());
    assert_eq!(run_for(vfbench_trial::config::CalibrationError { board_height_m: 0.0, ..Default::default() }), exact);
    let off = run_for(vfbench_trial::config::CalibrationError {
        board_height_m: 0.002,
        camera_rotation_deg: [0.0, 1.0, 0.0],
        ..Default::default()
    });
    assert_ne!(off, exact, "a 2 mm, 1° calibration error changed nothing");
}

/// The trial's lighting reaches the renders: at the start (CAM1 about 25 cm above the board) the
/// detector finds connectors under the scene's lights within the first second and none with
/// every light halved (results/detector/eval.md: nothing in dim light from 10 cm up); the
/// nominal setting written out changes no number.
#[test]
fn dim_lighting_hides_the_connectors_from_the_start_height_and_nominal_changes_nothing() {
    use vfbench_trial::lighting::Lighting;
    let run_in = |lighting: Lighting| {
        let mut c = config(Condition::ProbVisualServoing, 4);
        c.settings.time_limit_s = 1.0;
        c.settings.lighting = lighting;
        run(&c)
    };
    let nominal = run_in(Lighting::Nominal);
    assert!(nominal.time_to_first_detection_s.is_some(), "{nominal:?}");
    assert_eq!(run_in(Lighting::Dim).time_to_first_detection_s, None);
    let parsed: vfbench_trial::config::TrialSettings = serde_json::from_str(r#"{"lighting": "nominal"}"#).expect("settings");
    assert_eq!(parsed.lighting, Lighting::Nominal);
    let mut c = config(Condition::ProbVisualServoing, 4);
    c.settings.time_limit_s = 1.0;
    c.settings.lighting = parsed.lighting;
    assert_eq!(run(&c), nominal);
}

/// A design that reads no detections costs no camera: a second without a fixture renders no
/// frame and runs no detector, a second of the visual fixture renders CAM1 at its 30 Hz.
#[test]
fn a_trial_without_a_fixture_renders_nothing_and_a_visual_one_renders_at_the_camera_rate() {
    let one_second = |condition: Condition| {
        let mut c = config(condition, 4);
        c.settings.time_limit_s = 1.0;
        run_trial(&c, &fixtures(), &Outputs::default()).unwrap()
    };
    let none = one_second(Condition::NoFixture);
    assert_eq!((none.costs.render.calls, none.costs.detection.calls), (0, 0), "{:?}", none.costs);
    assert_eq!(none.metrics.time_to_first_detection_s, None);
    assert!(none.costs.physics.calls >= 999, "{:?}", none.costs);
    let visual = one_second(Condition::ProbVisualServoing);
    // Frames at 0, 1/30, …, 29/30 s; each delivered after the latency.
    assert_eq!(visual.costs.render.calls, 30, "{:?}", visual.costs);
    assert!(visual.costs.detection.calls >= 28, "{:?}", visual.costs);
}

#[test]
fn a_physically_absurd_contact_ends_the_trial_as_implausible() {
    // A start 1 nm above the board's top at its centre: the plug starts inside a housing, the
    // contact pushes it out with meganewtons, no MuJoCo warning. `run_study` refuses this start
    // before any trial (`episode::check_start`); a trial run on its own ends at once as a failure
    // with the force, rather than running on.
    let mut c = config(Condition::NoFixture, 1);
    c.settings.start_height_m = 1e-9;
    c.settings.start_spread_m = 0.0;
    assert!(vfbench_trial::episode::check_start(&c.settings).is_err());
    let r = run(&c);
    assert!(!r.success, "{} {} {} {}", r.reason, r.peak_contact_force_n, r.sim_time_s, r.final_position_error_mm);
    assert!(r.reason.starts_with("implausible: a contact force of "), "{}", r.reason);
    assert!(r.peak_contact_force_n > vfbench_trial::judge::MAX_PLAUSIBLE_CONTACT_N, "{}", r.peak_contact_force_n);
    assert!(r.sim_time_s < 1.0, "ended at {} s", r.sim_time_s);
}
