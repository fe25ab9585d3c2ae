//! Table II's tests on a study's records: the repeated-measures layout, the two-way ANOVA
//! Fixture × Run with Greenhouse–Geisser correction and partial η², the Friedman test and the
//! Bonferroni-adjusted Wilcoxon signed-rank tests.

use serde::Serialize;

use crate::stats::{bonferroni, friedman, mean, rm_anova_two_way, wilcoxon, AnovaRow};
use vfbench_study::study::{StudyConfig, TrialRecord};
use vfbench_trial::metrics::Metrics;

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

/// Table II's tests of one variable over a study's records.
#[derive(Debug, Clone, Serialize)]
pub struct Inference {
    /// The variable's name (Table II's row).
    pub variable: String,
    /// Participants with a value in every cell.
    pub participants_used: usize,
    /// Participants left out for a missing cell (their numbers, 1-based).
    pub excluded: Vec<usize>,
    /// The repeated-measures ANOVA (Fixture × Run), if it could be computed.
    pub anova: Option<Vec<AnovaRow>>,
    /// … or why not.
    pub anova_error: Option<String>,
    /// Friedman over the participants' means per condition.
    pub friedman: Option<(f64, f64)>,
    /// (a, b, T, p, p Bonferroni).
    pub wilcoxon: Vec<(String, String, f64, f64, f64)>,
}

/// Table II's tests of `metric` over `records` laid out by participant, condition and run.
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

/// The tests of Table II on a study's records: manipulation time (inserted trials) and effort.
pub fn study_inferences(config: &StudyConfig, records: &[TrialRecord]) -> Vec<Inference> {
    vec![
        infer(config, records, "Manipulation time (s)", |m| if m.success { m.manipulation_time_s } else { None }),
        infer(config, records, "Effort ∫‖F_hand‖dt (N·s), the workload proxy", |m| Some(m.effort_n_s)),
    ]
}
