//! The communication link's measures per condition (`vfbench_trial::link::LinkMetrics`), for
//! studies run over a link: what the channel's energy did, what the passivity controllers did,
//! and the drift between the commanded and the remote pose.

use std::fmt::Write as _;

use serde::{Deserialize, Serialize};
use vfbench_trial::link::LinkMetrics;

/// One condition's link measures over the trials that ran.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
pub struct LinkSummary {
    /// The round trip (s).
    pub round_trip_s: f64,
    /// The least channel energy of any trial (J): below zero the channel gave out energy it had
    /// not taken in.
    pub min_network_energy_j: f64,
    /// Trials whose channel energy went below −1 J.
    pub active_trials: usize,
    /// Passivity-controller activations per trial (mean).
    pub controller_activations_mean: f64,
    /// The energy the controllers dissipated per trial (J, mean).
    pub dissipated_mean_j: f64,
    /// The drift between the commanded and the remote pose (m): the trials' means, averaged.
    pub drift_mean_m: f64,
    /// … and the largest drift any trial ended with (m).
    pub drift_final_max_m: f64,
}

impl LinkSummary {
    /// Over `trials`' link measures; None if none has any.
    pub fn of(trials: &[&LinkMetrics]) -> Option<LinkSummary> {
        let first = trials.first()?;
        let n = trials.len() as f64;
        Some(LinkSummary {
            round_trip_s: first.round_trip_s,
            min_network_energy_j: trials.iter().map(|l| l.min_network_energy_j).fold(f64::INFINITY, f64::min),
            active_trials: trials.iter().filter(|l| l.min_network_energy_j < -1.0).count(),
            controller_activations_mean: trials.iter().map(|l| l.controller_activations as f64).sum::<f64>() / n,
            dissipated_mean_j: trials.iter().map(|l| l.dissipated_j).sum::<f64>() / n,
            drift_mean_m: trials.iter().map(|l| l.drift_mean_m).sum::<f64>() / n,
            drift_final_max_m: trials.iter().map(|l| l.drift_final_m).fold(0.0, f64::max),
        })
    }
}

/// The link's measures per condition, for studies run over a link.
/// `rows`: each condition's name, trial count and link summary.
pub(crate) fn link_md<'a>(s: &mut String, rows: impl Iterator<Item = (&'a str, usize, Option<&'a LinkSummary>)> + Clone) {
    if rows.clone().all(|(_, _, l)| l.is_none()) {
        return;
    }
    let fmt = |v: f64, decimals: usize| if v.is_finite() { format!("{v:.decimals$}") } else { "–".to_string() };
    let _ = writeln!(
        s,
        "\nThe communication link (trial/src/link.rs): the least energy of the channel over any trial (below zero it gave \
         out energy it had not taken in), the trials in which it went below −1 J, the passivity controllers' activations \
         and dissipated energy per trial, and the drift between the pose the operator commands and the remote's (the \
         trials' means averaged; the largest at a trial's end).\n"
    );
    let _ = writeln!(
        s,
        "| condition | round trip s | least channel energy J | trials below −1 J | activations / trial | dissipated J / trial | drift mean mm | largest final drift mm |\n|---|---:|---:|---:|---:|---:|---:|---:|"
    );
    for (name, trials, link) in rows {
        let Some(l) = link else { continue };
        let _ = writeln!(
            s,
            "| {} | {} | {} | {}/{} | {} | {} | {} | {} |",
            name,
            fmt(l.round_trip_s, 2),
            fmt(l.min_network_energy_j, 2),
            l.active_trials,
            trials,
            fmt(l.controller_activations_mean, 0),
            fmt(l.dissipated_mean_j, 2),
            fmt(l.drift_mean_m * 1e3, 1),
            fmt(l.drift_final_max_m * 1e3, 1),
        );
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_summary_takes_the_least_energy_the_largest_drift_and_the_means() {
        let trial = |energy: f64, activations: u64, drift_final_m: f64| LinkMetrics {
            round_trip_s: 0.6,
            min_network_energy_j: energy,
            controller_activations: activations,
            dissipated_j: activations as f64 * 0.01,
            drift_mean_m: drift_final_m / 2.0,
            drift_final_m,
            ..Default::default()
        };
        let (a, b, c) = (trial(-0.0, 100, 0.004), trial(-250.0, 0, 0.1), trial(-0.5, 300, 0.01));
        let s = LinkSummary::of(&[&a, &b, &c]).expect("a summary");
        assert_eq!((s.round_trip_s, s.min_network_energy_j, s.active_trials), (0.6, -250.0, 1));
        assert!((s.controller_activations_mean - 400.0 / 3.0).abs() < 1e-12);
        assert!((s.dissipated_mean_j - 4.0 / 3.0).abs() < 1e-12);
        assert!((s.drift_mean_m - 0.114 / 6.0).abs() < 1e-12 && s.drift_final_max_m == 0.1);
        assert_eq!(LinkSummary::of(&[]), None);
    }
}
