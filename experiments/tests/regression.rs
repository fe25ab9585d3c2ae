//! CI regression on insertion success: a short seeded batch of every condition (3 simulated
//! participants × 1 trial, 60 s limit: the `--quick` study with the no-fixture floor added)
//! against the committed baseline `results/regression/baseline.json`, which holds the batch's
//! configuration and its per-condition summary rows (`report::ConditionSummary`, serde).
//!
//! Bounds (stated here and in results/regression/README.md):
//! - success rate of each condition ≥ baseline − 1/3 (one trial of slack: rendering on another
//!   CPU may round differently and change a trial's course), and over the three fixture
//!   conditions together ≥ baseline − 0.15;
//! - median manipulation time of each condition ≤ 1.5 × baseline + 3 s.
//!
//! `VFBENCH_BLESS=1 cargo test --release -p vfbench-experiments --test regression` rewrites the
//! baseline (only the value 1: any other value is a mistake, refused).

// A test or benchmark: its failure is its panic.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use serde::{Deserialize, Serialize};
use vfbench_report::report::{summarise, ConditionSummary};
use vfbench_study::study::{run_study, RunOptions, StudyConfig};
use vfbench_trial::Condition;

#[derive(Serialize, Deserialize)]
struct Baseline {
    git_revision: String,
    config: StudyConfig,
    conditions: Vec<ConditionSummary>,
}

#[test]
fn insertion_success_and_time_do_not_regress() {
    let root = vfbench_sim::repo_root();
    // Every trained set: the default study spreads its participants over five.
    let fixtures = vfbench_trial::fixture_sets::FixtureSets::load(&root).unwrap();
    let mut config = StudyConfig::quick();
    config.conditions = Condition::STUDY.to_vec();
    let out = std::env::temp_dir().join(format!("vfbench-regression-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&out);
    let options = RunOptions { threads: 2, ..Default::default() };
    let records = run_study(&config, &out, &options, &vfbench_study::study::trial_runner(&fixtures), "regression test").unwrap();
    let _ = std::fs::remove_dir_all(&out);
    let now = summarise(&config.conditions, &records);
    let path = root.join("results/regression/baseline.json");
    let bless = std::env::var("VFBENCH_BLESS").ok();
    assert!(bless.as_deref().is_none_or(|v| v == "1"), "VFBENCH_BLESS={bless:?}: set it to 1 to re-bless, or unset it");
    if bless.is_some() {
        let doc = Baseline { git_revision: vfbench_study::provenance::Provenance::collect().git_revision, config, conditions: now };
        std::fs::write(&path, serde_json::to_string_pretty(&doc).unwrap()).unwrap();
        return;
    }
    let text = std::fs::read_to_string(&path).expect("results/regression/baseline.json");
    let baseline: Baseline = serde_json::from_str(&text).expect("a baseline of this format (re-bless it)");
    assert_eq!(baseline.config, config, "the batch changed: re-bless the baseline");
    let mut report = Vec::new();
    let (mut fixture_now, mut fixture_base, mut fixture_n) = (0.0, 0.0, 0.0);
    for (b, n) in baseline.conditions.iter().zip(&now) {
        assert_eq!(b.condition, n.condition);
        let name = n.condition.name();
        if n.success_rate < b.success_rate - 1.0 / 3.0 - 1e-9 {
            report.push(format!("{name}: success rate {:.2} < baseline {:.2} − 1/3", n.success_rate, b.success_rate));
        }
        if n.condition != Condition::NoFixture {
            fixture_now += n.success_rate;
            fixture_base += b.success_rate;
            fixture_n += 1.0;
        }
        if b.time_median_s.is_finite() && n.time_median_s > 1.5 * b.time_median_s + 3.0 {
            report.push(format!("{name}: median time {:.1} s > 1.5 × baseline {:.1} s + 3 s", n.time_median_s, b.time_median_s));
        }
    }
    if fixture_now / fixture_n < fixture_base / fixture_n - 0.15 {
        report.push(format!(
            "fixture conditions: success {:.2} < baseline {:.2} − 0.15",
            fixture_now / fixture_n,
            fixture_base / fixture_n
        ));
    }
    assert!(report.is_empty(), "regression against results/regression/baseline.json:\n{}\nnow: {now:#?}", report.join("\n"));
}
