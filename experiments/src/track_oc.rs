//! The tracker's operating characteristic: for each confirmation rule, how likely a connector
//! seen with detection probability P_d is confirmed (gets a fixture) and how soon, and how many
//! false tracks uniform phantoms confirm per second — measured on synthetic detection streams
//! through the trial's own tracker, beside the formulas.
//!
//! | quantity | stream | formula |
//! |---|---|---|
//! | P(a connector is confirmed within the rule's window) | a connector at one pose, detected with probability P_d per frame | M of N: Σ_{i=M..N} C(N,i) P_d^i (1−P_d)^(N−i); the paper's rule: P_d (its window is one frame) |
//! | confirmation delay | the same, over the confirmed streams | – |
//! | false tracks confirmed per second | phantoms only, at `rate` per frame, placed as `config::Corruption` places them | each phantom starts a track, which confirms when M − 1 of its next N − 1 frames put a phantom in its gate: rate × Σ_{i=M−1..N−1} C(N−1,i) g^i (1−g)^(N−1−i), g = rate × gate area / board area × ½ (the yaw) |

use rand::{Rng, SeedableRng};
use serde::Serialize;
use vfbench_controller::gaussian::Gaussian;
use vfbench_controller::manifold::{Cov6, Pose, Quat};
use vfbench_controller::tracking::{m_of_n_confirmation_probability, Confirmation, Tracker, TrackerParams};
use vfbench_trial::perception::{phantom_place, PHANTOM_HALF_X_M, PHANTOM_HALF_Y_M};

/// The camera rate the delays are converted at (Hz, the default `trial.camera_rate_hz`).
pub const FRAME_RATE_HZ: f64 = 30.0;

/// A rule with its name in the tables.
#[derive(Debug, Clone, Copy, Serialize)]
pub struct NamedRule {
    /// The rule's name in tables.
    pub name: &'static str,
    /// The rule.
    #[serde(skip)]
    pub confirmation: Confirmation,
}

/// The rules compared: the paper's and the named variants.
pub fn rules() -> Vec<NamedRule> {
    vec![
        NamedRule { name: "first detection (paper)", confirmation: Confirmation::FirstDetection },
        NamedRule { name: "2 of 3", confirmation: Confirmation::MOfN { m: 2, n: 3 } },
        NamedRule { name: "3 of 5", confirmation: Confirmation::MOfN { m: 3, n: 5 } },
        NamedRule {
            name: "score (P_d 0.9, P_fa 0.003, confirm 10, delete −2)",
            confirmation: Confirmation::Score { p_detect: 0.9, p_false_alarm: 0.003, confirm_llr: 10.0, delete_llr: -2.0 },
        },
    ]
}

/// The window a rule's confirmation probability is measured over (frames in view).
fn window(confirmation: &Confirmation) -> u32 {
    match *confirmation {
        Confirmation::FirstDetection => 1,
        Confirmation::MOfN { n, .. } => n,
        Confirmation::Score { .. } => 5,
    }
}

/// The formula's probability of confirming within the window, where there is one.
fn formula_true(confirmation: &Confirmation, p_detect: f64) -> Option<f64> {
    match *confirmation {
        Confirmation::FirstDetection => Some(p_detect),
        Confirmation::MOfN { m, n } => Some(m_of_n_confirmation_probability(m, n, p_detect)),
        Confirmation::Score { .. } => None,
    }
}

/// One rule at one detection probability.
#[derive(Debug, Clone, Serialize)]
pub struct TrueRow {
    /// The rule.
    pub rule: &'static str,
    /// P_d.
    pub p_detect: f64,
    /// The rule's window (frames).
    pub window_frames: u32,
    /// Confirmed fraction of the streams.
    pub measured: f64,
    /// The binomial formula's, where one applies.
    pub formula: Option<f64>,
    /// Mean frames from the first in view to confirmation, over the confirmed streams (1 = at once).
    pub delay_frames: f64,
    /// Streams simulated.
    pub streams: usize,
}

/// One rule at one phantom rate.
#[derive(Debug, Clone, Serialize)]
pub struct FalseRow {
    /// The rule.
    pub rule: &'static str,
    /// Phantoms per frame.
    pub phantom_rate_per_frame: f64,
    /// False tracks confirmed per second.
    pub measured_per_s: f64,
    /// The clutter formula's, where one applies.
    pub formula_per_s: Option<f64>,
    /// Simulated seconds.
    pub seconds: f64,
}

fn measurement(x: f64, y: f64, yaw: f64) -> Gaussian {
    let mut cov = Cov6::zeros();
    for i in 0..6 {
        cov[(i, i)] = if i < 3 { 1e-6 } else { 1e-4 };
    }
    let down = Quat::from_axis_angle(&nalgebra::Vector3::x_axis(), std::f64::consts::PI);
    Gaussian::new(Pose::new(nalgebra::Vector3::new(x, y, 0.0), Quat::from_axis_angle(&nalgebra::Vector3::z_axis(), yaw) * down), cov)
}

/// P(confirmed within the window) and the delay, over `streams` streams.
pub fn true_row(rule: &NamedRule, p_detect: f64, streams: usize, seed: u64) -> TrueRow {
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    let frames = window(&rule.confirmation);
    let connector = [measurement(0.5, 0.0, 0.0)];
    let (mut confirmed, mut delay_sum) = (0usize, 0.0);
    for _ in 0..streams {
        let mut tracker = Tracker::new(TrackerParams { confirmation: rule.confirmation, ..TrackerParams::default() });
        for frame in 1..=frames {
            let seen: &[Gaussian] = if rng.random::<f64>() < p_detect { &connector } else { &[] };
            tracker.update(seen);
            if tracker.confirmed().next().is_some() {
                confirmed += 1;
                delay_sum += f64::from(frame);
                break;
            }
        }
    }
    TrueRow {
        rule: rule.name,
        p_detect,
        window_frames: frames,
        measured: confirmed as f64 / streams as f64,
        formula: formula_true(&rule.confirmation, p_detect),
        delay_frames: if confirmed > 0 { delay_sum / confirmed as f64 } else { f64::NAN },
        streams,
    }
}

/// False tracks confirmed per second by phantoms alone at `rate` per frame, over `frames`.
pub fn false_row(rule: &NamedRule, rate: f64, frames: usize, seed: u64) -> FalseRow {
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    let mut tracker = Tracker::new(TrackerParams { confirmation: rule.confirmation, ..TrackerParams::default() });
    let mut ever_confirmed = std::collections::BTreeSet::new();
    for _ in 0..frames {
        let phantoms: Vec<Gaussian> = if rng.random::<f64>() < rate {
            let (x, y, yaw) = phantom_place(&mut rng);
            vec![measurement(x, y, yaw)]
        } else {
            Vec::new()
        };
        tracker.update(&phantoms);
        ever_confirmed.extend(tracker.confirmed().map(|t| t.id));
    }
    let seconds = frames as f64 / FRAME_RATE_HZ;
    let gate = TrackerParams::default().gate_m;
    let in_gate = rate * std::f64::consts::PI * gate * gate / (4.0 * PHANTOM_HALF_X_M * PHANTOM_HALF_Y_M) * 0.5;
    let formula_per_s = match rule.confirmation {
        Confirmation::FirstDetection => Some(rate * FRAME_RATE_HZ),
        Confirmation::MOfN { m, n } => Some(rate * FRAME_RATE_HZ * m_of_n_confirmation_probability(m - 1, n - 1, in_gate)),
        Confirmation::Score { .. } => None,
    };
    FalseRow {
        rule: rule.name,
        phantom_rate_per_frame: rate,
        measured_per_s: ever_confirmed.len() as f64 / seconds,
        formula_per_s,
        seconds,
    }
}

/// The whole characteristic: every rule at each P_d and each phantom rate.
pub fn characteristic(p_detects: &[f64], rates: &[f64], streams: usize, frames: usize) -> (Vec<TrueRow>, Vec<FalseRow>) {
    let mut trues = Vec::new();
    let mut falses = Vec::new();
    for (k, rule) in rules().iter().enumerate() {
        for (i, &p) in p_detects.iter().enumerate() {
            trues.push(true_row(rule, p, streams, 1000 * k as u64 + i as u64));
        }
        for (i, &r) in rates.iter().enumerate() {
            falses.push(false_row(rule, r, frames, 5000 + 1000 * k as u64 + i as u64));
        }
    }
    (trues, falses)
}

/// The page: both tables with the formulas beside the measurements.
pub fn markdown(trues: &[TrueRow], falses: &[FalseRow], command: &str) -> String {
    let f = |v: Option<f64>, d: usize| vfbench_report::report::fmt(v.unwrap_or(f64::NAN), d);
    let mut s = format!(
        "# The tracker's operating characteristic\n\nCommand: `{command}`. Synthetic detection streams through the trial's tracker \
         (controller/src/tracking.rs, gate {:.0} mm); formulas in experiments/src/track_oc.rs.\n\n\
         ## A connector in view\n\nDetected with probability P_d per frame; confirmed within the rule's window (frames in view), and the \
         mean frames to confirmation (1 = at the first frame; ms at {FRAME_RATE_HZ} Hz).\n\n\
         | rule | P_d | window | confirmed (measured) | formula | delay frames | delay ms | streams |\n|---|---:|---:|---:|---:|---:|---:|---:|\n",
        TrackerParams::default().gate_m * 1e3
    );
    for r in trues {
        s += &format!(
            "| {} | {:.2} | {} | {:.4} | {} | {:.2} | {:.0} | {} |\n",
            r.rule,
            r.p_detect,
            r.window_frames,
            r.measured,
            f(r.formula, 4),
            r.delay_frames,
            r.delay_frames * 1e3 / FRAME_RATE_HZ,
            r.streams
        );
    }
    s += "\n## Phantoms only\n\nUniform phantoms over the board (as `trial.corruption.false_positive_rate` places them), one per frame \
          with the given probability; false tracks confirmed per second.\n\n\
          | rule | phantoms per frame | false tracks / s (measured) | formula | simulated s |\n|---|---:|---:|---:|---:|\n";
    for r in falses {
        s += &format!(
            "| {} | {:.2} | {:.4} | {} | {:.0} |\n",
            r.rule,
            r.phantom_rate_per_frame,
            r.measured_per_s,
            f(r.formula_per_s, 4),
            r.seconds
        );
    }
    s
}

/// The figure: a connector's confirmation against P_d (dots measured, lines the formula, or the
/// measurements where there is none), and the false tracks per second against the phantom rate.
pub fn figure(path: &std::path::Path, trues: &[TrueRow], falses: &[FalseRow]) -> anyhow::Result<()> {
    use plotters::style::RGBColor;
    use vfbench_report::figures::{scatter_panels, ScatterPanel, ScatterSeries};
    const COLOURS: [RGBColor; 4] = [RGBColor(200, 60, 40), RGBColor(40, 110, 200), RGBColor(30, 150, 80), RGBColor(130, 60, 170)];
    let mut confirm = Vec::new();
    let mut false_tracks = Vec::new();
    for (k, rule) in rules().iter().enumerate() {
        let colour = COLOURS[k % COLOURS.len()];
        let mine: Vec<&TrueRow> = trues.iter().filter(|r| r.rule == rule.name).collect();
        let points: Vec<(f64, f64)> = mine.iter().map(|r| (r.p_detect, r.measured)).collect();
        let line = match formula_true(&rule.confirmation, 0.5) {
            Some(_) => (0..=50)
                .map(|i| 0.4 + 0.6 * f64::from(i) / 50.0)
                .filter_map(|p| formula_true(&rule.confirmation, p).map(|v| (p, v)))
                .collect(),
            None => points.clone(),
        };
        confirm.push(ScatterSeries { name: rule.name.to_string(), colour, points, line });
        let mine: Vec<(f64, f64)> =
            falses.iter().filter(|r| r.rule == rule.name).map(|r| (r.phantom_rate_per_frame, r.measured_per_s)).collect();
        false_tracks.push(ScatterSeries { name: rule.name.to_string(), colour, points: mine.clone(), line: mine });
    }
    let top = falses.iter().map(|r| r.measured_per_s).fold(1.0, f64::max) * 1.1;
    scatter_panels(
        path,
        2,
        &[
            ScatterPanel {
                title: "A connector in view: confirmed within the rule's window".into(),
                x_desc: "detection probability per frame P_d".into(),
                y_desc: "P(confirmed)".into(),
                x_range: (0.4, 1.0),
                y_range: (0.0, 1.05),
                series: confirm,
            },
            ScatterPanel {
                title: "Phantoms only: false tracks confirmed".into(),
                x_desc: "phantoms per frame".into(),
                y_desc: "false tracks per second".into(),
                x_range: (0.0, 0.32),
                y_range: (0.0, top),
                series: false_tracks,
            },
        ],
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn measured_confirmation_matches_the_formula_within_two_points() {
        let (trues, falses) = characteristic(&[0.5, 0.9], &[0.1], 20_000, 30 * 600);
        for r in &trues {
            if let Some(formula) = r.formula {
                assert!((r.measured - formula).abs() < 0.02, "{r:?}");
            }
        }
        // The paper's rule confirms every phantom (3 per second at 0.1 per frame, within 5 %);
        // 3 of 5 almost none.
        let paper = falses.iter().find(|r| r.rule.starts_with("first")).unwrap();
        assert!((paper.measured_per_s / 3.0 - 1.0).abs() < 0.05, "{paper:?}");
        let three_of_five = falses.iter().find(|r| r.rule == "3 of 5").unwrap();
        assert!(three_of_five.measured_per_s < 0.01, "{three_of_five:?}");
    }
}
