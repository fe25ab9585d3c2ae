//! A rerun recording of a short trial, read back: every entity the recording promises is there
//! with the archetype it should have, at the rates of `recording/mod.rs`.

// A test or benchmark: its failure is its panic.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use std::collections::BTreeMap;

use vfbench_trial::recording::{read_back, IMAGE_PERIOD_S, STATE_PERIOD_S};
use vfbench_trial::{run_trial, Condition, Outputs, TrialConfig};

#[test]
fn a_recorded_trial_reads_back_with_every_entity() {
    let fixtures = vfbench_trial::demos::load_fixtures(&vfbench_sim::repo_root()).unwrap();
    let path = std::env::temp_dir().join(format!("vfbench-recording-{}.rrd", std::process::id()));
    let mut config = TrialConfig::new(Condition::ProbMultiModal, 1);
    config.settings.time_limit_s = 4.0;
    let with = run_trial(&config, &fixtures, &Outputs { rrd_path: Some(path.clone()), ..Outputs::default() }).unwrap();
    // Recording does not change the trial.
    let without = run_trial(&config, &fixtures, &Outputs::default()).unwrap();
    assert_eq!(with.metrics, without.metrics);

    let entries = read_back(&path).unwrap();
    let views = vfbench_trial::recording::read_texts(&path, "ViewBlueprint:display_name").unwrap();
    let labels = vfbench_trial::recording::read_texts(&path, "Ellipsoids3D:labels").unwrap();
    let _ = std::fs::remove_file(&path);
    // The layout travels with the recording: every view of it, by name.
    for name in vfbench_trial::recording::LAYOUT_VIEWS {
        assert!(views.iter().any(|(_, v)| v == name), "view {name:?} not in the recording's layout: {views:?}");
    }
    // Tracks are labelled with their id and the socket they are nearest to.
    let track_labels: Vec<&String> = labels.iter().filter(|(e, _)| e == "/world/connectors").map(|(_, l)| l).collect();
    assert!(!track_labels.is_empty());
    for l in &track_labels {
        let (id, socket) = l.strip_prefix("track ").and_then(|r| r.split_once(" → ")).unwrap_or_else(|| panic!("label {l:?}"));
        assert!(id.parse::<u64>().is_ok() && socket.len() == 1 && "ABCDEF".contains(socket), "label {l:?}");
    }
    // Rows per (entity, descriptor).
    let mut rows: BTreeMap<(String, String), usize> = BTreeMap::new();
    for (e, d, n) in entries {
        *rows.entry((e, d)).or_default() += n;
    }
    let count = |entity: &str, archetype: &str| -> usize {
        rows.iter().filter(|((e, d), _)| e == entity && d.contains(archetype)).map(|(_, n)| *n).max().unwrap_or(0)
    };
    let states = (4.0 / STATE_PERIOD_S) as usize;
    for (entity, archetype, at_least) in [
        ("/world/board", "Boxes3D", 1),
        ("/world/sockets", "Boxes3D", 1),
        ("/world/trajectory_fixture", "Ellipsoids3D", 1),
        ("/trial/config", "TextDocument", 1),
        // Both arms as the model's geoms: the links' capsules, the bases' cylinders, the
        // tools' and the plug's boxes, the wrists' spheres.
        ("/world/remote_arm/capsules", "Capsules3D", states - 2),
        ("/world/remote_arm/cylinders", "Cylinders3D", states - 2),
        ("/world/remote_arm/boxes", "Boxes3D", states - 2),
        ("/world/remote_arm/spheres", "Ellipsoids3D", states - 2),
        ("/world/input_arm/capsules", "Capsules3D", states - 2),
        ("/world/input_arm/spheres", "Ellipsoids3D", states - 2),
        ("/world/ee", "Points3D", states - 2),
        ("/world/tool", "Transform3D", states - 2),
        ("/world/fused", "Arrows3D", states - 2),
        ("/world/connectors", "Ellipsoids3D", 10),
        ("/world/moe", "Ellipsoids3D", 10),
        ("/world/moe/attractor", "Points3D", 10),
        ("/world/fused/uncertainty", "Ellipsoids3D", 10),
        ("/plots/force/fused", "Scalars", states - 2),
        ("/plots/force/hand", "Scalars", states - 2),
        ("/plots/gating/init_expert", "Scalars", 10),
        ("/world/cam1", "Pinhole", (4.0 / IMAGE_PERIOD_S) as usize - 1),
        ("/world/cam1", "Transform3D", (4.0 / IMAGE_PERIOD_S) as usize - 1),
        ("/world/cam1/image", "Image", (4.0 / IMAGE_PERIOD_S) as usize - 1),
        ("/world/cam1/image/detections", "LineStrips2D", (4.0 / IMAGE_PERIOD_S) as usize - 1),
        ("/world/trajectory_fixture/path", "LineStrips3D", 1),
        ("/operator/phase", "TextLog", 1),
        ("/plots/stiffness/x", "Scalars", 10),
        ("/plots/stiffness/y", "Scalars", 10),
        ("/plots/stiffness/rot_z", "Scalars", 10),
        ("/world/operator/perceived_target", "Points3D", states / 2),
    ] {
        let n = count(entity, archetype);
        assert!(n >= at_least, "{entity} ({archetype}): {n} rows, expected ≥ {at_least}; have {:#?}", rows.keys().collect::<Vec<_>>());
    }
    // The trajectory fixture as its GMM: one labelled ellipsoid per component of the .gmm file.
    let gmm_text = std::fs::read_to_string(vfbench_trial::demos::fixture_path(&vfbench_sim::repo_root(), 'E')).unwrap();
    let k = vfbench_controller::gmm::Gmm::from_text(&gmm_text).unwrap().components.len();
    let gmm_labels: Vec<&String> = labels.iter().filter(|(e, _)| e == "/world/trajectory_fixture").map(|(_, l)| l).collect();
    assert_eq!(gmm_labels.len(), k, "one label per GMM component: {gmm_labels:?}");
    assert!(gmm_labels.iter().enumerate().all(|(i, l)| **l == format!("k{i}")), "{gmm_labels:?}");
    assert!(rows.keys().any(|(e, _)| e.starts_with("/plots/gating/track_")), "gating weights of the tracked connectors");
    assert_eq!(count("/plots/gating/unseen_target", "Scalars"), 0, "the paper's MoE has no unseen-target hypothesis");
    assert!(rows.keys().any(|(e, d)| e == "/world/connectors" && d.contains("labels")), "the tracks are labelled");
}

/// With the unseen-target hypothesis the recording plots its weight, a normalised weight in
/// [0, 1]; without it (the test above) there is no such series.
#[test]
fn the_unseen_target_hypothesis_weight_is_plotted_where_the_design_has_it() {
    let fixtures = vfbench_trial::demos::load_fixtures(&vfbench_sim::repo_root()).unwrap();
    let path = std::env::temp_dir().join(format!("vfbench-recording-unseen-{}.rrd", std::process::id()));
    let mut config = TrialConfig::new(Condition::ProbVisualServoing, 1);
    config.settings.time_limit_s = 3.0;
    config.settings.designs.paper.unseen_target_weight = Some(1e-6);
    run_trial(&config, &fixtures, &Outputs { rrd_path: Some(path.clone()), ..Outputs::default() }).unwrap();
    let weights = vfbench_trial::recording::read_scalars(&path, "plots/gating/unseen_target").unwrap();
    let _ = std::fs::remove_file(&path);
    assert!(weights.len() >= 10, "{} samples", weights.len());
    assert!(weights.iter().all(|w| (0.0..=1.0).contains(w) && *w > 0.0), "{weights:?}");
    // It falls as the plug comes down towards the connectors (above them by l_z = 6 cm's gate,
    // the tracked connectors already outweigh it: 1e-3 at the start, 20 cm up).
    let (first, last) = (weights[0], weights[weights.len() - 1]);
    assert!(last < 0.1 * first, "from {first} to {last}");
}

/// The recording's contact series is the maximum over each logging interval: its largest value
/// is the trial's peak contact force (every physics step), which 20 ms samples would miss.
#[test]
fn the_recorded_contact_series_keeps_the_peak() {
    let fixtures = vfbench_trial::demos::load_fixtures(&vfbench_sim::repo_root()).unwrap();
    let path = std::env::temp_dir().join(format!("vfbench-recording-peak-{}.rrd", std::process::id()));
    // A whole trial, to the insertion (the plug touches the housing on the way in).
    let config = TrialConfig::new(Condition::ProbVisualServoing, 1);
    let result = run_trial(&config, &fixtures, &Outputs { rrd_path: Some(path.clone()), ..Outputs::default() }).unwrap();
    let contact = vfbench_trial::recording::read_scalars(&path, "plots/force/contact").unwrap();
    let entries = read_back(&path).unwrap();
    let phases = entries.iter().filter(|(e, _, _)| e == "/operator/phase").count();
    let jams =
        vfbench_trial::recording::read_texts(&path, "TextLog:text").unwrap().into_iter().filter(|(e, _)| e == "/operator/jam").count();
    let _ = std::fs::remove_file(&path);
    let peak = result.metrics.peak_contact_force_n;
    assert!(peak > 1.0, "the trial touches the board (peak {peak} N)");
    assert!(contact.len() as f64 >= 0.9 * result.metrics.sim_time_s / STATE_PERIOD_S, "{} samples", contact.len());
    let recorded = contact.iter().copied().fold(0.0, f64::max);
    assert!((recorded - peak).abs() <= 1e-6 * peak.max(1.0), "recorded maximum {recorded} N against the trial's peak {peak} N");
    assert!(phases >= 2, "the operator's phases are logged as they change");
    assert_eq!(jams as u32, result.metrics.jams, "one event per jam");
}

/// A recording ended early holds nothing after its end, and the trial runs on unchanged.
#[test]
fn a_recording_ends_where_asked() {
    let fixtures = vfbench_trial::demos::load_fixtures(&vfbench_sim::repo_root()).unwrap();
    let path = std::env::temp_dir().join(format!("vfbench-recording-until-{}.rrd", std::process::id()));
    let mut config = TrialConfig::new(Condition::ProbMultiModal, 2);
    config.settings.time_limit_s = 3.0;
    let outputs = Outputs { rrd_path: Some(path.clone()), rrd_until_s: Some(1.0), ..Outputs::default() };
    let cut = run_trial(&config, &fixtures, &outputs).unwrap();
    let fused = vfbench_trial::recording::read_scalars(&path, "plots/force/fused").unwrap();
    let _ = std::fs::remove_file(&path);
    assert_eq!(cut.metrics, run_trial(&config, &fixtures, &Outputs::default()).unwrap().metrics);
    assert_eq!(fused.len(), (1.0 / STATE_PERIOD_S).round() as usize + 1, "state samples at 0, 20, …, 1000 ms");
}

#[test]
fn garbage_is_not_a_recording() {
    let path = std::env::temp_dir().join(format!("vfbench-garbage-{}.rrd", std::process::id()));
    std::fs::write(&path, b"not an rrd file at all").unwrap();
    let r = read_back(&path);
    let _ = std::fs::remove_file(&path);
    assert!(r.is_err() || r.unwrap().is_empty());
    assert!(read_back(std::path::Path::new("does/not/exist.rrd")).is_err());
}
