//! The study runner: the same numbers on any thread count, resume without recomputing or
//! duplicating, a failing or panicking trial recorded and the study going on, a bad
//! configuration refused before any work, counterbalanced orders, the report of known records.
//! (The committed folders: committed.rs; shards, sweeps and reuse: shards_and_reuse.rs.)

// A test or benchmark: its failure is its panic.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use std::collections::BTreeMap;
use std::sync::atomic::{AtomicUsize, Ordering};

use vfbench_study::study::{read_records, run_study, try_lock_for, RunOptions, StudyConfig, TrialRecord};
use vfbench_trial::{run_trial, Condition, Metrics, Outputs, TrialConfig};

mod common;

use common::{counting_runner, manifest, metrics, opts, tiny, tmp};

#[test]
fn numbers_do_not_depend_on_threads_and_a_resume_recomputes_nothing() {
    let fixtures = vfbench_trial::demos::load_fixtures(&vfbench_sim::repo_root()).unwrap();
    let config = tiny();
    let calls = AtomicUsize::new(0);
    let runner = counting_runner(&fixtures, &calls);
    let (a, b) = (tmp("one"), tmp("two"));
    let one: Vec<String> = run_study(&config, &a, &opts(1), &runner, "test").unwrap().iter().map(metrics).collect();
    let two: Vec<String> = run_study(&config, &b, &opts(2), &runner, "test").unwrap().iter().map(metrics).collect();
    assert_eq!(one.len(), 4);
    assert_eq!(one, two);
    assert_eq!(calls.load(Ordering::SeqCst), 8);
    // `vfbench compare`: the two runs match; an edited metric is found with its size.
    assert!(vfbench_report::compare::compare_studies(&a, &b).unwrap().differences.is_empty());
    let edited = tmp("edited");
    std::fs::create_dir_all(&edited).unwrap();
    let text = std::fs::read_to_string(b.join("trials.jsonl")).unwrap();
    let mut lines: Vec<serde_json::Value> = text.lines().map(|l| serde_json::from_str(l).unwrap()).collect();
    let effort = lines[1]["metrics"]["effort_n_s"].as_f64().unwrap();
    lines[1]["metrics"]["effort_n_s"] = serde_json::json!(effort + 0.25);
    lines.pop();
    std::fs::write(edited.join("trials.jsonl"), lines.iter().map(|l| l.to_string() + "\n").collect::<String>()).unwrap();
    let c = vfbench_report::compare::compare_studies(&a, &edited).unwrap();
    assert_eq!(c.compared, 3);
    assert_eq!(c.differences.len(), 2, "{:?}", c.differences);
    assert!(c.differences.iter().any(|d| d.metric == "effort_n_s" && (d.by.unwrap() - 0.25).abs() < 1e-9), "{:?}", c.differences);
    assert!(c.differences.iter().any(|d| d.metric == "record" && d.new == "missing"), "{:?}", c.differences);
    // Table I's shift: the edited effort raises its condition's mean, each reference number lies
    // in its own bootstrap interval, and an effort far beyond anything the participants gave
    // lies outside it.
    let cond = |r: &serde_json::Value| r["condition"].as_str().unwrap().to_string();
    let edited_condition = cond(&lines[1]);
    let shifts = vfbench_report::compare::table_i_shifts(&a, &edited, 500, 1).unwrap();
    assert_eq!(shifts.len(), 12, "6 numbers for each of 2 conditions");
    for t in &shifts {
        if t.condition.name() == edited_condition && t.metric == "effort mean N·s" {
            assert!(t.new > t.reference, "{t:?}");
        }
        assert!(t.reference_ci.0 <= t.reference && t.reference <= t.reference_ci.1 || !t.reference.is_finite(), "{t:?}");
    }
    lines[1]["metrics"]["effort_n_s"] = serde_json::json!(effort + 1e4);
    std::fs::write(edited.join("trials.jsonl"), lines.iter().map(|l| l.to_string() + "\n").collect::<String>()).unwrap();
    let shifts = vfbench_report::compare::table_i_shifts(&a, &edited, 500, 1).unwrap();
    let far = shifts.iter().find(|t| t.condition.name() == edited_condition && t.metric == "effort mean N·s").unwrap();
    assert!(!far.within(), "{far:?}");
    assert!(vfbench_report::compare::shifts_markdown(&shifts).contains("**no**"));
    let _ = std::fs::remove_dir_all(&edited);

    // Interrupt: drop the last finished trial and tear the line before it.
    let path = a.join("trials.jsonl");
    let text = std::fs::read_to_string(&path).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    let torn = &lines[2][..lines[2].len() / 2];
    std::fs::write(&path, format!("{}\n{}\n{torn}", lines[0], lines[1])).unwrap();
    let again: Vec<String> = run_study(&config, &a, &opts(2), &runner, "test").unwrap().iter().map(metrics).collect();
    assert_eq!(again, one);
    assert_eq!(calls.load(Ordering::SeqCst), 10, "only the two lost trials ran again");
    let records: BTreeMap<String, TrialRecord> = read_records(&path).unwrap();
    assert_eq!(records.len(), 4);
    assert_eq!(std::fs::read_to_string(&path).unwrap().lines().count(), 4, "no duplicates");

    // Resuming into a folder of another study is refused.
    let mut other = config.clone();
    other.seed = 2;
    let err = run_study(&other, &a, &opts(1), &runner, "test").unwrap_err().to_string();
    assert!(err.contains("another configuration (seed is 1 there, 2 here)"), "{err}");

    // A folder of the earlier record format is refused, not misread as failed trials.
    let manifest = a.join("study.json");
    let mut old: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&manifest).unwrap()).unwrap();
    old.as_object_mut().unwrap().remove("format");
    std::fs::write(&manifest, old.to_string()).unwrap();
    let err = run_study(&config, &a, &opts(1), &runner, "test").unwrap_err().to_string();
    assert!(err.contains("record format"), "{err}");
    let _ = std::fs::remove_dir_all(&a);
    let _ = std::fs::remove_dir_all(&b);
}

#[test]
fn a_panicking_or_failing_trial_is_recorded_and_the_study_goes_on() {
    let fixtures = vfbench_trial::demos::load_fixtures(&vfbench_sim::repo_root()).unwrap();
    let config = tiny();
    let plan = config.plan();
    let (bad_panic, bad_error) = (plan[0].seed, plan[1].seed);
    let runner = |t: &TrialConfig, o: &Outputs| {
        if t.seed == bad_panic {
            panic!("injected failure");
        }
        if t.seed == bad_error {
            anyhow::bail!("injected error");
        }
        run_trial(t, &fixtures, o)
    };
    let out = tmp("panic");
    let records = run_study(&config, &out, &opts(2), &runner, "test").unwrap();
    assert_eq!(records.len(), 4);
    assert!(!records[0].success() && records[0].reason().contains("panic: injected failure"), "{}", records[0].reason());
    assert!(!records[1].success() && records[1].reason().contains("error: injected error"), "{}", records[1].reason());
    assert!(records[..2].iter().all(|r| r.metrics.is_none()), "a failed trial has no metrics");
    assert!(records[2..].iter().all(|r| r.metric(|m| m.sim_time_s).unwrap() > 1.9), "the other trials ran");
    let _ = std::fs::remove_dir_all(&out);
}

/// A failed trial keeps its reason across a resume and is not run again unless asked.
#[test]
fn failed_trials_are_kept_on_resume_unless_retried() {
    let fixtures = vfbench_trial::demos::load_fixtures(&vfbench_sim::repo_root()).unwrap();
    let config = tiny();
    let bad = config.plan()[0].seed;
    let calls = AtomicUsize::new(0);
    let failing = |t: &TrialConfig, o: &Outputs| {
        calls.fetch_add(1, Ordering::SeqCst);
        if t.seed == bad {
            anyhow::bail!("injected error");
        }
        run_trial(t, &fixtures, o)
    };
    let healthy = counting_runner(&fixtures, &calls);
    let out = tmp("retry");
    run_study(&config, &out, &opts(2), &failing, "test").unwrap();
    assert_eq!(calls.swap(0, Ordering::SeqCst), 4);
    let again = run_study(&config, &out, &opts(2), &healthy, "test").unwrap();
    assert_eq!(calls.swap(0, Ordering::SeqCst), 0, "nothing reran");
    assert!(again[0].reason().contains("injected error"), "{}", again[0].reason());
    let retried = run_study(&config, &out, &RunOptions { retry_failed: true, ..opts(2) }, &healthy, "test").unwrap();
    assert_eq!(calls.load(Ordering::SeqCst), 1, "only the failed trial reran");
    assert!(retried[0].failure.is_none() && retried[0].metrics.is_some());
    let _ = std::fs::remove_dir_all(&out);
}

/// A study folder is used by one process at a time; records without their study.json, or
/// planned otherwise, are refused.
#[test]
fn a_locked_orphaned_or_foreign_folder_is_refused() {
    let runner = |_: &TrialConfig, _: &Outputs| -> anyhow::Result<vfbench_trial::TrialResult> { anyhow::bail!("not run") };
    let config = tiny();
    let out = tmp("lock");
    run_study(&config, &out, &opts(1), &runner, "test").unwrap();
    // Another process holds the lock (here: another handle of this one). A child that another
    // test's thread is starting may still hold a copy of the study's released lock for a moment.
    let held = std::fs::OpenOptions::new().write(true).open(out.join(".lock")).unwrap();
    assert!(try_lock_for(&held, std::time::Duration::from_secs(2)).unwrap(), "the finished study still holds its lock");
    let err = run_study(&config, &out, &opts(1), &runner, "test").unwrap_err().to_string();
    assert!(err.contains("in use by another vfbench study"), "{err}");
    drop(held);
    assert!(run_study(&config, &out, &opts(1), &runner, "test").is_ok(), "free again");
    // A record planned with another seed.
    let path = out.join("trials.jsonl");
    let text = std::fs::read_to_string(&path).unwrap();
    let mut first: serde_json::Value = serde_json::from_str(text.lines().next().unwrap()).unwrap();
    first["seed"] = serde_json::json!(12345);
    std::fs::write(&path, format!("{first}\n")).unwrap();
    let err = run_study(&config, &out, &opts(1), &runner, "test").unwrap_err().to_string();
    assert!(err.contains("planned otherwise"), "{err}");
    // Records without their study.json.
    std::fs::remove_file(out.join("study.json")).unwrap();
    let err = run_study(&config, &out, &opts(1), &runner, "test").unwrap_err().to_string();
    assert!(err.contains("no study.json"), "{err}");
    let _ = std::fs::remove_dir_all(&out);
}

/// A released lock is free to the next study at once, even while another thread keeps starting
/// child processes, each of which holds a copy of the lock's file until it runs its program.
#[test]
fn a_released_folder_is_free_while_other_threads_start_processes() {
    let runner = |_: &TrialConfig, _: &Outputs| -> anyhow::Result<vfbench_trial::TrialResult> { anyhow::bail!("not run") };
    let config = tiny();
    let out = tmp("lock-spawn");
    let done = std::sync::atomic::AtomicBool::new(false);
    std::thread::scope(|s| {
        s.spawn(|| {
            while !done.load(Ordering::SeqCst) {
                let _ = std::process::Command::new("true").status();
            }
        });
        for round in 0..40 {
            let run = run_study(&config, &out, &opts(1), &runner, "test");
            if let Err(e) = &run {
                done.store(true, Ordering::SeqCst);
                panic!("round {round}: {e:#}");
            }
        }
        done.store(true, Ordering::SeqCst);
    });
    let _ = std::fs::remove_dir_all(&out);
}

#[test]
fn a_bad_configuration_is_refused_before_any_work() {
    let runner = |_: &TrialConfig, _: &Outputs| -> anyhow::Result<vfbench_trial::TrialResult> { panic!("no trial may run") };
    // Each refused with its key, bound and unit (or what is wrong), before any file.
    let with = |f: &dyn Fn(&mut StudyConfig)| {
        let mut c = StudyConfig::default();
        f(&mut c);
        c
    };
    let bad: [(StudyConfig, &str); 6] = [
        (StudyConfig { participants: 0, ..Default::default() }, "participants must be within 1..=1000, got 0"),
        (StudyConfig { conditions: vec![], ..Default::default() }, "the study needs at least one condition"),
        (
            StudyConfig { conditions: vec![Condition::MultiModal, Condition::MultiModal], ..Default::default() },
            "condition multi-modal is listed twice",
        ),
        (with(&|c| c.trial.target = 'Z'), "trial.target: unknown connector 'Z': the board has ['A', 'B', 'C', 'D', 'E', 'F']"),
        (with(&|c| c.trial.time_limit_s = -1.0), "trial.time_limit_s must be within (0, 3600] s, got -1"),
        (
            with(&|c| c.trial.camera_size_px = [1280, 960]),
            "trial.camera_size_px: must be within 1..=640 × 1..=480 px (the models' offscreen buffer), got 1280 × 960",
        ),
    ];
    for (c, expected) in bad {
        let out = tmp("bad");
        let e = format!("{:#}", run_study(&c, &out, &opts(1), &runner, "test").unwrap_err());
        assert!(e.contains(expected), "expected {expected:?} in {e}");
        assert!(!out.join("study.json").exists(), "nothing written for {c:?}");
    }
    // A valid range, an impossible start: the plug inside the board (1 nm above it), refused by
    // name before any trial or file.
    let mut c = StudyConfig::default();
    c.trial.start_height_m = 1e-9;
    let out = tmp("bad-start");
    let e = format!("{:#}", run_study(&c, &out, &opts(1), &runner, "test").unwrap_err());
    assert!(e.contains("starts the plug inside a housing"), "{e}");
    assert!(!out.join("study.json").exists(), "nothing written for a start inside the board");
    // The reach check itself (every start within the offsets' bounds is reachable today: a start
    // 1.5 m away is not).
    let mut far = vfbench_trial::TrialSettings::default();
    assert!(vfbench_trial::episode::check_start(&far).is_ok());
    far.start_offset_xy_m = [1.5, 0.0];
    let e = format!("{:#}", vfbench_trial::episode::check_start(&far).unwrap_err());
    assert!(e.contains("the remote arm cannot reach"), "{e}");
    // A randomised start is checked over its disc: a centre within reach whose disc reaches 1 m
    // out is refused, naming the spread.
    let mut spread = vfbench_trial::TrialSettings { start_spread_m: 0.05, ..Default::default() };
    assert!(vfbench_trial::episode::check_start(&spread).is_ok());
    spread.start_offset_xy_m = [0.0, 0.0];
    spread.start_spread_m = 0.2;
    spread.start_height_m = 0.5;
    let near = vfbench_trial::TrialSettings { start_height_m: 0.5, ..Default::default() };
    assert!(vfbench_trial::episode::check_start(&near).is_ok(), "the centre alone is reachable");
    let e = format!("{:#}", vfbench_trial::episode::check_start(&spread).unwrap_err());
    assert!(e.contains("trial.start_spread_m = 0.2 m"), "{e}");
    // Unknown fields of a configuration file are an error, not silently ignored.
    assert!(serde_json::from_str::<StudyConfig>(r#"{"participant": 3}"#).is_err());
    let partial: StudyConfig = serde_json::from_str(r#"{"participants": 4, "trial": {"time_limit_s": 30}}"#).unwrap();
    assert_eq!((partial.participants, partial.trials_per_condition, partial.trial.time_limit_s), (4, 3, 30.0));
}

#[test]
fn the_default_plan_counterbalances_and_seeds_every_trial() {
    let config = StudyConfig::default();
    let plan = config.plan();
    // The three conditions of Table I, then the no-fixture floor, for everyone.
    assert_eq!(plan.len(), 15 * 3 * 3 + 15 * 3);
    assert!(plan.iter().filter(|t| t.condition == Condition::NoFixture).all(|t| t.block == 4));
    // Adding the floor changes no other trial.
    let without = StudyConfig { floor: Vec::new(), ..StudyConfig::default() }.plan();
    assert_eq!(without.len(), 135);
    assert!(without.iter().all(|t| plan.contains(t)));
    // Each of the 6 orders of 3 conditions is used, the first 12 participants cover each twice.
    let order = |p: usize| -> Vec<Condition> {
        let mut blocks: Vec<(usize, Condition)> = plan
            .iter()
            .filter(|t| t.participant == p && t.run == 1 && t.condition != Condition::NoFixture)
            .map(|t| (t.block, t.condition))
            .collect();
        blocks.sort_by_key(|b| b.0);
        blocks.into_iter().map(|b| b.1).collect()
    };
    let mut counts: BTreeMap<String, usize> = BTreeMap::new();
    for p in 1..=12 {
        *counts.entry(format!("{:?}", order(p))).or_default() += 1;
    }
    assert_eq!(counts.len(), 6);
    assert!(counts.values().all(|&n| n == 2));
    // Each condition comes first equally often over the first 12.
    for c in &config.conditions {
        assert_eq!((1..=12).filter(|&p| order(p)[0] == *c).count(), 4);
    }
    // Unique seeds; a participant keeps one participant seed.
    let mut seeds: Vec<u64> = plan.iter().map(|t| t.seed).collect();
    seeds.sort();
    seeds.dedup();
    assert_eq!(seeds.len(), plan.len());
    assert!(plan
        .iter()
        .filter(|t| t.participant == 3)
        .all(|t| t.participant_seed == plan.iter().find(|u| u.participant == 3).unwrap().participant_seed));
}

/// The report from known records: the CSVs have a row per trial and per condition, Table I holds
/// the hand-computed mean and variance, Table II the ANOVA of the layout, failures are listed.
#[test]
fn the_report_summarises_known_records() {
    let config = StudyConfig { participants: 4, trials_per_condition: 2, floor: Vec::new(), ..Default::default() };
    let plan = config.plan();
    let records: Vec<TrialRecord> = plan
        .iter()
        .map(|p| {
            let ci = config.conditions.iter().position(|c| *c == p.condition).unwrap() as f64;
            // Time = 10 + 5·condition + participant + run; participant 4 fails its first multi-modal trial.
            let failed = p.participant == 4 && p.condition == Condition::MultiModal && p.run == 1;
            let metrics = Metrics {
                success: !failed,
                reason: if failed { "timeout".into() } else { "inserted".into() },
                manipulation_time_s: (!failed).then_some(10.0 + 5.0 * ci + p.participant as f64 + p.run as f64),
                sim_time_s: 30.0,
                final_position_error_mm: 0.1,
                final_angle_error_deg: 0.5,
                peak_contact_force_n: 20.0,
                mean_contact_force_n: 1.0,
                effort_n_s: 20.0 + ci + 0.5 * p.participant as f64,
                time_to_first_detection_s: Some(0.033),
                ..Metrics::default()
            };
            TrialRecord::of_metrics(p.clone(), metrics, 1.0)
        })
        .collect();
    let out = tmp("report");
    std::fs::create_dir_all(&out).unwrap();
    let summary = vfbench_report::report::write_outputs(&out, &manifest(&config), &records, 60.0, false).unwrap();
    // prob-multi-modal: times 10 + p + r for p in 1..=4, r in 1..=2, mean and sample variance by hand.
    let t: Vec<f64> = (1..=4).flat_map(|p| (1..=2).map(move |r| 10.0 + p as f64 + r as f64)).collect();
    let mean = t.iter().sum::<f64>() / 8.0;
    let var = t.iter().map(|x| (x - mean) * (x - mean)).sum::<f64>() / 7.0;
    assert!((summary[0].time_mean_s - mean).abs() < 1e-12 && (summary[0].time_variance_s2 - var).abs() < 1e-12);
    assert_eq!((summary[2].inserted, summary[2].trials), (7, 8));
    let csv = std::fs::read_to_string(out.join("trials.csv")).unwrap();
    assert_eq!(csv.lines().count(), plan.len() + 1);
    // The header comes from the record's fields: the plan's, every metric's, the costs'.
    let header: Vec<&str> = csv.lines().next().unwrap().split(',').collect();
    for column in [
        "id",
        "participant_seed",
        "success",
        "manipulation_time_s",
        "effort_n_s",
        "detector_errors",
        "sim_warnings",
        "failure",
        "costs_render_mean_us",
        "wall_time_s",
    ] {
        assert!(header.contains(&column), "{column} missing from {header:?}");
    }
    let row: Vec<&str> = csv.lines().nth(1).unwrap().split(',').collect();
    let at = |c: &str| header.iter().position(|h| *h == c).unwrap();
    assert_eq!((row[at("id")], row[at("success")], row[at("manipulation_time_s")]), (plan[0].id.as_str(), "true", "12.0"));
    assert_eq!(std::fs::read_to_string(out.join("summary.csv")).unwrap().lines().count(), 4);
    let md = std::fs::read_to_string(out.join("report.md")).unwrap();
    assert!(md.contains(&format!("| prob-multi-modal | high | 8/8 | {mean:.1} ({var:.1})")), "{md}");
    assert!(md.contains("p04-multi-modal-r1 (timeout)"));
    // Time: participant 4 has an empty cell and is left out; effort uses all four.
    assert!(md.contains("3 participants (left out, a cell without a value: [4])"), "{md}");
    // df2 = (3 − 1)(3 − 1) = 4 for time with 3 participants, (3 − 1)(4 − 1) = 6 for effort.
    assert!(md.contains("| Fixture | 2 | 4 |") && md.contains("| Fixture | 2 | 6 |"), "{md}");
    let report: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(out.join("report.json")).unwrap()).unwrap();
    // The effort differs by exactly 1 N·s per condition for everyone: a perfect Fixture effect.
    let effort = &report["inferences"][1];
    assert_eq!(effort["participants_used"], 4);
    let fixture = &effort["anova"][0];
    assert!(
        fixture["p_unc"].as_f64().unwrap() < 1e-6 || fixture["f"].as_f64().unwrap().is_infinite() || fixture["f"].is_null(),
        "{fixture}"
    );
    let _ = std::fs::remove_dir_all(&out);
}

/// A condition without an insertion shows "–" where its times would be, never "NaN".
#[test]
fn a_condition_without_insertions_reads_as_a_dash() {
    let config = StudyConfig {
        participants: 2,
        trials_per_condition: 1,
        conditions: vec![Condition::MultiModal, Condition::NoFixture],
        ..Default::default()
    };
    let records: Vec<TrialRecord> = config
        .plan()
        .iter()
        .map(|p| {
            let inserted = p.condition == Condition::MultiModal;
            let metrics = Metrics {
                success: inserted,
                reason: if inserted { "inserted".into() } else { "timeout".into() },
                manipulation_time_s: inserted.then_some(20.0 + p.participant as f64),
                effort_n_s: 10.0,
                ..Metrics::default()
            };
            TrialRecord::of_metrics(p.clone(), metrics, 1.0)
        })
        .collect();
    let out = tmp("dash");
    std::fs::create_dir_all(&out).unwrap();
    vfbench_report::report::write_outputs(&out, &manifest(&config), &records, 1.0, false).unwrap();
    let md = std::fs::read_to_string(out.join("report.md")).unwrap();
    let _ = std::fs::remove_dir_all(&out);
    assert!(!md.contains("NaN"), "{md}");
    assert!(md.contains("| no-fixture | – | 0/2 | – (–) [–] | – |"), "{md}");
}
