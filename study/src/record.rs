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
    /// The plan entry (its fields flattened into the record).
    #[serde(flatten)]
    pub plan: PlannedTrial,
    /// None when the trial could not run to its end (`failure` says why).
    pub metrics: Option<Metrics>,
    /// An error or a panic that stopped the trial.
    pub failure: Option<String>,
    /// Wall-clock costs (µs; they vary between runs and machines, the metrics do not).
    pub costs: Option<StageCosts>,
    /// The trial's own wall time (s).
    pub wall_time_s: f64,
    /// The study folder this record was taken from instead of being run (`RunOptions::reuse`):
    /// the same trial configuration and seeds there. Absent for a trial run here.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub reused_from: Option<String>,
    /// The run that executed this trial (a reused record keeps its own); absent from records
    /// made before it was recorded, whose folder's study.json names only the folder's first run.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub made_by: Option<MadeBy>,
    /// A person played it (`vfbench play`), not the simulated operator; absent otherwise.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub person: Option<PersonTrial>,
}

/// Who played a trial at the console and what they answered after it (`vfbench play`).
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct PersonTrial {
    /// `person`: the operator was a person (the simulated operator's records have no such entry).
    pub operator: String,
    /// The person's id, as given when the session started.
    pub person_id: String,
    /// The NASA-TLX answered after this trial.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub tlx: Option<crate::questionnaire::Tlx>,
    /// The SUS answered after this trial's block (on the block's last trial).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub sus: Option<crate::questionnaire::Sus>,
}

/// The provenance of the run that executed a trial: the repository's revision and whether its
/// code differed from it, the revision the binary was built from, and the run's start (UTC).
#[derive(Debug, Clone, Default, PartialEq, Eq, PartialOrd, Ord, Serialize, Deserialize)]
pub struct MadeBy {
    /// The repository's revision.
    pub git_revision: String,
    /// Whether its code differed from it.
    pub git_dirty: bool,
    /// The binary's revision.
    pub binary_revision: String,
    /// The run's start (UTC).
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
    /// Whether the trial inserted.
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
            person: None,
        }
    }

    /// A record of a trial that ran to `metrics`, with nothing else known (no costs, no run
    /// named): what tests and readers of other formats build.
    pub fn of_metrics(plan: PlannedTrial, metrics: Metrics, wall_time_s: f64) -> TrialRecord {
        TrialRecord {
            plan,
            metrics: Some(metrics),
            failure: None,
            costs: None,
            wall_time_s,
            reused_from: None,
            made_by: None,
            person: None,
        }
    }

    pub(crate) fn failed(plan: PlannedTrial, failure: String, wall_time_s: f64) -> TrialRecord {
        TrialRecord {
            plan,
            metrics: None,
            failure: Some(failure),
            costs: None,
            wall_time_s,
            reused_from: None,
            made_by: None,
            person: None,
        }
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
            person: None,
        }
    }
}

/// The layout of trials.jsonl and study.json; a folder of another layout is refused, never
/// misread. 2: records hold `metrics` (or a `failure`), trial settings are `TrialSettings`, a
/// setting left out of study.json meant operator v2's value. 3 (operator v3 the default): the
/// same records, every setting written out. Both are read ([`StudyManifest::read`]); a format-2
/// manifest reads with the settings it left out set to what they meant then
/// ([`format_2_defaults`]), so an operator v2 folder is never taken for an operator v3 one.
pub const RECORD_FORMAT: u32 = 3;

/// The record formats this vfbench reads: [`RECORD_FORMAT`] and 2, whose records are laid out
/// alike and whose manifests [`StudyManifest::read`] completes.
pub const READABLE_FORMATS: [u32; 2] = [2, RECORD_FORMAT];

/// What a setting that a format-2 manifest left out meant when it was written: operator v2's
/// perception and motor law, the fixed start and the committed fixture pair. Each value is
/// serialised from its own type, so a renamed variant cannot drift from the reader. Paths are
/// (section, key) within `config`.
pub fn format_2_defaults() -> Result<Vec<(&'static str, &'static str, serde_json::Value)>> {
    use vfbench_trial::operator::{MotorModel, PerceptionMode};
    Ok(vec![
        ("trial", "operator_perception", serde_json::to_value(PerceptionMode::ErrorModel)?),
        ("trial", "operator_motor", serde_json::to_value(MotorModel::FittedFitts)?),
        ("trial", "start_spread_m", serde_json::to_value(0.0_f64)?),
        ("", "trajectory_fixture_sets", serde_json::to_value(0_u32)?),
    ])
}

/// What `study.json` holds: enough to reproduce the run and to refuse resuming a different one.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct StudyManifest {
    /// [`RECORD_FORMAT`] of the run.
    pub format: u32,
    /// The study's configuration.
    pub config: StudyConfig,
    /// The repository's revision at the start.
    pub git_revision: String,
    /// Whether its code differed from it.
    pub git_dirty: bool,
    /// The revision the binary that ran the study was built from (`provenance.rs`); absent
    /// from studies made before it was recorded.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub binary_revision: Option<String>,
    /// The start (UTC).
    pub started_utc: String,
    /// The command line.
    pub command: String,
    /// Every planned trial, in plan order.
    pub plan: Vec<PlannedTrial>,
    /// Set for a shard of a study (`shard.rs`): the folder holds only that shard's trials.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub shard: Option<crate::shard::Shard>,
}

impl StudyManifest {
    /// Reads `study.json`: the one reader of a manifest (resume, reuse, merge, replication,
    /// passes, the report command). A format-2 manifest is completed with
    /// [`format_2_defaults`] where it is silent; a format outside [`READABLE_FORMATS`] is refused
    /// by name. The returned manifest keeps the format it was written in.
    pub fn read(path: &Path) -> Result<StudyManifest> {
        let text = std::fs::read_to_string(path).with_context(|| format!("reading {}", path.display()))?;
        Self::parse(&text).with_context(|| format!("{}: not a study manifest this vfbench reads", path.display()))
    }

    /// [`StudyManifest::read`] of a manifest's text.
    pub fn parse(text: &str) -> Result<StudyManifest> {
        let mut value: serde_json::Value = serde_json::from_str(text).context("not JSON")?;
        let format = value.get("format").and_then(|f| f.as_u64());
        match format {
            Some(f) if f == u64::from(RECORD_FORMAT) => {}
            Some(2) => {
                let Some(config) = value.get_mut("config").and_then(|c| c.as_object_mut()) else {
                    bail!("a format-2 manifest without a config object");
                };
                for (section, key, meaning) in format_2_defaults()? {
                    let table = if section.is_empty() {
                        Some(&mut *config)
                    } else {
                        config.entry(section).or_insert_with(|| serde_json::Value::Object(Default::default())).as_object_mut()
                    };
                    let Some(table) = table else {
                        bail!("config.{section} is not an object");
                    };
                    table.entry(key).or_insert(meaning);
                }
            }
            other => bail!(
                "record format {} (this vfbench reads {} and writes {RECORD_FORMAT})",
                other.map(|f| f.to_string()).unwrap_or_else(|| "1 or unknown".into()),
                READABLE_FORMATS.map(|f| f.to_string()).join(" and ")
            ),
        }
        Ok(serde_json::from_value(value)?)
    }
}

/// A complete study folder: its manifest and every planned trial's record, in plan order (an
/// error naming the first planned trial without a record).
pub fn read_complete(folder: &Path) -> Result<(StudyManifest, Vec<TrialRecord>)> {
    let manifest = StudyManifest::read(&folder.join("study.json"))?;
    let done = read_records(&folder.join("trials.jsonl"))?;
    let records = manifest
        .plan
        .iter()
        .map(|p| {
            done.get(&p.id).cloned().with_context(|| format!("{}: the study is not complete (no record of {})", folder.display(), p.id))
        })
        .collect::<Result<Vec<_>>>()?;
    Ok((manifest, records))
}

/// Where a trial's forces are kept: `OUT/forces/ID.json`.
pub fn forces_path(out: &Path, id: &str) -> PathBuf {
    out.join("forces").join(format!("{id}.json"))
}

/// Writes a trial's forces whole ([`vfbench_trial::files::write_whole`]: a failed write, a full
/// disk, leaves no truncated file); every error names its path.
pub(crate) fn write_forces(path: &Path, forces: &[ForceSample]) -> Result<()> {
    if let Some(dir) = path.parent() {
        vfbench_trial::files::create_dir_all(dir)?;
    }
    Ok(vfbench_trial::files::write_whole(path, serde_json::to_string(forces)?)?)
}

/// The forces a figure trial kept, if they are there.
pub fn read_forces(out: &Path, id: &str) -> Result<Vec<ForceSample>> {
    let path = forces_path(out, id);
    let text = std::fs::read_to_string(&path).with_context(|| format!("reading {}", path.display()))?;
    serde_json::from_str(&text).with_context(|| format!("{}: not a force series", path.display()))
}

/// Writes `records` as the whole of a records file, one JSON line each
/// ([`vfbench_trial::files::write_whole`]: an interruption leaves the old file or the new one).
pub fn write_records<'a>(path: &Path, records: impl IntoIterator<Item = &'a TrialRecord>) -> Result<()> {
    let mut text = String::new();
    for r in records {
        text.push_str(&serde_json::to_string(r)?);
        text.push('\n');
    }
    Ok(vfbench_trial::files::write_whole(path, text)?)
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

/// The configuration of trial `id` of the study in `folder` (its study.json: the study's trial
/// settings with the participant's fixture set, the plan's seeds), so that one trial of a study
/// can be run again alone (`vfbench trial --from-study`) and give its record's metrics. An id
/// the plan lacks is an error naming the folder and a few ids it has.
pub fn trial_of_study(folder: &Path, id: &str) -> Result<vfbench_trial::TrialConfig> {
    let manifest = StudyManifest::read(&folder.join("study.json"))?;
    let Some(plan) = manifest.plan.iter().find(|p| p.id == id) else {
        let some: Vec<&str> = manifest.plan.iter().take(3).map(|p| p.id.as_str()).collect();
        bail!("{}: the study has no trial {id:?} (its {} trials include {})", folder.display(), manifest.plan.len(), some.join(", "));
    };
    Ok(manifest.config.trial_config(plan))
}

/// The per-trial CSV: one row per trial in plan order, every metric, columns from the record's
/// serde form (`table.rs`); the switch time is a column in studies with a switch of target, the
/// false-fixture impulse in studies whose records measured it, the source of reused records in
/// studies that reused some.
pub fn write_trials_csv(records: &[TrialRecord], path: &Path) -> Result<()> {
    let mut template = TrialRecord::template();
    let has = |f: fn(&vfbench_trial::metrics::Metrics) -> bool| records.iter().any(|r| r.metrics.as_ref().is_some_and(f));
    if let Some(m) = template.metrics.as_mut() {
        if has(|m| m.switched_at_s.is_some()) {
            m.switched_at_s = Some(0.0);
        }
        if has(|m| m.false_fixture_impulse_n_s.is_some()) {
            m.false_fixture_impulse_n_s = Some(0.0);
        }
        if has(|m| m.link.is_some()) {
            // The predictive display's columns only where a trial had one (they are written only then).
            let predictive_display = has(|m| m.link.as_ref().is_some_and(|l| l.predictive_display));
            let predictive_contact = has(|m| m.link.as_ref().is_some_and(|l| l.predictive_contact));
            m.link = Some(vfbench_trial::link::LinkMetrics { predictive_display, predictive_contact, ..Default::default() });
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
    /// The trial's id.
    pub id: &'a str,
    /// The participant.
    pub participant: usize,
    /// The condition's name.
    pub condition: &'static str,
    /// The trial's seed.
    pub seed: u64,
    /// The participant's seed.
    pub participant_seed: u64,
    /// Whether it inserted.
    pub success: bool,
    /// Why it ended.
    pub reason: &'a str,
}

impl<'a> TrialColumns<'a> {
    /// The columns of record `r`.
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

#[cfg(test)]
mod tests {
    use super::*;
    use vfbench_trial::operator::{MotorModel, PerceptionMode};

    /// A manifest as a format-2 binary wrote it before the operator settings existed: no
    /// perception, motor law, start spread or fixture sets anywhere.
    fn format_2_text(trial: serde_json::Value) -> String {
        serde_json::json!({
            "format": 2,
            "config": { "participants": 2, "trials_per_condition": 1, "conditions": ["no-fixture"], "seed": 7, "trial": trial },
            "git_revision": "abc", "git_dirty": false, "started_utc": "2026-12-01T00:00:00Z", "command": "vfbench study", "plan": []
        })
        .to_string()
    }

    #[test]
    fn a_format_2_manifest_reads_as_operator_v2_where_it_is_silent() {
        let m = StudyManifest::parse(&format_2_text(serde_json::json!({ "time_limit_s": 60.0 }))).unwrap();
        assert_eq!(m.format, 2, "the manifest keeps the format it was written in");
        assert_eq!(m.config.trial.operator_perception, PerceptionMode::ErrorModel);
        assert_eq!(m.config.trial.operator_motor, MotorModel::FittedFitts);
        assert_eq!(m.config.trial.start_spread_m, 0.0);
        assert_eq!(m.config.trajectory_fixture_sets, 0);
        // What it did say is kept, and it is not the default study.
        assert_eq!(m.config.trial.time_limit_s, 60.0);
        assert_ne!(m.config.trial, vfbench_trial::TrialSettings::default());
        // Without any trial section at all, too.
        let bare = format_2_text(serde_json::Value::Null).replace(",\"trial\":null", "");
        assert!(!bare.contains("\"trial\""), "{bare}");
        let m = StudyManifest::parse(&bare).unwrap();
        assert_eq!(m.config.trial.operator_perception, PerceptionMode::ErrorModel);
    }

    #[test]
    fn a_format_2_manifest_keeps_the_settings_it_wrote_out() {
        let text = format_2_text(serde_json::json!({
            "operator_perception": "console-views", "operator_motor": "literature", "start_spread_m": 0.05
        }))
        .replace("\"seed\":7", "\"seed\":7,\"trajectory_fixture_sets\":5");
        let m = StudyManifest::parse(&text).unwrap();
        assert_eq!(m.config.trial.operator_perception, PerceptionMode::ConsoleViews);
        assert_eq!(m.config.trial.operator_motor, MotorModel::Literature);
        assert_eq!(m.config.trial.start_spread_m, 0.05);
        assert_eq!(m.config.trajectory_fixture_sets, 5);
    }

    #[test]
    fn a_format_3_manifest_reads_the_current_defaults_and_round_trips() {
        let text = format_2_text(serde_json::json!({})).replace("\"format\":2", "\"format\":3");
        let m = StudyManifest::parse(&text).unwrap();
        assert_eq!(m.config.trial, vfbench_trial::TrialSettings::default());
        assert_eq!(m.config.trial.operator_perception, PerceptionMode::ConsoleViews);
        assert_eq!(m.config.trajectory_fixture_sets, crate::plan::DEFAULT_FIXTURE_SETS);
        // Written out by this binary, every setting is there: a later default cannot change it.
        let written = serde_json::to_value(&m).unwrap();
        assert_eq!(written["config"]["trajectory_fixture_sets"], 5);
        assert_eq!(written["config"]["trial"]["operator_perception"], "console-views");
        let again = StudyManifest::parse(&written.to_string()).unwrap();
        assert_eq!(again.config, m.config);
    }

    #[test]
    fn trials_csv_has_the_predictive_display_column_where_a_trial_had_one() {
        let dir = std::env::temp_dir().join(format!("vfbench-record-csv-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let record = |predictive_display: bool, predictive_contact: bool| {
            let mut r = TrialRecord::template();
            if let Some(m) = r.metrics.as_mut() {
                m.link = Some(vfbench_trial::link::LinkMetrics { predictive_display, predictive_contact, ..Default::default() });
            }
            r
        };
        let path = dir.join("trials.csv");
        write_trials_csv(&[record(false, false), record(true, false)], &path).unwrap();
        let text = std::fs::read_to_string(&path).unwrap();
        assert!(text.lines().next().unwrap().contains("link_predictive_display"), "{text}");
        assert!(!text.contains("link_predictive_contact"), "{text}");
        write_trials_csv(&[record(true, false), record(true, true)], &path).unwrap();
        let text = std::fs::read_to_string(&path).unwrap();
        assert!(text.lines().next().unwrap().contains("link_predictive_contact"), "{text}");
        write_trials_csv(&[record(false, false)], &path).unwrap();
        let text = std::fs::read_to_string(&path).unwrap();
        assert!(!text.contains("link_predictive_display"), "{text}");
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn other_formats_are_refused_by_name() {
        for (format, shown) in [("1", "record format 1"), ("4", "record format 4"), ("\"x\"", "record format 1 or unknown")] {
            let text = format_2_text(serde_json::json!({})).replace("\"format\":2", &format!("\"format\":{format}"));
            let err = format!("{:#}", StudyManifest::parse(&text).unwrap_err());
            assert!(err.contains(shown) && err.contains("reads 2 and 3"), "{err}");
        }
        let err = format!("{:#}", StudyManifest::parse("{").unwrap_err());
        assert!(err.contains("not JSON"), "{err}");
    }
}
