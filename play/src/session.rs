//! One person's session: the default study's trials of one participant in its counterbalanced
//! order, a practice trial first, the TLX after each trial and the SUS after each block (the
//! paper's Section VI-C), every record written into a study folder as it is made. The practice
//! is repeated until the person ends it, as the paper's participants practised "until they are
//! confident".
//!
//! The folder is a study folder like `vfbench study`'s: `study.json` (the study's
//! configuration, this participant's plan, the command and the provenance), `trials.jsonl` (one
//! record per planned trial, with `person`: the operator, the person's id and the answers), its
//! lock, and `practice.jsonl` (the practice trials, outside the plan). A session opened again on
//! the same folder resumes at the first step not done: a trial without a record, a record without
//! its TLX, a block without its SUS.

use std::path::{Path, PathBuf};

use anyhow::{bail, Context, Result};
use vfbench_study::questionnaire::{Sus, Tlx};
use vfbench_study::study::{
    read_records, write_records, MadeBy, PersonTrial, PlannedTrial, StudyConfig, StudyLock, StudyManifest, TrialRecord, RECORD_FORMAT,
};
use vfbench_trial::{Condition, TrialConfig, TrialResult};

/// What a session plays and where it writes.
#[derive(Debug, Clone)]
pub struct SessionConfig {
    /// The person's id (letters, digits, `-` and `_`; it names nothing on disk).
    pub person_id: String,
    /// Whose trials of the study the person plays (1-based: the counterbalanced order and seeds
    /// of that simulated participant).
    pub participant: usize,
    /// The study (the default study unless a configuration is given).
    pub study: StudyConfig,
    /// The practice trial's condition, None for no practice (the paper's participants practised
    /// with the visual-servoing fixture alone).
    pub practice: Option<Condition>,
    /// The study folder.
    pub out: PathBuf,
    /// The command line, for the manifest.
    pub command: String,
}

/// Where a session stands.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Step {
    /// The practice trial is next.
    Practice,
    /// Planned trial `i` (of the participant's plan) is next.
    Trial(usize),
    /// The TLX for planned trial `i` is next.
    Tlx(usize),
    /// The SUS for the block that ends with planned trial `i` is next.
    Sus(usize),
    /// Every step is done.
    Done,
}

/// A session: its plan, its records so far, the folder's lock.
pub struct Session {
    config: SessionConfig,
    plan: Vec<PlannedTrial>,
    records: Vec<Option<TrialRecord>>,
    practised: bool,
    /// Practice trials played so far (in practice.jsonl).
    practices: usize,
    made_by: MadeBy,
    _lock: StudyLock,
}

impl Session {
    /// Opens the session's folder: a new one gets its manifest; one that holds this very session
    /// is resumed; any other is refused.
    pub fn open(config: SessionConfig) -> Result<Session> {
        check_person_id(&config.person_id)?;
        config.study.validate().context("bad study configuration")?;
        let plan: Vec<PlannedTrial> = config.study.plan().into_iter().filter(|p| p.participant == config.participant).collect();
        if plan.is_empty() {
            bail!("participant {} has no trials in this study (it has {} participants)", config.participant, config.study.participants);
        }
        vfbench_trial::files::create_dir_all(&config.out)?;
        let lock = StudyLock::acquire(&config.out)?;
        let manifest_path = config.out.join("study.json");
        if manifest_path.exists() {
            let old = StudyManifest::read(&manifest_path)?;
            if old.config != config.study || old.plan != plan {
                bail!("{} holds another study or participant; choose another --out", config.out.display());
            }
        } else {
            write_manifest(&config, &plan)?;
        }
        let mut read = read_records(&config.out.join("trials.jsonl"))?;
        let records: Vec<Option<TrialRecord>> = plan.iter().map(|p| read.remove(&p.id)).collect();
        if let Some(other) = records.iter().flatten().find(|r| r.person.as_ref().is_none_or(|p| p.person_id != config.person_id)) {
            bail!("{}: {} was played by someone else; choose another --out", config.out.display(), other.plan.id);
        }
        let practice_lines = std::fs::read_to_string(config.out.join("practice.jsonl")).unwrap_or_default();
        let practices = practice_lines.lines().filter(|l| !l.trim().is_empty()).count();
        let practised = config.practice.is_none() || records.iter().any(Option::is_some);
        Ok(Session { config, plan, records, practised, practices, made_by: MadeBy::this_run(), _lock: lock })
    }

    /// The step the session is at.
    pub fn step(&self) -> Step {
        if !self.practised {
            return Step::Practice;
        }
        for (i, r) in self.records.iter().enumerate() {
            let Some(r) = r else { return Step::Trial(i) };
            let person = r.person.as_ref();
            if person.is_none_or(|p| p.tlx.is_none()) {
                return Step::Tlx(i);
            }
            if self.ends_block(i) && person.is_none_or(|p| p.sus.is_none()) {
                return Step::Sus(i);
            }
        }
        Step::Done
    }

    /// Whether planned trial `i` is its block's last.
    fn ends_block(&self, i: usize) -> bool {
        self.plan.get(i + 1).is_none_or(|next| next.block != self.plan[i].block)
    }

    /// The participant's plan.
    pub fn plan(&self) -> &[PlannedTrial] {
        &self.plan
    }

    /// The trial the step plays, None at a questionnaire or the end. The k-th practice trial
    /// (from 0) is the first planned trial's configuration with the practice condition and seed
    /// `u64::MAX − p − 1000·k` for participant p, seeds the study's plan does not draw in
    /// practice (its seeds come from the study seed's stream).
    pub fn trial_at(&self, step: Step) -> Option<TrialConfig> {
        match step {
            Step::Practice => {
                let condition = self.config.practice?;
                let mut c = self.config.study.trial_config(&self.plan[0]);
                c.condition = condition;
                c.seed = u64::MAX - self.config.participant as u64 - 1000 * self.practices as u64;
                Some(c)
            }
            Step::Trial(i) => self.plan.get(i).map(|p| self.config.study.trial_config(p)),
            Step::Tlx(_) | Step::Sus(_) | Step::Done => None,
        }
    }

    /// Keeps the result of the trial played at `step` (the record written at once).
    pub fn finish_trial(&mut self, step: Step, result: TrialResult) -> Result<()> {
        let person = PersonTrial { operator: "person".into(), person_id: self.config.person_id.clone(), tlx: None, sus: None };
        match step {
            Step::Practice => {
                let plan = PlannedTrial { id: format!("practice-{}", self.config.participant), ..self.plan[0].clone() };
                let record = self.record(plan, result, person);
                let path = self.config.out.join("practice.jsonl");
                if !path.exists() {
                    vfbench_trial::files::write_whole(&path, "")?;
                }
                let mut file = vfbench_trial::files::WholeLines::open(&path)?;
                file.append(&serde_json::to_string(&record)?)?;
                self.practices += 1;
            }
            Step::Trial(i) if self.records.get(i).is_some_and(Option::is_none) => {
                self.records[i] = Some(self.record(self.plan[i].clone(), result, person));
                self.write()?;
            }
            other => bail!("no trial is played at {other:?}"),
        }
        Ok(())
    }

    /// Ends the practice (the paper's participants practised until they were confident): the
    /// study's trials come next. Refused when the session is not at its practice.
    pub fn end_practice(&mut self) -> Result<()> {
        if self.step() != Step::Practice {
            bail!("the practice is over");
        }
        self.practised = true;
        Ok(())
    }

    /// Practice trials played so far.
    pub fn practices(&self) -> usize {
        self.practices
    }

    /// Keeps the TLX answered at the step (refused at another step).
    pub fn answer_tlx(&mut self, tlx: Tlx) -> Result<()> {
        let Step::Tlx(i) = self.step() else { bail!("no TLX is asked now") };
        if let Some(p) = self.records[i].as_mut().and_then(|r| r.person.as_mut()) {
            p.tlx = Some(tlx);
        }
        self.write()
    }

    /// Keeps the SUS answered at the step (refused at another step).
    pub fn answer_sus(&mut self, sus: Sus) -> Result<()> {
        let Step::Sus(i) = self.step() else { bail!("no SUS is asked now") };
        if let Some(p) = self.records[i].as_mut().and_then(|r| r.person.as_mut()) {
            p.sus = Some(sus);
        }
        self.write()
    }

    /// The records so far, in plan order.
    pub fn records(&self) -> impl Iterator<Item = &TrialRecord> {
        self.records.iter().flatten()
    }

    fn record(&self, plan: PlannedTrial, result: TrialResult, person: PersonTrial) -> TrialRecord {
        TrialRecord {
            costs: Some(result.costs),
            made_by: Some(self.made_by.clone()),
            person: Some(person),
            ..TrialRecord::of_metrics(plan, result.metrics, result.wall_time_s)
        }
    }

    fn write(&self) -> Result<()> {
        write_records(&self.config.out.join("trials.jsonl"), self.records())
    }

    /// The study folder.
    pub fn out(&self) -> &Path {
        &self.config.out
    }
}

fn write_manifest(config: &SessionConfig, plan: &[PlannedTrial]) -> Result<()> {
    let prov = vfbench_study::provenance::Provenance::collect();
    let manifest = StudyManifest {
        format: RECORD_FORMAT,
        config: config.study.clone(),
        git_revision: prov.git_revision,
        git_dirty: prov.git_dirty,
        binary_revision: Some(prov.binary_revision.to_string()),
        started_utc: prov.date_utc,
        command: config.command.clone(),
        plan: plan.to_vec(),
        shard: None,
    };
    Ok(vfbench_trial::files::write_whole(&config.out.join("study.json"), serde_json::to_string_pretty(&manifest)?)?)
}

/// A person's id: 1–40 letters, digits, `-` or `_`.
pub fn check_person_id(id: &str) -> Result<()> {
    if id.is_empty() || id.len() > 40 || !id.chars().all(|c| c.is_ascii_alphanumeric() || c == '-' || c == '_') {
        bail!("person id {id:?}: 1 to 40 letters, digits, - or _");
    }
    Ok(())
}
