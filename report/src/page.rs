//! report.md, the study's page: its provenance, Table I beside the paper's with what was fitted,
//! the settings the paper does not give, the physical measures and where the time goes, the
//! trajectory fixture sets, Table II and the figures.

use std::fmt::Write as _;

use crate::inference::Inference;
use crate::stats::mean;
use crate::summary::{ConditionSummary, PAPER_TABLE_I, PAPER_TABLE_II};
use vfbench_study::study::{StudyConfig, StudyManifest, TrialRecord};
use vfbench_trial::condition::Condition;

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

/// "[low, high] ±e": an interval with the Monte-Carlo error of its bounds, the error to one
/// decimal more than the bounds.
pub fn fmt_ci_mc(low: f64, high: f64, mc_error: f64, decimals: usize) -> String {
    format!("[{}, {}] ±{}", fmt(low, decimals), fmt(high, decimals), fmt(mc_error, decimals + 1))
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
         `trials.jsonl`. This page was written from the records by a binary built at `{}`; the runs that made the \
         trials are named in their records (`vfbench passes`).\n",
        manifest.command,
        manifest.git_revision,
        if manifest.git_dirty { " (uncommitted changes)" } else { "" },
        manifest.started_utc,
        c.participants,
        c.conditions.len(),
        c.trials_per_condition,
        c.seed,
        wall_s / 60.0,
        records_wall_s / 60.0,
        vfbench_study::provenance::BINARY_REVISION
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
            "from a point drawn uniformly in a disc of {:.0} mm radius around one {:.0} mm above the board",
            c.trial.start_spread_m * 1e3,
            c.trial.start_height_m * 1e3
        )
    } else {
        format!("from the same pose in every trial, {:.0} mm above the board", c.trial.start_height_m * 1e3)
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
/// The false-fixture impulse per condition, for studies whose records measured it.
fn false_fixture_md(s: &mut String, summary: &[ConditionSummary]) {
    if summary.iter().all(|r| r.false_fixture_impulse_mean_n_s.is_none()) {
        return;
    }
    let _ = writeln!(
        s,
        "\nThe false-fixture impulse: ∫ the fixture force pointing at a socket other than the operator's target dt \
         (N·s; trial/src/false_pull.rs), mean and largest over the trials that ran. P = 2's and ref. [3]'s trajectory \
         fixtures lead to E while the target is F, and count.\n"
    );
    let _ = writeln!(s, "| condition | false-fixture impulse mean N·s | largest N·s |\n|---|---:|---:|");
    for row in summary {
        let _ = writeln!(
            s,
            "| {} | {} | {} |",
            row.condition.name(),
            row.false_fixture_impulse_mean_n_s.map(|v| fmt(v, 2)).unwrap_or("–".into()),
            row.false_fixture_impulse_max_n_s.map(|v| fmt(v, 2)).unwrap_or("–".into()),
        );
    }
}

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
    false_fixture_md(s, summary);
    crate::link_summary::link_md(s, summary.iter().map(|r| (r.condition.name(), r.trials, r.link.as_ref())));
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::summary::summarise;
    use vfbench_trial::metrics::Metrics;

    /// The fitted-or-predicted sentence of a study's report, for its configuration.
    fn fitted_sentence(c: &StudyConfig) -> String {
        let mut s = String::new();
        fitted_and_settings_md(&mut s, c);
        s.lines().find(|l| l.starts_with("Fitted or predicted")).unwrap_or_default().to_string()
    }

    #[test]
    fn the_report_says_what_was_fitted_for_each_operator() {
        let mut v2 = StudyConfig::default();
        v2.trial.operator_motor = vfbench_trial::operator::MotorModel::FittedFitts;
        v2.trial.operator_perception = vfbench_trial::operator::PerceptionMode::ErrorModel;
        assert!(fitted_sentence(&v2).contains("Fitts slope b = 3.857 s/bit"), "{}", fitted_sentence(&v2));
        // The default study is operator v3's: nothing fitted.
        let mut v3 = StudyConfig::default();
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
                TrialRecord::of_metrics(plan, metrics, 0.0)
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
        // Operator v2's study: the committed pair, the fixed start.
        let mut v2 = StudyConfig { trajectory_fixture_sets: 0, ..StudyConfig::default() };
        v2.trial.start_spread_m = 0.0;
        let mut kept = String::new();
        settings_md(&mut kept, &v2);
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
                TrialRecord::of_metrics(plan, metrics, 0.0)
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
