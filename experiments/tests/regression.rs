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
//! And against numbers from outside the code, the paper's (Section VI-C): every fixture
//! condition inserts at least 2 of its 3 trials (the paper's participants completed the task in
//! every fixture condition; one trial of slack), and every inserted trial ends within the
//! task's tolerance, a positional offset of at most 0.7 mm and an angular deviation of at most
//! 2° (the tighter of the paper's 4°/2°, whose two axes it does not name, applied to the whole
//! rotation between plug and socket).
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
    let mut report = Vec::new();
    for (r, m) in records.iter().filter_map(|r| r.metrics.as_ref().map(|m| (r, m))) {
        if m.success && (m.final_position_error_mm > 0.7 || m.final_angle_error_deg > 2.0) {
            report.push(format!(
                "{}: inserted {:.2} mm and {:.2}° off the socket, past the paper's 0.7 mm / 2°",
                r.plan.id, m.final_position_error_mm, m.final_angle_error_deg
            ));
        }
    }
    for n in now.iter().filter(|n| n.condition != Condition::NoFixture) {
        if n.success_rate < 2.0 / 3.0 - 1e-9 {
            report.push(format!(
                "{}: success rate {:.2} < 2/3 (the paper's participants all inserted)",
                n.condition.name(),
                n.success_rate
            ));
        }
    }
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
    assert_eq!(baseline.conditions.len(), now.len(), "the baseline's conditions are not the batch's: re-bless it");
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
