//! The committed automation page (results/framework/automation/): its runs run again give its
//! records to the digit, and an edited cell of its page is named by `vfbench verify`.

// A test or benchmark: its failure is its panic.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use vfbench_experiments::automation::{read_runs, run};

/// Set 0 (reaches its end) and set 3 (meets the housing first) at the default speed.
#[test]
fn committed_runs_run_again_to_their_records() {
    let runs = read_runs(&vfbench_sim::repo_root().join("results/framework/automation")).unwrap();
    assert_eq!(runs.len(), 18);
    for set in [0, 3] {
        let committed = runs.iter().find(|r| r.set == set && r.speed_m_per_s == 0.05).unwrap();
        assert_eq!(&run(&vfbench_sim::repo_root(), set, 0.05).unwrap(), committed, "set {set}");
    }
}

#[test]
fn an_edited_cell_of_the_automation_page_is_named() {
    let repo = vfbench_sim::repo_root();
    let base = std::env::temp_dir().join(format!("vfbench-automation-verify-{}", std::process::id()));
    let folder = base.join("results/framework/automation");
    std::fs::create_dir_all(&folder).unwrap();
    for file in ["automation.md", "automation.json", "runs.jsonl"] {
        std::fs::copy(repo.join("results/framework/automation").join(file), folder.join(file)).unwrap();
    }
    let named = || {
        vfbench_experiments::verify::verify(&base.join("results"), &base)
            .unwrap()
            .iter()
            .any(|f| f.file == "results/framework/automation/automation.md" && f.check == "derived")
    };
    assert!(!named(), "an untouched copy verifies");
    let page = folder.join("automation.md");
    let text = std::fs::read_to_string(&page).unwrap();
    let first_row = text.lines().find(|l| l.starts_with("| 0 | 0.025 |")).unwrap();
    std::fs::write(&page, text.replace(first_row, &first_row.replace("| 0 | 0.025 | 0.2", "| 0 | 0.025 | 0.3"))).unwrap();
    assert!(named(), "an edited path length is named");
    // … and, with the page restored, a run's record: its page no longer follows from it.
    std::fs::write(&page, text).unwrap();
    let runs = folder.join("runs.jsonl");
    let records = std::fs::read_to_string(&runs).unwrap();
    std::fs::write(&runs, records.replacen("\"reached_end\":true", "\"reached_end\":false", 1)).unwrap();
    assert!(named(), "an edited record is named");
    let _ = std::fs::remove_dir_all(&base);
}
