//! The comparison of fixture designs (`vfbench designs`, results/designs/): the default study
//! design with every registered design as a counterbalanced condition, the flexibility
//! experiment over the same designs, and every design's difference from the paper's two
//! probabilistic conditions with participant-bootstrap intervals.
//!
//! Both parts are plain studies (`study.rs`); trials that results/study and results/flexibility
//! already hold (same configuration and seeds) are taken from them (`RunOptions::reuse`), so only
//! the other designs' trials run.

use std::fmt::Write as _;

use serde::Serialize;

use crate::flexibility;
use crate::sensitivity::{Measure, PopulationResult};
use vfbench_report::report::{fmt, fmt_ci_mc};
use vfbench_study::study::StudyConfig;
use vfbench_trial::condition::Condition;

/// Which designs a comparison runs: the RA-L paper's family (`results/operator-v3/designs`) or
/// the follow-up's (arXiv 2506.10239, `results/framework`), each with the paper's two
/// probabilistic conditions as its references.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, serde::Deserialize, clap::ValueEnum)]
#[serde(rename_all = "kebab-case")]
pub enum Family {
    /// Every registered design but the follow-up's (and those for full automation only).
    #[default]
    Paper,
    /// The follow-up's designs beside the paper's P = 2 and P = 1: its coupled-stiffness MoE, the
    /// DS with it, and all three (DS, adapted trajectory, coupled MoE).
    Framework,
}

impl Family {
    /// The designs compared (no fixture is the floor, not a design).
    pub fn designs(self) -> Vec<Condition> {
        match self {
            Family::Paper => Condition::ALL
                .iter()
                .copied()
                .filter(|c| *c != Condition::NoFixture && !Condition::FRAMEWORK.contains(c) && !Condition::AUTOMATION.contains(c))
                .collect(),
            Family::Framework => REFERENCES.iter().copied().chain(Condition::FRAMEWORK).collect(),
        }
    }
}

/// The designs of the paper's family (see [`Family::designs`]).
pub fn designs() -> Vec<Condition> {
    Family::Paper.designs()
}

/// A study design (the default one: 15 participants × 3 trials, counterbalanced by a Williams
/// design, the no-fixture floor) over a family's designs, with `base`'s settings.
pub fn study(base: &StudyConfig, family: Family) -> StudyConfig {
    StudyConfig { conditions: family.designs(), ..base.clone() }
}

/// The flexibility experiment over a family's designs, with the study's settings (the literal
/// variant is the paper's conditions' question, answered in results/flexibility).
pub fn flexibility_design(base: &StudyConfig, family: Family) -> flexibility::Design {
    flexibility::Design {
        conditions: family.designs(),
        variants: vec![flexibility::Variant::Study],
        base: base.clone(),
        ..flexibility::Design::default()
    }
}

/// The paper's two probabilistic conditions, against which every design is compared.
pub const REFERENCES: [Condition; 2] = [Condition::ProbMultiModal, Condition::ProbVisualServoing];

/// The designs comparison: the study over every design and the switch experiment.
#[derive(Debug, Clone, Serialize)]
pub struct Comparison {
    /// The default study design over the designs, with intervals and differences.
    pub study: PopulationResult,
    /// The switch experiment's rows.
    pub flexibility: Vec<flexibility::Row>,
}

/// What each design trades, in a sentence per design (the page's discussion reads the numbers
/// against these mechanisms).
pub fn mechanism(c: Condition) -> &'static str {
    match c {
        Condition::ProbMultiModal => {
            "MoE over every tracked connector, stiffness from its precision (11), fused with the trajectory fixture towards E by (16)"
        }
        Condition::ProbVisualServoing => "the MoE alone: stiffness from the precision, no trajectory",
        Condition::MultiModal => {
            "one programmed target (F) and a hand-designed switch to a trajectory towards F: cannot follow a change of mind"
        }
        Condition::ConstantStiffness => {
            "the MoE with full stiffness whatever the precision: pulls hard while the detections are still vague"
        }
        Condition::LikelihoodLibrary => "demonstrated paths only, no vision: guides where the demonstrations went",
        Condition::HardSwitch => "the nearest connector's spring alone; a switch is paid for by an energy tank",
        Condition::ScaledSum => "every connector's spring at once, scaled by distance, not normalised: neighbours pull against each other",
        Condition::NoFixture => "nothing: the operator's own perception and motor noise",
        Condition::FrameworkVisualServoing => {
            "the MoE with the follow-up's coupled stiffness: free along the geodesic between detections, stiff across it"
        }
        Condition::FrameworkDsVisualServoing => {
            "a velocity field learnt from the approaches to E pushes the robot along them, the coupled MoE takes over near the detections"
        }
        Condition::FrameworkSemiAutomated => {
            "the velocity field, the trajectory to E faded out by distance (34), and the coupled MoE, in one product"
        }
        Condition::FrameworkAutomatedTrajectory => {
            "the trajectory to F at 3000 N/m pushed along its demonstrated direction (35)–(36): full automation of the approach, no vision"
        }
    }
}

/// designs.md.
pub fn markdown(c: &Comparison, family: Family, command: &str, wall_s: f64) -> String {
    let mut s = String::new();
    let (title, over) = match family {
        Family::Paper => ("Fixture designs on one simulated study", "every registered fixture design"),
        Family::Framework => (
            "The follow-up's fixture designs on one simulated study",
            "the follow-up's designs (arXiv 2506.10239: its coupled-stiffness MoE, the dynamical-system fixture with it, and both with the adapted trajectory fixture) and the paper's P = 2 and P = 1",
        ),
    };
    let _ = writeln!(s, "# {title}\n");
    let _ = writeln!(
        s,
        "Command: `{command}` ({:.1} min of wall time in this pass; trials already held by the reused folders are taken \
         from them). The study: the default design (15 participants × 3 trials) over {over}, \
         counterbalanced by a Williams design, then the no-fixture floor; study folder `{}` at revision `{}`. \
         Intervals: 95 % percentile bootstrap over participants ({} resamples), each followed by the Monte-Carlo \
         error of its bounds (their SD over {} other resampling seeds).\n",
        wall_s / 60.0,
        c.study.folder,
        c.study.git_revision,
        crate::sensitivity::RESAMPLES,
        crate::sensitivity::MC_REPEATS,
    );
    table_i_md(&mut s, c);
    let p = |v: Option<f64>| v.map(|p| format!("{p:.3}")).unwrap_or_else(|| "–".into());
    let _ = writeln!(
        s,
        "\nTable II's Fixture effect over the designs (repeated-measures ANOVA, Greenhouse–Geisser): time p = {}, effort p = {}.\n",
        p(c.study.fixture_time_p),
        p(c.study.fixture_effort_p)
    );
    against_the_papers_md(&mut s, c);
    flexibility_md(&mut s, c);
    s
}

/// Table I over the designs, with participant-bootstrap intervals.
fn table_i_md(s: &mut String, c: &Comparison) {
    let _ = writeln!(s, "## Table I over the designs\n");
    let _ = writeln!(
        s,
        "| design | what it does | inserted | 95 % CI | time mean (SD) s | 95 % CI | effort mean N·s | jams / trial | peak contact median N |\n|---|---|---:|---:|---:|---:|---:|---:|---:|"
    );
    for row in &c.study.summary {
        let e = c.study.estimates.iter().find(|e| e.condition == row.condition);
        let ci = |v: Option<((f64, f64, f64), f64)>, d: usize| v.map(|((_, lo, hi), mc)| fmt_ci_mc(lo, hi, mc, d)).unwrap_or_default();
        let _ = writeln!(
            s,
            "| {} | {} | {}/{} | {} | {} ({}) | {} | {} | {} | {} |",
            row.condition.name(),
            mechanism(row.condition),
            row.inserted,
            row.trials,
            ci(e.map(|e| (e.success, e.success_mc_error)), 2),
            fmt(row.time_mean_s, 1),
            fmt(row.time_sd_s, 1),
            ci(e.map(|e| (e.time_s, e.time_mc_error_s)), 1),
            fmt(row.effort_mean_n_s, 1),
            fmt(row.jams_per_trial, 2),
            fmt(row.peak_contact_median_n, 1),
        );
    }
}

/// Each design against the paper's two conditions: differences with their intervals and
/// Monte-Carlo errors.
fn against_the_papers_md(s: &mut String, c: &Comparison) {
    let _ = writeln!(s, "## Each design against the paper's\n");
    let _ = writeln!(
        s,
        "Design − reference, estimate [95 % CI] ± the Monte-Carlo error of its bounds (their SD over other resampling \
         seeds); **bold** where the interval excludes 0, *fragile* where it does so by less than two of those errors.\n\n| design | reference | time s | effort N·s | jams / trial | inserted fraction |\n|---|---|---:|---:|---:|---:|"
    );
    for reference in REFERENCES {
        for row in &c.study.summary {
            let d = row.condition;
            if d == reference || (REFERENCES.contains(&d) && reference == REFERENCES[1]) {
                continue;
            }
            let cells: Vec<String> = Measure::ALL
                .iter()
                .map(|&m| {
                    let (estimate, ci, x) = match (c.study.difference(d, reference, m), c.study.difference(reference, d, m)) {
                        (Some(x), _) => (x.estimate, x.ci, x),
                        (None, Some(x)) => (-x.estimate, (-x.ci.1, -x.ci.0), x),
                        (None, None) => return "–".into(),
                    };
                    let dec = if matches!(m, Measure::Success | Measure::Jams) { 2 } else { 1 };
                    let text = format!("{} [{}, {}]", fmt(estimate, dec), fmt(ci.0, dec), fmt(ci.1, dec));
                    let text = if ci.0 > 0.0 || ci.1 < 0.0 { format!("**{text}**") } else { text };
                    let fragile = if x.is_fragile() { " *fragile*" } else { "" };
                    format!("{text} ±{}{fragile}", fmt(x.mc_error, dec + 1))
                })
                .collect();
            let _ = writeln!(s, "| {} | {} | {} |", d.name(), reference.name(), cells.join(" | "));
        }
    }
}

/// The switch experiment's table.
fn flexibility_md(s: &mut String, c: &Comparison) {
    let _ = writeln!(s, "\n## Flexibility: a switch of target near the board\n");
    let _ = writeln!(
        s,
        "Every participant sets out for F and, once above it and aligning, switches to A, B or D (one trial per target and \
         design, the study's settings; `flexibility/`). Success: inserted into the new target within 90 s.\n\n\
         ![flexibility](flexibility/flexibility.png)\n\n| design | inserted | success 95 % CI | time after switch mean s | 95 % CI | by target | how the others ended |\n|---|---:|---:|---:|---:|---|---|"
    );
    for r in &c.flexibility {
        let _ = writeln!(
            s,
            "| {} | {}/{} | {} | {} | {} | {} | {} |",
            r.condition.name(),
            r.inserted,
            r.trials,
            fmt_ci_mc(r.success_ci.0, r.success_ci.1, r.success_ci_mc_error, 2),
            fmt(r.time_after_switch_mean_s, 1),
            fmt_ci_mc(r.time_after_switch_ci_s.0, r.time_after_switch_ci_s.1, r.time_after_switch_ci_mc_error_s, 1),
            r.by_target_cell(),
            r.failures_cell()
        );
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_framework_family_is_the_papers_two_and_the_follow_ups_three_with_their_trials_seeds() {
        let study = study(&StudyConfig::default(), Family::Framework);
        study.validate().expect("a valid study");
        assert_eq!(
            study.conditions,
            vec![
                Condition::ProbMultiModal,
                Condition::ProbVisualServoing,
                Condition::FrameworkVisualServoing,
                Condition::FrameworkDsVisualServoing,
                Condition::FrameworkSemiAutomated
            ]
        );
        flexibility_design(&StudyConfig::default(), Family::Framework).validate().expect("a valid flexibility design");
        // The paper's two keep the seeds of the default study's trials (so they are reused).
        let paper = StudyConfig::default().plan();
        for q in study.plan().iter().filter(|q| !Condition::FRAMEWORK.contains(&q.condition)) {
            let p = paper.iter().find(|p| p.id == q.id).expect("planned by the default study too");
            assert_eq!((p.seed, p.participant_seed), (q.seed, q.participant_seed), "{}", q.id);
        }
        // The page says which family it is.
        let c = Comparison { study: crate::sensitivity::analyse("designs", "x", "r", &study, &[]), flexibility: Vec::new() };
        assert!(markdown(&c, Family::Framework, "cmd", 0.0).starts_with("# The follow-up's fixture designs"));
        assert!(markdown(&c, Family::Paper, "cmd", 0.0).starts_with("# Fixture designs on one"));
    }

    #[test]
    fn the_comparison_plans_every_design_and_keeps_the_paper_conditions_trials() {
        let study = study(&StudyConfig::default(), Family::Paper);
        study.validate().expect("a valid study");
        assert_eq!(study.conditions.len(), Condition::ALL.len() - 1 - Condition::FRAMEWORK.len() - Condition::AUTOMATION.len());
        assert!(Condition::FRAMEWORK.iter().all(|c| !study.conditions.contains(c)));
        assert!(study.all_conditions().contains(&Condition::NoFixture));
        flexibility_design(&StudyConfig::default(), Family::Paper).validate().expect("a valid flexibility design");
        // The paper's conditions keep their seeds: their trials are results/study's.
        let paper = StudyConfig::default().plan();
        let all = study.plan();
        for p in &paper {
            let same = all.iter().find(|q| q.id == p.id).expect("every trial of the default study is planned");
            assert_eq!((same.seed, same.participant_seed), (p.seed, p.participant_seed));
        }
    }
}
