//! Whether the study's conclusions depend on who the operators are (`vfbench sensitivity`):
//! the default study design run on each operator population (`operator/population.rs`), with,
//! per population, Table I and for every pair of conditions the difference in time, effort,
//! jams and success with a 95 % bootstrap interval over participants; then which conclusions
//! keep their sign in every population, which flip, and which of the paper's qualitative claims
//! hold everywhere.
//!
//! A difference is *resolved* when its interval excludes zero. Across populations a
//! conclusion **holds** (resolved the same way everywhere), holds *partly* (resolved the same
//! way in some, unresolved in others), **flips** (resolved in opposite directions in two
//! populations) or stays unresolved everywhere.

use std::fmt::Write as _;

use serde::Serialize;

use vfbench_report::report::{fmt, infer, summarise, ConditionSummary};
use vfbench_report::stats::{cluster_interval, cluster_interval_with_mc_error, interval_mc_error, mean};
use vfbench_study::study::{StudyConfig, TrialRecord};
use vfbench_trial::condition::Condition;
use vfbench_trial::metrics::Metrics;

/// Participant resamples per interval, and their seed (intervals are reproducible).
pub const RESAMPLES: usize = 2000;
/// The bootstrap's seed.
pub const BOOTSTRAP_SEED: u64 = 1;

/// A measure compared between conditions; each is a statistic of the pooled trials.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Measure {
    /// Mean manipulation time of the inserted trials (s).
    Time,
    /// Mean effort ∫‖F_hand‖dt over all trials (N·s).
    Effort,
    /// Jams per trial.
    Jams,
    /// Fraction of trials inserted.
    Success,
}

impl Measure {
    /// Every measure.
    pub const ALL: [Measure; 4] = [Measure::Time, Measure::Effort, Measure::Jams, Measure::Success];

    /// The measure's name in tables.
    pub fn name(self) -> &'static str {
        match self {
            Measure::Time => "time s",
            Measure::Effort => "effort N·s",
            Measure::Jams => "jams / trial",
            Measure::Success => "inserted fraction",
        }
    }

    /// The measure over trials (NaN where undefined: a mean time without an insertion).
    pub fn of(self, trials: &[&Metrics]) -> f64 {
        let over = |f: &dyn Fn(&Metrics) -> f64| mean(&trials.iter().map(|m| f(m)).collect::<Vec<f64>>());
        match self {
            Measure::Time => mean(&trials.iter().filter(|m| m.success).filter_map(|m| m.manipulation_time_s).collect::<Vec<f64>>()),
            Measure::Effort => over(&|m| m.effort_n_s),
            Measure::Jams => over(&|m| m.jams as f64),
            Measure::Success => over(&|m| if m.success { 1.0 } else { 0.0 }),
        }
    }
}

/// How a difference a − b is resolved by its interval.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Sign {
    /// The interval lies above zero: a is higher.
    Higher,
    /// Below zero: a is lower.
    Lower,
    /// The interval contains zero (or is undefined).
    Unresolved,
}

impl Sign {
    /// The sign an interval resolves.
    pub fn of_interval((lo, hi): (f64, f64)) -> Sign {
        if lo > 0.0 {
            Sign::Higher
        } else if hi < 0.0 {
            Sign::Lower
        } else {
            Sign::Unresolved
        }
    }

    fn symbol(self) -> &'static str {
        match self {
            Sign::Higher => "+",
            Sign::Lower => "−",
            Sign::Unresolved => "0",
        }
    }
}

/// A − b of one measure in one population.
#[derive(Debug, Clone, Serialize)]
pub struct Difference {
    /// The first condition.
    pub a: Condition,
    /// The second.
    pub b: Condition,
    /// The measure.
    pub measure: Measure,
    /// a − b.
    pub estimate: f64,
    /// 95 % percentile interval over participant resamples.
    pub ci: (f64, f64),
    /// The Monte-Carlo error of the interval's bounds: their SD over [`MC_REPEATS`] other
    /// resampling seeds (`stats::interval_mc_error`).
    pub mc_error: f64,
    /// The sign its interval resolves.
    pub sign: Sign,
}

impl Difference {
    /// A resolved sign whose bound nearest 0 lies within two Monte-Carlo errors of it: another
    /// resampling seed could leave the interval containing 0.
    pub fn is_fragile(&self) -> bool {
        self.sign != Sign::Unresolved && self.ci.0.abs().min(self.ci.1.abs()) < 2.0 * self.mc_error
    }
}

/// Resampling seeds besides [`BOOTSTRAP_SEED`] over which a difference's bounds are recomputed
/// for their Monte-Carlo error.
pub const MC_REPEATS: usize = 10;

/// One condition's measures with their intervals.
#[derive(Debug, Clone, Serialize)]
pub struct ConditionEstimate {
    /// The condition.
    pub condition: Condition,
    /// (estimate, 95 % interval low, high).
    pub time_s: (f64, f64, f64),
    /// The Monte-Carlo error of the time's interval bounds (s).
    pub time_mc_error_s: f64,
    /// Inserted fraction: (estimate, low, high).
    pub success: (f64, f64, f64),
    /// The Monte-Carlo error of the inserted fraction's interval bounds.
    pub success_mc_error: f64,
}

/// One population's study, analysed.
#[derive(Debug, Clone, Serialize)]
pub struct PopulationResult {
    /// The population's name.
    pub population: String,
    /// The study folder, relative to the repository root.
    pub folder: String,
    /// Its study's revision.
    pub git_revision: String,
    /// Table I's rows.
    pub summary: Vec<ConditionSummary>,
    /// Per condition: the mean time and the inserted fraction with their 95 % intervals.
    pub estimates: Vec<ConditionEstimate>,
    /// Every pairwise difference.
    pub differences: Vec<Difference>,
    /// Table II's Fixture effect (Greenhouse–Geisser p) on time and on effort, over the
    /// counterbalanced conditions.
    pub fixture_time_p: Option<f64>,
    /// … and effort's.
    pub fixture_effort_p: Option<f64>,
}

impl PopulationResult {
    /// The difference a − b of `measure`, if computed.
    pub fn difference(&self, a: Condition, b: Condition, measure: Measure) -> Option<&Difference> {
        self.differences.iter().find(|d| d.a == a && d.b == b && d.measure == measure)
    }

    /// The sign of a − b, either way round.
    pub fn sign(&self, a: Condition, b: Condition, measure: Measure) -> Sign {
        if let Some(d) = self.difference(a, b, measure) {
            return d.sign;
        }
        match self.difference(b, a, measure).map(|d| d.sign) {
            Some(Sign::Higher) => Sign::Lower,
            Some(Sign::Lower) => Sign::Higher,
            _ => Sign::Unresolved,
        }
    }
}

/// Analyses one population's records: Table I, every pair's differences, Table II's p.
pub fn analyse(population: &str, folder: &str, git_revision: &str, config: &StudyConfig, records: &[TrialRecord]) -> PopulationResult {
    let conditions = config.all_conditions();
    let summary = summarise(&conditions, records);
    // One cluster per participant: their trials, every condition.
    let mut clusters: Vec<Vec<(Condition, Metrics)>> = vec![Vec::new(); config.participants];
    for r in records {
        if let (Some(m), Some(cluster)) = (&r.metrics, clusters.get_mut(r.plan.participant.wrapping_sub(1))) {
            cluster.push((r.plan.condition, m.clone()));
        }
    }
    let of = |trials: &[&(Condition, Metrics)], c: Condition, measure: Measure| {
        measure.of(&trials.iter().filter(|(k, _)| *k == c).map(|(_, m)| m).collect::<Vec<&Metrics>>())
    };
    let all: Vec<&(Condition, Metrics)> = clusters.iter().flatten().collect();
    let estimate = |c: Condition, measure: Measure| {
        let (lo, hi, mc) = cluster_interval_with_mc_error(&clusters, |pick| of(pick, c, measure), RESAMPLES, BOOTSTRAP_SEED, MC_REPEATS);
        ((of(&all, c, measure), lo, hi), mc)
    };
    let estimates = conditions
        .iter()
        .map(|&c| {
            let (time_s, time_mc_error_s) = estimate(c, Measure::Time);
            let (success, success_mc_error) = estimate(c, Measure::Success);
            ConditionEstimate { condition: c, time_s, time_mc_error_s, success, success_mc_error }
        })
        .collect();
    let mut differences = Vec::new();
    for (i, &a) in conditions.iter().enumerate() {
        for &b in &conditions[i + 1..] {
            for measure in Measure::ALL {
                let estimate = of(&all, a, measure) - of(&all, b, measure);
                let statistic = |pick: &[&(Condition, Metrics)]| of(pick, a, measure) - of(pick, b, measure);
                let ci = cluster_interval(&clusters, statistic, RESAMPLES, BOOTSTRAP_SEED);
                let mc_error = interval_mc_error(&clusters, statistic, RESAMPLES, BOOTSTRAP_SEED, MC_REPEATS);
                differences.push(Difference { a, b, measure, estimate, ci, mc_error, sign: Sign::of_interval(ci) });
            }
        }
    }
    let fixture_p = |inference: vfbench_report::report::Inference| {
        inference.anova.and_then(|rows| rows.into_iter().find(|r| r.source == "Fixture").map(|r| r.p_gg))
    };
    let time = infer(config, records, "time", |m| if m.success { m.manipulation_time_s } else { None });
    let effort = infer(config, records, "effort", |m| Some(m.effort_n_s));
    PopulationResult {
        population: population.to_string(),
        folder: folder.to_string(),
        git_revision: git_revision.to_string(),
        summary,
        estimates,
        differences,
        fixture_time_p: fixture_p(time),
        fixture_effort_p: fixture_p(effort),
    }
}

/// How one conclusion (a pair and a measure) fares across populations.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Verdict {
    /// Resolved the same way in every population.
    Holds,
    /// Resolved the same way in some, unresolved in the others.
    Partly,
    /// Resolved in opposite directions in two populations.
    Flips,
    /// Unresolved everywhere.
    Unresolved,
}

impl Verdict {
    /// The verdict of one conclusion's signs across populations.
    pub fn of(signs: &[Sign]) -> Verdict {
        let (up, down) = (signs.contains(&Sign::Higher), signs.contains(&Sign::Lower));
        let open = signs.contains(&Sign::Unresolved);
        match (up, down, open) {
            (true, true, _) => Verdict::Flips,
            (false, false, _) => Verdict::Unresolved,
            (_, _, true) => Verdict::Partly,
            _ => Verdict::Holds,
        }
    }

    fn text(self) -> &'static str {
        match self {
            Verdict::Holds => "holds",
            Verdict::Partly => "partly",
            Verdict::Flips => "**flips**",
            Verdict::Unresolved => "unresolved",
        }
    }
}

/// One conclusion across the populations.
#[derive(Debug, Clone, Serialize)]
pub struct Consistency {
    /// The first condition.
    pub a: Condition,
    /// The second.
    pub b: Condition,
    /// The measure.
    pub measure: Measure,
    /// One per population, in the results' order.
    pub signs: Vec<Sign>,
    /// The verdict.
    pub verdict: Verdict,
}

/// Every conclusion of the first population's pairs, across all populations.
pub fn consistency(results: &[PopulationResult]) -> Vec<Consistency> {
    let Some(first) = results.first() else { return Vec::new() };
    first
        .differences
        .iter()
        .map(|d| {
            let signs: Vec<Sign> = results.iter().map(|r| r.sign(d.a, d.b, d.measure)).collect();
            Consistency { a: d.a, b: d.b, measure: d.measure, verdict: Verdict::of(&signs), signs }
        })
        .collect()
}

/// A qualitative claim of the paper, checked per population.
#[derive(Debug, Clone, Serialize)]
pub struct Claim {
    /// The claim as the paper makes it.
    pub claim: &'static str,
    /// Where the paper makes it.
    pub source: &'static str,
    /// How it is checked here.
    pub test: &'static str,
    /// One per population (None: the population lacks a condition the test needs).
    pub holds: Vec<Option<bool>>,
}

/// The paper's qualitative claims that the simulation can check.
pub fn claims(results: &[PopulationResult]) -> Vec<Claim> {
    use Condition::*;
    let has = |r: &PopulationResult, cs: &[Condition]| cs.iter().all(|c| r.summary.iter().any(|s| s.condition == *c));
    let check = |cs: &'static [Condition], f: &dyn Fn(&PopulationResult) -> bool| -> Vec<Option<bool>> {
        results.iter().map(|r| has(r, cs).then(|| f(r))).collect()
    };
    vec![
        Claim {
            claim: "manipulation time does not differ between the three fixtures",
            source: "Table II (Fixture n.s.), VI-C",
            test: "Table II's Fixture effect on time, p ≥ .05 (Greenhouse–Geisser)",
            holds: check(&[ProbMultiModal, ProbVisualServoing, MultiModal], &|r| r.fixture_time_p.is_some_and(|p| p >= 0.05)),
        },
        Claim {
            claim: "probabilistic multi-modal keeps the baseline's performance despite the added flexibility",
            source: "abstract, VI-C",
            test: "prob-multi-modal − multi-modal: time not resolved higher, success not resolved lower",
            holds: check(&[ProbMultiModal, MultiModal], &|r| {
                r.sign(ProbMultiModal, MultiModal, Measure::Time) != Sign::Higher
                    && r.sign(ProbMultiModal, MultiModal, Measure::Success) != Sign::Lower
            }),
        },
        Claim {
            claim: "the baseline [3] demands less than probabilistic visual servoing, which gives no guidance towards the board",
            source: "VI-C (workload of Multi-Modal below Prob. Visual-Servoing)",
            test: "prob-visual-servoing − multi-modal: effort resolved higher",
            holds: check(&[ProbVisualServoing, MultiModal], &|r| r.sign(ProbVisualServoing, MultiModal, Measure::Effort) == Sign::Higher),
        },
        Claim {
            claim: "probabilistic multi-modal and the baseline [3] demand the same",
            source: "VI-C (no significant workload difference)",
            test: "prob-multi-modal − multi-modal: effort unresolved",
            holds: check(&[ProbMultiModal, MultiModal], &|r| r.sign(ProbMultiModal, MultiModal, Measure::Effort) == Sign::Unresolved),
        },
        Claim {
            claim: "without a fixture the insertion is harder than with any of the three",
            source: "VI-C (insertion \"not possible\" without fixtures)",
            test: "no-fixture − each fixture: success resolved lower or time resolved higher",
            holds: check(&[NoFixture, ProbMultiModal, ProbVisualServoing, MultiModal], &|r| {
                [ProbMultiModal, ProbVisualServoing, MultiModal]
                    .iter()
                    .all(|&c| r.sign(NoFixture, c, Measure::Success) == Sign::Lower || r.sign(NoFixture, c, Measure::Time) == Sign::Higher)
            }),
        },
    ]
}

/// The figure: per population, each condition's mean time and inserted fraction with their
/// intervals.
pub fn figure(path: &std::path::Path, results: &[PopulationResult]) -> anyhow::Result<()> {
    use vfbench_report::figures::{colour_of, interval_panels, IntervalPanel, IntervalSeries};
    let conditions: Vec<Condition> = results.first().map(|r| r.estimates.iter().map(|e| e.condition).collect()).unwrap_or_default();
    let series = |f: fn(&ConditionEstimate) -> (f64, f64, f64)| -> Vec<IntervalSeries> {
        conditions
            .iter()
            .map(|&c| IntervalSeries {
                name: c.name().to_string(),
                colour: colour_of(c),
                filled: c != Condition::NoFixture,
                points: results
                    .iter()
                    .map(|r| r.estimates.iter().find(|e| e.condition == c).map(f).unwrap_or((f64::NAN, f64::NAN, f64::NAN)))
                    .collect(),
            })
            .collect()
    };
    let time_max = results.iter().flat_map(|r| r.estimates.iter().map(|e| e.time_s.2)).filter(|v| v.is_finite()).fold(10.0, f64::max);
    let names: Vec<String> = results.iter().map(|r| r.population.clone()).collect();
    interval_panels(
        path,
        &[
            IntervalPanel {
                title: "Manipulation time (inserted trials)".into(),
                y_desc: "mean time s, 95 % CI over participants".into(),
                y_range: (0.0, time_max * 1.15),
                categories: names.clone(),
                series: series(|e| e.time_s),
                legend: plotters::prelude::SeriesLabelPosition::UpperRight,
            },
            IntervalPanel {
                title: "Inserted fraction".into(),
                y_desc: "fraction of trials, 95 % CI over participants".into(),
                y_range: (0.0, 1.05),
                categories: names,
                series: series(|e| e.success),
                legend: plotters::prelude::SeriesLabelPosition::LowerRight,
            },
        ],
    )
}

fn p_cell(p: Option<f64>) -> String {
    match p {
        Some(p) if p < 0.001 => "< .001".into(),
        Some(p) => format!("{p:.3}"),
        None => "–".into(),
    }
}

/// The sensitivity report.
pub fn markdown(results: &[PopulationResult], command: &str, wall_s: f64) -> String {
    let mut s = String::new();
    let _ = writeln!(s, "# Sensitivity of the study to the operator population\n");
    let _ = writeln!(
        s,
        "Command: `{command}` ({:.1} min of wall time in this pass; a population already run is read, not rerun). Each \
         population ran the default study design (15 participants × 3 trials × the three conditions, counterbalanced, \
         and the no-fixture floor) under the same study seed, so its participants have the same seeds and differ only \
         in the ranges they are drawn from (trial/src/operator/population.rs). Intervals: 95 % percentile \
         bootstrap over participants ({RESAMPLES} resamples, seed {BOOTSTRAP_SEED}); each difference's interval is \
         followed by the Monte-Carlo error of its bounds (their SD over {MC_REPEATS} other resampling seeds), and a \
         resolved sign whose bound nearest 0 is within two of those errors of it is marked fragile.\n",
        wall_s / 60.0
    );
    let _ = writeln!(s, "![sensitivity.png](sensitivity.png)\n\n*Per population, each condition's mean manipulation time and inserted fraction with 95 % bootstrap intervals over participants (hollow: no fixture).*\n");
    table_i_md(&mut s, results);
    claims_md(&mut s, results);
    differences_md(&mut s, results);
    s
}

/// Table I per population, with Table II's Fixture p values.
fn table_i_md(s: &mut String, results: &[PopulationResult]) {
    let _ = writeln!(s, "## Table I per population\n");
    let _ = writeln!(
        s,
        "| population | condition | inserted | time mean (SD) s | effort mean N·s | jams / trial | align s | Fixture p (time) | Fixture p (effort) |\n|---|---|---:|---:|---:|---:|---:|---:|---:|"
    );
    for r in results {
        for (i, row) in r.summary.iter().enumerate() {
            let (pt, pe) = if i == 0 { (p_cell(r.fixture_time_p), p_cell(r.fixture_effort_p)) } else { (String::new(), String::new()) };
            let _ = writeln!(
                s,
                "| {} | {} | {}/{} | {} ({}) | {} | {} | {} | {pt} | {pe} |",
                if i == 0 { r.population.as_str() } else { "" },
                row.condition.name(),
                row.inserted,
                row.trials,
                fmt(row.time_mean_s, 1),
                fmt(row.time_sd_s, 1),
                fmt(row.effort_mean_n_s, 1),
                fmt(row.jams_per_trial, 2),
                fmt(row.phase_mean_s.align, 1),
            );
        }
    }
}

/// The paper's qualitative claims per population, and every pairwise conclusion's sign.
fn claims_md(s: &mut String, results: &[PopulationResult]) {
    let _ = writeln!(s, "\n## The paper's qualitative claims\n");
    let names: Vec<&str> = results.iter().map(|r| r.population.as_str()).collect();
    let _ = writeln!(s, "| claim | source | test | {} | in all |\n|---|---|---|{}---|", names.join(" | "), "---|".repeat(names.len()));
    for c in claims(results) {
        let cells: Vec<&str> = c
            .holds
            .iter()
            .map(|h| match h {
                Some(true) => "yes",
                Some(false) => "**no**",
                None => "–",
            })
            .collect();
        let all = c.holds.iter().all(|h| *h == Some(true));
        let _ = writeln!(s, "| {} | {} | {} | {} | {} |", c.claim, c.source, c.test, cells.join(" | "), if all { "yes" } else { "**no**" });
    }
    let _ = writeln!(
        s,
        "\n## Every pairwise conclusion across populations\n\nSign of a − b per population: + (interval above 0), − (below), \
         0 (contains 0). Verdict: holds (same resolved sign everywhere), partly (same sign where resolved), **flips** \
         (opposite resolved signs), unresolved.\n"
    );
    let _ = writeln!(s, "| a − b | measure | {} | verdict |\n|---|---|{}---|", names.join(" | "), "---|".repeat(names.len()));
    for c in consistency(results) {
        let signs: Vec<&str> = c.signs.iter().map(|x| x.symbol()).collect();
        let _ = writeln!(s, "| {} − {} | {} | {} | {} |", c.a.name(), c.b.name(), c.measure.name(), signs.join(" | "), c.verdict.text());
    }
}

/// Each population's differences with their intervals and Monte-Carlo errors.
fn differences_md(s: &mut String, results: &[PopulationResult]) {
    let _ = writeln!(s, "\n## Differences with their intervals\n");
    for r in results {
        let _ = writeln!(s, "### {}\n\n`{}` at revision `{}`\n", r.population, r.folder, r.git_revision);
        let _ = writeln!(s, "| a − b | measure | estimate | 95 % CI | ± MC error | |\n|---|---|---:|---:|---:|---|");
        for d in &r.differences {
            let dec = if matches!(d.measure, Measure::Success | Measure::Jams) { 2 } else { 1 };
            let _ = writeln!(
                s,
                "| {} − {} | {} | {} | [{}, {}] | {} | {} |",
                d.a.name(),
                d.b.name(),
                d.measure.name(),
                fmt(d.estimate, dec),
                fmt(d.ci.0, dec),
                fmt(d.ci.1, dec),
                fmt(d.mc_error, dec + 1),
                if d.is_fragile() { "fragile" } else { "" }
            );
        }
        let _ = writeln!(s);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_sign_is_fragile_when_its_bound_is_within_two_mc_errors_of_zero() {
        let d = |ci: (f64, f64), mc_error: f64| Difference {
            a: Condition::ProbMultiModal,
            b: Condition::NoFixture,
            measure: Measure::Time,
            estimate: (ci.0 + ci.1) / 2.0,
            ci,
            mc_error,
            sign: Sign::of_interval(ci),
        };
        assert!(d((0.1, 5.0), 0.1).is_fragile(), "0.1 from 0 with an error of 0.1");
        assert!(!d((0.3, 5.0), 0.1).is_fragile(), "three errors from 0");
        assert!(d((-5.0, -0.15), 0.1).is_fragile(), "the upper bound of a negative difference");
        assert!(!d((-1.0, 1.0), 5.0).is_fragile(), "an unresolved sign is not fragile");
    }

    #[test]
    fn verdicts_follow_the_signs() {
        use Sign::*;
        assert_eq!(Verdict::of(&[Higher, Higher]), Verdict::Holds);
        assert_eq!(Verdict::of(&[Higher, Unresolved]), Verdict::Partly);
        assert_eq!(Verdict::of(&[Higher, Lower, Unresolved]), Verdict::Flips);
        assert_eq!(Verdict::of(&[Unresolved, Unresolved]), Verdict::Unresolved);
        assert_eq!(Sign::of_interval((0.1, 2.0)), Higher);
        assert_eq!(Sign::of_interval((-2.0, -0.1)), Lower);
        assert_eq!(Sign::of_interval((-0.1, 2.0)), Unresolved);
        assert_eq!(Sign::of_interval((f64::NAN, f64::NAN)), Unresolved);
    }

    fn record(participant: usize, condition: Condition, success: bool, time_s: f64, effort_n_s: f64) -> TrialRecord {
        let mut r = TrialRecord::template();
        r.plan.participant = participant;
        r.plan.condition = condition;
        r.plan.id = format!("p{participant}-{}", condition.name());
        r.failure = None;
        r.metrics = Some(Metrics { success, manipulation_time_s: success.then_some(time_s), effort_n_s, ..Metrics::default() });
        r
    }

    #[test]
    fn a_clear_difference_is_resolved_and_its_estimate_is_the_pooled_one() {
        // Ten participants: the first condition takes 10 s + p, the second 20 s + p; effort equal
        // up to noise of either sign. Reference values by hand: time difference −10 s exactly.
        let config = StudyConfig {
            participants: 10,
            trials_per_condition: 1,
            conditions: vec![Condition::ProbMultiModal, Condition::MultiModal],
            floor: Vec::new(),
            ..StudyConfig::default()
        };
        let mut records = Vec::new();
        for p in 1..=10 {
            let wobble = if p % 2 == 0 { 1.0 } else { -1.0 };
            records.push(record(p, Condition::ProbMultiModal, true, 10.0 + p as f64, 50.0 + wobble));
            records.push(record(p, Condition::MultiModal, true, 20.0 + p as f64, 50.0 - wobble));
        }
        let r = analyse("test", "none", "none", &config, &records);
        let time = r.difference(Condition::ProbMultiModal, Condition::MultiModal, Measure::Time).expect("pair");
        assert!((time.estimate + 10.0).abs() < 1e-9);
        assert_eq!(time.sign, Sign::Lower);
        assert_eq!(r.sign(Condition::MultiModal, Condition::ProbMultiModal, Measure::Time), Sign::Higher);
        let effort = r.difference(Condition::ProbMultiModal, Condition::MultiModal, Measure::Effort).expect("pair");
        assert!(effort.estimate.abs() < 1e-9);
        assert_eq!(effort.sign, Sign::Unresolved);
        assert_eq!(r.sign(Condition::ProbMultiModal, Condition::MultiModal, Measure::Success), Sign::Unresolved);
    }
}
