//! Two studies' trials compared metric by metric (`vfbench compare REFERENCE NEW`): the check
//! that a recomputed study reproduces a committed one. Wall-clock costs are not compared.

use std::path::Path;

use anyhow::{bail, Result};

use vfbench_study::study::{read_records, TrialRecord};

/// One metric of one trial that differs.
#[derive(Debug, Clone, PartialEq)]
pub struct Difference {
    /// The trial's id.
    pub id: String,
    /// The metric (a flattened column name, `table.rs`), or "record" for a missing trial.
    pub metric: String,
    /// The reference's value (a cell, as trials.csv writes it).
    pub reference: String,
    /// The new study's.
    pub new: String,
    /// |new − reference| for numbers.
    pub by: Option<f64>,
}

/// The result of a comparison.
#[derive(Debug, Default)]
pub struct Comparison {
    /// Trials present in both.
    pub compared: usize,
    /// Every metric of every trial that differs, in the reference's order.
    pub differences: Vec<Difference>,
}

fn cells(r: &TrialRecord) -> Result<Vec<(String, String)>> {
    #[derive(serde::Serialize)]
    struct Compared<'a> {
        plan: &'a vfbench_study::study::PlannedTrial,
        metrics: &'a Option<vfbench_trial::metrics::Metrics>,
        failure: &'a Option<String>,
    }
    vfbench_trial::table::flatten(&Compared { plan: &r.plan, metrics: &r.metrics, failure: &r.failure }, &["metrics", "plan"])
}

/// Compares the trials of two study folders (their trials.jsonl), in the reference's order.
pub fn compare_studies(reference: &Path, new: &Path) -> Result<Comparison> {
    let (a, b) = (read_records(&reference.join("trials.jsonl"))?, read_records(&new.join("trials.jsonl"))?);
    if a.is_empty() {
        bail!("{}: no trials to compare with", reference.display());
    }
    let mut out = Comparison::default();
    for (id, ra) in &a {
        let Some(rb) = b.get(id) else {
            out.differences.push(Difference {
                id: id.clone(),
                metric: "record".into(),
                reference: "present".into(),
                new: "missing".into(),
                by: None,
            });
            continue;
        };
        out.compared += 1;
        let (ca, cb) = (cells(ra)?, cells(rb)?);
        for (column, va) in &ca {
            let vb = cb.iter().find(|(c, _)| c == column).map(|(_, v)| v.clone()).unwrap_or_default();
            if *va != vb {
                let by = match (va.parse::<f64>(), vb.parse::<f64>()) {
                    (Ok(x), Ok(y)) => Some((y - x).abs()),
                    _ => None,
                };
                out.differences.push(Difference { id: id.clone(), metric: column.clone(), reference: va.clone(), new: vb, by });
            }
        }
    }
    for id in b.keys().filter(|id| !a.contains_key(*id)) {
        out.differences.push(Difference {
            id: id.clone(),
            metric: "record".into(),
            reference: "missing".into(),
            new: "present".into(),
            by: None,
        });
    }
    Ok(out)
}

impl Comparison {
    /// A human summary: "matches" or every difference, one per line.
    pub fn report(&self, reference: &Path) -> String {
        if self.differences.is_empty() {
            return format!("{} trials: every metric matches the committed reference {}", self.compared, reference.display());
        }
        let mut s = format!("{} trials compared with {}; {} differences:\n", self.compared, reference.display(), self.differences.len());
        for d in &self.differences {
            let by = d.by.map(|b| format!(" (by {b:.3e})")).unwrap_or_default();
            s.push_str(&format!("  {}: {} {} → {}{by}\n", d.id, d.metric, d.reference, d.new));
        }
        s
    }
}

/// One Table I number of two studies of the same plan, with the seed-to-seed spread of the
/// reference: a 95 % bootstrap interval over participants.
#[derive(Debug, Clone, PartialEq)]
pub struct TableShift {
    /// The condition.
    pub condition: vfbench_trial::Condition,
    /// Table I's metric.
    pub metric: &'static str,
    /// Its value in the reference study.
    pub reference: f64,
    /// … and in the new one.
    pub new: f64,
    /// 2.5 % and 97.5 % percentiles of the metric over participant resamples of the reference.
    pub reference_ci: (f64, f64),
}

impl TableShift {
    /// Whether the new value lies within the reference's bootstrap interval.
    pub fn within(&self) -> bool {
        self.new >= self.reference_ci.0 && self.new <= self.reference_ci.1
    }
}

/// The Table I numbers of a set of trials (one condition): inserted fraction, time mean, SD
/// and median over the inserted trials, effort mean, jams per trial.
fn table_i_numbers(trials: &[&vfbench_trial::metrics::Metrics]) -> [f64; 6] {
    use crate::stats::{mean, median, sample_variance};
    let n = trials.len() as f64;
    let times: Vec<f64> = trials.iter().filter(|m| m.success).filter_map(|m| m.manipulation_time_s).collect();
    let effort: Vec<f64> = trials.iter().map(|m| m.effort_n_s).collect();
    [
        trials.iter().filter(|m| m.success).count() as f64 / n,
        mean(&times),
        sample_variance(&times).sqrt(),
        median(&times),
        mean(&effort),
        trials.iter().map(|m| m.jams as f64).sum::<f64>() / n,
    ]
}

const TABLE_I_METRICS: [&str; 6] = ["inserted fraction", "time mean s", "time SD s", "time median s", "effort mean N·s", "jams / trial"];

/// Table I of two studies side by side, each number with the reference's 95 % bootstrap
/// interval over participants (`resamples` resamples of the participants with replacement, all
/// of a drawn participant's trials of the condition; seeded, so the intervals are reproducible).
/// Trials without metrics are left out.
pub fn table_i_shifts(reference: &Path, new: &Path, resamples: usize, seed: u64) -> Result<Vec<TableShift>> {
    use rand::{Rng, SeedableRng};
    let (a, b) = (read_records(&reference.join("trials.jsonl"))?, read_records(&new.join("trials.jsonl"))?);
    let mut conditions: Vec<vfbench_trial::Condition> = Vec::new();
    for r in a.values() {
        if !conditions.contains(&r.plan.condition) {
            conditions.push(r.plan.condition);
        }
    }
    conditions.sort_by_key(|c| vfbench_trial::Condition::ALL.iter().position(|x| x == c));
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    let mut out = Vec::new();
    for condition in conditions {
        let of =
            |recs: &std::collections::BTreeMap<String, TrialRecord>| -> std::collections::BTreeMap<usize, Vec<vfbench_trial::metrics::Metrics>> {
                let mut by = std::collections::BTreeMap::new();
                for r in recs.values().filter(|r| r.plan.condition == condition) {
                    if let Some(m) = &r.metrics {
                        by.entry(r.plan.participant).or_insert_with(Vec::new).push(m.clone());
                    }
                }
                by
            };
        let (ref_by, new_by) = (of(&a), of(&b));
        let (ref_all, new_all): (Vec<_>, Vec<_>) = (ref_by.values().flatten().collect(), new_by.values().flatten().collect());
        let (ref_numbers, new_numbers) = (table_i_numbers(&ref_all), table_i_numbers(&new_all));
        let participants: Vec<&Vec<vfbench_trial::metrics::Metrics>> = ref_by.values().collect();
        if participants.is_empty() {
            continue;
        }
        let mut draws: Vec<[f64; 6]> = Vec::with_capacity(resamples);
        for _ in 0..resamples {
            let mut pick = Vec::new();
            for _ in 0..participants.len() {
                pick.extend(participants[rng.random_range(0..participants.len())].iter());
            }
            draws.push(table_i_numbers(&pick));
        }
        for (k, metric) in TABLE_I_METRICS.iter().enumerate() {
            let mut v: Vec<f64> = draws.iter().map(|d| d[k]).filter(|x| x.is_finite()).collect();
            v.sort_by(f64::total_cmp);
            let at = |q: f64| v.get(((q * (v.len().max(1) - 1) as f64).round()) as usize).copied().unwrap_or(f64::NAN);
            out.push(TableShift {
                condition,
                metric,
                reference: ref_numbers[k],
                new: new_numbers[k],
                reference_ci: (at(0.025), at(0.975)),
            });
        }
    }
    Ok(out)
}

/// The shifts as a Markdown table, with how many lie within the reference's interval.
pub fn shifts_markdown(shifts: &[TableShift]) -> String {
    let mut s = String::from(
        "| condition | metric | reference | new | reference 95 % bootstrap CI (participants) | within |\n|---|---|---:|---:|---:|---|\n",
    );
    for t in shifts {
        s.push_str(&format!(
            "| {} | {} | {:.3} | {:.3} | [{:.3}, {:.3}] | {} |\n",
            t.condition.name(),
            t.metric,
            t.reference,
            t.new,
            t.reference_ci.0,
            t.reference_ci.1,
            if t.within() { "yes" } else { "**no**" }
        ));
    }
    let inside = shifts.iter().filter(|t| t.within()).count();
    s.push_str(&format!("\n{inside} of {} numbers lie within the reference's seed-to-seed spread.\n", shifts.len()));
    s
}
