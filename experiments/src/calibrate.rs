//! The operator's calibration (`vfbench calibrate`): one named parameter ([`Parameter`]: the
//! population's mean Fitts slope b for operator v2, the look dwell for operator v3, whose Fitts'
//! law comes from the literature), fitted so that the Multi-Modal baseline's mean manipulation
//! time on a *calibration population* equals the paper's 22.9 s (Table I, ref. [3]). The calibration
//! population is the study's design for that one condition under its own seed
//! ([`CALIBRATION_SEED`]), so none of its participants or trials is one of the study's: the
//! study's numbers, the baseline's included, are predictions. The SD of the time is not fitted;
//! its residual is reported.
//!
//! The fit is the secant method on r(x) = mean time(x) − 22.9 s (the mean grows with either
//! parameter: every planned movement lasts a + b·bits, every look its fixation plus the dwell),
//! with the same seeds at every x (common random numbers), stopped when |r| ≤ [`TOLERANCE_S`] or
//! after [`MAX_EVALUATIONS`].

use anyhow::{bail, Result};
use serde::{Deserialize, Serialize};

use vfbench_report::report::PAPER_TABLE_I;
use vfbench_study::study::StudyConfig;
use vfbench_trial::condition::Condition;

pub use vfbench_trial::seeds::CALIBRATION_SEED;
/// The fit stops when the mean time is this close to the paper's (s): a tenth of the baseline's
/// bootstrap half-width over 15 participants (≈ 4 s in results/study).
pub const TOLERANCE_S: f64 = 0.4;
/// At most this many values tried.
pub const MAX_EVALUATIONS: usize = 6;
/// The range b is searched in (s/bit).
pub const B_RANGE: (f64, f64) = (0.2, 6.0);
/// The range the look dwell is searched in (s).
pub const DWELL_RANGE: (f64, f64) = (0.0, 10.0);

/// The parameter a calibration fits.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, clap::ValueEnum)]
#[serde(rename_all = "kebab-case")]
pub enum Parameter {
    /// `trial.calibration.fitts_b_s_per_bit` (operator v2: `operator_motor = fitted-fitts`).
    FittsB,
    /// `trial.calibration.look_dwell_s` (operator v3: `operator_motor = literature`).
    LookDwell,
}

impl Parameter {
    /// The setting's path in a study configuration.
    pub fn path(self) -> &'static str {
        match self {
            Parameter::FittsB => "trial.calibration.fitts_b_s_per_bit",
            Parameter::LookDwell => "trial.calibration.look_dwell_s",
        }
    }

    /// Its symbol and unit in the tables.
    pub fn symbol(self) -> &'static str {
        match self {
            Parameter::FittsB => "b",
            Parameter::LookDwell => "dwell",
        }
    }

    /// The parameter's unit.
    pub fn unit(self) -> &'static str {
        match self {
            Parameter::FittsB => "s/bit",
            Parameter::LookDwell => "s",
        }
    }

    /// What it is, in a sentence's words.
    pub fn meaning(self) -> &'static str {
        match self {
            Parameter::FittsB => "the population's mean Fitts slope",
            Parameter::LookDwell => "the time every look of the alignment and the descent takes beyond its fixation",
        }
    }

    /// The range the secant searches.
    pub fn range(self) -> (f64, f64) {
        match self {
            Parameter::FittsB => B_RANGE,
            Parameter::LookDwell => DWELL_RANGE,
        }
    }

    /// The parameter a study's operator is calibrated by: Fitts' slope when it moves by the
    /// fitted law, else the look dwell.
    pub fn of(study: &StudyConfig) -> Parameter {
        if study.trial.operator_motor.is_fitted() {
            Parameter::FittsB
        } else {
            Parameter::LookDwell
        }
    }

    /// Sets the parameter to `value` in `c`.
    pub fn set(self, c: &mut StudyConfig, value: f64) {
        match self {
            Parameter::FittsB => c.trial.calibration.fitts_b_s_per_bit = value,
            Parameter::LookDwell => c.trial.calibration.look_dwell_s = value,
        }
    }

    /// The folder of the evaluation at `value`.
    pub fn folder(self, value: f64) -> String {
        format!("{}_{value:.3}", self.symbol())
    }
}

/// The numbers the calibration fits to (Table I, Multi-Modal).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Target {
    /// The condition fitted (the Multi-Modal baseline).
    pub condition: Condition,
    /// The paper's mean manipulation time (s).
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

/// One evaluation of the calibration population at one value of the parameter.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Evaluation {
    /// The parameter's value (in its unit, [`Parameter::unit`]).
    #[serde(alias = "fitts_b_s_per_bit")]
    pub value: f64,
    /// Trials run.
    pub trials: usize,
    /// Trials inserted.
    pub inserted: usize,
    /// Their mean manipulation time (s).
    pub time_mean_s: f64,
    /// Its SD (s).
    pub time_sd_s: f64,
    /// Mean time − the paper's mean (s).
    pub residual_s: f64,
}

impl Evaluation {
    /// The evaluation at `value` from the calibration population's summary row.
    pub fn of(target: Target, value: f64, row: &vfbench_report::report::ConditionSummary) -> Evaluation {
        Evaluation {
            value,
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
    /// What was fitted to.
    pub target: Target,
    /// Which parameter.
    pub parameter: Parameter,
    /// The fitted value (in its unit).
    #[serde(alias = "fitted_fitts_b_s_per_bit")]
    pub fitted_value: f64,
    /// Mean time at the fitted value − the paper's mean (s).
    pub residual_s: f64,
    /// SD of the time at the fitted b − the paper's bracket (s): a check, not fitted.
    pub sd_residual_s: f64,
    /// Every value tried, in order.
    pub evaluations: Vec<Evaluation>,
    /// Whether the residual fell within the tolerance.
    pub converged: bool,
}

/// The calibration population: the study's design for the baseline alone, under
/// [`CALIBRATION_SEED`], with the study's trial settings and `parameter` at `value`.
pub fn population(study: &StudyConfig, parameter: Parameter, value: f64) -> StudyConfig {
    let mut c = study.clone();
    c.conditions = vec![Condition::MultiModal];
    c.floor = Vec::new();
    c.seed = study.trial.calibration.population_seed;
    c.purpose = vfbench_study::study::Purpose::Calibration;
    parameter.set(&mut c, value);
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

/// Fits `parameter` by the secant method from `b0`, `b1`; `evaluate` runs the calibration
/// population at one value. The fit is the evaluation closest to the target.
pub fn fit(target: Target, parameter: Parameter, b0: f64, b1: f64, mut evaluate: impl FnMut(f64) -> Result<Evaluation>) -> Result<Fit> {
    let mut evaluations: Vec<Evaluation> = Vec::new();
    let mut next = Some(b0);
    let mut previous: Option<(f64, f64)> = None;
    while let Some(b) = next.take() {
        let e = evaluate(b)?;
        evaluations.push(e);
        let r = e.residual_s;
        if !r.is_finite() {
            bail!("the calibration population gave no mean time at {} = {b} {} (no trial inserted)", parameter.symbol(), parameter.unit());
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
                    b * 1.5 + 0.1
                } else {
                    b / 1.5
                }
            }
        };
        previous = Some((b, r));
        let (lo, hi) = parameter.range();
        let proposal = (proposal.clamp(lo, hi) * 1000.0).round() / 1000.0;
        if !evaluations.iter().any(|e| e.value == proposal) {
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
        parameter,
        fitted_value: best.value,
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
        "Fitted: **{} = {:.3} {}** ({}), so that the {} condition's mean manipulation \
         time on the calibration population is {:.2} s against the paper's {:.1} s (residual {:+.2} s{}). Not fitted: \
         the SD, {:.2} s against the paper's bracket {:.1} (residual {:+.2} s).\n",
        fit.parameter.symbol(),
        fit.fitted_value,
        fit.parameter.unit(),
        fit.parameter.meaning(),
        t.condition.name(),
        t.time_mean_s + fit.residual_s,
        t.time_mean_s,
        fit.residual_s,
        if fit.converged { "" } else { "; the search stopped before the tolerance" },
        t.time_sd_s + fit.sd_residual_s,
        t.time_sd_s,
        fit.sd_residual_s
    );
    let _ = writeln!(
        s,
        "| {} {} | inserted | time mean s | SD s | residual s |\n|---:|---:|---:|---:|---:|",
        fit.parameter.symbol(),
        fit.parameter.unit()
    );
    for e in &fit.evaluations {
        let _ = writeln!(
            s,
            "| {:.3} | {}/{} | {:.2} | {:.2} | {:+.2} |",
            e.value, e.inserted, e.trials, e.time_mean_s, e.time_sd_s, e.residual_s
        );
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    fn linear(b: f64) -> Result<Evaluation> {
        let mean = 6.0 + 9.0 * b + 0.3 * (7.0 * b).sin();
        Ok(Evaluation { value: b, trials: 45, inserted: 45, time_mean_s: mean, time_sd_s: 10.0, residual_s: mean - 22.9 })
    }

    #[test]
    fn the_secant_finds_the_slope_that_gives_the_target_mean() {
        let fit = fit(Target::paper(), Parameter::FittsB, 1.2, 2.4, linear).unwrap();
        assert!(fit.converged, "{fit:?}");
        assert!(fit.residual_s.abs() <= TOLERANCE_S);
        assert!((fit.fitted_value - 1.878).abs() < 0.05, "{}", fit.fitted_value);
        assert!(fit.evaluations.len() <= 4, "{}", fit.evaluations.len());
        assert!((fit.sd_residual_s - (10.0 - 15.7)).abs() < 1e-12);
    }

    #[test]
    fn an_unreachable_target_stops_at_the_bound_and_says_it_did_not_converge() {
        let flat = |b: f64| Ok(Evaluation { value: b, trials: 45, inserted: 45, time_mean_s: 5.0, time_sd_s: 1.0, residual_s: 5.0 - 22.9 });
        let fit = fit(Target::paper(), Parameter::FittsB, 1.0, 2.0, flat).unwrap();
        assert!(!fit.converged);
        assert!(fit.evaluations.len() <= MAX_EVALUATIONS);
        assert!(fit.evaluations.iter().all(|e| (B_RANGE.0..=B_RANGE.1).contains(&e.value)));
        // The dwell starts at 0 and stays in its own range.
        let fit = super::fit(Target::paper(), Parameter::LookDwell, 0.0, 1.0, flat).unwrap();
        assert!(fit.evaluations.iter().all(|e| (DWELL_RANGE.0..=DWELL_RANGE.1).contains(&e.value)));
        assert!(fit.evaluations.len() >= 3, "a flat residual still steps on: {:?}", fit.evaluations);
    }

    #[test]
    fn the_calibration_population_shares_no_seed_with_the_default_study() {
        let study = StudyConfig::default();
        let calibration = population(&study, Parameter::FittsB, 1.0);
        assert_eq!(calibration.conditions, vec![Condition::MultiModal]);
        assert_eq!(calibration.plan().len(), 45);
        assert!(shared_seeds(&study, &calibration).is_empty());
        // And the check can fail: a study shares every seed with itself.
        assert_eq!(shared_seeds(&study, &study).len(), 15 + study.plan().len());
        // The parameter follows the operator's motor law (the default's, operator v3, is the
        // look dwell; operator v2's the Fitts slope), and sets only itself.
        assert_eq!(Parameter::of(&study), Parameter::LookDwell);
        let mut v2 = study.clone();
        v2.trial.operator_motor = vfbench_trial::operator::MotorModel::FittedFitts;
        assert_eq!(Parameter::of(&v2), Parameter::FittsB);
        let v3 = study.clone();
        assert_eq!(Parameter::of(&v3), Parameter::LookDwell);
        let dwell = population(&v3, Parameter::LookDwell, 1.25);
        assert_eq!(dwell.trial.calibration.look_dwell_s, 1.25);
        assert_eq!(dwell.trial.calibration.fitts_b_s_per_bit, study.trial.calibration.fitts_b_s_per_bit);
    }
}
