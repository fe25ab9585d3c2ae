//! Study kinds built on the runner: shards merged into the whole study, a sweep point as the
//! plain study of its configuration, reused records, the forces figure's choice of trial.

// A test or benchmark: its failure is its panic.
#![allow(clippy::unwrap_used, clippy::expect_used)]

mod common;

use std::sync::atomic::{AtomicUsize, Ordering};

use common::{counting_runner, manifest, metrics, opts, tiny, tmp};
use vfbench_study::study::{run_study, RunOptions, StudyConfig, TrialRecord};
use vfbench_trial::{Condition, Metrics};

/// A study run as 3 shards and merged equals the study run whole (records in plan order, same
/// metrics); a shard resumes on its own; merges of shards that do not make one study are refused
/// with the shard or trial named.
#[test]
fn shards_merge_into_the_whole_study_and_bad_merges_are_refused() {
    use vfbench_study::merge::{collect, write_merged};
    use vfbench_study::shard::Shard;
    let fixtures = vfbench_trial::demos::load_fixtures(&vfbench_sim::repo_root()).unwrap();
    let config = tiny();
    let calls = AtomicUsize::new(0);
    let runner = counting_runner(&fixtures, &calls);
    let whole = tmp("whole");
    let expected: Vec<String> = run_study(&config, &whole, &opts(2), &runner, "test").unwrap().iter().map(metrics).collect();
    calls.store(0, Ordering::SeqCst);
    let root = tmp("sharded");
    let dir = |k: usize| root.join(format!("shards/{k}"));
    for k in 1..=3 {
        let shard = Some(Shard { index: k, count: 3 });
        let records = run_study(&config, &dir(k), &RunOptions { shard, ..opts(1) }, &runner, "test").unwrap();
        assert_eq!(records.len(), [2, 1, 1][k - 1], "shard {k}/3 holds every third trial of 4");
        // Run again: the shard resumes and recomputes nothing.
        run_study(&config, &dir(k), &RunOptions { shard, ..opts(1) }, &runner, "test").unwrap();
    }
    assert_eq!(calls.load(Ordering::SeqCst), 4, "each trial ran once, in its own shard");
    let dirs: Vec<_> = (1..=3).map(dir).collect();
    let merged = collect(&dirs).unwrap();
    assert_eq!(merged.records.iter().map(metrics).collect::<Vec<_>>(), expected);
    let out = root.join("merged");
    write_merged(&out, &dirs, &merged).unwrap();
    assert!(vfbench_report::compare::compare_studies(&whole, &out).unwrap().differences.is_empty());
    // A shard folder refuses to be resumed as another shard or as the whole study.
    let wrong = run_study(&config, &dir(1), &RunOptions { shard: Some(Shard { index: 2, count: 3 }), ..opts(1) }, &runner, "test");
    assert!(format!("{:#}", wrong.unwrap_err()).contains("holds shard 1/3, not shard 2/3"));
    // Missing shard, duplicated shard, a missing trial, another configuration.
    let message = |dirs: &[std::path::PathBuf]| format!("{:#}", collect(dirs).err().expect("refused"));
    assert!(message(&dirs[..2]).contains("missing shards: 3/3"));
    assert!(message(&[dirs[0].clone(), dirs[0].clone(), dirs[1].clone(), dirs[2].clone()]).contains("shard 1/3 given 2 times"));
    let first = config.plan()[0].id.clone();
    let lines = std::fs::read_to_string(dirs[0].join("trials.jsonl")).unwrap();
    std::fs::write(
        dirs[0].join("trials.jsonl"),
        lines.lines().filter(|l| !l.contains(&first)).map(|l| format!("{l}\n")).collect::<String>(),
    )
    .unwrap();
    let m = message(&dirs);
    assert!(m.contains("1 trials missing") && m.contains(&first), "{m}");
    let mut other = config.clone();
    other.seed += 1;
    let odd = root.join("odd");
    run_study(&other, &odd, &RunOptions { shard: Some(Shard { index: 3, count: 3 }), ..opts(1) }, &runner, "test").unwrap();
    assert!(message(&[dirs[0].clone(), dirs[1].clone(), odd]).contains("differs from"));
    assert!("0/3".parse::<Shard>().is_err() && "4/3".parse::<Shard>().is_err() && "2of3".parse::<Shard>().is_err());
    let _ = std::fs::remove_dir_all(&root);
    let _ = std::fs::remove_dir_all(&whole);
}

/// A sweep point is the plain study of its configuration: the same rows, trial for trial; and
/// the points differ where the varied parameter matters.
#[test]
fn a_sweep_point_equals_the_plain_study_of_its_configuration() {
    // Every trained set: the default study spreads its participants over five.
    let fixtures = vfbench_trial::fixture_sets::FixtureSets::load(&vfbench_sim::repo_root()).unwrap();
    let runner = vfbench_study::study::trial_runner(&fixtures);
    let base = tiny();
    let varies: Vec<vfbench_experiments::sweep::Vary> = vec!["trial.camera_latency_s=0.033,0.5".parse().unwrap()];
    let out = tmp("sweep");
    let done = vfbench_experiments::sweep::run(&base, &varies, &out, &opts(2), &runner, "test").unwrap();
    assert_eq!(done.len(), 2);
    let (point, records) = &done[1];
    assert_eq!(point.config.trial.camera_latency_s, 0.5);
    // The point's config.json is what `vfbench study --config` reads.
    let written: StudyConfig =
        serde_json::from_str(&std::fs::read_to_string(out.join(&point.folder).join("config.json")).unwrap()).unwrap();
    assert_eq!(written, point.config);
    let plain = tmp("sweep-plain");
    let alone = run_study(&written, &plain, &opts(1), &runner, "test").unwrap();
    assert_eq!(records.iter().map(metrics).collect::<Vec<_>>(), alone.iter().map(metrics).collect::<Vec<_>>());
    // Same seeds at both points (common random numbers) …
    let seeds = |rs: &[TrialRecord]| rs.iter().map(|r| r.plan.seed).collect::<Vec<_>>();
    assert_eq!(seeds(&done[0].1), seeds(records));
    // … and the latency reaches the trial: the first detection comes half a second later.
    // (P = 1's first trial: the no-fixture trials of operator v3 render no camera.)
    let first = |rs: &[TrialRecord]| {
        let r = rs.iter().find(|r| r.plan.condition == Condition::ProbVisualServoing).unwrap();
        r.metrics.as_ref().unwrap().time_to_first_detection_s.unwrap()
    };
    assert!(first(records) - first(&done[0].1) > 0.4, "{} vs {}", first(records), first(&done[0].1));
    // A second pass reads the points and runs nothing.
    let calls = AtomicUsize::new(0);
    let counting = counting_runner(fixtures.get(0).unwrap(), &calls);
    vfbench_experiments::sweep::run(&base, &varies, &out, &opts(2), &counting, "test").unwrap();
    assert_eq!(calls.load(Ordering::SeqCst), 0);
    // Sharded like a study: shard K/2 of every point, each shard in its own folder, merged point
    // by point, reads as the whole sweep (same rows) and runs nothing more.
    let shards = [tmp("sweep-shard-1"), tmp("sweep-shard-2")];
    for (k, dir) in shards.iter().enumerate() {
        let shard = Some(vfbench_study::shard::Shard { index: k + 1, count: 2 });
        let part = vfbench_experiments::sweep::run(&base, &varies, dir, &RunOptions { shard, ..opts(1) }, &runner, "test").unwrap();
        assert_eq!(part.iter().map(|(_, r)| r.len()).sum::<usize>(), 4, "half of 2 points × 4 trials");
    }
    let merged = tmp("sweep-merged");
    assert!(vfbench_experiments::sweep::merge_shards(&base, &varies, &merged, &shards[..1]).is_err(), "a missing shard is refused");
    assert_eq!(vfbench_experiments::sweep::merge_shards(&base, &varies, &merged, &shards).unwrap(), 2);
    let from_shards = vfbench_experiments::sweep::run(&base, &varies, &merged, &opts(2), &counting, "test").unwrap();
    assert_eq!(calls.load(Ordering::SeqCst), 0);
    for ((_, a), (_, b)) in done.iter().zip(&from_shards) {
        assert_eq!(a.iter().map(metrics).collect::<Vec<_>>(), b.iter().map(metrics).collect::<Vec<_>>());
    }
    for d in shards.iter().chain([&merged, &out, &plain]) {
        let _ = std::fs::remove_dir_all(d);
    }
}

#[test]
fn a_reused_record_is_the_one_the_trial_would_compute_and_names_its_source() {
    let fixtures = vfbench_trial::demos::load_fixtures(&vfbench_sim::repo_root()).unwrap();
    let calls = AtomicUsize::new(0);
    let runner = counting_runner(&fixtures, &calls);
    let first = tiny();
    let (a, b, c) = (tmp("reuse-source"), tmp("reuse-target"), tmp("reuse-fresh"));
    run_study(&first, &a, &opts(2), &runner, "test").unwrap();
    assert_eq!(calls.swap(0, Ordering::SeqCst), 4);
    // A larger study with one more condition: only its new trials run.
    let mut second = tiny();
    second.conditions.insert(1, Condition::HardSwitch);
    let reusing = run_study(&second, &b, &RunOptions { reuse: vec![a.clone()], ..opts(2) }, &runner, "test").unwrap();
    assert_eq!(calls.swap(0, Ordering::SeqCst), 2, "only the hard-switch trials run");
    let reused: Vec<&TrialRecord> = reusing.iter().filter(|r| r.reused_from.is_some()).collect();
    assert_eq!(reused.len(), 4);
    assert!(reused.iter().all(|r| r.reused_from.as_deref() == Some(a.to_str().unwrap())));
    // The same records as the larger study computed from scratch (blocks differ, numbers not).
    let fresh = run_study(&second, &c, &opts(2), &runner, "test").unwrap();
    assert_eq!(calls.swap(0, Ordering::SeqCst), 6);
    let without_source = |r: &TrialRecord| {
        let mut r = r.clone();
        r.reused_from = None;
        metrics(&r)
    };
    assert_eq!(reusing.iter().map(without_source).collect::<Vec<_>>(), fresh.iter().map(without_source).collect::<Vec<_>>());
    // Other trial settings: nothing is taken.
    let mut other = second.clone();
    other.trial.time_limit_s = 1.5;
    let d = tmp("reuse-other");
    let none = run_study(&other, &d, &RunOptions { reuse: vec![a.clone()], ..opts(2) }, &runner, "test").unwrap();
    assert!(none.iter().all(|r| r.reused_from.is_none()));
    assert_eq!(calls.load(Ordering::SeqCst), 6);
    vfbench_study::study::write_trials_csv(&reusing, &b.join("trials.csv")).unwrap();
    for d in [a, b, c, d] {
        let _ = std::fs::remove_dir_all(d);
    }
}

/// The forces figure shows each condition's median-time inserted trial (computed here by hand),
/// falls back to a trial whose forces were kept when the median's were not, and the report
/// removes every other trial's forces.
#[test]
fn the_forces_figure_takes_the_median_trial_and_the_rest_is_removed() {
    use vfbench_report::report::{forces_figure_trials, FigureTrial};
    let config = StudyConfig { participants: 3, trials_per_condition: 1, floor: Vec::new(), ..Default::default() };
    let plan = config.plan();
    // Times 30 − 7·participant for the first condition (median: participant 2, 16 s); the
    // second condition's participant 1 fails, so its median of {2, 3} is the lower, participant 3.
    let records: Vec<TrialRecord> = plan
        .iter()
        .map(|p| {
            let ci = config.conditions.iter().position(|c| *c == p.condition).unwrap();
            let failed = ci == 1 && p.participant == 1;
            let time = if ci == 1 { 40.0 - 10.0 * p.participant as f64 } else { 30.0 - 7.0 * p.participant as f64 };
            let metrics = Metrics {
                success: !failed,
                reason: if failed { "timeout".into() } else { "inserted".into() },
                manipulation_time_s: (!failed).then_some(time),
                ..Metrics::default()
            };
            TrialRecord::of_metrics(p.clone(), metrics, 1.0)
        })
        .collect();
    let out = tmp("forces-median");
    let id = |ci: usize, participant: usize| {
        plan.iter().find(|p| p.condition == config.conditions[ci] && p.participant == participant).unwrap().id.clone()
    };
    std::fs::create_dir_all(out.join("forces")).unwrap();
    // Every trial kept its forces but the third condition's median one (participant 2).
    for p in &plan {
        if p.id != id(2, 2) {
            std::fs::write(vfbench_study::study::forces_path(&out, &p.id), "[]").unwrap();
        }
    }
    let chosen: Vec<(String, FigureTrial)> =
        forces_figure_trials(&out, &config.conditions, &records).into_iter().map(|(r, w)| (r.plan.id.clone(), w)).collect();
    assert_eq!(chosen, vec![(id(0, 2), FigureTrial::MedianTime), (id(1, 3), FigureTrial::MedianTime), (id(2, 1), FigureTrial::FirstKept)]);
    vfbench_report::report::write_outputs(&out, &manifest(&config), &records, 1.0, true).unwrap();
    let mut left: Vec<String> = std::fs::read_dir(out.join("forces"))
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().trim_end_matches(".json").to_string())
        .collect();
    left.sort();
    let mut want: Vec<String> = chosen.into_iter().map(|(id, _)| id).collect();
    want.sort();
    assert_eq!(left, want);
    assert!(out.join("forces.png").exists());
    let _ = std::fs::remove_dir_all(&out);
}
