//! Automatic tuning (`vfbench tune`): named numeric parameters of a study configuration (by
//! path, as a sweep names them: `trial.gating_length_xy_m`, `trial.designs.paper.kappa`, …)
//! searched by CMA-ES to minimise a stated objective over a *training* population, then the best
//! evaluated on a *held-out* population beside the hand-set values.
//!
//! **Why CMA-ES** (the `cmaes` crate): the objective is a black box (a study of closed-loop
//! trials), noisy across seeds, with plateaus (a success rate moves in steps) and no gradient;
//! CMA-ES ranks candidates instead of fitting the objective's values, which makes it indifferent
//! to the plateaus and to monotone rescalings of the objective, and its few settings have
//! standard defaults. Bayesian optimisation is more frugal per evaluation but its surrogate (a
//! Gaussian process) models poorly the steps a failure makes in the objective, and the Rust
//! crates that offer it pull a linear-algebra stack of their own.
//!
//! **Search space.** Each parameter is searched as u ∈ [0, 1], the value being
//! `lower + u (upper − lower)`, or `lower (upper / lower)^u` on a log scale; CMA-ES starts at the
//! hand-set values (the base configuration's) with step [`Search::initial_step`]. A candidate
//! outside the box is evaluated at its projection onto the box and pays
//! [`BOUNDARY_PENALTY`] · ‖u − clamp(u)‖² (the simplest of Hansen's boundary handlings).
//!
//! **Objective** (per trial, averaged over the training trials):
//! c = t_manipulation (s) if inserted, else [`Objective::failure_cost_s`]; plus
//! [`Objective::effort_weight_s_per_n_s`] · effort (N·s). With the default failure cost (twice
//! the time limit) a failure outweighs any time saved on other trials: success first, then time,
//! with effort penalised.
//!
//! **Populations.** The training population is the study design under [`TRAIN_SEED`]; the
//! held-out population is the default study's design (seed 1) for the tuned conditions, so the
//! hand-set values' held-out trials are the committed study's. The two share no seed (checked).
//! Every evaluation is a study folder (`OUT/evals/eNNN/`): the search is resumable, and it is
//! deterministic (the same candidates in the same order) since every trial is.

use anyhow::{bail, Context, Result};
use serde::{Deserialize, Serialize};
use serde_json::Value;

pub use crate::sensitivity::MC_REPEATS;
mod page;

pub use page::{markdown, write_history_csv};

use crate::sensitivity::{Measure, BOOTSTRAP_SEED};
use vfbench_report::stats::{cluster_interval, interval_mc_error};
use vfbench_study::study::{StudyConfig, TrialRecord};
use vfbench_trial::condition::Condition;
use vfbench_trial::metrics::Metrics;

/// The training population's study seed (not the study's 1, nor the calibration's).
pub const TRAIN_SEED: u64 = 20_261_216;
/// Penalty per squared unit of the normalised distance outside the search box.
pub const BOUNDARY_PENALTY: f64 = 1000.0;
/// At most this many evaluations in one search.
pub const MAX_EVALUATIONS: usize = 500;

/// One searched parameter.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Parameter {
    /// Dotted path into the study configuration.
    pub path: String,
    /// The box's lower bound.
    pub lower: f64,
    /// … and upper bound.
    pub upper: f64,
    /// Search log(value) rather than the value (both bounds positive).
    #[serde(default)]
    pub log: bool,
}

impl Parameter {
    /// The value at u ∈ [0, 1].
    pub fn value(&self, u: f64) -> f64 {
        let u = u.clamp(0.0, 1.0);
        if self.log {
            self.lower * (self.upper / self.lower).powf(u)
        } else {
            self.lower + u * (self.upper - self.lower)
        }
    }

    /// u of a value (clamped to the box).
    pub fn unit(&self, value: f64) -> f64 {
        let u = if self.log {
            (value / self.lower).ln() / (self.upper / self.lower).ln()
        } else {
            (value - self.lower) / (self.upper - self.lower)
        };
        u.clamp(0.0, 1.0)
    }

    fn validate(&self) -> Result<()> {
        let finite = self.lower.is_finite() && self.upper.is_finite();
        if !finite || self.lower >= self.upper {
            bail!("parameter {}: needs finite lower < upper, got [{}, {}]", self.path, self.lower, self.upper);
        }
        if self.log && self.lower <= 0.0 {
            bail!("parameter {}: a log-scale range needs positive bounds, got [{}, {}]", self.path, self.lower, self.upper);
        }
        // The box lies within the setting's valid range (the same table the configuration is
        // checked against), so no candidate is refused mid-search.
        if let Some(r) = vfbench_trial::ranges::of(&self.path) {
            if !(r.contains(self.lower) && r.contains(self.upper)) {
                bail!(
                    "parameter {}: the search box [{}, {}] leaves the setting's range {} {}",
                    self.path,
                    self.lower,
                    self.upper,
                    r.interval(),
                    r.unit
                );
            }
        }
        Ok(())
    }
}

/// What the search minimises (see the module's formula).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Objective {
    /// The cost of a trial that did not insert (s of manipulation time).
    pub failure_cost_s: f64,
    /// Seconds of cost per N·s of the operator's effort.
    pub effort_weight_s_per_n_s: f64,
}

impl Default for Objective {
    fn default() -> Self {
        // More than any inserted trial can take (the limit is 90 s); 62 N·s (P = 2's mean
        // effort) costs 1.2 s.
        Objective { failure_cost_s: 120.0, effort_weight_s_per_n_s: 0.02 }
    }
}

impl Objective {
    /// c of one trial; a trial without metrics (an error) costs a failure.
    pub fn trial_cost(&self, m: Option<&Metrics>) -> f64 {
        match m {
            Some(m) => {
                let time = if m.success { m.manipulation_time_s.unwrap_or(self.failure_cost_s) } else { self.failure_cost_s };
                let effort = if m.effort_n_s.is_finite() { m.effort_n_s } else { 0.0 };
                time + self.effort_weight_s_per_n_s * effort
            }
            None => self.failure_cost_s,
        }
    }

    /// The mean cost over a study's trials.
    pub fn of(&self, records: &[TrialRecord]) -> f64 {
        if records.is_empty() {
            return f64::INFINITY;
        }
        records.iter().map(|r| self.trial_cost(r.metrics.as_ref())).sum::<f64>() / records.len() as f64
    }
}

/// CMA-ES's settings.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Search {
    /// λ, candidates per generation.
    pub population_size: usize,
    /// Generations.
    pub generations: usize,
    /// σ₀ in units of the box (u).
    pub initial_step: f64,
    /// CMA-ES's own random stream.
    pub seed: u64,
}

impl Default for Search {
    fn default() -> Self {
        Search { population_size: 6, generations: 5, initial_step: 0.2, seed: 1 }
    }
}

/// A tuning run: what is searched, on which population, for what.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct TuneConfig {
    /// The training population's study (its trial settings hold the hand-set values).
    pub train: StudyConfig,
    /// The held-out population's study.
    pub held_out: StudyConfig,
    /// The parameters searched.
    pub parameters: Vec<Parameter>,
    /// The objective.
    pub objective: Objective,
    /// CMA-ES's settings.
    pub search: Search,
}

impl Default for TuneConfig {
    /// The paper's design (P = 2) tuned in its gating length l_x = l_y (8) and κ, η of (11), on
    /// 8 training participants × 1 trial, held out on the default study's 15 × 3.
    fn default() -> Self {
        let conditions = vec![Condition::ProbMultiModal];
        let train = StudyConfig {
            participants: 8,
            trials_per_condition: 1,
            conditions: conditions.clone(),
            seed: TRAIN_SEED,
            floor: Vec::new(),
            ..Default::default()
        };
        let held_out = StudyConfig { conditions, floor: Vec::new(), ..Default::default() };
        let p = |path: &str, lower: f64, upper: f64| Parameter { path: path.into(), lower, upper, log: true };
        TuneConfig {
            train,
            held_out,
            parameters: vec![
                p("trial.gating_length_xy_m", 0.002, 0.06),
                p("trial.designs.paper.kappa", 1e2, 1e5),
                p("trial.designs.paper.eta", 1e-8, 1e-4),
            ],
            objective: Objective::default(),
            search: Search::default(),
        }
    }
}

fn value_at(config: &Value, path: &str) -> Option<f64> {
    path.split('.').try_fold(config, |node, key| node.get(key))?.as_f64()
}

impl TuneConfig {
    /// Whether the search is valid: parameters listed once with boxes inside their ranges, the two populations with the same settings and no shared seed, the evaluation count bounded, the step in (0, 1].
    pub fn validate(&self) -> Result<()> {
        self.train.validate().context("train")?;
        self.held_out.validate().context("held_out")?;
        if self.parameters.is_empty() {
            bail!("a tuning searches at least one parameter");
        }
        for (i, p) in self.parameters.iter().enumerate() {
            p.validate()?;
            if self.parameters[..i].iter().any(|q| q.path == p.path) {
                bail!("parameter {} is listed twice", p.path);
            }
        }
        if self.train.trial != self.held_out.trial {
            bail!("train and held_out must have the same trial settings (the hand-set values are the train's)");
        }
        let shared = crate::calibrate::shared_seeds(&self.train, &self.held_out);
        if !shared.is_empty() {
            bail!("the training and held-out populations share {} seeds: choose another train.seed", shared.len());
        }
        let s = &self.search;
        // The evaluation count, checked: a product of user numbers must not wrap past the bound.
        let evaluations = s.population_size.checked_mul(s.generations).and_then(|n| n.checked_add(1));
        if s.population_size < 2 || s.generations == 0 || evaluations.is_none_or(|n| n > MAX_EVALUATIONS) {
            bail!("search: population_size ≥ 2, generations ≥ 1 and at most {MAX_EVALUATIONS} evaluations in all");
        }
        if !(s.initial_step > 0.0 && s.initial_step <= 1.0) {
            bail!("search.initial_step must be within (0, 1] (a fraction of the box), got {}", s.initial_step);
        }
        if !(self.objective.failure_cost_s.is_finite() && self.objective.effort_weight_s_per_n_s.is_finite())
            || self.objective.effort_weight_s_per_n_s < 0.0
        {
            bail!("objective: finite failure_cost_s and a non-negative effort_weight_s_per_n_s");
        }
        // Every path exists and the hand-set value is numeric and in range.
        self.hand_set()?;
        self.at(&self.parameters.iter().map(|p| p.value(0.5)).collect::<Vec<_>>(), &self.train)?;
        Ok(())
    }

    /// The hand-set values: the base configuration's, one per parameter.
    pub fn hand_set(&self) -> Result<Vec<f64>> {
        let json = serde_json::to_value(&self.train)?;
        self.parameters
            .iter()
            .map(|p| {
                let v = value_at(&json, &p.path).with_context(|| format!("{}: not a number in the study configuration", p.path))?;
                if v < p.lower || v > p.upper {
                    bail!("{}: the hand-set value {v} lies outside the searched [{}, {}]", p.path, p.lower, p.upper);
                }
                Ok(v)
            })
            .collect()
    }

    /// `study` with the parameters set to `values`.
    pub fn at(&self, values: &[f64], study: &StudyConfig) -> Result<StudyConfig> {
        let mut json = serde_json::to_value(study)?;
        for (p, v) in self.parameters.iter().zip(values) {
            crate::sweep::set(&mut json, &p.path, &Value::from(*v))?;
        }
        let config: StudyConfig = serde_json::from_value(json).context("the tuned values do not make a study configuration")?;
        config.validate().with_context(|| format!("at {values:?}"))?;
        Ok(config)
    }
}

/// One evaluation of the search.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Evaluation {
    /// 0: the hand-set values; then CMA-ES's candidates in order.
    pub index: usize,
    /// 0 for the hand-set values.
    pub generation: usize,
    /// The candidate as CMA-ES proposed it (u, possibly outside [0, 1]).
    pub unit: Vec<f64>,
    /// The values evaluated (the projection onto the box).
    pub values: Vec<f64>,
    /// Training trials.
    pub trials: usize,
    /// Inserted.
    pub inserted: usize,
    /// Mean manipulation time of the inserted (s).
    pub time_mean_s: f64,
    /// Mean effort (N·s).
    pub effort_mean_n_s: f64,
    /// The objective of the trials (without the boundary penalty).
    pub objective: f64,
    /// The boundary penalty paid.
    pub penalty: f64,
}

/// Runs the search; `evaluate` runs the training study at a configuration (a folder per index).
/// Returns every evaluation in order.
pub fn search(config: &TuneConfig, mut evaluate: impl FnMut(usize, &StudyConfig) -> Result<Vec<TrialRecord>>) -> Result<Vec<Evaluation>> {
    config.validate()?;
    let hand = config.hand_set()?;
    let unit0: Vec<f64> = config.parameters.iter().zip(&hand).map(|(p, v)| p.unit(*v)).collect();
    let mut history: Vec<Evaluation> = Vec::new();
    let mut failure: Option<anyhow::Error> = None;
    let mut run = |index: usize, generation: usize, unit: &[f64], history: &mut Vec<Evaluation>| -> Result<f64> {
        let values: Vec<f64> = config.parameters.iter().zip(unit).map(|(p, u)| p.value(*u)).collect();
        // The hand-set point is evaluated at its exact values, not through u.
        let values = if index == 0 { hand.clone() } else { values };
        let penalty = BOUNDARY_PENALTY * unit.iter().map(|u| (u - u.clamp(0.0, 1.0)).powi(2)).sum::<f64>();
        let study = config.at(&values, &config.train)?;
        let records = evaluate(index, &study)?;
        let ok: Vec<&Metrics> = records.iter().filter_map(|r| r.metrics.as_ref()).collect();
        let objective = config.objective.of(&records);
        history.push(Evaluation {
            index,
            generation,
            unit: unit.to_vec(),
            values,
            trials: records.len(),
            inserted: ok.iter().filter(|m| m.success).count(),
            time_mean_s: Measure::Time.of(&ok),
            effort_mean_n_s: Measure::Effort.of(&ok),
            objective,
            penalty,
        });
        Ok(objective + penalty)
    };
    run(0, 0, &unit0, &mut history)?;
    let lambda = config.search.population_size;
    let options = cmaes::CMAESOptions::new(unit0.clone(), config.search.initial_step)
        .population_size(lambda)
        .max_generations(config.search.generations)
        .seed(config.search.seed);
    {
        let objective = |u: &cmaes::DVector<f64>| -> f64 {
            if failure.is_some() {
                return f64::INFINITY;
            }
            let index = history.len();
            let generation = 1 + (index - 1) / lambda;
            match run(index, generation, u.as_slice(), &mut history) {
                Ok(v) => v,
                Err(e) => {
                    failure = Some(e);
                    f64::INFINITY
                }
            }
        };
        let mut cmaes = options.build(objective).map_err(|e| anyhow::anyhow!("CMA-ES options: {e:?}"))?;
        let _ = cmaes.run();
    }
    if let Some(e) = failure {
        return Err(e);
    }
    Ok(history)
}

/// The best evaluation (lowest objective + penalty; the earliest on a tie).
pub fn best(history: &[Evaluation]) -> Option<&Evaluation> {
    history.iter().fold(None, |best: Option<&Evaluation>, e| match best {
        Some(b) if b.objective + b.penalty <= e.objective + e.penalty => Some(b),
        _ => Some(e),
    })
}

/// Participant resamples of the held-out intervals: enough that their bounds move by a small
/// fraction of the interval across resampling seeds (the Monte-Carlo error beside each).
pub const HELD_OUT_RESAMPLES: usize = 10_000;

/// What tune.md shows of search.png (appended when the figure was drawn).
pub const SEARCH_FIGURE_MD: &str =
    "\n![search](search.png)\n\n*The objective of every evaluation on the training population (red: the hand-set values), and the best so far.*\n";

/// One measure on the held-out population: hand-set, tuned and tuned − hand-set, each with its
/// 95 % interval over participant resamples (the two share participants and trial seeds, so the
/// difference is paired) and the Monte-Carlo error of that interval's bounds.
#[derive(Debug, Clone, Serialize)]
pub struct HeldOutRow {
    /// The condition.
    pub condition: Condition,
    /// The measure.
    pub measure: Measure,
    /// Hand-set values: (estimate, low, high).
    pub hand_set: (f64, f64, f64),
    /// Tuned values: (estimate, low, high).
    pub tuned: (f64, f64, f64),
    /// Tuned − hand-set: (estimate, low, high).
    pub difference: (f64, f64, f64),
    /// The SD of the bounds over [`MC_REPEATS`] other resampling seeds: hand-set, tuned, difference.
    pub mc_error: [f64; 3],
}

/// A held-out trial: (of the tuned values, its condition, its metrics).
type Tagged = (bool, Condition, Metrics);

/// The held-out comparison of two studies of the same design (hand-set, tuned).
pub fn held_out(config: &StudyConfig, hand_set: &[TrialRecord], tuned: &[TrialRecord]) -> Vec<HeldOutRow> {
    // One cluster per participant.
    let mut clusters: Vec<Vec<Tagged>> = vec![Vec::new(); config.participants];
    for (is_tuned, records) in [(false, hand_set), (true, tuned)] {
        for r in records {
            if let (Some(m), Some(c)) = (&r.metrics, clusters.get_mut(r.plan.participant.wrapping_sub(1))) {
                c.push((is_tuned, r.plan.condition, m.clone()));
            }
        }
    }
    let all: Vec<&Tagged> = clusters.iter().flatten().collect();
    let of = |trials: &[&Tagged], tuned: bool, c: Condition, m: Measure| {
        m.of(&trials.iter().filter(|(t, k, _)| *t == tuned && *k == c).map(|(_, _, x)| x).collect::<Vec<&Metrics>>())
    };
    let mut rows = Vec::new();
    for c in config.all_conditions() {
        for m in [Measure::Success, Measure::Time, Measure::Effort, Measure::Jams] {
            let with = |f: &dyn Fn(&[&Tagged]) -> f64| {
                let (lo, hi) = cluster_interval(&clusters, f, HELD_OUT_RESAMPLES, BOOTSTRAP_SEED);
                ((f(&all), lo, hi), interval_mc_error(&clusters, f, HELD_OUT_RESAMPLES, BOOTSTRAP_SEED, MC_REPEATS))
            };
            let (hand_set, hand_mc) = with(&|t| of(t, false, c, m));
            let (tuned, tuned_mc) = with(&|t| of(t, true, c, m));
            let (difference, difference_mc) = with(&|t| of(t, true, c, m) - of(t, false, c, m));
            rows.push(HeldOutRow { condition: c, measure: m, hand_set, tuned, difference, mc_error: [hand_mc, tuned_mc, difference_mc] });
        }
    }
    rows
}

#[cfg(test)]
mod tests {
    use super::*;

    fn record(participant: usize, condition: Condition, success: bool, time_s: f64, effort: f64) -> TrialRecord {
        let mut r = TrialRecord::template();
        r.plan.participant = participant;
        r.plan.condition = condition;
        if let Some(m) = r.metrics.as_mut() {
            m.success = success;
            m.manipulation_time_s = success.then_some(time_s);
            m.effort_n_s = effort;
        }
        r
    }

    #[test]
    fn parameters_map_the_box_both_ways() {
        let p = Parameter { path: "x".into(), lower: 1e-8, upper: 1e-4, log: true };
        assert!((p.value(0.5) - 1e-6).abs() < 1e-18);
        assert!((p.unit(1e-6) - 0.5).abs() < 1e-12);
        assert_eq!(p.value(-3.0), 1e-8);
        assert_eq!(p.value(7.0), 1e-4);
        let q = Parameter { path: "y".into(), lower: -1.0, upper: 3.0, log: false };
        assert_eq!(q.value(0.25), 0.0);
        assert_eq!(q.unit(3.0), 1.0);
    }

    #[test]
    fn a_failure_costs_more_than_any_time_and_effort_is_weighted() {
        let o = Objective { failure_cost_s: 120.0, effort_weight_s_per_n_s: 0.5 };
        let records = [record(1, Condition::ProbMultiModal, true, 20.0, 10.0), record(2, Condition::ProbMultiModal, false, f64::NAN, 4.0)];
        // (20 + 5) and (120 + 2), by hand.
        assert!((o.of(&records) - (25.0 + 122.0) / 2.0).abs() < 1e-12);
        assert_eq!(o.trial_cost(None), 120.0);
        assert_eq!(o.of(&[]), f64::INFINITY);
    }

    #[test]
    fn the_default_tuning_is_valid_and_holds_the_papers_values() {
        let c = TuneConfig::default();
        c.validate().expect("valid");
        let hand = c.hand_set().expect("hand-set");
        assert_eq!(hand, vec![0.01, 3e3, 1e-6]);
        let at = c.at(&[0.02, 1e3, 1e-7], &c.train).expect("config");
        assert_eq!(at.trial.gating_length_xy_m, 0.02);
        assert_eq!((at.trial.designs.paper.kappa, at.trial.designs.paper.eta), (1e3, 1e-7));
        // The held-out trials of the hand-set values are the default study's P = 2 trials.
        let study = StudyConfig::default();
        let p2: Vec<_> = study.plan().into_iter().filter(|p| p.condition == Condition::ProbMultiModal).collect();
        assert_eq!(c.held_out.plan(), p2.iter().map(|p| vfbench_study::study::PlannedTrial { block: 1, ..p.clone() }).collect::<Vec<_>>());
    }

    #[test]
    fn bad_tunings_are_refused_with_the_reason() {
        let mut c = TuneConfig::default();
        c.parameters[0].path = "trial.no_such".into();
        assert!(format!("{:#}", c.validate().unwrap_err()).contains("no_such"));
        let mut c = TuneConfig::default();
        c.parameters[1].lower = 1e4; // hand-set 3e3 outside
        assert!(format!("{:#}", c.validate().unwrap_err()).contains("outside"));
        let mut c = TuneConfig::default();
        c.train.seed = c.held_out.seed;
        assert!(format!("{:#}", c.validate().unwrap_err()).contains("share"));
        let mut c = TuneConfig::default();
        c.parameters[2].lower = -1.0;
        assert!(format!("{:#}", c.validate().unwrap_err()).contains("positive"));
        // Counts whose product wraps (2⁶³ × 2 in a 64-bit usize) are refused, not run.
        let mut c = TuneConfig::default();
        c.search.population_size = 1 << 63;
        c.search.generations = 2;
        assert!(format!("{:#}", c.validate().unwrap_err()).contains("at most 500 evaluations"));
        // A box past the setting's range (ranges.rs: η within (0, 1]) is refused before any work.
        let mut c = TuneConfig::default();
        c.parameters[2].upper = 2.0;
        assert!(format!("{:#}", c.validate().unwrap_err()).contains("leaves the setting's range (0, 1]"));
    }

    /// The search on a stand-in objective (no trials): a quadratic bowl in u whose minimum is
    /// known, through the same evaluate hook. CMA-ES must beat the start and approach it, stay
    /// in the box, and give the same history twice (its seed).
    #[test]
    fn the_search_finds_a_known_minimum_and_is_deterministic() {
        let c = TuneConfig { search: Search { population_size: 6, generations: 12, initial_step: 0.2, seed: 7 }, ..Default::default() };
        let target_u = [0.8, 0.3, 0.6];
        let run = |c: &TuneConfig| {
            search(c, |_, study| {
                let values = [study.trial.gating_length_xy_m, study.trial.designs.paper.kappa, study.trial.designs.paper.eta];
                let d2: f64 = c.parameters.iter().zip(values).zip(target_u).map(|((p, v), t)| (p.unit(v) - t).powi(2)).sum();
                // Cost as time: 20 s + 100 s per squared unit, all inserted.
                Ok(vec![record(1, Condition::ProbMultiModal, true, 20.0 + 100.0 * d2, 0.0)])
            })
            .expect("search")
        };
        let h = run(&c);
        assert_eq!(h.len(), 1 + 6 * 12);
        let b = best(&h).expect("best");
        assert!(b.objective < h[0].objective - 5.0, "start {} best {}", h[0].objective, b.objective);
        assert!(b.objective < 21.0, "best {}", b.objective);
        assert!(h.iter().all(|e| c.parameters.iter().zip(&e.values).all(|(p, v)| *v >= p.lower && *v <= p.upper)));
        assert_eq!(h, run(&c));
    }

    #[test]
    fn held_out_differences_are_paired_by_participant() {
        let study = StudyConfig { participants: 2, conditions: vec![Condition::ProbMultiModal], floor: Vec::new(), ..Default::default() };
        let c = Condition::ProbMultiModal;
        let hand = [record(1, c, true, 20.0, 50.0), record(2, c, true, 30.0, 60.0)];
        let tuned = [record(1, c, true, 18.0, 40.0), record(2, c, true, 28.0, 50.0)];
        let rows = held_out(&study, &hand, &tuned);
        let time = rows.iter().find(|r| r.measure == Measure::Time).expect("time row");
        // Every participant is 2 s faster: the paired interval is exactly −2.
        assert_eq!(time.difference, (-2.0, -2.0, -2.0));
        assert_eq!(time.mc_error[2], 0.0, "a difference the same on every resample has no Monte-Carlo error");
        assert_eq!(time.hand_set.0, 25.0);
        let success = rows.iter().find(|r| r.measure == Measure::Success).expect("success row");
        assert_eq!(success.difference.0, 0.0);
    }

    #[test]
    fn a_mean_that_does_not_exist_is_an_empty_cell_in_the_history() {
        let c = TuneConfig::default();
        let n = c.parameters.len();
        let e = Evaluation {
            index: 0,
            generation: 0,
            unit: vec![0.5; n],
            values: vec![1.0; n],
            trials: 3,
            inserted: 0,
            time_mean_s: f64::NAN,
            effort_mean_n_s: 12.5,
            objective: 120.0,
            penalty: 0.0,
        };
        let path = std::env::temp_dir().join(format!("vfbench-history-{}.csv", std::process::id()));
        write_history_csv(&path, &c, &[e]).unwrap();
        let text = std::fs::read_to_string(&path).unwrap();
        let _ = std::fs::remove_file(&path);
        let row = text.lines().nth(1).unwrap();
        assert!(!text.contains("NaN"), "{text}");
        assert!(row.ends_with(",3,0,,12.5,120,0"), "{row}");
    }
}
