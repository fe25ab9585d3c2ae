//! The operator's calibration (`vfbench calibrate`): one named parameter, the population's mean
//! Fitts slope b, fitted so that the Multi-Modal baseline's mean manipulation time on a
//! *calibration population* equals the paper's 22.9 s (Table I, ref. [3]). The calibration
//! population is the study's design for that one condition under its own seed
//! ([`CALIBRATION_SEED`]), so none of its participants or trials is one of the study's: the
//! study's numbers, the baseline's included, are predictions. The SD of the time is not fitted;
//! its residual is reported.
//!
//! The fit is the secant method on r(b) = mean time(b) − 22.9 s (the mean grows with b: every
//! planned movement lasts a + b·bits), with the same seeds at every b (common random numbers),
//! stopped when |r| ≤ [`TOLERANCE_S`] or after [`MAX_EVALUATIONS`].

use anyhow::{bail, Result};
use serde::{Deserialize, Serialize};

use vfbench_report::report::PAPER_TABLE_I;
use vfbench_study::study::StudyConfig;
use vfbench_trial::condition::Condition;

pub use vfbench_trial::seeds::CALIBRATION_SEED;
/// The fit stops when the mean time is this close to the paper's (s): a tenth of the baseline's
/// bootstrap half-width over 15 participants (≈ 4 s in results/study).
pub const TOLERANCE_S: f64 = 0.4;
pub const MAX_EVALUATIONS: usize = 6;
/// The range b is searched in (s/bit).
pub const B_RANGE: (f64, f64) = (0.2, 6.0);

/// The numbers the calibration fits to (Table I, Multi-Modal).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Target {
    pub condition: Condition,
    pub time_mean_s: f64,
    /// The paper's bracket, read as an SD (results/study/README.md): not fitted, compared.
    pub time_sd_s: f64,
}

impl Target {
    /// The Multi-Modal row of the paper's Table I.
    pub fn paper() -> Target {
        let row = PAPER_TABLE_I.iter().find(|r| r.condition == Condition::MultiModal);
        let (mean, sd) = row.map(|r| r.time_s).unwrap_or((22.9, 15.7));
        Target { condition: Condition::MultiModal, time_mean_s: mean, time_sd_s: sd }
    }
}

/// One evaluation of the calibration population at one b.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Evaluation {
    pub fitts_b_s_per_bit: f64,
    pub trials: usize,
    pub inserted: usize,
    pub time_mean_s: f64,
    pub time_sd_s: f64,
    /// Mean time − the paper's mean (s).
    pub residual_s: f64,
}

impl Evaluation {
    /// The evaluation at `b` from the calibration population's summary row.
    pub fn of(target: Target, b: f64, row: &vfbench_report::report::ConditionSummary) -> Evaluation {
        Evaluation {
            fitts_b_s_per_bit: b,
            trials: row.trials,
            inserted: row.inserted,
            time_mean_s: row.time_mean_s,
            time_sd_s: row.time_sd_s,
            residual_s: row.time_mean_s - target.time_mean_s,
        }
    }
}

/// The calibration's result, written to results/calibration/calibration.json.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Fit {
    pub target: Target,
    pub fitted_fitts_b_s_per_bit: f64,
    pub residual_s: f64,
    /// SD of the time at the fitted b − the paper's bracket (s): a check, not fitted.
    pub sd_residual_s: f64,
    pub evaluations: Vec<Evaluation>,
    pub converged: bool,
}

/// The calibration population: the study's design for the baseline alone, under
/// [`CALIBRATION_SEED`], with the study's trial settings and `b`.
pub fn population(study: &StudyConfig, fitts_b_s_per_bit: f64) -> StudyConfig {
    let mut c = study.clone();
    c.conditions = vec![Condition::MultiModal];
    c.floor = Vec::new();
    c.seed = study.trial.calibration.population_seed;
    c.purpose = vfbench_study::study::Purpose::Calibration;
    c.trial.calibration.fitts_b_s_per_bit = fitts_b_s_per_bit;
    c
}

/// The seeds two studies share (participants' and trials'); empty when they are disjoint.
pub fn shared_seeds(a: &StudyConfig, b: &StudyConfig) -> Vec<u64> {
    let seeds = |c: &StudyConfig| {
        let mut s: Vec<u64> = c.plan().iter().flat_map(|p| [p.participant_seed, p.seed]).collect();
        s.sort_unstable();
        s.dedup();
        s
    };
    let (sa, sb) = (seeds(a), seeds(b));
    sa.into_iter().filter(|s| sb.binary_search(s).is_ok()).collect()
}

/// Fits b by the secant method from `b0`, `b1`; `evaluate` runs the calibration population at
/// one b. The fit is the evaluation closest to the target.
pub fn fit(target: Target, b0: f64, b1: f64, mut evaluate: impl FnMut(f64) -> Result<Evaluation>) -> Result<Fit> {
    let mut evaluations: Vec<Evaluation> = Vec::new();
    let mut next = Some(b0);
    let mut previous: Option<(f64, f64)> = None;
    while let Some(b) = next.take() {
        let e = evaluate(b)?;
        evaluations.push(e);
        let r = e.residual_s;
        if !r.is_finite() {
            bail!("the calibration population gave no mean time at b = {b} s/bit (no trial inserted)");
        }
        // Both starting points are always evaluated: their secant is the local sensitivity of
        // the mean to b, reported with the fit.
        if r.abs() <= TOLERANCE_S && evaluations.len() >= 2 {
            break;
        }
        if evaluations.len() >= MAX_EVALUATIONS {
            break;
        }
        let proposal = match previous {
            None => b1,
            Some((b_prev, r_prev)) => {
                let slope = (r - r_prev) / (b - b_prev);
                // The mean time grows with b; a flat or inverted secant (seed noise) steps
                // geometrically towards the target instead.
                if slope.is_finite() && slope > 1e-6 {
                    b - r / slope
                } else if r < 0.0 {
                    b * 1.5
                } else {
                    b / 1.5
                }
            }
        };
        previous = Some((b, r));
        let proposal = (proposal.clamp(B_RANGE.0, B_RANGE.1) * 1000.0).round() / 1000.0;
        if !evaluations.iter().any(|e| e.fitts_b_s_per_bit == proposal) {
            next = Some(proposal);
        }
    }
    let best = evaluations
        .iter()
        .min_by(|a, b| a.residual_s.abs().total_cmp(&b.residual_s.abs()))
        .copied()
        .ok_or_else(|| anyhow::anyhow!("no evaluation of the calibration population was made"))?;
    Ok(Fit {
        target,
        fitted_fitts_b_s_per_bit: best.fitts_b_s_per_bit,
        residual_s: best.residual_s,
        sd_residual_s: best.time_sd_s - target.time_sd_s,
        evaluations,
        converged: best.residual_s.abs() <= TOLERANCE_S,
    })
}

/// calibration.md: the command, the fit, every evaluation and the residuals.
pub fn markdown(fit: &Fit, provenance: &vfbench_study::provenance::Provenance, wall_s: f64) -> String {
    use std::fmt::Write as _;
    let mut s = String::new();
    let t = fit.target;
    let _ = writeln!(s, "# Operator calibration\n");
    let _ = writeln!(
        s,
        "Command: `{}` — revision `{}`{} — {} — {:.1} min of wall time on {} cores.\n",
        provenance.command,
        provenance.git_revision,
        if provenance.git_dirty { " (uncommitted changes)" } else { "" },
        provenance.date_utc,
        wall_s / 60.0,
        provenance.cores
    );
    let _ = writeln!(
        s,
        "Fitted: **b = {:.3} s/bit** (the population's mean Fitts slope), so that the {} condition's mean manipulation \
         time on the calibration population is {:.2} s against the paper's {:.1} s (residual {:+.2} s{}). Not fitted: \
         the SD, {:.2} s against the paper's bracket {:.1} (residual {:+.2} s).\n",
        fit.fitted_fitts_b_s_per_bit,
        t.condition.name(),
        t.time_mean_s + fit.residual_s,
        t.time_mean_s,
        fit.residual_s,
        if fit.converged { "" } else { "; the search stopped before the tolerance" },
        t.time_sd_s + fit.sd_residual_s,
        t.time_sd_s,
        fit.sd_residual_s
    );
    let _ = writeln!(s, "| b s/bit | inserted | time mean s | SD s | residual s |\n|---:|---:|---:|---:|---:|");
    for e in &fit.evaluations {
        let _ = writeln!(
            s,
            "| {:.3} | {}/{} | {:.2} | {:.2} | {:+.2} |",
            e.fitts_b_s_per_bit, e.inserted, e.trials, e.time_mean_s, e.time_sd_s, e.residual_s
        );
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    fn linear(b: f64) -> Result<Evaluation> {
        let mean = 6.0 + 9.0 * b + 0.3 * (7.0 * b).sin();
        Ok(Evaluation { fitts_b_s_per_bit: b, trials: 45, inserted: 45, time_mean_s: mean, time_sd_s: 10.0, residual_s: mean - 22.9 })
    }

    #[test]
    fn the_secant_finds_the_slope_that_gives_the_target_mean() {
        let fit = fit(Target::paper(), 1.2, 2.4, linear).unwrap();
        assert!(fit.converged, "{fit:?}");
        assert!(fit.residual_s.abs() <= TOLERANCE_S);
        assert!((fit.fitted_fitts_b_s_per_bit - 1.878).abs() < 0.05, "{}", fit.fitted_fitts_b_s_per_bit);
        assert!(fit.evaluations.len() <= 4, "{}", fit.evaluations.len());
        assert!((fit.sd_residual_s - (10.0 - 15.7)).abs() < 1e-12);
    }

    #[test]
    fn an_unreachable_target_stops_at_the_bound_and_says_it_did_not_converge() {
        let flat = |b: f64| {
            Ok(Evaluation { fitts_b_s_per_bit: b, trials: 45, inserted: 45, time_mean_s: 5.0, time_sd_s: 1.0, residual_s: 5.0 - 22.9 })
        };
        let fit = fit(Target::paper(), 1.0, 2.0, flat).unwrap();
        assert!(!fit.converged);
        assert!(fit.evaluations.len() <= MAX_EVALUATIONS);
        assert!(fit.evaluations.iter().all(|e| (B_RANGE.0..=B_RANGE.1).contains(&e.fitts_b_s_per_bit)));
    }

    #[test]
    fn the_calibration_population_shares_no_seed_with_the_default_study() {
        let study = StudyConfig::default();
        let calibration = population(&study, 1.0);
        assert_eq!(calibration.conditions, vec![Condition::MultiModal]);
        assert_eq!(calibration.plan().len(), 45);
        assert!(shared_seeds(&study, &calibration).is_empty());
        // And the check can fail: a study shares every seed with itself.
        assert_eq!(shared_seeds(&study, &study).len(), 15 + study.plan().len());
    }
}
