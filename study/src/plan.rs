//! A study's design: its configuration (participants, conditions, the floor, the trial
//! settings, the fixture sets), its validation, and the plan: every trial in the order the
//! participants perform them, counterbalanced, each with its seeds.

use anyhow::{bail, Result};
use serde::{Deserialize, Serialize};

use vfbench_trial::condition::Condition;
use vfbench_trial::config::{TrialConfig, TrialSettings};
use vfbench_trial::seeds::derive_seed;

/// What a study is: its design and the settings of every trial.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(default, deny_unknown_fields)]
pub struct StudyConfig {
    /// Simulated participants.
    pub participants: usize,
    /// Trials per condition and participant (Table II's runs).
    pub trials_per_condition: usize,
    /// The conditions, in the order that counterbalancing permutes.
    pub conditions: Vec<Condition>,
    /// The study seed: every participant's and trial's seed derives from it.
    pub seed: u64,
    /// The settings of every trial (its condition and seeds are set per trial).
    pub trial: TrialSettings,
    /// Conditions every participant also performs after the counterbalanced blocks, reported in
    /// Table I beside the others but left out of Table II's tests: the paper ran no such
    /// condition and reports insertion "not possible" without fixtures. Default: no fixture.
    /// One that is also in `conditions` is run once, as one of them. Absent from a
    /// configuration file: none (so the files of studies made before the floor read as run).
    #[serde(default)]
    pub floor: Vec<Condition>,
    /// What the study is for: a study predicts; a calibration population is what the operator's
    /// calibration is fitted on (`calibrate.rs`), the only use of its seed.
    pub purpose: Purpose,
    /// Spread the participants over this many trained trajectory fixture sets
    /// (`vfbench_trial::fixture_sets`): participant p's trials use set ((p − 1) mod N) + 1, so
    /// the demonstrations behind a fixture are a random factor of the study, nested in the
    /// participant. Default [`DEFAULT_FIXTURE_SETS`]; 0 (every study made before the sets):
    /// every trial uses `trial.trajectory_fixture_set`. Always written out, so that a manifest
    /// never depends on the default of the binary that reads it.
    pub trajectory_fixture_sets: u32,
}

/// The trained trajectory fixture sets a study spreads its participants over by default: the
/// five demonstration draws of models/fixtures/sets/1-5 (operator v3's default study).
pub const DEFAULT_FIXTURE_SETS: u32 = 5;

/// What a study's numbers are for: the study's predictions, or a calibration's fit.
#[derive(Debug, Clone, Copy, Serialize, Deserialize, PartialEq, Eq, Default)]
#[serde(rename_all = "kebab-case")]
pub enum Purpose {
    /// A study: its seed may not be the calibration population's.
    #[default]
    Study,
    /// A calibration: its trials are the fit.
    Calibration,
}

/// The paper's three conditions of Table I.
pub const TABLE_I: [Condition; 3] = [Condition::ProbMultiModal, Condition::ProbVisualServoing, Condition::MultiModal];
/// Bounds of a study's size: far above any study of the field (the paper's had 15 × 3), low
/// enough that a typo cannot plan millions of trials.
pub const MAX_PARTICIPANTS: usize = 1000;
/// The most trials per condition and participant a configuration may ask for.
pub const MAX_TRIALS_PER_CONDITION: usize = 100;
/// At most this many counterbalanced conditions (every registered design fits).
pub const MAX_CONDITIONS: usize = 12;

impl Default for StudyConfig {
    /// The paper's design: 15 participants, 3 trials per condition, the three conditions.
    fn default() -> Self {
        StudyConfig {
            participants: 15,
            trials_per_condition: 3,
            conditions: TABLE_I.to_vec(),
            seed: 1,
            trial: TrialSettings::default(),
            floor: vec![Condition::NoFixture],
            purpose: Purpose::Study,
            trajectory_fixture_sets: DEFAULT_FIXTURE_SETS,
        }
    }
}

impl StudyConfig {
    /// A smoke run: 3 participants, 1 trial each, 60 s limit.
    pub fn quick() -> Self {
        let mut c = StudyConfig { participants: 3, trials_per_condition: 1, floor: Vec::new(), ..Default::default() };
        c.trial.time_limit_s = 60.0;
        c
    }

    /// Whether the design and every trial setting are valid (the error names the setting).
    pub fn validate(&self) -> Result<()> {
        if self.participants == 0 || self.participants > MAX_PARTICIPANTS {
            bail!("participants must be within 1..={MAX_PARTICIPANTS}, got {}", self.participants);
        }
        if self.trials_per_condition == 0 || self.trials_per_condition > MAX_TRIALS_PER_CONDITION {
            bail!("trials per condition must be within 1..={MAX_TRIALS_PER_CONDITION}, got {}", self.trials_per_condition);
        }
        if self.conditions.is_empty() {
            bail!("the study needs at least one condition");
        }
        for (i, c) in self.conditions.iter().enumerate() {
            if self.conditions[..i].contains(c) {
                bail!("condition {} is listed twice", c.name());
            }
        }
        for (i, c) in self.floor.iter().enumerate() {
            if self.floor[..i].contains(c) {
                bail!("floor condition {} is listed twice", c.name());
            }
        }
        if self.conditions.len() > MAX_CONDITIONS {
            bail!("at most {MAX_CONDITIONS} counterbalanced conditions, got {}", self.conditions.len());
        }
        if self.trajectory_fixture_sets > vfbench_trial::fixture_sets::MAX_FIXTURE_SETS {
            bail!(
                "trajectory_fixture_sets must be within 0..={}, got {}",
                vfbench_trial::fixture_sets::MAX_FIXTURE_SETS,
                self.trajectory_fixture_sets
            );
        }
        if self.purpose == Purpose::Study && self.seed == self.trial.calibration.population_seed {
            bail!(
                "the study seed {} is the calibration population's (trial.calibration.population_seed): its numbers would be \
                 the fit, not predictions; choose another seed",
                self.seed
            );
        }
        self.trial.validate().map_err(|e| anyhow::anyhow!("trial settings: {e}"))
    }

    /// The configuration of trial `plan` of this study: the study's settings with the participant's fixture set, the plan's seeds.
    pub fn trial_config(&self, plan: &PlannedTrial) -> TrialConfig {
        let mut settings = self.trial.clone();
        settings.trajectory_fixture_set = self.fixture_set_of(plan.participant);
        TrialConfig { condition: plan.condition, seed: plan.seed, participant_seed: Some(plan.participant_seed), settings }
    }

    /// The trajectory fixture set participant `participant` (1-based) uses.
    pub fn fixture_set_of(&self, participant: usize) -> u32 {
        match self.trajectory_fixture_sets {
            0 => self.trial.trajectory_fixture_set,
            n => (participant.saturating_sub(1) % n as usize) as u32 + 1,
        }
    }

    /// The floor conditions not already among the conditions.
    pub fn floor_conditions(&self) -> Vec<Condition> {
        self.floor.iter().copied().filter(|c| !self.conditions.contains(c)).collect()
    }

    /// Every condition run: the counterbalanced ones, then the floor.
    pub fn all_conditions(&self) -> Vec<Condition> {
        self.conditions.iter().copied().chain(self.floor_conditions()).collect()
    }

    /// Every trial of the study in the order the participants perform them: the counterbalanced
    /// blocks, then the floor conditions' blocks. A trial's seed depends on the participant, its
    /// condition and its run only, so adding a floor or reordering blocks changes no other trial.
    pub fn plan(&self) -> Vec<PlannedTrial> {
        let orders = block_orders(self.conditions.len());
        let floor = self.floor_conditions();
        let mut plan = Vec::new();
        for p in 1..=self.participants {
            let order = &orders[(p - 1) % orders.len()];
            let participant_seed = derive_seed(self.seed, &[p as u64]);
            let blocks = order.iter().map(|&ci| self.conditions[ci]).chain(floor.iter().copied());
            for (block, condition) in blocks.enumerate() {
                for run in 1..=self.trials_per_condition {
                    let seed = derive_seed(self.seed, &[p as u64, condition.seed_code(), run as u64]);
                    plan.push(PlannedTrial {
                        id: format!("p{p:02}-{}-r{run}", condition.name()),
                        participant: p,
                        condition,
                        block: block + 1,
                        run,
                        participant_seed,
                        seed,
                    });
                }
            }
        }
        plan
    }
}

/// The block orders participants cycle through: for up to 3 conditions every order
/// (lexicographic; 3! = 6, the paper's complete counterbalancing), for more a Williams design
/// ([`williams_orders`]): with k! orders, the first participants would all start alike.
pub fn block_orders(k: usize) -> Vec<Vec<usize>> {
    if k <= 3 {
        permutations(k)
    } else {
        williams_orders(k)
    }
}

/// A Williams design (Williams 1949, "Experimental designs balanced for the estimation of
/// residual effects of treatments"): a Latin square whose first row is 0, 1, k−1, 2, k−2, …
/// and whose row r adds r (mod k), so that every condition appears once in every position and
/// follows every other exactly once; for odd k the rows reversed are added (2k orders), which
/// restores the balance of first-order carry-over.
pub fn williams_orders(k: usize) -> Vec<Vec<usize>> {
    let mut first = Vec::with_capacity(k);
    let (mut low, mut high) = (1usize, k);
    for j in 0..k {
        if j == 0 {
            first.push(0);
        } else if j % 2 == 1 {
            first.push(low);
            low += 1;
        } else {
            high -= 1;
            first.push(high);
        }
    }
    let mut rows: Vec<Vec<usize>> = (0..k).map(|r| first.iter().map(|c| (c + r) % k).collect()).collect();
    if k % 2 == 1 {
        let reversed: Vec<Vec<usize>> = rows.iter().map(|row| row.iter().rev().copied().collect()).collect();
        rows.extend(reversed);
    }
    rows
}

/// All orders of 0..k in lexicographic order.
pub fn permutations(k: usize) -> Vec<Vec<usize>> {
    fn rec(prefix: &mut Vec<usize>, rest: &mut Vec<usize>, out: &mut Vec<Vec<usize>>) {
        if rest.is_empty() {
            out.push(prefix.clone());
            return;
        }
        for i in 0..rest.len() {
            let v = rest.remove(i);
            prefix.push(v);
            rec(prefix, rest, out);
            prefix.pop();
            rest.insert(i, v);
        }
    }
    let mut out = Vec::new();
    rec(&mut Vec::new(), &mut (0..k).collect(), &mut out);
    out
}

/// One trial of a study's plan: who, which condition, where in the order, its seeds.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
pub struct PlannedTrial {
    /// `pNN-CONDITION-rR`.
    pub id: String,
    /// The participant (1-based).
    pub participant: usize,
    /// The condition.
    pub condition: Condition,
    /// Position of the condition's block in this participant's order (1-based).
    pub block: usize,
    /// Trial number within the block (the "Run" factor of Table II).
    pub run: usize,
    /// The participant's seed (their parameters).
    pub participant_seed: u64,
    /// The trial's seed (its random streams).
    pub seed: u64,
}
