//! The flexibility experiment (VI-C, Table I's "Flexibility" column): the operator sets out for
//! the programmed connector F and changes their mind near the board, when they have arrived
//! above F and begun to align, for another connector. The paper's users switched targets near
//! the board online, "which is not possible in [3]": ref. [3]'s vision is programmed for F.
//!
//! Design: every simulated participant makes one switch per new target (default A, B and D:
//! 48 mm across the board with F's orientation, 58 mm diagonally and 60 mm along the row, both
//! turned by 180°) under every condition; success is insertion into the new target within the
//! trial's 90 s, and the time after the switch runs from the switch to insertion. Each target's
//! trials are one study (`study.rs`: resumable, shardable, same seeds for the same participant
//! across targets) in `OUT/VARIANT/to_X/`.
//!
//! Two variants of the settings: the study's (gating length 1 cm, the hand feels the coupling
//! force) and the paper's read literally (l = 6 cm, (2) with w_ee,remote including the fixture),
//! so that a reader sees what the two deviations buy. Without a fixture the two are the same
//! trial (no fixture wrench: nothing to gate, nothing different to feed back), so the literal
//! variant runs the three fixtures only.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use serde::Serialize;

use vfbench_report::report::{fmt, fmt_ci_mc};
use vfbench_report::stats::{cluster_interval_with_mc_error, mean, median};
use vfbench_study::study::{StudyConfig, TrialColumns, TrialRecord, TABLE_I};
use vfbench_trial::condition::Condition;
use vfbench_trial::config::{CouplingFeedback, SwitchTrigger};
use vfbench_trial::metrics::Metrics;
use vfbench_trial::table::Decimals3;

/// The paper's gating length l_x = l_y of (8) (m), VI-C.
pub const PAPER_GATING_LENGTH_M: f64 = 0.06;

/// Which settings the trials run with.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, serde::Deserialize, clap::ValueEnum)]
#[serde(rename_all = "kebab-case")]
pub enum Variant {
    /// The study's settings (gating 1 cm, coupling feedback).
    Study,
    /// The paper read literally (gating 6 cm, feedback (2) with the fixture inside).
    Literal,
}

impl Variant {
    /// The variant's name in folders and tables.
    pub fn name(self) -> &'static str {
        match self {
            Variant::Study => "study",
            Variant::Literal => "literal",
        }
    }
}

/// The experiment's design (as flexibility.json writes it; `vfbench verify` reads it back).
#[derive(Debug, Clone, PartialEq, Serialize, serde::Deserialize)]
pub struct Design {
    /// Participants (each switches to every target).
    pub participants: usize,
    /// The connector the operator sets out for (ref. [3]'s programmed target).
    pub from: char,
    /// The connectors they switch to, one trial per target, participant and condition.
    pub to: Vec<char>,
    /// The study seed.
    pub seed: u64,
    /// The counterbalanced fixture conditions (default: the three of Table I; no fixture is the
    /// study variant's floor).
    pub conditions: Vec<Condition>,
    /// The variants run.
    pub variants: Vec<Variant>,
    /// The targets of the literal variant, if fewer than `to` (its trials are the costliest:
    /// most time out at 90 s).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub literal_to: Option<Vec<char>>,
    /// The study every variant starts from: its trial settings (the operator, the fixture sets)
    /// apply; its design (participants, conditions, seed, floor) is replaced by the
    /// experiment's. Default: the default study.
    #[serde(default, skip_serializing_if = "is_default_study")]
    pub base: StudyConfig,
}

fn is_default_study(c: &StudyConfig) -> bool {
    *c == StudyConfig::default()
}

impl Default for Design {
    fn default() -> Self {
        Design {
            participants: 15,
            from: 'F',
            to: vec!['A', 'B', 'D'],
            seed: 1,
            conditions: TABLE_I.to_vec(),
            variants: vec![Variant::Study, Variant::Literal],
            literal_to: None,
            base: StudyConfig::default(),
        }
    }
}

impl Design {
    /// The study of one variant and one new target.
    pub fn study(&self, variant: Variant, to: char) -> StudyConfig {
        let mut c = StudyConfig {
            participants: self.participants,
            trials_per_condition: 1,
            conditions: self.conditions.clone(),
            seed: self.seed,
            floor: match variant {
                Variant::Study => vec![Condition::NoFixture],
                Variant::Literal => Vec::new(),
            },
            ..self.base.clone()
        };
        c.trial.target = self.from;
        c.trial.switch_to = Some((0.0, to));
        c.trial.switch_trigger = SwitchTrigger::Arrival;
        if variant == Variant::Literal {
            c.trial.gating_length_xy_m = PAPER_GATING_LENGTH_M;
            c.trial.feedback = CouplingFeedback::RemoteWrench;
        }
        c
    }

    /// The targets a variant runs.
    pub fn targets(&self, variant: Variant) -> &[char] {
        match (variant, &self.literal_to) {
            (Variant::Literal, Some(to)) => to,
            _ => &self.to,
        }
    }

    /// The study folder of `variant` and target `to`.
    pub fn folder(out: &Path, variant: Variant, to: char) -> PathBuf {
        out.join(variant.name()).join(format!("to_{to}"))
    }

    /// A clear error for a design no experiment can run.
    pub fn validate(&self) -> anyhow::Result<()> {
        if self.to.is_empty() || self.variants.is_empty() {
            anyhow::bail!("the flexibility experiment needs at least one target to switch to and one variant");
        }
        for (i, &t) in self.to.iter().enumerate() {
            if t == self.from {
                anyhow::bail!("switching from {} to {t} is no switch", self.from);
            }
            if self.to[..i].contains(&t) {
                anyhow::bail!("target {t} is listed twice");
            }
        }
        if let Some(literal) = &self.literal_to {
            if literal.is_empty() || literal.iter().any(|t| !self.to.contains(t)) {
                anyhow::bail!("the literal variant's targets {literal:?} must be some of the targets {:?}", self.to);
            }
        }
        for v in &self.variants {
            for &t in self.targets(*v) {
                self.study(*v, t).validate()?;
            }
        }
        Ok(())
    }
}

/// One condition of one variant, over every switch.
#[derive(Debug, Clone, Serialize)]
pub struct Row {
    /// The variant.
    pub variant: Variant,
    /// The condition.
    pub condition: Condition,
    /// Trials.
    pub trials: usize,
    /// Inserted into the new target.
    pub inserted: usize,
    /// Inserted fraction and its 95 % bootstrap interval over participants.
    pub success_rate: f64,
    /// The success rate's 95 % participant-bootstrap interval.
    pub success_ci: (f64, f64),
    /// The Monte-Carlo error of that interval's bounds (their SD over other resampling seeds).
    pub success_ci_mc_error: f64,
    /// From the switch to insertion (s), over the inserted trials: mean with its interval,
    /// median.
    pub time_after_switch_mean_s: f64,
    /// … the time's interval (s).
    pub time_after_switch_ci_s: (f64, f64),
    /// The Monte-Carlo error of the time's interval bounds (s).
    pub time_after_switch_ci_mc_error_s: f64,
    /// The median time after the switch (s).
    pub time_after_switch_median_s: f64,
    /// Jams per trial.
    pub jams_per_trial: f64,
    /// Inserted per new target, in the design's order.
    pub inserted_by_target: Vec<(char, usize, usize)>,
    /// How the others ended (reason → count, sorted by reason).
    pub failures: Vec<(String, usize)>,
}

impl Row {
    /// The table cell of `inserted_by_target`: "A 11/15, B 0/15, …".
    pub fn by_target_cell(&self) -> String {
        self.inserted_by_target.iter().map(|(t, k, n)| format!("{t} {k}/{n}")).collect::<Vec<_>>().join(", ")
    }

    /// The table cell of `failures`: "timeout × 28, …", or "–".
    pub fn failures_cell(&self) -> String {
        if self.failures.is_empty() {
            return "–".into();
        }
        self.failures.iter().map(|(why, n)| format!("{why} × {n}")).collect::<Vec<_>>().join(", ")
    }
}

fn success_rate(trials: &[&Metrics]) -> f64 {
    mean(&trials.iter().map(|m| if m.success { 1.0 } else { 0.0 }).collect::<Vec<f64>>())
}

fn time_after_switch(trials: &[&Metrics]) -> Vec<f64> {
    trials.iter().filter_map(|m| m.time_after_switch_s()).collect()
}

/// Resamples per interval and their seed.
pub const RESAMPLES: usize = 2000;
/// The bootstrap's seed.
pub const BOOTSTRAP_SEED: u64 = 1;
/// Other resampling seeds over which each interval's Monte-Carlo error is taken.
pub const MC_REPEATS: usize = crate::sensitivity::MC_REPEATS;

/// The rows of one variant from its targets' records.
pub fn analyse(variant: Variant, participants: usize, by_target: &[(char, Vec<TrialRecord>)]) -> Vec<Row> {
    let mut conditions: Vec<Condition> = Vec::new();
    for (_, records) in by_target {
        for r in records {
            if !conditions.contains(&r.plan.condition) {
                conditions.push(r.plan.condition);
            }
        }
    }
    conditions.sort_by_key(|c| Condition::ALL.iter().position(|x| x == c));
    conditions
        .into_iter()
        .map(|condition| {
            let mut clusters: Vec<Vec<Metrics>> = vec![Vec::new(); participants];
            let mut trials = 0;
            let mut inserted_by_target = Vec::new();
            let mut failures = std::collections::BTreeMap::<String, usize>::new();
            for (to, records) in by_target {
                let of_condition: Vec<&TrialRecord> = records.iter().filter(|r| r.plan.condition == condition).collect();
                trials += of_condition.len();
                inserted_by_target.push((*to, of_condition.iter().filter(|r| r.success()).count(), of_condition.len()));
                for r in of_condition {
                    if !r.success() {
                        *failures.entry(r.reason().to_string()).or_default() += 1;
                    }
                    if let (Some(m), Some(c)) = (&r.metrics, clusters.get_mut(r.plan.participant.wrapping_sub(1))) {
                        c.push(m.clone());
                    }
                }
            }
            let all: Vec<&Metrics> = clusters.iter().flatten().collect();
            let times = time_after_switch(&all);
            let (success_low, success_high, success_mc) =
                cluster_interval_with_mc_error(&clusters, success_rate, RESAMPLES, BOOTSTRAP_SEED, MC_REPEATS);
            let time_of = |pick: &[&Metrics]| mean(&time_after_switch(pick));
            let (time_low, time_high, time_mc) = cluster_interval_with_mc_error(&clusters, time_of, RESAMPLES, BOOTSTRAP_SEED, MC_REPEATS);
            Row {
                variant,
                condition,
                trials,
                inserted: all.iter().filter(|m| m.success).count(),
                success_rate: success_rate(&all),
                success_ci: (success_low, success_high),
                success_ci_mc_error: success_mc,
                time_after_switch_mean_s: mean(&times),
                time_after_switch_ci_s: (time_low, time_high),
                time_after_switch_ci_mc_error_s: time_mc,
                time_after_switch_median_s: median(&times),
                jams_per_trial: mean(&all.iter().map(|m| m.jams as f64).collect::<Vec<f64>>()),
                inserted_by_target,
                failures: failures.into_iter().collect(),
            }
        })
        .collect()
}

/// The figure: success and time after the switch per condition, one series per variant.
pub fn figure(path: &Path, rows: &[Row]) -> anyhow::Result<()> {
    use plotters::style::RGBColor;
    use vfbench_report::figures::{interval_panels, IntervalPanel, IntervalSeries};
    let mut conditions: Vec<Condition> = Vec::new();
    for r in rows {
        if !conditions.contains(&r.condition) {
            conditions.push(r.condition);
        }
    }
    let mut variants: Vec<Variant> = Vec::new();
    for r in rows {
        if !variants.contains(&r.variant) {
            variants.push(r.variant);
        }
    }
    let series = |f: fn(&Row) -> (f64, f64, f64)| -> Vec<IntervalSeries> {
        variants
            .iter()
            .map(|&v| IntervalSeries {
                name: format!("{} settings", v.name()),
                colour: match v {
                    Variant::Study => RGBColor(31, 119, 180),
                    Variant::Literal => RGBColor(255, 127, 14),
                },
                filled: v == Variant::Study,
                points: conditions
                    .iter()
                    .map(|&c| rows.iter().find(|r| r.variant == v && r.condition == c).map(f).unwrap_or((f64::NAN, f64::NAN, f64::NAN)))
                    .collect(),
            })
            .collect()
    };
    let time_max = rows.iter().map(|r| r.time_after_switch_ci_s.1).filter(|v| v.is_finite()).fold(10.0, f64::max);
    let names: Vec<String> = conditions.iter().map(|c| c.name().to_string()).collect();
    interval_panels(
        path,
        &[
            IntervalPanel {
                title: "Inserted into the new target".into(),
                y_desc: "fraction of switches, 95 % CI over participants".into(),
                y_range: (0.0, 1.05),
                categories: names.clone(),
                series: series(|r| (r.success_rate, r.success_ci.0, r.success_ci.1)),
                legend: plotters::prelude::SeriesLabelPosition::LowerRight,
            },
            IntervalPanel {
                title: "Time from the switch to insertion".into(),
                y_desc: "mean s, 95 % CI over participants".into(),
                y_range: (0.0, time_max * 1.15),
                categories: names,
                series: series(|r| (r.time_after_switch_mean_s, r.time_after_switch_ci_s.0, r.time_after_switch_ci_s.1)),
                legend: plotters::prelude::SeriesLabelPosition::LowerRight,
            },
        ],
    )
}

/// The experiment's report.
pub fn markdown(design: &Design, rows: &[Row], command: &str, revision: &str, wall_s: f64) -> String {
    let mut s = String::new();
    let _ = writeln!(s, "# Flexibility: a change of target near the board\n");
    let targets: Vec<String> = design.to.iter().map(|t| t.to_string()).collect();
    let _ = writeln!(
        s,
        "Command: `{command}` — revision `{revision}` — {:.1} min of wall time in this pass (targets already run are \
         read, not rerun). {} participants set out for {} and, once above it and aligning, switch to {} (one trial \
         per target and condition); success is insertion into the new target within 90 s of the trial's start. \
         Intervals: 95 % percentile bootstrap over participants ({RESAMPLES} resamples), each followed by the \
         Monte-Carlo error of its bounds (their SD over {MC_REPEATS} other resampling seeds). Settings: *study* = gating \
         length 10 mm and the hand feels the coupling force; *literal* = the paper's gating length 60 mm and (2) \
         read literally (the fixture inside w_ee,remote). Without a fixture both variants are the same trial; it \
         runs once, under *study*.\n",
        wall_s / 60.0,
        design.participants,
        design.from,
        targets.join(", ")
    );
    if let Some(literal) = &design.literal_to {
        let l: Vec<String> = literal.iter().map(|t| t.to_string()).collect();
        let _ = writeln!(
            s,
            "The literal variant ran the switch to {} only: its trials mostly run to the 90 s limit, and the compute went to \
             the study's settings first.\n",
            l.join(", ")
        );
    }
    let _ = writeln!(
        s,
        "![flexibility.png](flexibility.png)\n\n*Per condition: the fraction of switches that ended inserted into the new target and the time from the switch to insertion, with 95 % bootstrap intervals over participants; filled: the study's settings, hollow: the paper's read literally.*\n"
    );
    let _ = writeln!(
        s,
        "| settings | condition | inserted | success 95 % CI | time after switch mean s | 95 % CI | median s | jams / trial | by target | how the others ended |\n|---|---|---:|---:|---:|---:|---:|---:|---|---|"
    );
    for r in rows {
        let _ = writeln!(
            s,
            "| {} | {} | {}/{} | {} | {} | {} | {} | {} | {} | {} |",
            r.variant.name(),
            r.condition.name(),
            r.inserted,
            r.trials,
            fmt_ci_mc(r.success_ci.0, r.success_ci.1, r.success_ci_mc_error, 2),
            fmt(r.time_after_switch_mean_s, 1),
            fmt_ci_mc(r.time_after_switch_ci_s.0, r.time_after_switch_ci_s.1, r.time_after_switch_ci_mc_error_s, 1),
            fmt(r.time_after_switch_median_s, 1),
            fmt(r.jams_per_trial, 2),
            r.by_target_cell(),
            r.failures_cell()
        );
    }
    s
}

/// What [`run`] gives: the rows of every variant, every record with its variant and target, and
/// the revisions the study folders were made at.
pub struct Run {
    /// One row per variant and condition.
    pub rows: Vec<Row>,
    /// Every record with its variant and target.
    pub records: Vec<(Variant, char, TrialRecord)>,
    /// The revision the pages were written at.
    pub revision: String,
}

/// Runs (or reads, where complete) every variant's and target's study folder under `out`.
pub fn run(
    design: &Design,
    out: &Path,
    options: &vfbench_study::study::RunOptions,
    runner: &vfbench_study::study::Runner,
    command: &str,
) -> anyhow::Result<Run> {
    let (mut rows, mut records, mut revisions) = (Vec::new(), Vec::new(), std::collections::BTreeSet::new());
    for &variant in &design.variants {
        let mut by_target = Vec::new();
        for &t in design.targets(variant) {
            let folder = Design::folder(out, variant, t);
            log::info!("{} settings, switch to {t}: {}", variant.name(), folder.display());
            let (manifest, got) = vfbench_study::study::run_or_read(&design.study(variant, t), &folder, options, runner, command)?;
            revisions.insert(format!("{}{}", manifest.git_revision, if manifest.git_dirty { " (dirty)" } else { "" }));
            records.extend(got.iter().map(|r| (variant, t, r.clone())));
            by_target.push((t, got));
        }
        rows.extend(analyse(variant, design.participants, &by_target));
    }
    Ok(Run { rows, records, revision: revisions.into_iter().collect::<Vec<_>>().join(", ") })
}

/// Writes OUT/flexibility.{md,json,csv,png}; returns the markdown.
pub fn write_outputs(out: &Path, design: &Design, run: &Run, command: &str, wall_s: f64) -> anyhow::Result<String> {
    let md = markdown(design, &run.rows, command, &run.revision, wall_s);
    let json = serde_json::json!({ "command": command, "provenance": vfbench_study::provenance::Provenance::collect(), "revision": run.revision, "wall_time_s": wall_s, "design": design, "rows": run.rows });
    vfbench_trial::files::write_whole(&out.join("flexibility.json"), serde_json::to_string_pretty(&json)? + "\n")?;
    vfbench_trial::files::write_whole(&out.join("flexibility.md"), &md)?;
    write_trials_csv(&out.join("flexibility.csv"), &run.records)?;
    if let Err(e) = figure(&out.join("flexibility.png"), &run.rows) {
        log::warn!("flexibility figure skipped: {e:#}");
    }
    Ok(md)
}

/// One row per trial: the variant, the new target, the trial's plan and what the experiment
/// reads of it.
pub fn write_trials_csv(path: &Path, records: &[(Variant, char, TrialRecord)]) -> anyhow::Result<()> {
    let rows: Vec<TrialRow> = records.iter().map(|(variant, to, r)| TrialRow::of(*variant, *to, r)).collect();
    let template_record = TrialRecord::template();
    vfbench_trial::table::write_csv(path, &TrialRow::of(Variant::Study, 'A', &template_record), &rows, &[])
}

/// A row of flexibility.csv; its columns are its fields (`table.rs`).
#[derive(Serialize)]
struct TrialRow<'a> {
    variant: &'static str,
    to: char,
    #[serde(flatten)]
    trial: TrialColumns<'a>,
    switched_at_s: Option<Decimals3>,
    time_after_switch_s: Option<Decimals3>,
    jams: Option<u32>,
    effort_n_s: Option<Decimals3>,
}

impl<'a> TrialRow<'a> {
    fn of(variant: Variant, to: char, r: &'a TrialRecord) -> TrialRow<'a> {
        let m = r.metrics.as_ref();
        TrialRow {
            variant: variant.name(),
            to,
            trial: TrialColumns::of(r),
            switched_at_s: m.and_then(|m| m.switched_at_s).map(Decimals3),
            time_after_switch_s: m.and_then(|m| m.time_after_switch_s()).map(Decimals3),
            jams: m.map(|m| m.jams),
            effort_n_s: m.map(|m| Decimals3(m.effort_n_s)),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_designs_studies_differ_only_where_they_should() {
        let d = Design::default();
        d.validate().expect("default design");
        let (study, literal) = (d.study(Variant::Study, 'A'), d.study(Variant::Literal, 'A'));
        assert_eq!(study.trial.switch_to, Some((0.0, 'A')));
        assert_eq!(study.trial.switch_trigger, SwitchTrigger::Arrival);
        assert_eq!(study.floor, vec![Condition::NoFixture]);
        assert!(literal.floor.is_empty());
        assert_eq!(literal.trial.gating_length_xy_m, PAPER_GATING_LENGTH_M);
        assert_eq!(literal.trial.feedback, CouplingFeedback::RemoteWrench);
        // Same participants across targets and variants: the plans' participant seeds agree.
        let seeds = |c: &StudyConfig| c.plan().into_iter().map(|p| (p.participant, p.participant_seed)).collect::<Vec<_>>();
        assert_eq!(seeds(&d.study(Variant::Study, 'B'))[..3], seeds(&literal)[..3]);
        let bad = Design { to: vec!['F'], ..Design::default() };
        assert!(bad.validate().is_err());
        let unknown = Design { to: vec!['Q'], ..Design::default() };
        assert!(unknown.validate().unwrap_err().to_string().contains("unknown connector"));
    }

    /// A base study lends its trial settings and fixture sets, not its design: the operator of
    /// `vfbench flexibility --config` plays the experiment's participants, seed and conditions.
    #[test]
    fn a_base_study_lends_its_settings_not_its_design() {
        let mut base = StudyConfig {
            participants: 4,
            seed: 7,
            trajectory_fixture_sets: 5,
            conditions: vec![Condition::ScaledSum],
            ..StudyConfig::default()
        };
        base.trial.operator_perception = vfbench_trial::operator::PerceptionMode::ConsoleViews;
        base.trial.start_spread_m = 0.05;
        let d = Design { base: base.clone(), ..Design::default() };
        let default_study = Design::default().study(Variant::Study, 'A');
        for variant in [Variant::Study, Variant::Literal] {
            let s = d.study(variant, 'A');
            assert_eq!(s.trial.operator_perception, base.trial.operator_perception);
            assert_eq!(s.trial.start_spread_m, 0.05);
            assert_eq!(s.trajectory_fixture_sets, 5);
            assert_eq!((s.participants, s.seed, &s.conditions), (15, 1, &TABLE_I.to_vec()));
            assert_eq!(s.trial.switch_to, Some((0.0, 'A')));
        }
        // Apart from the lent settings, the study variant is the default design's.
        let s = d.study(Variant::Study, 'A');
        let back = StudyConfig { trajectory_fixture_sets: default_study.trajectory_fixture_sets, trial: default_study.trial.clone(), ..s };
        assert_eq!(back, default_study);
    }

    #[test]
    fn time_after_switch_counts_from_the_switch_and_only_for_insertions() {
        let m = Metrics { success: true, sim_time_s: 40.0, switched_at_s: Some(25.0), ..Metrics::default() };
        assert_eq!(m.time_after_switch_s(), Some(15.0));
        assert_eq!(Metrics { success: false, ..m.clone() }.time_after_switch_s(), None);
        assert_eq!(Metrics { switched_at_s: None, ..m }.time_after_switch_s(), None);
    }
}
