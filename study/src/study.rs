//! The pilot study of Section VI-C on simulated participants: every participant performs
//! `trials_per_condition` trials with each condition in one block, the order of the blocks
//! counterbalanced across participants (every order in turn for up to three conditions, a Williams design for more), every trial seeded.
//!
//! Determinism: a trial is its configuration plus two seeds (the participant's and its own),
//! derived from the study seed (`seeds.rs`), so the numbers do not depend on the thread count
//! or on the order in which workers pick trials. Resume: finished trials are appended to
//! `trials.jsonl` as they end; a restarted study skips the ids found there.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::Instant;

use anyhow::{bail, Context, Result};

use vfbench_trial::condition::Condition;
use vfbench_trial::config::{Outputs, TrialConfig};
use vfbench_trial::episode::TrialResult;
use vfbench_trial::files::WholeLines;

pub use crate::lock::try_lock_for;
pub use crate::lock::StudyLock;
pub use crate::plan::*;
use crate::progress::Progress;
pub use crate::record::*;

/// What runs one trial: [`vfbench_trial::episode::run_trial`] with the trained fixtures in a study;
/// tests substitute it.
pub type Runner<'a> = dyn Fn(&TrialConfig, &Outputs) -> Result<TrialResult> + Sync + 'a;

/// The study's runner: the closed-loop trial with the trained fixtures.
pub fn trial_runner(
    fixtures: &vfbench_trial::fixture_sets::FixtureSets,
) -> impl Fn(&TrialConfig, &Outputs) -> Result<TrialResult> + Sync + '_ {
    move |t, o| vfbench_trial::episode::run_trial(t, fixtures.get(t.settings.trajectory_fixture_set)?, o)
}

/// How a study runs (none of it changes the numbers).
#[derive(Debug, Clone, Default)]
pub struct RunOptions {
    /// Worker threads (at least 1).
    pub threads: usize,
    /// Trials to record for the rerun viewer, into `OUT/rrd/ID.rrd`.
    pub rrd: Vec<String>,
    /// Show a progress bar on a terminal.
    pub progress: bool,
    /// Run again the trials that failed (an error or a panic); by default they are kept with
    /// their reason.
    pub retry_failed: bool,
    /// Run only this shard of the plan (`shard.rs`).
    pub shard: Option<crate::shard::Shard>,
    /// Study folders whose records stand in for trials of this study with the same trial
    /// configuration (condition, seeds and every trial setting; a trial is its configuration
    /// and its seeds, so the record is the one this study would compute, which
    /// `tests/committed.rs` checks on committed trials). A reused record says where it came from;
    /// failed records are not reused.
    pub reuse: Vec<PathBuf>,
    /// Keep every trial's forces (`OUT/forces/ID.json`, a sample every 10 ms) for the report's
    /// forces figure, which shows each condition's median-time trial; the report removes the
    /// others once the study is complete (`vfbench_report::report::forces_figure_trials`).
    pub keep_forces: bool,
}

/// Runs a trial, turning an error or a panic into a failed record; keeps what `outputs` asks
/// for beside the results.
pub fn run_planned(config: &StudyConfig, plan: &PlannedTrial, runner: &Runner, outputs: &Outputs, out: &Path) -> TrialRecord {
    let wall = Instant::now();
    let trial = config.trial_config(plan);
    let outcome = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| runner(&trial, outputs)));
    match outcome {
        Ok(Ok(r)) => {
            if outputs.record_forces {
                if let Err(e) = write_forces(&forces_path(out, &plan.id), &r.forces) {
                    log::warn!("{}: forces not kept: {e:#}", plan.id);
                }
            }
            TrialRecord::from_result(plan.clone(), r)
        }
        Ok(Err(e)) => TrialRecord::failed(plan.clone(), format!("error: {e:#}"), wall.elapsed().as_secs_f64()),
        Err(panic) => {
            let msg =
                panic.downcast_ref::<String>().cloned().or_else(|| panic.downcast_ref::<&str>().map(|s| s.to_string())).unwrap_or_default();
            TrialRecord::failed(plan.clone(), format!("panic: {msg}"), wall.elapsed().as_secs_f64())
        }
    }
}

/// Runs (or resumes) a study into `out`; returns every record in plan order.
pub fn run_study(config: &StudyConfig, out: &Path, options: &RunOptions, runner: &Runner, command: &str) -> Result<Vec<TrialRecord>> {
    config.validate()?;
    // A start no trial can take is refused before any file is written, not 135 failed trials.
    vfbench_trial::episode::check_start(&config.trial)?;
    let plan = config.plan();
    if let Some(warning) = vfbench_trial::cost::study_cost_warning(&config.trial, plan.len(), options.threads) {
        log::warn!("{warning}");
    }
    for id in &options.rrd {
        if !plan.iter().any(|p| &p.id == id) {
            bail!("--rrd {id}: no such trial in this study");
        }
    }
    vfbench_trial::files::create_dir_all(out)?;
    let _lock = StudyLock::acquire(out)?;
    // The recordings' folder before the manifest: a folder that cannot hold them (a file in the
    // way) is refused with nothing written but the lock.
    if !options.rrd.is_empty() {
        vfbench_trial::files::create_dir_all(&out.join("rrd"))?;
    }
    let manifest_path = out.join("study.json");
    let records_path = out.join("trials.jsonl");
    if !manifest_path.exists() && records_path.exists() {
        bail!(
            "{} has trial records but no study.json: which study they belong to is unknown; choose another --out or delete it",
            out.display()
        );
    }
    check_or_write_manifest(config, out, options, &plan, command)?;
    let in_shard = |i: usize| options.shard.is_none_or(|s| s.holds(i));
    let mut done = read_own_records(&records_path, &plan, options)?;
    rewrite_records(&records_path, &plan, &done)?;
    let todo: Vec<&PlannedTrial> =
        plan.iter().enumerate().filter(|(i, p)| in_shard(*i) && !done.contains_key(&p.id)).map(|(_, p)| p).collect();
    if !done.is_empty() {
        log::info!("resuming, {} of {} trials already done", done.len(), plan.len());
    }
    let (reused, todo) = take_reusable(config, todo, &options.reuse, options.keep_forces, out)?;
    if !reused.is_empty() {
        log::info!(
            "{} trials taken from {}",
            reused.len(),
            options.reuse.iter().map(|p| p.display().to_string()).collect::<Vec<_>>().join(", ")
        );
        let mut file = WholeLines::open(&records_path)?;
        for r in reused {
            file.append(&serde_json::to_string(&r)?)?;
            done.insert(r.plan.id.clone(), r);
        }
    }
    let planned_here = (0..plan.len()).filter(|&i| in_shard(i)).count();
    run_trials(config, out, options, runner, &todo, planned_here, &mut done)?;
    Ok(plan.iter().filter_map(|p| done.get(&p.id).cloned()).collect())
}

/// A new folder gets the study's manifest (configuration, plan, provenance); an existing one
/// must hold this very study (record format, shard, configuration).
fn check_or_write_manifest(config: &StudyConfig, out: &Path, options: &RunOptions, plan: &[PlannedTrial], command: &str) -> Result<()> {
    let manifest_path = out.join("study.json");
    if let Ok(text) = std::fs::read_to_string(&manifest_path) {
        let old = StudyManifest::parse(&text).map_err(|e| {
            anyhow::anyhow!("{} holds a study this vfbench cannot resume ({e:#}); choose another --out or delete it", out.display())
        })?;
        if old.shard != options.shard {
            let name = |s: Option<crate::shard::Shard>| s.map(|s| format!("shard {s}")).unwrap_or_else(|| "the whole study".into());
            bail!("{} holds {}, not {}; choose another --out", out.display(), name(old.shard), name(options.shard));
        }
        if old.config != *config {
            let (was, now) = (serde_json::to_value(&old.config)?, serde_json::to_value(config)?);
            let what = crate::record::first_difference(&was, &now, "")
                .map(|(field, a, b)| format!("{field} is {a} there, {b} here"))
                .unwrap_or_else(|| "they differ".into());
            bail!("{} holds a study with another configuration ({what}); choose another --out or delete it", out.display());
        }
    } else {
        let prov = crate::provenance::Provenance::collect();
        let manifest = StudyManifest {
            format: RECORD_FORMAT,
            config: config.clone(),
            git_revision: prov.git_revision,
            git_dirty: prov.git_dirty,
            binary_revision: Some(prov.binary_revision.to_string()),
            started_utc: prov.date_utc,
            command: command.into(),
            plan: plan.to_vec(),
            shard: options.shard,
        };
        vfbench_trial::files::write_whole(&manifest_path, serde_json::to_string_pretty(&manifest)?)?;
    }
    Ok(())
}

/// The folder's records, each checked to be a trial of this study (and of this shard) planned
/// the same way; failed ones dropped when they are to be retried.
fn read_own_records(records_path: &Path, plan: &[PlannedTrial], options: &RunOptions) -> Result<BTreeMap<String, TrialRecord>> {
    let in_shard = |i: usize| options.shard.is_none_or(|s| s.holds(i));
    let mut done = read_records(records_path)?;
    for (id, r) in &done {
        match plan.iter().position(|p| &p.id == id) {
            Some(i) if !in_shard(i) => bail!(
                "{}: {id} is not a trial of shard {}; choose another --out or delete it",
                records_path.display(),
                options.shard.map(|s| s.to_string()).unwrap_or_default()
            ),
            Some(i) if plan[i] == r.plan => {}
            Some(i) => bail!(
                "{}: the record of {id} was planned otherwise (record {:?}, study {:?}); choose another --out or delete it",
                records_path.display(),
                r.plan,
                plan[i]
            ),
            None => bail!("{}: {id} is not a trial of this study; choose another --out or delete it", records_path.display()),
        }
    }
    if options.retry_failed {
        let before = done.len();
        done.retain(|_, r| r.failure.is_none());
        if done.len() < before {
            log::info!("retrying {} failed trials", before - done.len());
        }
    }
    Ok(done)
}

/// Rewrites the records file without torn lines before appending, as a whole
/// ([`vfbench_trial::files::write_whole`]), so an interruption leaves either file whole.
fn rewrite_records(records_path: &Path, plan: &[PlannedTrial], done: &BTreeMap<String, TrialRecord>) -> Result<()> {
    crate::record::write_records(records_path, plan.iter().filter_map(|p| done.get(&p.id)))
}

/// Runs `todo` on the options' workers, appending each record to trials.jsonl as it arrives
/// (one whole line per write) and to `done`.
fn run_trials(
    config: &StudyConfig,
    out: &Path,
    options: &RunOptions,
    runner: &Runner,
    todo: &[&PlannedTrial],
    planned_here: usize,
    done: &mut BTreeMap<String, TrialRecord>,
) -> Result<()> {
    let records_path = out.join("trials.jsonl");
    let outputs_of = |p: &PlannedTrial| Outputs {
        record_forces: options.keep_forces,
        rrd_path: options.rrd.contains(&p.id).then(|| out.join("rrd").join(format!("{}.rrd", p.id))),
        ..Outputs::default()
    };
    let made_by = crate::record::MadeBy::this_run();
    let progress = Progress::new(planned_here, done.len(), options.progress);
    let next = AtomicUsize::new(0);
    let (tx, rx) = std::sync::mpsc::channel::<TrialRecord>();
    let mut file = WholeLines::open(&records_path)?;
    let threads = options.threads.max(1).min(todo.len().max(1));
    std::thread::scope(|scope| -> Result<()> {
        for _ in 0..threads {
            let tx = tx.clone();
            let (next, outputs_of, made_by) = (&next, &outputs_of, &made_by);
            scope.spawn(move || loop {
                let i = next.fetch_add(1, Ordering::SeqCst);
                let Some(p) = todo.get(i) else { break };
                let record = TrialRecord { made_by: Some(made_by.clone()), ..run_planned(config, p, runner, &outputs_of(p), out) };
                if tx.send(record).is_err() {
                    break;
                }
            });
        }
        drop(tx);
        for r in rx {
            // One write per record: a whole line, never interleaved, cut off again if the disk
            // is full.
            file.append(&serde_json::to_string(&r)?)?;
            progress.done(&r);
            done.insert(r.plan.id.clone(), r);
        }
        Ok(())
    })?;
    progress.finish();
    Ok(())
}

/// Splits `todo` into the trials whose records another study folder already holds (same
/// [`TrialConfig`]: condition, seeds and settings, the trajectory fixture set included where the
/// condition reads one), returned as this study's records with their source named, and those
/// still to run. With `copy_forces` a reused trial's forces are copied
/// too, where its source kept them.
fn take_reusable<'p>(
    config: &StudyConfig,
    todo: Vec<&'p PlannedTrial>,
    sources: &[PathBuf],
    copy_forces: bool,
    out: &Path,
) -> Result<(Vec<TrialRecord>, Vec<&'p PlannedTrial>)> {
    if sources.is_empty() {
        return Ok((Vec::new(), todo));
    }
    type Key = (Condition, u64, u64);
    let mut available: BTreeMap<Key, (TrialRecord, &Path, u32)> = BTreeMap::new();
    for source in sources {
        let manifest = StudyManifest::read(&source.join("study.json")).context("--reuse")?;
        if manifest.config.trial != config.trial {
            log::info!("--reuse {}: other trial settings, nothing taken from it", source.display());
            continue;
        }
        for r in read_records(&source.join("trials.jsonl"))?.into_values() {
            if r.failure.is_none() && r.metrics.is_some() {
                let set = manifest.config.fixture_set_of(r.plan.participant);
                available.entry((r.plan.condition, r.plan.seed, r.plan.participant_seed)).or_insert((r, source.as_path(), set));
            }
        }
    }
    let (mut reused, mut rest) = (Vec::new(), Vec::new());
    for p in todo {
        let Some((source_record, source, set)) = available.get(&(p.condition, p.seed, p.participant_seed)) else {
            rest.push(p);
            continue;
        };
        if p.condition.uses_trained_fixtures() && *set != config.fixture_set_of(p.participant) {
            rest.push(p);
            continue;
        }
        let from = forces_path(source, &source_record.plan.id);
        if copy_forces && from.exists() {
            let to = forces_path(out, &p.id);
            if let Some(dir) = to.parent() {
                vfbench_trial::files::create_dir_all(dir)?;
            }
            std::fs::copy(&from, &to).with_context(|| format!("copying {} to {}", from.display(), to.display()))?;
        }
        let mut r = source_record.clone();
        r.plan = p.clone();
        r.reused_from = Some(vfbench_trial::files::name_in_repository(source));
        reused.push(r);
    }
    Ok((reused, rest))
}

/// A study's records: read when `out` holds this very study complete (nothing is rewritten), run
/// or resumed otherwise ([`run_study`]). Returns the manifest and the records in plan order.
pub fn run_or_read(
    config: &StudyConfig,
    out: &Path,
    options: &RunOptions,
    runner: &Runner,
    command: &str,
) -> Result<(StudyManifest, Vec<TrialRecord>)> {
    if let Ok(manifest) = StudyManifest::read(&out.join("study.json")) {
        if manifest.config == *config && manifest.shard.is_none() {
            let done = read_records(&out.join("trials.jsonl"))?;
            let plan = config.plan();
            if plan.iter().all(|p| done.get(&p.id).is_some_and(|r| r.plan == *p)) {
                return Ok((manifest, plan.iter().filter_map(|p| done.get(&p.id).cloned()).collect()));
            }
        }
    }
    let records = run_study(config, out, options, runner, command)?;
    Ok((StudyManifest::read(&out.join("study.json"))?, records))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A runner without the simulator: every trial "inserts" in (its fixture set + 1) s.
    fn set_revealing_runner(calls: &AtomicUsize) -> impl Fn(&TrialConfig, &Outputs) -> Result<TrialResult> + Sync + '_ {
        move |t, _| {
            calls.fetch_add(1, Ordering::SeqCst);
            let mut rng = vfbench_trial::seeds::rng(t.seed, vfbench_trial::seeds::Stream::Participant);
            let fitts = vfbench_trial::operator::FittsLaw { a_s: 0.3, b_s_per_bit: 0.4 };
            let participant = vfbench_trial::operator::Participant::sample(&mut rng, &fitts, &t.settings.population);
            let metrics = vfbench_trial::metrics::Metrics {
                success: true,
                manipulation_time_s: Some(f64::from(t.settings.trajectory_fixture_set) + 1.0),
                ..Default::default()
            };
            Ok(TrialResult { metrics, participant, costs: Default::default(), wall_time_s: 0.0, path: Vec::new(), forces: Vec::new() })
        }
    }

    /// A study spread over fixture sets reuses a study on one fixture's records only where the
    /// condition reads no trained fixture: P = 1's trials are taken, P = 2's run with their own set.
    #[test]
    fn reuse_takes_no_record_made_with_another_fixture_set() {
        let dir = std::env::temp_dir().join(format!("vfbench-reuse-sets-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        let calls = AtomicUsize::new(0);
        let runner = set_revealing_runner(&calls);
        let one_fixture = StudyConfig {
            participants: 4,
            trials_per_condition: 1,
            conditions: vec![Condition::ProbMultiModal, Condition::ProbVisualServoing],
            floor: Vec::new(),
            trajectory_fixture_sets: 0,
            ..StudyConfig::default()
        };
        let options = RunOptions { threads: 2, ..Default::default() };
        run_study(&one_fixture, &dir.join("one"), &options, &runner, "test").unwrap();
        assert_eq!(calls.swap(0, Ordering::SeqCst), 8);
        let spread = StudyConfig { trajectory_fixture_sets: 2, ..one_fixture.clone() };
        let reusing = RunOptions { reuse: vec![dir.join("one")], ..options };
        let records = run_study(&spread, &dir.join("spread"), &reusing, &runner, "test").unwrap();
        assert_eq!(calls.load(Ordering::SeqCst), 4, "only the P = 2 trials run again");
        for r in &records {
            let time = r.metrics.as_ref().and_then(|m| m.manipulation_time_s);
            match r.plan.condition {
                Condition::ProbMultiModal => {
                    assert!(r.reused_from.is_none());
                    assert_eq!(time, Some(f64::from(spread.fixture_set_of(r.plan.participant)) + 1.0), "{}", r.plan.id);
                }
                _ => assert!(r.reused_from.is_some() && time == Some(1.0), "{}", r.plan.id),
            }
        }
        let _ = std::fs::remove_dir_all(&dir);
    }

    /// A trial run here names this run (revision, binary, date); a reused one keeps the run
    /// that made it in its source folder, and one made before records named their run keeps
    /// naming none (not this run: it did not run it).
    #[test]
    fn each_record_names_the_run_that_made_it_and_reuse_keeps_it() {
        let dir = std::env::temp_dir().join(format!("vfbench-made-by-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        let calls = AtomicUsize::new(0);
        let runner = set_revealing_runner(&calls);
        let source = StudyConfig {
            participants: 2,
            trials_per_condition: 1,
            conditions: vec![Condition::ProbVisualServoing],
            floor: Vec::new(),
            ..StudyConfig::default()
        };
        let options = RunOptions { threads: 2, ..Default::default() };
        let made = run_study(&source, &dir.join("source"), &options, &runner, "test").unwrap();
        let this_run = crate::record::MadeBy::this_run();
        for r in &made {
            let m = r.made_by.as_ref().expect("a trial run here names its run");
            assert_eq!(
                (&m.git_revision, &m.binary_revision, m.git_dirty),
                (&this_run.git_revision, &this_run.binary_revision, this_run.git_dirty)
            );
            assert!(!m.date_utc.is_empty());
        }
        // The source's first record as an older run made it, the second as one before provenance.
        let older = crate::record::MadeBy {
            git_revision: "older".into(),
            binary_revision: "older".into(),
            git_dirty: false,
            date_utc: "then".into(),
        };
        let rewritten: Vec<TrialRecord> =
            vec![TrialRecord { made_by: Some(older.clone()), ..made[0].clone() }, TrialRecord { made_by: None, ..made[1].clone() }];
        let text: String = rewritten.iter().map(|r| serde_json::to_string(r).unwrap() + "\n").collect();
        std::fs::write(dir.join("source").join("trials.jsonl"), text).unwrap();
        let wider = StudyConfig { conditions: vec![Condition::ProbVisualServoing, Condition::ProbMultiModal], ..source.clone() };
        let reusing = RunOptions { reuse: vec![dir.join("source")], ..options };
        let records = run_study(&wider, &dir.join("wider"), &reusing, &runner, "test").unwrap();
        for r in &records {
            match (r.plan.condition, r.plan.participant) {
                (Condition::ProbVisualServoing, 1) => assert_eq!(r.made_by.as_ref(), Some(&older), "{}", r.plan.id),
                (Condition::ProbVisualServoing, _) => assert_eq!(r.made_by, None, "{}", r.plan.id),
                _ => assert_eq!(r.made_by.as_ref().map(|m| &m.git_revision), Some(&this_run.git_revision), "{}", r.plan.id),
            }
        }
        let _ = std::fs::remove_dir_all(&dir);
    }

    /// With N sets, participant p's every trial names set ((p − 1) mod N) + 1; without, the trial
    /// settings' own set; a runner refuses a set it does not hold, naming the command.
    #[test]
    fn participants_cycle_through_the_fixture_sets() {
        let mut config = StudyConfig { participants: 7, trajectory_fixture_sets: 3, ..StudyConfig::default() };
        let sets: Vec<(usize, u32)> =
            config.plan().iter().map(|p| (p.participant, config.trial_config(p).settings.trajectory_fixture_set)).collect();
        assert!(sets.iter().all(|&(p, k)| k as usize == (p - 1) % 3 + 1), "{sets:?}");
        assert_eq!(
            sets.iter().filter(|(_, k)| *k == 1).count(),
            3 * 12,
            "participants 1, 4, 7 × 4 blocks (3 conditions and the floor) of 3 trials"
        );
        config.trajectory_fixture_sets = 0;
        config.trial.trajectory_fixture_set = 2;
        assert!(config.plan().iter().all(|p| config.trial_config(p).settings.trajectory_fixture_set == 2));
        let only_set_0 = vfbench_trial::fixture_sets::FixtureSets::single(vfbench_trial::Fixtures::default());
        let runner = trial_runner(&only_set_0);
        let plan = &config.plan()[0];
        let e = runner(&config.trial_config(plan), &Outputs::default()).err().map(|e| e.to_string()).unwrap_or_default();
        assert!(e.contains("train-fixture --set 2"), "{e}");
        config.trajectory_fixture_sets = vfbench_trial::fixture_sets::MAX_FIXTURE_SETS + 1;
        assert!(config.validate().is_err());
    }

    #[test]
    fn a_second_record_of_an_id_is_dropped_when_identical_and_refused_when_it_differs() {
        let dir = std::env::temp_dir().join(format!("vfbench-records-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("trials.jsonl");
        let mut r = TrialRecord::template();
        r.plan.id = "p01-no-fixture-r1".into();
        r.failure = None;
        if let Some(m) = r.metrics.as_mut() {
            m.effort_n_s = 45.0;
        }
        let line = serde_json::to_string(&r).unwrap();
        std::fs::write(&path, format!("{line}\n{line}\n")).unwrap();
        assert_eq!(read_records(&path).unwrap().len(), 1);
        if let Some(m) = r.metrics.as_mut() {
            m.effort_n_s = 999.0;
        }
        std::fs::write(&path, format!("{line}\n{}\n", serde_json::to_string(&r).unwrap())).unwrap();
        let e = read_records(&path).unwrap_err().to_string();
        let _ = std::fs::remove_dir_all(&dir);
        assert!(e.contains("trials.jsonl:2: a second record of p01-no-fixture-r1 differs"), "{e}");
        assert!(e.contains("metrics.effort_n_s (45.0 there, 999.0 here)"), "{e}");
    }

    #[test]
    fn williams_orders_are_latin_and_balanced_for_carry_over() {
        for k in 2..=MAX_CONDITIONS {
            let rows = williams_orders(k);
            assert_eq!(rows.len(), if k % 2 == 0 { k } else { 2 * k }, "k = {k}");
            let copies = rows.len() / k;
            for row in &rows {
                let mut sorted = row.clone();
                sorted.sort_unstable();
                assert_eq!(sorted, (0..k).collect::<Vec<_>>(), "k = {k}: {row:?} is not an order");
            }
            // Every condition equally often in every position.
            for position in 0..k {
                for c in 0..k {
                    assert_eq!(rows.iter().filter(|r| r[position] == c).count(), copies, "k = {k}: condition {c} at {position}");
                }
            }
            // Every condition immediately followed by every other equally often.
            for a in 0..k {
                for b in (0..k).filter(|&b| b != a) {
                    let n: usize = rows.iter().map(|r| r.windows(2).filter(|w| w[0] == a && w[1] == b).count()).sum();
                    assert_eq!(n, copies, "k = {k}: {a} → {b}");
                }
            }
        }
    }

    #[test]
    fn up_to_three_conditions_run_every_order_as_before() {
        // The committed studies (three counterbalanced conditions) were planned with every order.
        assert_eq!(block_orders(3), vec![vec![0, 1, 2], vec![0, 2, 1], vec![1, 0, 2], vec![1, 2, 0], vec![2, 0, 1], vec![2, 1, 0]]);
        assert_eq!(block_orders(1), vec![vec![0]]);
        assert_eq!(block_orders(4), williams_orders(4));
        assert_eq!(williams_orders(4)[0], vec![0, 1, 3, 2]);
    }
}
