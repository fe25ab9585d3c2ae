//! The study runner: the same numbers on any thread count, resume without recomputing or
//! duplicating, a failing or panicking trial recorded and the study going on, a bad
//! configuration refused before any work, counterbalanced orders.

use std::collections::BTreeMap;
use std::sync::atomic::{AtomicUsize, Ordering};

use vfbench::episode::{run_trial, Condition, TrialConfig};
use vfbench::study::{read_records, run_study, StudyConfig, TrialRecord};

fn tiny() -> StudyConfig {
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

fn tmp(name: &str) -> std::path::PathBuf {
    let d = std::env::temp_dir().join(format!("vfbench-study-test-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}

/// The metrics of a record without its wall-clock costs.
fn metrics(r: &TrialRecord) -> String {
    let mut v = serde_json::to_value(r).unwrap();
    let m = v.as_object_mut().unwrap();
    m.remove("costs");
    m.remove("wall_time_s");
    serde_json::to_string(&v).unwrap()
}

#[test]
fn numbers_do_not_depend_on_threads_and_a_resume_recomputes_nothing() {
    let fixtures = vfbench::demos::load_fixtures(&vfbench_sim::repo_root()).unwrap();
    let config = tiny();
    let calls = AtomicUsize::new(0);
    let runner = |t: &TrialConfig| {
        calls.fetch_add(1, Ordering::SeqCst);
        run_trial(t, &fixtures)
    };
    let (a, b) = (tmp("one"), tmp("two"));
    let one: Vec<String> = run_study(&config, &a, 1, &runner, "test").unwrap().iter().map(metrics).collect();
    let two: Vec<String> = run_study(&config, &b, 2, &runner, "test").unwrap().iter().map(metrics).collect();
    assert_eq!(one.len(), 4);
    assert_eq!(one, two);
    assert_eq!(calls.load(Ordering::SeqCst), 8);

    // Interrupt: drop the last finished trial and tear the line before it.
    let path = a.join("trials.jsonl");
    let text = std::fs::read_to_string(&path).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    let torn = &lines[2][..lines[2].len() / 2];
    std::fs::write(&path, format!("{}\n{}\n{torn}", lines[0], lines[1])).unwrap();
    let again: Vec<String> = run_study(&config, &a, 2, &runner, "test").unwrap().iter().map(metrics).collect();
    assert_eq!(again, one);
    assert_eq!(calls.load(Ordering::SeqCst), 10, "only the two lost trials ran again");
    let records: BTreeMap<String, TrialRecord> = read_records(&path).unwrap();
    assert_eq!(records.len(), 4);
    assert_eq!(std::fs::read_to_string(&path).unwrap().lines().count(), 4, "no duplicates");

    // Resuming into a folder of another study is refused.
    let mut other = config.clone();
    other.seed = 2;
    let err = run_study(&other, &a, 1, &runner, "test").unwrap_err().to_string();
    assert!(err.contains("another configuration"), "{err}");
    let _ = std::fs::remove_dir_all(&a);
    let _ = std::fs::remove_dir_all(&b);
}

#[test]
fn a_panicking_or_failing_trial_is_recorded_and_the_study_goes_on() {
    let fixtures = vfbench::demos::load_fixtures(&vfbench_sim::repo_root()).unwrap();
    let config = tiny();
    let plan = config.plan();
    let (bad_panic, bad_error) = (plan[0].seed, plan[1].seed);
    let runner = |t: &TrialConfig| {
        if t.seed == bad_panic {
            panic!("injected failure");
        }
        if t.seed == bad_error {
            anyhow::bail!("injected error");
        }
        run_trial(t, &fixtures)
    };
    let out = tmp("panic");
    let records = run_study(&config, &out, 2, &runner, "test").unwrap();
    assert_eq!(records.len(), 4);
    assert!(!records[0].success && records[0].reason.contains("panic: injected failure"), "{}", records[0].reason);
    assert!(!records[1].success && records[1].reason.contains("error: injected error"), "{}", records[1].reason);
    assert!(records[2..].iter().all(|r| r.sim_time_s > 1.9), "the other trials ran");
    let _ = std::fs::remove_dir_all(&out);
}

#[test]
fn a_bad_configuration_is_refused_before_any_work() {
    let runner = |_: &TrialConfig| -> anyhow::Result<vfbench::episode::TrialResult> { panic!("no trial may run") };
    let bad = [
        StudyConfig { participants: 0, ..Default::default() },
        StudyConfig { conditions: vec![], ..Default::default() },
        StudyConfig { conditions: vec![Condition::MultiModal, Condition::MultiModal], ..Default::default() },
        {
            let mut c = StudyConfig::default();
            c.trial.target = 'Z';
            c
        },
        {
            let mut c = StudyConfig::default();
            c.trial.time_limit_s = -1.0;
            c
        },
        {
            let mut c = StudyConfig::default();
            c.trial.camera_size_px = [1280, 960];
            c
        },
    ];
    for c in bad {
        let out = tmp("bad");
        assert!(run_study(&c, &out, 1, &runner, "test").is_err(), "{c:?}");
        assert!(!out.join("study.json").exists(), "nothing written for {c:?}");
    }
    // Unknown fields of a configuration file are an error, not silently ignored.
    assert!(serde_json::from_str::<StudyConfig>(r#"{"participant": 3}"#).is_err());
    let partial: StudyConfig = serde_json::from_str(r#"{"participants": 4, "trial": {"time_limit_s": 30}}"#).unwrap();
    assert_eq!((partial.participants, partial.trials_per_condition, partial.trial.time_limit_s), (4, 3, 30.0));
}

#[test]
fn the_default_plan_counterbalances_and_seeds_every_trial() {
    let config = StudyConfig::default();
    let plan = config.plan();
    assert_eq!(plan.len(), 15 * 3 * 3);
    // Each of the 6 orders of 3 conditions is used, the first 12 participants cover each twice.
    let order = |p: usize| -> Vec<Condition> {
        let mut blocks: Vec<(usize, Condition)> =
            plan.iter().filter(|t| t.participant == p && t.run == 1).map(|t| (t.block, t.condition)).collect();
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
