//! Two studies' trials compared metric by metric (`vfbench compare REFERENCE NEW`): the check
//! that a recomputed study reproduces a committed one. Wall-clock costs are not compared.

use std::path::Path;

use anyhow::{bail, Result};

use crate::study::{read_records, TrialRecord};

/// One metric of one trial that differs.
#[derive(Debug, Clone, PartialEq)]
pub struct Difference {
    pub id: String,
    /// The metric (a flattened column name, `table.rs`), or "record" for a missing trial.
    pub metric: String,
    pub reference: String,
    pub new: String,
    /// |new − reference| for numbers.
    pub by: Option<f64>,
}

/// The result of a comparison.
#[derive(Debug, Default)]
pub struct Comparison {
    pub compared: usize,
    pub differences: Vec<Difference>,
}

fn cells(r: &TrialRecord) -> Result<Vec<(String, String)>> {
    #[derive(serde::Serialize)]
    struct Compared<'a> {
        plan: &'a crate::study::PlannedTrial,
        metrics: &'a Option<crate::metrics::Metrics>,
        failure: &'a Option<String>,
    }
    crate::table::flatten(&Compared { plan: &r.plan, metrics: &r.metrics, failure: &r.failure }, &["metrics", "plan"])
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
