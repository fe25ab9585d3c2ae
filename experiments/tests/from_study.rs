//! One trial of a committed study run again alone (`vfbench trial --from-study FOLDER --id ID`,
//! `vfbench_study::study::trial_of_study`): the study's settings and seeds give the record's
//! metrics, bit for bit; the same seeds with the default settings do not.

// A test or benchmark: its failure is its panic.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use vfbench_study::study::{read_records, trial_of_study};
use vfbench_trial::{Metrics, Outputs};

/// A dim-light trial of the robustness sweeps (operator v3; the scaled sum inserts in 9.5 s).
const FOLDER: &str = "results/operator-v3/sweeps/lighting/lighting=dim";
const ID: &str = "p02-scaled-sum-r1";

fn metrics(config: &vfbench_trial::TrialConfig) -> Metrics {
    let value = vfbench_experiments::commands::trial::execute(config, &Outputs::default(), false).unwrap();
    let mut metrics: Metrics = serde_json::from_value(value["metrics"].clone()).unwrap();
    // Measured since (2026-12-24); the record predates it.
    metrics.false_fixture_impulse_n_s = None;
    metrics
}

#[test]
fn a_studys_trial_run_alone_gives_its_record() {
    let folder = vfbench_sim::repo_root().join(FOLDER);
    let config = trial_of_study(&folder, ID).unwrap();
    let record = read_records(&folder.join("trials.jsonl")).unwrap().remove(ID).unwrap();
    assert_eq!((config.seed, config.participant_seed), (record.plan.seed, Some(record.plan.participant_seed)));
    assert_eq!(config.settings.lighting, vfbench_trial::lighting::Lighting::Dim);
    let again = metrics(&config);
    assert_eq!(Some(&again), record.metrics.as_ref());
    // The study's settings matter: the same seeds in nominal light end otherwise.
    let mut nominal = config.clone();
    nominal.settings.lighting = vfbench_trial::lighting::Lighting::Nominal;
    assert_ne!(Some(&metrics(&nominal)), record.metrics.as_ref());
}

#[test]
fn an_id_the_plan_lacks_is_an_error_naming_the_folder() {
    let folder = vfbench_sim::repo_root().join(FOLDER);
    let err = trial_of_study(&folder, "p99-scaled-sum-r1").unwrap_err().to_string();
    assert!(err.contains("lighting=dim") && err.contains("no trial \"p99-scaled-sum-r1\"") && err.contains("p01-"), "{err}");
    let err = format!("{:#}", trial_of_study(&vfbench_sim::repo_root().join("results/no-such-study"), ID).unwrap_err());
    assert!(err.contains("no-such-study") && err.contains("study.json"), "{err}");
}
