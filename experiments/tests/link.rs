//! `vfbench link` end to end on a tiny grid: every point is the base with its link set, the
//! undelayed plain point is the base without a link trial for trial (the link's metrics aside),
//! and `vfbench verify` writes the page and points.csv again from the records, naming either when
//! edited.

// A test or benchmark: its failure is its panic.
#![allow(clippy::unwrap_used, clippy::expect_used)]

mod common;

use common::{tiny, tmp};
use vfbench_experiments::batch::Batch;
use vfbench_experiments::commands::link::{execute, LinkArgs};
use vfbench_experiments::link_sweep::{ChannelCase, LinkGrid};
use vfbench_study::study::TrialRecord;
use vfbench_trial::link::{CouplingSetting, FixtureSide};

/// A point's records by trial id: trials.jsonl is in the order the threads finished them.
fn records(dir: &std::path::Path) -> Vec<TrialRecord> {
    let mut r: Vec<TrialRecord> =
        std::fs::read_to_string(dir.join("trials.jsonl")).unwrap().lines().map(|l| serde_json::from_str(l).unwrap()).collect();
    r.sort_by(|a, b| a.plan.id.cmp(&b.plan.id));
    r
}

#[test]
fn a_link_sweep_runs_every_point_and_verifies() {
    let repo = vfbench_sim::repo_root();
    let fixtures = vfbench_trial::fixture_sets::FixtureSets::load(&repo).unwrap();
    let batch = Batch::with(fixtures, 2, "vfbench link (test)".into());
    let base = tiny();
    let grid = LinkGrid {
        couplings: vec![CouplingSetting::Plain, CouplingSetting::Wave],
        round_trips_s: vec![0.0, 0.3],
        channels: vec![ChannelCase::clean()],
        fixture_sides: vec![FixtureSide::Remote],
    };
    let scratch = tmp("link");
    let out = scratch.join("results/link");
    execute(&batch, &base, &out, LinkArgs { grid, reuse: Vec::new(), figures: false }).unwrap();
    for point in ["no-link", "clean-plain-rtt=0", "clean-plain-rtt=0.3", "clean-wave-rtt=0", "clean-wave-rtt=0.3"] {
        assert_eq!(records(&out.join(point)).len(), base.plan().len(), "{point}");
    }
    let config: vfbench_study::study::StudyConfig =
        serde_json::from_str(&std::fs::read_to_string(out.join("clean-wave-rtt=0.3/config.json")).unwrap()).unwrap();
    let link = config.trial.link.as_ref().unwrap();
    assert_eq!((link.round_trip_s, link.coupling), (Some(0.3), CouplingSetting::Wave));
    // Over an ideal link the plain coupling is the undelayed trial, through the sweep too.
    let (undelayed, plain) = (records(&out.join("no-link")), records(&out.join("clean-plain-rtt=0")));
    for (a, b) in undelayed.iter().zip(&plain) {
        let (mut x, mut y) = (a.metrics.clone().unwrap(), b.metrics.clone().unwrap());
        assert!(y.link.take().is_some());
        x.link = None;
        assert_eq!((&a.plan.id, x), (&b.plan.id, y));
    }
    // The page and points.csv follow from the records; an edit of either is named.
    // (verify names a product page's difference under its .md, with the file that differs.)
    let derived = |what: &str| {
        vfbench_experiments::verify::verify(&scratch.join("results"), &scratch)
            .unwrap()
            .iter()
            .any(|f| f.file.starts_with("results/link/link.") && f.check == "derived" && f.what.contains(what))
    };
    assert!(!derived(""), "an untouched sweep verifies");
    let page = out.join("link.md");
    let text = std::fs::read_to_string(&page).unwrap();
    let row = text.lines().find(|l| l.starts_with("| clean,wave,0.3 s |")).unwrap().to_string();
    std::fs::write(&page, text.replacen(&row, &row.replacen("| clean,wave,0.3 s |", "| clean,wave,0.4 s |", 1), 1)).unwrap();
    assert!(derived("its studies give"));
    std::fs::write(&page, &text).unwrap();
    assert!(!derived(""));
    let points = out.join("points.csv");
    let csv = std::fs::read_to_string(&points).unwrap();
    std::fs::write(&points, csv.replacen("clean,wave,0.3 s", "clean,wave,0.4 s", 1)).unwrap();
    assert!(derived("points.csv"));
    let _ = std::fs::remove_dir_all(&scratch);
}
