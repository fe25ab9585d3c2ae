//! What the study tests share: a tiny study, a runner that counts its trials, scratch folders,
//! a manifest, the records' metrics without their costs.

// A test or benchmark: its failure is its panic.
#![allow(clippy::unwrap_used, clippy::expect_used)]
#![allow(dead_code)]

use std::sync::atomic::{AtomicUsize, Ordering};

use vfbench_study::study::{RunOptions, StudyConfig, TrialRecord};
use vfbench_trial::{run_trial, Condition, Outputs, TrialConfig};

pub fn tiny() -> StudyConfig {
    let mut c = StudyConfig {
        participants: 2,
        trials_per_condition: 1,
        conditions: vec![Condition::ProbVisualServoing, Condition::NoFixture],
        ..Default::default()
    };
    // Short trials: the runner is under test, not the insertion.
    c.trial.time_limit_s = 2.0;
    c
}

/// The closed-loop trial, counting its calls in `calls`.
pub fn counting_runner<'a>(
    fixtures: &'a vfbench_trial::Fixtures,
    calls: &'a AtomicUsize,
) -> impl Fn(&TrialConfig, &Outputs) -> anyhow::Result<vfbench_trial::TrialResult> + Sync + 'a {
    move |t, o| {
        calls.fetch_add(1, Ordering::SeqCst);
        run_trial(t, fixtures, o)
    }
}

pub fn tmp(name: &str) -> std::path::PathBuf {
    let d = std::env::temp_dir().join(format!("vfbench-study-test-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}

/// The manifest a study of `config` would write (for the report's tests).
pub fn manifest(config: &StudyConfig) -> vfbench_study::study::StudyManifest {
    vfbench_study::study::StudyManifest {
        format: vfbench_study::study::RECORD_FORMAT,
        config: config.clone(),
        git_revision: "test".into(),
        git_dirty: false,
        binary_revision: None,
        started_utc: "now".into(),
        command: "test".into(),
        plan: config.plan(),
        shard: None,
    }
}

pub fn opts(threads: usize) -> RunOptions {
    RunOptions { threads, ..Default::default() }
}

/// The metrics of a record without its wall-clock costs.
pub fn metrics(r: &TrialRecord) -> String {
    let mut v = serde_json::to_value(r).unwrap();
    let m = v.as_object_mut().unwrap();
    m.remove("costs");
    m.remove("made_by");
    m.remove("wall_time_s");
    serde_json::to_string(&v).unwrap()
}
