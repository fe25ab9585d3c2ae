//! CI regression on insertion success: a short seeded batch of every condition (3 simulated
//! participants × 1 trial, 60 s limit: the `--quick` study with the no-fixture floor added)
//! against the committed baseline `results/regression/baseline.json`.
//!
//! Bounds (stated here and in results/regression/README.md):
//! - success rate of each condition ≥ baseline − 1/3 (one trial of slack: rendering on another
//!   CPU may round differently and change a trial's course), and over the three fixture
//!   conditions together ≥ baseline − 0.15;
//! - median manipulation time of each condition ≤ 1.5 × baseline + 3 s.
//!
//! `VFBENCH_BLESS=1 cargo test --release -p vfbench --test regression` rewrites the baseline.

use serde_json::{json, Value};
use vfbench::episode::Condition;
use vfbench::report::summarise;
use vfbench::study::{run_study, StudyConfig};

#[test]
fn insertion_success_and_time_do_not_regress() {
    let root = vfbench_sim::repo_root();
    let fixtures = vfbench::demos::load_fixtures(&root).unwrap();
    let mut config = StudyConfig::quick();
    config.conditions = Condition::ALL.to_vec();
    let out = std::env::temp_dir().join(format!("vfbench-regression-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&out);
    let records = run_study(&config, &out, 2, &vfbench::study::trial_runner(&fixtures), "regression test").unwrap();
    let _ = std::fs::remove_dir_all(&out);
    let summary = summarise(&config.conditions, &records);
    let now: Vec<Value> = summary
        .iter()
        .map(|s| {
            json!({
                "condition": s.condition.name(),
                "trials": s.trials,
                "success_rate": s.success_rate,
                "median_time_s": if s.time_median_s.is_finite() { json!(s.time_median_s) } else { Value::Null },
            })
        })
        .collect();
    let path = root.join("results/regression/baseline.json");
    if std::env::var("VFBENCH_BLESS").is_ok() {
        let rev = vfbench::provenance::Provenance::collect().git_revision;
        let doc = json!({ "git_revision": rev, "config": config, "conditions": now });
        std::fs::write(&path, serde_json::to_string_pretty(&doc).unwrap()).unwrap();
        return;
    }
    let baseline: Value = serde_json::from_str(&std::fs::read_to_string(&path).expect("results/regression/baseline.json")).unwrap();
    assert_eq!(baseline["config"], serde_json::to_value(&config).unwrap(), "the batch changed: re-bless the baseline");
    let mut report = Vec::new();
    let (mut fixture_now, mut fixture_base, mut fixture_n) = (0.0, 0.0, 0.0);
    for (b, n) in baseline["conditions"].as_array().unwrap().iter().zip(&now) {
        assert_eq!(b["condition"], n["condition"]);
        let (sb, sn) = (b["success_rate"].as_f64().unwrap(), n["success_rate"].as_f64().unwrap());
        if sn < sb - 1.0 / 3.0 - 1e-9 {
            report.push(format!("{}: success rate {sn:.2} < baseline {sb:.2} − 1/3", n["condition"]));
        }
        if n["condition"] != "no-fixture" {
            fixture_now += sn;
            fixture_base += sb;
            fixture_n += 1.0;
        }
        if let (Some(tb), Some(tn)) = (b["median_time_s"].as_f64(), n["median_time_s"].as_f64()) {
            if tn > 1.5 * tb + 3.0 {
                report.push(format!("{}: median time {tn:.1} s > 1.5 × baseline {tb:.1} s + 3 s", n["condition"]));
            }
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
