//! What a study keeps of its trials: one record per trial (its plan entry, metrics or failure,
//! costs), the manifest `study.json`, the forces a figure needs, and the CSV of the records.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use anyhow::{bail, Context, Result};
use serde::{Deserialize, Serialize};

use vfbench_trial::condition::Condition;
use vfbench_trial::episode::TrialResult;
use vfbench_trial::metrics::{ForceSample, Metrics, StageCosts};

use crate::plan::{PlannedTrial, StudyConfig};

/// One finished trial: the plan entry and its metrics, or why it has none.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TrialRecord {
    #[serde(flatten)]
    pub plan: PlannedTrial,
    /// None when the trial could not run to its end (`failure` says why).
    pub metrics: Option<Metrics>,
    /// An error or a panic that stopped the trial.
    pub failure: Option<String>,
    /// Wall-clock costs (µs; they vary between runs and machines, the metrics do not).
    pub costs: Option<StageCosts>,
    pub wall_time_s: f64,
    /// The study folder this record was taken from instead of being run (`RunOptions::reuse`):
    /// the same trial configuration and seeds there. Absent for a trial run here.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub reused_from: Option<String>,
    /// The run that executed this trial (a reused record keeps its own); absent from records
    /// made before it was recorded, whose folder's study.json names only the folder's first run.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub made_by: Option<MadeBy>,
}

/// The provenance of the run that executed a trial: the repository's revision and whether its
/// code differed from it, the revision the binary was built from, and the run's start (UTC).
#[derive(Debug, Clone, Default, PartialEq, Eq, PartialOrd, Ord, Serialize, Deserialize)]
pub struct MadeBy {
    pub git_revision: String,
    pub git_dirty: bool,
    pub binary_revision: String,
    pub date_utc: String,
}

impl MadeBy {
    /// This process's run (git is asked once; call it once per run, not per trial).
    pub fn this_run() -> MadeBy {
        let p = crate::provenance::Provenance::collect();
        MadeBy {
            git_revision: p.git_revision,
            git_dirty: p.git_dirty,
            binary_revision: p.binary_revision.to_string(),
            date_utc: p.date_utc,
        }
    }

    /// Whether the trial ran from committed code: a clean tree and a binary built from the
    /// revision it ran at.
    pub fn is_clean(&self) -> bool {
        !self.git_dirty && self.binary_revision == self.git_revision
    }
}

impl TrialRecord {
    pub fn success(&self) -> bool {
        self.metrics.as_ref().is_some_and(|m| m.success)
    }

    /// Why the trial ended: its end reason, or its failure.
    pub fn reason(&self) -> &str {
        match (&self.metrics, &self.failure) {
            (Some(m), _) => &m.reason,
            (None, Some(f)) => f,
            (None, None) => "unknown",
        }
    }

    /// A metric of a trial that ran (None for a failed one).
    pub fn metric<T>(&self, f: impl Fn(&Metrics) -> T) -> Option<T> {
        self.metrics.as_ref().map(f)
    }

    pub(crate) fn from_result(plan: PlannedTrial, r: TrialResult) -> TrialRecord {
        TrialRecord {
            plan,
            metrics: Some(r.metrics),
            failure: None,
            costs: Some(r.costs),
            wall_time_s: r.wall_time_s,
            reused_from: None,
            made_by: None,
        }
    }

    /// A record of a trial that ran to `metrics`, with nothing else known (no costs, no run
    /// named): what tests and readers of other formats build.
    pub fn of_metrics(plan: PlannedTrial, metrics: Metrics, wall_time_s: f64) -> TrialRecord {
        TrialRecord { plan, metrics: Some(metrics), failure: None, costs: None, wall_time_s, reused_from: None, made_by: None }
    }

    pub(crate) fn failed(plan: PlannedTrial, failure: String, wall_time_s: f64) -> TrialRecord {
        TrialRecord { plan, metrics: None, failure: Some(failure), costs: None, wall_time_s, reused_from: None, made_by: None }
    }

    /// A record with every field present: the columns of trials.csv.
    pub fn template() -> TrialRecord {
        TrialRecord {
            plan: PlannedTrial {
                id: String::new(),
                participant: 0,
                condition: Condition::NoFixture,
                block: 0,
                run: 0,
                participant_seed: 0,
                seed: 0,
            },
            metrics: Some(Metrics::default()),
            failure: Some(String::new()),
            costs: Some(StageCosts::default()),
            wall_time_s: 0.0,
            reused_from: None,
            made_by: None,
        }
    }
}

/// The layout of trials.jsonl and study.json; a folder of another layout is refused, never
/// misread. 2: records hold `metrics` (or a `failure`), trial settings are `TrialSettings`.
pub const RECORD_FORMAT: u32 = 2;

/// What `study.json` holds: enough to reproduce the run and to refuse resuming a different one.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct StudyManifest {
    /// [`RECORD_FORMAT`] of the run.
    pub format: u32,
    pub config: StudyConfig,
    pub git_revision: String,
    pub git_dirty: bool,
    /// The revision the binary that ran the study was built from (`provenance.rs`); absent
    /// from studies made before it was recorded.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub binary_revision: Option<String>,
    pub started_utc: String,
    pub command: String,
    pub plan: Vec<PlannedTrial>,
    /// Set for a shard of a study (`shard.rs`): the folder holds only that shard's trials.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub shard: Option<crate::shard::Shard>,
}

/// Where a trial's forces are kept: `OUT/forces/ID.json`.
pub fn forces_path(out: &Path, id: &str) -> PathBuf {
    out.join("forces").join(format!("{id}.json"))
}

/// Writes a trial's forces through a temporary file renamed over the final one, so a failed
/// write (a full disk) leaves no truncated file; every error names its path.
pub(crate) fn write_forces(path: &Path, forces: &[ForceSample]) -> Result<()> {
    if let Some(dir) = path.parent() {
        std::fs::create_dir_all(dir).with_context(|| format!("creating {}", dir.display()))?;
    }
    let tmp = path.with_extension("json.tmp");
    std::fs::write(&tmp, serde_json::to_string(forces)?).with_context(|| format!("writing {}", tmp.display()))?;
    std::fs::rename(&tmp, path).with_context(|| format!("renaming {} to {}", tmp.display(), path.display()))
}

/// The forces a figure trial kept, if they are there.
pub fn read_forces(out: &Path, id: &str) -> Result<Vec<ForceSample>> {
    let path = forces_path(out, id);
    let text = std::fs::read_to_string(&path).with_context(|| format!("reading {}", path.display()))?;
    serde_json::from_str(&text).with_context(|| format!("{}: not a force series", path.display()))
}

/// Reads the finished trials of `trials.jsonl` (a torn last line from an interruption is
/// skipped and its trial run again). Records are keyed by id: a second record of an id that is
/// identical to the first is dropped with a note; one that differs is an error naming the id,
/// the first differing field and both values (resume and merge read through here).
pub fn read_records(path: &Path) -> Result<BTreeMap<String, TrialRecord>> {
    let mut done = BTreeMap::new();
    let text = match std::fs::read_to_string(path) {
        Ok(t) => t,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(done),
        Err(e) => return Err(e).with_context(|| format!("reading {}", path.display())),
    };
    for (i, line) in text.lines().enumerate() {
        match serde_json::from_str::<TrialRecord>(line) {
            Ok(r) if r.metrics.is_none() && r.failure.is_none() => {
                log::warn!("{}:{}: a record with neither metrics nor a failure skipped, its trial runs again", path.display(), i + 1)
            }
            Ok(r) => match done.get(&r.plan.id) {
                None => {
                    done.insert(r.plan.id.clone(), r);
                }
                Some(first) => {
                    let (a, b) = (serde_json::to_value(first)?, serde_json::to_value(&r)?);
                    match first_difference(&a, &b, "") {
                        None => log::info!("{}:{}: a second, identical record of {} dropped", path.display(), i + 1, r.plan.id),
                        Some((field, was, now)) => bail!(
                            "{}:{}: a second record of {} differs from the first in {field} ({was} there, {now} here): which one \
                             is the trial's is unknown; delete the wrong line",
                            path.display(),
                            i + 1,
                            r.plan.id
                        ),
                    }
                }
            },
            Err(e) => log::warn!("{}:{}: unreadable record skipped, its trial runs again ({e})", path.display(), i + 1),
        }
    }
    Ok(done)
}

/// The first field (a dotted path) where two records' JSON differ, with both values.
pub(crate) fn first_difference(
    a: &serde_json::Value,
    b: &serde_json::Value,
    at: &str,
) -> Option<(String, serde_json::Value, serde_json::Value)> {
    use serde_json::Value;
    let join = |key: &str| if at.is_empty() { key.to_string() } else { format!("{at}.{key}") };
    match (a, b) {
        (Value::Object(x), Value::Object(y)) => {
            for (key, va) in x {
                let vb = y.get(key).unwrap_or(&Value::Null);
                if let Some(d) = first_difference(va, vb, &join(key)) {
                    return Some(d);
                }
            }
            y.iter().find(|(key, _)| !x.contains_key(*key)).map(|(key, vb)| (join(key), Value::Null, vb.clone()))
        }
        _ if a == b => None,
        _ => Some((if at.is_empty() { "the record".into() } else { at.to_string() }, a.clone(), b.clone())),
    }
}

/// The per-trial CSV: one row per trial in plan order, every metric, columns from the record's
/// serde form (`table.rs`); the switch time is a column in studies with a switch of target, the
/// source of reused records in studies that reused some.
pub fn write_trials_csv(records: &[TrialRecord], path: &Path) -> Result<()> {
    let mut template = TrialRecord::template();
    if records.iter().any(|r| r.metrics.as_ref().is_some_and(|m| m.switched_at_s.is_some())) {
        if let Some(m) = template.metrics.as_mut() {
            m.switched_at_s = Some(0.0);
        }
    }
    if records.iter().any(|r| r.reused_from.is_some()) {
        template.reused_from = Some(String::new());
    }
    if records.iter().any(|r| r.made_by.is_some()) {
        template.made_by = Some(MadeBy::default());
    }
    vfbench_trial::table::write_csv(path, &template, records, &["metrics"])
}

/// The columns every per-trial CSV starts its trial with: the plan and the outcome (flattened
/// into a row with `#[serde(flatten)]`, `table.rs` names the columns).
#[derive(Serialize)]
pub struct TrialColumns<'a> {
    pub id: &'a str,
    pub participant: usize,
    pub condition: &'static str,
    pub seed: u64,
    pub participant_seed: u64,
    pub success: bool,
    pub reason: &'a str,
}

impl<'a> TrialColumns<'a> {
    pub fn of(r: &'a TrialRecord) -> TrialColumns<'a> {
        TrialColumns {
            id: &r.plan.id,
            participant: r.plan.participant,
            condition: r.plan.condition.name(),
            seed: r.plan.seed,
            participant_seed: r.plan.participant_seed,
            success: r.success(),
            reason: r.reason(),
        }
    }
}
