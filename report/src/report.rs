//! The study's summary and report: Table I per condition beside the paper's, Table II (two-way
//! repeated-measures ANOVA Fixture × Run with Greenhouse–Geisser correction and partial η²), the
//! Friedman test and Bonferroni-adjusted Wilcoxon signed-rank tests, and the figures.

use std::fmt::Write as _;
use std::path::Path;

use anyhow::{Context, Result};
use serde::{Deserialize, Serialize};

use crate::stats::{bonferroni, friedman, mean, median, rm_anova_two_way, sample_variance as var, wilcoxon, AnovaRow};
use vfbench_study::study::{StudyConfig, StudyManifest, TrialRecord};
use vfbench_trial::condition::Condition;
use vfbench_trial::metrics::Metrics;

/// A row of the paper's Table I. The brackets are labelled "variance" in the paper.
#[derive(Debug, Clone, Copy)]
pub struct PaperTableIRow {
    pub condition: Condition,
    pub flexibility: &'static str,
    pub time_s: (f64, f64),
    pub tlx: (f64, f64),
    pub sus: (f64, f64),
}

/// Table I of the paper: manipulation time, NASA-TLX workload and SUS, mean (bracket).
pub const PAPER_TABLE_I: [PaperTableIRow; 3] = [
    PaperTableIRow { condition: Condition::ProbMultiModal, flexibility: "high", time_s: (27.8, 18.1), tlx: (5.9, 3.4), sus: (70.2, 15.6) },
    PaperTableIRow {
        condition: Condition::ProbVisualServoing,
        flexibility: "high",
        time_s: (29.0, 18.8),
        tlx: (6.5, 3.6),
        sus: (70.2, 15.8),
    },
    PaperTableIRow { condition: Condition::MultiModal, flexibility: "low", time_s: (22.9, 15.7), tlx: (4.7, 2.9), sus: (81.0, 12.4) },
];

/// Table II of the paper: (dependent variable, factor, df1, df2, F, p).
pub const PAPER_TABLE_II: [(&str, &str, &str, &str, &str, &str); 6] = [
    ("Manipulation time", "Fixture", "2", "28", "1.0764", "n.s."),
    ("Manipulation time", "Run", "2", "28", "1.5299", "n.s."),
    ("Manipulation time", "Fixture × Run", "8 (sic; 4 for 3 × 3 levels)", "56", "0.7131", "n.s."),
    ("Average TLX", "Fixture", "1.39 (GG)", "19.46 (GG)", "4.1347", "< .05"),
    ("Average TLX", "Run", "2", "28", "9.8455", "< .001"),
    ("Average TLX", "Fixture × Run", "8 (sic)", "56", "1.1958", "n.s."),
];

#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
pub struct ConditionSummary {
    pub condition: Condition,
    pub trials: usize,
    pub inserted: usize,
    #[serde(deserialize_with = "vfbench_trial::table::f64_or_nan")]
    pub success_rate: f64,
    /// Over the successful trials.
    #[serde(deserialize_with = "vfbench_trial::table::f64_or_nan")]
    pub time_mean_s: f64,
    #[serde(deserialize_with = "vfbench_trial::table::f64_or_nan")]
    pub time_variance_s2: f64,
    #[serde(deserialize_with = "vfbench_trial::table::f64_or_nan")]
    pub time_sd_s: f64,
    #[serde(deserialize_with = "vfbench_trial::table::f64_or_nan")]
    pub time_median_s: f64,
    #[serde(deserialize_with = "vfbench_trial::table::f64_or_nan")]
    pub time_min_s: f64,
    #[serde(deserialize_with = "vfbench_trial::table::f64_or_nan")]
    pub time_max_s: f64,
    /// Over all trials that ran.
    #[serde(deserialize_with = "vfbench_trial::table::f64_or_nan")]
    pub effort_mean_n_s: f64,
    #[serde(deserialize_with = "vfbench_trial::table::f64_or_nan")]
    pub effort_sd_n_s: f64,
    #[serde(deserialize_with = "vfbench_trial::table::f64_or_nan")]
    pub jams_per_trial: f64,
    #[serde(deserialize_with = "vfbench_trial::table::f64_or_nan")]
    pub final_error_median_mm: f64,
    #[serde(deserialize_with = "vfbench_trial::table::f64_or_nan")]
    pub peak_contact_median_n: f64,
    /// The trajectory fixture's pull at the target (the paper's VI-D ≈ 0.03 N) over every
    /// trial that reached the target, failed ones included.
    pub trajectory_force_at_target_mean_n: Option<f64>,
    /// … over the inserted trials only (what the paper's number describes), and their count.
    #[serde(default)]
    pub trajectory_force_at_target_inserted_mean_n: Option<f64>,
    #[serde(default)]
    pub trajectory_force_at_target_inserted: usize,
    pub first_detection_median_s: Option<f64>,
    /// Detector, MLE, trajectory and MuJoCo errors the trials survived, summed.
    pub errors_survived: u64,
    /// Mean simulated time per operator phase over all trials that ran (s).
    #[serde(default)]
    pub phase_mean_s: vfbench_trial::metrics::PhaseTimes,
    /// The operator's looks and corrective sub-movements per trial (means over all trials).
    #[serde(default, deserialize_with = "vfbench_trial::table::f64_or_nan")]
    pub looks_per_trial: f64,
    #[serde(default, deserialize_with = "vfbench_trial::table::f64_or_nan")]
    pub submovements_per_trial: f64,
    pub failures: Vec<(String, String)>,
}

pub fn summarise(conditions: &[Condition], records: &[TrialRecord]) -> Vec<ConditionSummary> {
    conditions
        .iter()
        .map(|&c| {
            let rs: Vec<&TrialRecord> = records.iter().filter(|r| r.plan.condition == c).collect();
            let ran: Vec<&Metrics> = rs.iter().filter_map(|r| r.metrics.as_ref()).collect();
            let times: Vec<f64> = ran.iter().filter(|m| m.success).filter_map(|m| m.manipulation_time_s).collect();
            let effort: Vec<f64> = ran.iter().map(|m| m.effort_n_s).filter(|v| v.is_finite()).collect();
            let traj: Vec<f64> = ran.iter().filter_map(|m| m.trajectory_force_at_target_n).collect();
            let traj_inserted: Vec<f64> = ran.iter().filter(|m| m.success).filter_map(|m| m.trajectory_force_at_target_n).collect();
            let det: Vec<f64> = ran.iter().filter_map(|m| m.time_to_first_detection_s).collect();
            let inserted = ran.iter().filter(|m| m.success).count();
            let over_ran = |f: fn(&Metrics) -> f64| ran.iter().map(|m| f(m)).collect::<Vec<f64>>();
            ConditionSummary {
                condition: c,
                trials: rs.len(),
                inserted,
                success_rate: if rs.is_empty() { f64::NAN } else { inserted as f64 / rs.len() as f64 },
                time_mean_s: mean(&times),
                time_variance_s2: var(&times),
                time_sd_s: var(&times).sqrt(),
                time_median_s: median(&times),
                time_min_s: times.iter().copied().fold(f64::NAN, f64::min),
                time_max_s: times.iter().copied().fold(f64::NAN, f64::max),
                effort_mean_n_s: mean(&effort),
                effort_sd_n_s: var(&effort).sqrt(),
                jams_per_trial: mean(&over_ran(|m| m.jams as f64)),
                final_error_median_mm: median(&over_ran(|m| m.final_position_error_mm)),
                peak_contact_median_n: median(&over_ran(|m| m.peak_contact_force_n)),
                trajectory_force_at_target_mean_n: if traj.is_empty() { None } else { Some(mean(&traj)) },
                trajectory_force_at_target_inserted_mean_n: if traj_inserted.is_empty() { None } else { Some(mean(&traj_inserted)) },
                trajectory_force_at_target_inserted: traj_inserted.len(),
                first_detection_median_s: if det.is_empty() { None } else { Some(median(&det)) },
                errors_survived: ran.iter().map(|m| (m.detector_errors + m.mle_errors + m.trajectory_errors + m.sim_warnings) as u64).sum(),
                phase_mean_s: vfbench_trial::metrics::PhaseTimes {
                    approach: mean(&over_ran(|m| m.phase_time_s.approach)),
                    align: mean(&over_ran(|m| m.phase_time_s.align)),
                    insert: mean(&over_ran(|m| m.phase_time_s.insert)),
                    back_off: mean(&over_ran(|m| m.phase_time_s.back_off)),
                    holding: mean(&over_ran(|m| m.phase_time_s.holding)),
                },
                looks_per_trial: mean(&over_ran(|m| m.operator_work.looks as f64)),
                submovements_per_trial: mean(&over_ran(|m| m.operator_work.submovements as f64)),
                failures: rs.iter().filter(|r| !r.success()).map(|r| (r.plan.id.clone(), r.reason().to_string())).collect(),
            }
        })
        .collect()
}

/// summary.csv: one row per condition, columns from [`ConditionSummary`]'s serde form.
pub fn write_summary_csv(summary: &[ConditionSummary], path: &Path) -> Result<()> {
    // Every field present (Options as null): the columns.
    let template = summarise(&[Condition::NoFixture], &[]).remove(0);
    vfbench_trial::table::write_csv(path, &template, summary, &[])
}

/// The repeated-measures layout y[participant][condition][run] of one metric; participants
/// missing any cell (a failed trial) are left out, as pingouin does. Returns the data and the
/// excluded participants.
pub fn layout(config: &StudyConfig, records: &[TrialRecord], metric: impl Fn(&Metrics) -> Option<f64>) -> (Vec<Vec<Vec<f64>>>, Vec<usize>) {
    let (mut y, mut excluded) = (Vec::new(), Vec::new());
    for p in 1..=config.participants {
        let cells: Option<Vec<Vec<f64>>> = config
            .conditions
            .iter()
            .map(|&c| {
                (1..=config.trials_per_condition)
                    .map(|run| {
                        records
                            .iter()
                            .find(|r| r.plan.participant == p && r.plan.condition == c && r.plan.run == run)
                            .and_then(|r| r.metrics.as_ref())
                            .and_then(&metric)
                            .filter(|v| v.is_finite())
                    })
                    .collect()
            })
            .collect();
        match cells {
            Some(c) => y.push(c),
            None => excluded.push(p),
        }
    }
    (y, excluded)
}

#[derive(Debug, Clone, Serialize)]
pub struct Inference {
    pub variable: String,
    pub participants_used: usize,
    pub excluded: Vec<usize>,
    pub anova: Option<Vec<AnovaRow>>,
    pub anova_error: Option<String>,
    /// Friedman over the participants' means per condition.
    pub friedman: Option<(f64, f64)>,
    /// (a, b, T, p, p Bonferroni).
    pub wilcoxon: Vec<(String, String, f64, f64, f64)>,
}

pub fn infer(config: &StudyConfig, records: &[TrialRecord], variable: &str, metric: impl Fn(&Metrics) -> Option<f64>) -> Inference {
    let (y, excluded) = layout(config, records, metric);
    let (anova, anova_error) = match rm_anova_two_way(&y, ["Fixture", "Run"]) {
        Ok(rows) => (Some(rows), None),
        Err(e) => (None, Some(e.to_string())),
    };
    let means: Vec<Vec<f64>> = y.iter().map(|s| s.iter().map(|c| mean(c)).collect()).collect();
    let fr = friedman(&means).ok().map(|t| (t.statistic, t.p));
    let k = config.conditions.len();
    let m = k * (k - 1) / 2;
    let mut pairs = Vec::new();
    for i in 0..k {
        for j in i + 1..k {
            let a: Vec<f64> = means.iter().map(|s| s[i]).collect();
            let b: Vec<f64> = means.iter().map(|s| s[j]).collect();
            if let Ok(w) = wilcoxon(&a, &b) {
                pairs.push((
                    config.conditions[i].name().to_string(),
                    config.conditions[j].name().to_string(),
                    w.statistic,
                    w.p,
                    bonferroni(w.p, m),
                ));
            }
        }
    }
    Inference { variable: variable.into(), participants_used: y.len(), excluded, anova, anova_error, friedman: fr, wilcoxon: pairs }
}

/// A number for people: `decimals` digits, "–" where there is no value (NaN: e.g. the mean
/// time of a condition without insertions).
pub fn fmt(v: f64, decimals: usize) -> String {
    if v.is_finite() {
        format!("{v:.decimals$}")
    } else {
        "–".into()
    }
}

/// "estimate [low, high]", each with [`fmt`].
pub fn fmt_interval((estimate, low, high): (f64, f64, f64), decimals: usize) -> String {
    format!("{} [{}, {}]", fmt(estimate, decimals), fmt(low, decimals), fmt(high, decimals))
}

fn p_text(p: f64) -> String {
    if !p.is_finite() {
        "–".into()
    } else if p < 0.001 {
        "< .001".into()
    } else {
        format!("{p:.3}")
    }
}

fn inference_md(s: &mut String, inf: &Inference) {
    let _ = writeln!(
        s,
        "\n**{}** — {} participants{}.\n",
        inf.variable,
        inf.participants_used,
        if inf.excluded.is_empty() { String::new() } else { format!(" (left out, a cell without a value: {:?})", inf.excluded) }
    );
    if let Some(rows) = &inf.anova {
        let _ = writeln!(s, "| factor | df1 | df2 | F | p | ε (GG) | df1·ε | df2·ε | p (GG) | partial η² |\n|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|");
        for r in rows {
            let _ = writeln!(
                s,
                "| {} | {} | {} | {} | {} | {} | {} | {} | {} | {} |",
                r.source,
                fmt(r.df1, 0),
                fmt(r.df2, 0),
                fmt(r.f, 4),
                p_text(r.p_unc),
                fmt(r.epsilon_gg, 3),
                fmt(r.df1 * r.epsilon_gg, 2),
                fmt(r.df2 * r.epsilon_gg, 2),
                p_text(r.p_gg),
                fmt(r.partial_eta_sq, 4)
            );
        }
    } else if let Some(e) = &inf.anova_error {
        let _ = writeln!(s, "ANOVA not computed: {e}");
    }
    if let Some((chi, p)) = inf.friedman {
        let _ = writeln!(s, "\nFriedman over the participants' condition means: χ² = {chi:.3}, p = {}.", p_text(p));
    }
    if !inf.wilcoxon.is_empty() {
        let _ = writeln!(s, "\n| Wilcoxon signed-rank | T | p | p (Bonferroni) |\n|---|---:|---:|---:|");
        for (a, b, t, p, pb) in &inf.wilcoxon {
            let _ = writeln!(s, "| {a} vs {b} | {t:.1} | {} | {} |", p_text(*p), p_text(*pb));
        }
    }
}

/// The Markdown report: the study's provenance, Table I beside the paper with what was fitted,
/// the physical measures and where the time goes, Table II, the figures.
pub fn markdown(
    manifest: &StudyManifest,
    records: &[TrialRecord],
    summary: &[ConditionSummary],
    inferences: &[Inference],
    wall_s: f64,
    figures: &[String],
) -> String {
    let records_wall_s: f64 = records.iter().map(|r| r.wall_time_s).filter(|v| v.is_finite()).sum();
    let mut s = String::new();
    header_md(&mut s, manifest, wall_s, records_wall_s);
    table_i_md(&mut s, summary);
    fitted_and_settings_md(&mut s, &manifest.config);
    physical_md(&mut s, summary);
    fixture_sets_md(&mut s, &manifest.config, records);
    table_ii_md(&mut s, inferences);
    figures_md(&mut s, figures);
    s
}

/// The command, revision, size and wall times of the study, and its population if not the default.
fn header_md(s: &mut String, manifest: &StudyManifest, wall_s: f64, records_wall_s: f64) {
    let c = &manifest.config;
    let _ = writeln!(s, "# Simulated pilot study (Section VI-C)\n");
    let _ = writeln!(
        s,
        "Command: `{}` — revision `{}`{} — started {} — {} participants × {} conditions × {} trials, study seed {}; \
         this pass took {:.1} min of wall time (a resumed pass only counts what it ran); the trials' own wall times sum to \
         {:.1} min. The resolved configuration, the plan and every seed are in `study.json`; every trial in `trials.csv`, \
         `trials.jsonl`.\n",
        manifest.command,
        manifest.git_revision,
        if manifest.git_dirty { " (uncommitted changes)" } else { "" },
        manifest.started_utc,
        c.participants,
        c.conditions.len(),
        c.trials_per_condition,
        c.seed,
        wall_s / 60.0,
        records_wall_s / 60.0
    );
    if c.trial.population != vfbench_trial::operator::Population::default() {
        let _ = writeln!(
            s,
            "Operator population: `{}` (not the study's default; its ranges are in `study.json`, the named ones in \
             trial/src/operator/population.rs).\n",
            c.trial.population.name
        );
    }
}

/// Table I: the simulation's rows beside the paper's.
fn table_i_md(s: &mut String, summary: &[ConditionSummary]) {
    let _ = writeln!(s, "## Table I — simulation beside the paper\n");
    let _ = writeln!(
        s,
        "Simulated: inserted / trials; manipulation time over the inserted trials, mean (variance) [SD], median; \
         the workload proxy is the operator's effort ∫‖F_hand‖dt on the input device (N·s), mean (SD) over all trials. \
         Paper: manipulation time and NASA-TLX workload mean (bracket; the paper labels it variance), SUS.\n"
    );
    let _ = writeln!(
        s,
        "| condition | flexibility (paper) | inserted | time mean (var) [SD] s | median s | effort N·s | jams / trial | paper time s | paper TLX | paper SUS |\n|---|---|---:|---:|---:|---:|---:|---:|---:|---:|"
    );
    for row in summary {
        let paper = PAPER_TABLE_I.iter().find(|p| p.condition == row.condition);
        let _ = writeln!(
            s,
            "| {} | {} | {}/{} | {} ({}) [{}] | {} | {} ({}) | {} | {} | {} | {} |",
            row.condition.name(),
            paper.map(|p| p.flexibility).unwrap_or("–"),
            row.inserted,
            row.trials,
            fmt(row.time_mean_s, 1),
            fmt(row.time_variance_s2, 1),
            fmt(row.time_sd_s, 1),
            fmt(row.time_median_s, 1),
            fmt(row.effort_mean_n_s, 1),
            fmt(row.effort_sd_n_s, 1),
            fmt(row.jams_per_trial, 2),
            paper.map(|p| format!("{} ({})", p.time_s.0, p.time_s.1)).unwrap_or("–".into()),
            paper.map(|p| format!("{} ({})", p.tlx.0, p.tlx.1)).unwrap_or("–".into()),
            paper.map(|p| format!("{} ({})", p.sus.0, p.sus.1)).unwrap_or("–".into()),
        );
    }
}

/// What was fitted and what is predicted, the settings that differ from the paper, and why there is no TLX or SUS.
fn fitted_and_settings_md(s: &mut String, c: &StudyConfig) {
    let calibration = &c.trial.calibration;
    let population = &c.trial.population;
    if !c.trial.operator_motor.is_fitted() && calibration.look_dwell_s > 0.0 {
        let _ = writeln!(
            s,
            "\nFitted or predicted: one number of the operator model was fitted, the look dwell = {:.3} s (the time every \
             look of the alignment and the descent takes beyond its fixation), so that the multi-modal condition's mean \
             time on a *calibration population* (study seed {}, disjoint from this study's seeds) equals the paper's \
             22.9 s. Its Fitts' law comes from measurements of people (trial/src/operator/motor.rs), not from the paper. \
             On this study's own participants the multi-modal mean time is the fit's replication; every other number \
             is a prediction.",
            calibration.look_dwell_s, calibration.population_seed
        );
    } else if !c.trial.operator_motor.is_fitted() {
        let _ = writeln!(
            s,
            "\nFitted or predicted: nothing was fitted; every number above is a prediction. The operator moves by a \
             Fitts' law from measurements of people (trial/src/operator/motor.rs: a teleoperator's 2.88 bit/s with \
             MacKenzie & Ware's intercept and lag term) and perceives {}; no number of it was set on the paper's times.",
            match c.trial.operator_perception {
                vfbench_trial::operator::PerceptionMode::ConsoleViews =>
                    "through the console's views (operator v3, trial/src/operator/README.md)",
                vfbench_trial::operator::PerceptionMode::ErrorModel => "through the error model (operator v2)",
            }
        );
    } else if *population == vfbench_trial::operator::Population::default() {
        let _ = writeln!(
            s,
            "\nFitted or predicted: one number of the operator model was fitted, the population's mean Fitts slope \
             b = {:.3} s/bit, so that the multi-modal condition's mean time on a *calibration population* (study seed {}, \
             disjoint from this study's seeds; results/calibration/) equals the paper's 22.9 s. On this study's own \
             participants every number above is a prediction; the multi-modal mean time is the fit's replication on new \
             participants, the other conditions' numbers and every SD, median, effort and jam count are predictions.",
            calibration.fitts_b_s_per_bit, calibration.population_seed
        );
    } else {
        let _ = writeln!(
            s,
            "\nFitted or predicted: every number above is a prediction. The one fitted number of the operator model, the \
             default population's mean Fitts slope b = {:.3} s/bit (fitted on the multi-modal condition of a calibration \
             population, study seed {}; results/calibration/), is scaled here by {} and not refitted, so not even the \
             multi-modal mean is the fit's replication.",
            calibration.fitts_b_s_per_bit, calibration.population_seed, population.fitts_b_scale
        );
    }
    let _ = writeln!(
        s,
        "\nTwo settings differ from the paper, on purpose (controller/README.md, Findings): the gating length \
         l_x = l_y of (8) is {:.0} mm, not 6 cm (our board's same-orientation connectors are 30–48 mm apart; with 6 cm \
         the mixture never singles one out and a switch of target fails), and the hand feels the coupling force of \
         the position-computed architecture, not w_ee,remote of (2) read literally (which cancels the fixture at \
         equilibrium, so the hand would not feel the guidance it yields to).",
        c.trial.gating_length_xy_m * 1e3
    );
    settings_md(s, c);
    let _ = writeln!(
        s,
        "\nNo NASA-TLX or SUS numbers are simulated: they are a person's ratings. What a simulation can give instead is \
         physical: the hand's effort, the jams, the contact forces, the time. The effort is a proxy of the physical \
         demand only, not of mental demand or frustration.\n"
    );
}

/// The settings this simulation chose where the paper is silent or its system differs: where the
/// trajectory fixtures come from, the fixtures' wrench bound, the start, the time limit.
fn settings_md(s: &mut String, c: &StudyConfig) {
    let fixtures = if c.trajectory_fixture_sets > 0 {
        format!(
            "{} pairs, each fitted to 100 simulated demonstrations of its own (models/fixtures/sets/1–{}), participant p \
             using set ((p − 1) mod {}) + 1",
            c.trajectory_fixture_sets, c.trajectory_fixture_sets, c.trajectory_fixture_sets
        )
    } else if c.trial.trajectory_fixture_set > 0 {
        format!("the pair of models/fixtures/sets/{}/, fitted to 100 simulated demonstrations", c.trial.trajectory_fixture_set)
    } else {
        "the committed pair of models/fixtures/, fitted to 100 simulated demonstrations at an older revision and kept \
         because a pair retrained later made P = 2 fail (models/fixtures/README.md)"
            .to_string()
    };
    let start = if c.trial.start_spread_m > 0.0 {
        format!(
            "drawn uniformly in a disc of {:.0} mm radius around a point {:.0} mm above the board",
            c.trial.start_spread_m * 1e3,
            c.trial.start_height_m * 1e3
        )
    } else {
        format!("the same pose in every trial, {:.0} mm above the board", c.trial.start_height_m * 1e3)
    };
    let _ = writeln!(
        s,
        "\nSettings the paper does not give, chosen here: the trajectory fixtures (Multi-Modal and P = 2) are GMMs \
         learnt from simulated operators' demonstrations, not from the human demonstrations of ref. [3]: {fixtures}; \
         every fixture's wrench is bounded at {:.0} N and {:.0} N·m; the tool starts {start}; a trial not inserted \
         within {:.0} s of simulated time ends as a failure (a time-out).",
        vfbench_trial::designs::MAX_FIXTURE_FORCE_N,
        vfbench_trial::designs::MAX_FIXTURE_TORQUE_NM,
        c.trial.time_limit_s
    );
}

/// The physical measures per condition, the phases' times and the person's work, and the trials that did not insert.
fn physical_md(s: &mut String, summary: &[ConditionSummary]) {
    let _ = writeln!(
        s,
        "Per condition, over the trials that ran: the plug's final distance from the socket's axis and the peak \
         contact force (medians), the trajectory fixture's pull when the plug is at the target (the paper's VI-D: \
         ≈ 0.03 N), the mean over the inserted trials with their count in brackets, and the first detection's time.\n"
    );
    let _ = writeln!(
        s,
        "| condition | final error median mm | peak contact median N | trajectory force at target N (inserted trials) | first detection median s |\n|---|---:|---:|---:|---:|"
    );
    for row in summary {
        let _ = writeln!(
            s,
            "| {} | {} | {} | {} | {} |",
            row.condition.name(),
            fmt(row.final_error_median_mm, 2),
            fmt(row.peak_contact_median_n, 1),
            row.trajectory_force_at_target_inserted_mean_n
                .map(|v| format!("{v:.4} ({})", row.trajectory_force_at_target_inserted))
                .unwrap_or("–".into()),
            row.first_detection_median_s.map(|v| format!("{v:.2}")).unwrap_or("–".into()),
        );
    }
    let _ = writeln!(
        s,
        "\n### Where the time goes\n\nMean simulated seconds per operator phase over all trials (from the start, 20 cm above \
         the board; the manipulation time counts from 10 cm), and the person's work: looks (one from afar per approach, \
         then each fixation of the alignment), corrective sub-movements, jams. Alignment is looking and correcting until \
         the person's belief puts the plug within 0.7 mm with their criterion's confidence (trial/README.md).\n"
    );
    let _ = writeln!(
        s,
        "| condition | approach s | align s | insert s | back-off s | looks / trial | sub-movements / trial | jams / trial |\n|---|---:|---:|---:|---:|---:|---:|---:|"
    );
    for row in summary {
        let p = &row.phase_mean_s;
        let _ = writeln!(
            s,
            "| {} | {} | {} | {} | {} | {} | {} | {} |",
            row.condition.name(),
            fmt(p.approach, 1),
            fmt(p.align, 1),
            fmt(p.insert, 1),
            fmt(p.back_off, 1),
            fmt(row.looks_per_trial, 1),
            fmt(row.submovements_per_trial, 1),
            fmt(row.jams_per_trial, 2)
        );
    }
    let failures: Vec<&(String, String)> = summary.iter().flat_map(|r| r.failures.iter()).collect();
    if !failures.is_empty() {
        let _ = writeln!(
            s,
            "\nTrials that did not insert: {}.",
            failures.iter().map(|(id, why)| format!("{id} ({why})")).collect::<Vec<_>>().join(", ")
        );
    }
}

/// One condition's trials of one fixture set: inserted, trials, mean time over the inserted.
pub fn by_fixture_set(config: &StudyConfig, records: &[TrialRecord], condition: Condition, set: u32) -> (usize, usize, f64) {
    let of_set: Vec<&TrialRecord> =
        records.iter().filter(|r| r.plan.condition == condition && config.fixture_set_of(r.plan.participant) == set).collect();
    let times: Vec<f64> =
        of_set.iter().filter_map(|r| r.metrics.as_ref()).filter(|m| m.success).filter_map(|m| m.manipulation_time_s).collect();
    (times.len(), of_set.len(), mean(&times))
}

/// Which trained trajectory fixtures a condition reads, as the per-set table names them.
fn fixtures_read(condition: Condition) -> String {
    match condition.trajectory_target() {
        Some(target) => format!("towards {target}"),
        None if condition.uses_trained_fixtures() => {
            let targets: Vec<String> = vfbench_trial::condition::LIBRARY_TARGETS.iter().map(char::to_string).collect();
            format!("towards {}", targets.join(" and "))
        }
        None => "–".to_string(),
    }
}

/// With the participants spread over trajectory fixture sets: every condition per set. The
/// conditions without a trajectory fixture are the control: their spread over the sets is the
/// participants' alone.
fn fixture_sets_md(s: &mut String, c: &StudyConfig, records: &[TrialRecord]) {
    let n = c.trajectory_fixture_sets;
    if n == 0 {
        return;
    }
    let _ = writeln!(
        s,
        "\n### Trajectory fixture sets\n\nThe participants are spread over {n} trajectory fixture sets (models/fixtures/sets/, \
         each trained on its own demonstrations; participant p uses set ((p − 1) mod {n}) + 1), so the set is a random \
         factor nested in the participant: Table II's participant term holds its variance. Per set: inserted / trials, \
         mean time over the inserted (s). A condition without a trajectory fixture (–) differs between sets only by who \
         its participants are.\n"
    );
    let sets: Vec<u32> = (1..=n).collect();
    let head: String = sets.iter().map(|k| format!(" set {k} |")).collect();
    let rule: String = sets.iter().map(|_| "---:|").collect();
    let _ = writeln!(s, "| condition | trajectory fixture |{head}\n|---|---|{rule}");
    for condition in c.all_conditions() {
        let cells: String = sets
            .iter()
            .map(|&k| {
                let (inserted, trials, time) = by_fixture_set(c, records, condition, k);
                format!(" {inserted}/{trials}, {} |", fmt(time, 1))
            })
            .collect();
        let _ = writeln!(s, "| {} | {} |{cells}", condition.name(), fixtures_read(condition));
    }
}

/// Table II: the paper's and the simulated tests.
fn table_ii_md(s: &mut String, inferences: &[Inference]) {
    let _ = writeln!(s, "\n## Table II — repeated-measures ANOVA (Fixture × Run)\n");
    let _ = writeln!(s, "The paper's Table II:\n\n| variable | factor | df1 | df2 | F | p |\n|---|---|---|---|---:|---|");
    for r in PAPER_TABLE_II {
        let _ = writeln!(s, "| {} | {} | {} | {} | {} | {} |", r.0, r.1, r.2, r.3, r.4, r.5);
    }
    let _ = writeln!(
        s,
        "\nSimulated (Greenhouse–Geisser ε per effect as pingouin computes it; the paper's Friedman and Wilcoxon tests \
         were on SUS, here they are on the same variables as the ANOVA, over each participant's mean per condition):"
    );
    for inf in inferences {
        inference_md(s, inf);
    }
}

/// The report's figures with their captions.
fn figures_md(s: &mut String, figures: &[String]) {
    if !figures.is_empty() {
        let _ = writeln!(s, "\n## Figures\n");
        for f in figures {
            let _ = writeln!(s, "![{f}]({f})\n\n*{}*\n", figure_caption(f));
        }
    }
}

/// What a reader should know to read each figure of the report.
fn figure_caption(file: &str) -> &'static str {
    match file {
        "manipulation_time.png" => {
            "Manipulation time of the successful trials per condition. Box: quartiles and median; whiskers: the furthest trials within 1.5 IQR of the box (Tukey); black diamond: the mean, which Table I compares; dots: every trial."
        }
        "forces.png" => {
            "One trial per condition, the one of median manipulation time among its inserted trials (each panel's title names it): the forces over time, clipped at 16 N. Fused fixture wrench on the robot (broad light-purple band, underneath), the visual fixture alone (narrower green band on it), the trajectory fixture alone before the product (P = 2, orange), the hand's force on the input device (thin blue line with the operator's tremor, on top), the plug's contact force (grey), and the plug's height above the board (right axis): where series coincide each stays visible."
        }
        "gating_map.png" => {
            "Gating weight h_m of (8) over the board, the maximum over the six connectors, unnormalised, at the paper's gating length (left) and the study's (right): with 6 cm the connectors' weights merge, with 1 cm each connector has its own basin."
        }
        _ => "",
    }
}

/// Everything `vfbench study` writes after the trials: CSVs, figures, report.{md,json}. The
/// figures use only what the trials recorded (trials.jsonl and the kept force series).
pub fn write_outputs(
    out: &Path,
    manifest: &StudyManifest,
    records: &[TrialRecord],
    wall_s: f64,
    with_figures: bool,
) -> Result<Vec<ConditionSummary>> {
    let config = &manifest.config;
    vfbench_study::study::write_trials_csv(records, &out.join("trials.csv"))?;
    let summary = summarise(&config.all_conditions(), records);
    write_summary_csv(&summary, &out.join("summary.csv"))?;
    let inferences = study_inferences(config, records);
    let mut figures = Vec::new();
    if with_figures {
        match make_figures(out, config, records, &summary) {
            Ok(f) => figures = f,
            Err(e) => log::warn!("figures skipped: {e:#}"),
        }
    }
    std::fs::write(out.join("report.md"), markdown(manifest, records, &summary, &inferences, wall_s, &figures))?;
    #[derive(Serialize)]
    struct Report<'a> {
        summary: &'a [ConditionSummary],
        inferences: &'a [Inference],
    }
    std::fs::write(out.join("report.json"), serde_json::to_string_pretty(&Report { summary: &summary, inferences: &inferences })?)?;
    Ok(summary)
}

/// The tests of Table II on a study's records: manipulation time (inserted trials) and effort.
pub fn study_inferences(config: &StudyConfig, records: &[TrialRecord]) -> Vec<Inference> {
    vec![
        infer(config, records, "Manipulation time (s)", |m| if m.success { m.manipulation_time_s } else { None }),
        infer(config, records, "Effort ∫‖F_hand‖dt (N·s), the workload proxy", |m| Some(m.effort_n_s)),
    ]
}

/// Why a trial is in the forces figure.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FigureTrial {
    /// The median manipulation time of the condition's inserted trials (the lower of the two
    /// middle ones for an even count; ties by trial id).
    MedianTime,
    /// The median trial's forces were not kept (a folder from before every trial kept its
    /// forces): the first trial in plan order whose forces were.
    FirstKept,
}

impl FigureTrial {
    pub fn describe(self) -> &'static str {
        match self {
            FigureTrial::MedianTime => "the median time",
            FigureTrial::FirstKept => "not the median: the first trial whose forces were kept",
        }
    }
}

/// The trial of each condition (in `conditions`' order) the forces figure shows: the median-time
/// inserted one if `out/forces/` holds its forces, else the first one that does; a condition
/// with neither is left out.
pub fn forces_figure_trials<'r>(out: &Path, conditions: &[Condition], records: &'r [TrialRecord]) -> Vec<(&'r TrialRecord, FigureTrial)> {
    let kept = |r: &TrialRecord| vfbench_study::study::forces_path(out, &r.plan.id).exists();
    let mut chosen = Vec::new();
    for &c in conditions {
        let of_c: Vec<&TrialRecord> = records.iter().filter(|r| r.plan.condition == c).collect();
        let mut inserted: Vec<(f64, &TrialRecord)> = of_c
            .iter()
            .filter_map(|r| r.metrics.as_ref().filter(|m| m.success).and_then(|m| m.manipulation_time_s).map(|t| (t, *r)))
            .filter(|(t, _)| t.is_finite())
            .collect();
        inserted.sort_by(|a, b| a.0.total_cmp(&b.0).then_with(|| a.1.plan.id.cmp(&b.1.plan.id)));
        match inserted.get(inserted.len().saturating_sub(1) / 2).map(|(_, r)| *r).filter(|r| kept(r)) {
            Some(median) => chosen.push((median, FigureTrial::MedianTime)),
            None => {
                if let Some(first) = of_c.into_iter().find(|r| kept(r)) {
                    chosen.push((first, FigureTrial::FirstKept));
                }
            }
        }
    }
    chosen
}

/// Removes the kept forces of every trial of `out/forces/` but the figure's (once a study is
/// complete the others are not read again; 0.5 MB each).
fn prune_forces(out: &Path, chosen: &[(&TrialRecord, FigureTrial)]) -> Result<()> {
    let keep: std::collections::BTreeSet<std::path::PathBuf> =
        chosen.iter().map(|(r, _)| vfbench_study::study::forces_path(out, &r.plan.id)).collect();
    let Ok(entries) = std::fs::read_dir(out.join("forces")) else { return Ok(()) };
    for e in entries {
        let path = e?.path();
        if path.extension().is_some_and(|x| x == "json") && !keep.contains(&path) {
            std::fs::remove_file(&path).with_context(|| format!("removing {}", path.display()))?;
        }
    }
    Ok(())
}

fn make_figures(out: &Path, config: &StudyConfig, records: &[TrialRecord], summary: &[ConditionSummary]) -> Result<Vec<String>> {
    use vfbench_controller::manifold::Pose;
    use vfbench_controller::moe::{gate, MoeParams};
    let mut names = Vec::new();
    let groups: Vec<(Condition, Vec<f64>)> = summary
        .iter()
        .map(|s| {
            let times = records
                .iter()
                .filter(|r| r.plan.condition == s.condition)
                .filter_map(|r| r.metrics.as_ref())
                .filter(|m| m.success)
                .filter_map(|m| m.manipulation_time_s)
                .collect();
            (s.condition, times)
        })
        .collect();
    crate::figures::manipulation_time_boxplot(&out.join("manipulation_time.png"), &groups)?;
    names.push("manipulation_time.png".to_string());

    // The forces the trials kept while they ran (`study.rs`): each condition's median-time trial.
    let chosen = forces_figure_trials(out, &summary.iter().map(|s| s.condition).collect::<Vec<_>>(), records);
    prune_forces(out, &chosen)?;
    let mut traces = Vec::new();
    for (r, which) in chosen {
        match vfbench_study::study::read_forces(out, &r.plan.id) {
            Ok(forces) => {
                let time = r.metric(|m| m.manipulation_time_s).flatten().unwrap_or(f64::NAN);
                traces.push((r.plan.condition, format!("{} ({}, {time:.1} s; {})", r.plan.id, r.reason(), which.describe()), forces));
            }
            Err(e) => log::warn!("forces figure without {}: {e:#}", r.plan.id),
        }
    }
    if !traces.is_empty() {
        crate::figures::forces_over_trial(&out.join("forces.png"), &traces)?;
        names.push("forces.png".to_string());
    }

    // Fig. 5 with the board's connector poses (from the model's constants): the paper's
    // l = 6 cm and the study's.
    let sockets = vfbench_trial::geometry::analytic_sockets();
    let labels: Vec<(char, f64, f64)> = sockets.iter().map(|(l, p)| (*l, p.position.x, p.position.y)).collect();
    let b = vfbench_sim::models::cubesat::BACKPLANE_POS_M;
    let weights = |params: MoeParams| {
        let sockets = sockets.clone();
        move |x: f64, y: f64| {
            sockets
                .iter()
                .map(|(_, mu)| gate(&Pose::new(nalgebra::Vector3::new(x, y, mu.position.z), mu.rotation), mu, &params))
                .fold(0.0, f64::max)
        }
    };
    let paper = MoeParams::default();
    let mut ours = MoeParams::default();
    ours.gating_lengths[0] = config.trial.gating_length_xy_m;
    ours.gating_lengths[1] = config.trial.gating_length_xy_m;
    let panels: Vec<crate::figures::Panel> = vec![
        (format!("max h_m, l = {:.0} mm (paper)", paper.gating_lengths[0] * 1e3), Box::new(weights(paper))),
        (format!("max h_m, l = {:.0} mm (study)", ours.gating_lengths[0] * 1e3), Box::new(weights(ours))),
    ];
    crate::figures::gating_map(&out.join("gating_map.png"), (b[0], b[1]), 0.06, &labels, &panels)?;
    names.push("gating_map.png".to_string());
    Ok(names)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The fitted-or-predicted sentence of a study's report, for its configuration.
    fn fitted_sentence(c: &StudyConfig) -> String {
        let mut s = String::new();
        fitted_and_settings_md(&mut s, c);
        s.lines().find(|l| l.starts_with("Fitted or predicted")).unwrap_or_default().to_string()
    }

    #[test]
    fn the_report_says_what_was_fitted_for_each_operator() {
        let v2 = StudyConfig::default();
        assert!(fitted_sentence(&v2).contains("Fitts slope b = 3.857 s/bit"), "{}", fitted_sentence(&v2));
        let mut v3 = StudyConfig::default();
        v3.trial.operator_motor = vfbench_trial::operator::MotorModel::Literature;
        v3.trial.operator_perception = vfbench_trial::operator::PerceptionMode::ConsoleViews;
        let predicted = fitted_sentence(&v3);
        assert!(predicted.contains("nothing was fitted") && predicted.contains("console's views"), "{predicted}");
        v3.trial.calibration.look_dwell_s = 1.25;
        let calibrated = fitted_sentence(&v3);
        assert!(calibrated.contains("the look dwell = 1.250 s") && calibrated.contains("fit's replication"), "{calibrated}");
    }

    /// VI-D's pull is averaged over the inserted trials only (the paper's number describes
    /// insertions), with their count; the all-trials mean stays in the summary.
    #[test]
    fn the_pull_at_the_target_is_averaged_over_the_inserted_trials() {
        let config = StudyConfig {
            participants: 4,
            trials_per_condition: 1,
            conditions: vec![Condition::ProbMultiModal],
            floor: Vec::new(),
            ..StudyConfig::default()
        };
        let records: Vec<TrialRecord> = config
            .plan()
            .into_iter()
            .map(|plan| {
                // Participants 1–3 insert with a pull of 0.01, 0.02, 0.03 N; 4 times out at 0.5 N.
                let success = plan.participant < 4;
                let pull = if success { 0.01 * plan.participant as f64 } else { 0.5 };
                let metrics = Metrics { success, trajectory_force_at_target_n: Some(pull), ..Metrics::default() };
                TrialRecord { plan, metrics: Some(metrics), failure: None, costs: None, wall_time_s: 0.0, reused_from: None, made_by: None }
            })
            .collect();
        let row = &summarise(&config.conditions, &records)[0];
        assert_eq!(row.trajectory_force_at_target_inserted, 3);
        assert!((row.trajectory_force_at_target_inserted_mean_n.unwrap() - 0.02).abs() < 1e-12);
        assert!((row.trajectory_force_at_target_mean_n.unwrap() - 0.14).abs() < 1e-12);
        let mut md = String::new();
        physical_md(&mut md, std::slice::from_ref(row));
        assert!(md.contains("| 0.0200 (3) |"), "{md}");
    }

    /// The settings the paper does not give are declared with this study's values: the fixtures'
    /// source, the wrench bound, the start and the time limit.
    #[test]
    fn the_report_declares_the_settings_the_paper_does_not_give() {
        let mut kept = String::new();
        settings_md(&mut kept, &StudyConfig::default());
        assert!(kept.contains("committed pair of models/fixtures/") && kept.contains("made P = 2 fail"), "{kept}");
        assert!(kept.contains("bounded at 15 N and 4 N·m") && kept.contains("same pose in every trial, 200 mm"), "{kept}");
        assert!(kept.contains("within 90 s"), "{kept}");
        let mut c = StudyConfig { trajectory_fixture_sets: 5, ..StudyConfig::default() };
        c.trial.start_spread_m = 0.05;
        c.trial.time_limit_s = 60.0;
        let mut sets = String::new();
        settings_md(&mut sets, &c);
        assert!(sets.contains("5 pairs") && sets.contains("sets/1–5") && sets.contains("((p − 1) mod 5) + 1"), "{sets}");
        assert!(sets.contains("disc of 50 mm radius") && sets.contains("within 60 s"), "{sets}");
        assert!(!sets.contains("  "), "a run of spaces: {sets}");
    }

    /// Participants 1 and 3 use set 1 and insert in 10 and 20 s; 2 and 4 use set 2 and fail: the
    /// per-set table says so, and a study without sets has no such table.
    #[test]
    fn trials_are_counted_under_their_participants_fixture_set() {
        let config = StudyConfig {
            participants: 4,
            trials_per_condition: 1,
            conditions: vec![Condition::ProbMultiModal],
            floor: Vec::new(),
            trajectory_fixture_sets: 2,
            ..StudyConfig::default()
        };
        let records: Vec<TrialRecord> = config
            .plan()
            .into_iter()
            .map(|plan| {
                let success = plan.participant % 2 == 1;
                let metrics = Metrics {
                    success,
                    manipulation_time_s: success.then_some(10.0 * plan.participant.div_ceil(2) as f64),
                    ..Metrics::default()
                };
                TrialRecord { plan, metrics: Some(metrics), failure: None, costs: None, wall_time_s: 0.0, reused_from: None, made_by: None }
            })
            .collect();
        assert_eq!(by_fixture_set(&config, &records, Condition::ProbMultiModal, 1), (2, 2, 15.0));
        let (inserted, trials, time) = by_fixture_set(&config, &records, Condition::ProbMultiModal, 2);
        assert_eq!((inserted, trials), (0, 2));
        assert!(time.is_nan());
        let mut md = String::new();
        fixture_sets_md(&mut md, &config, &records);
        assert!(md.contains("| prob-multi-modal | towards E | 2/2, 15.0 | 0/2, "), "{md}");
        assert!(!md.contains("  "), "a run of spaces in the paragraph: {md}");
        let mut none = String::new();
        fixture_sets_md(&mut none, &StudyConfig { trajectory_fixture_sets: 0, ..config }, &records);
        assert!(none.is_empty());
    }
}
