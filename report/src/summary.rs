//! Table I's numbers: the paper's rows, and each condition's summary of a study's records
//! (summary.csv).

use std::path::Path;

use anyhow::Result;
use serde::{Deserialize, Serialize};

use crate::stats::{mean, median, sample_variance as var};
use vfbench_study::study::TrialRecord;
use vfbench_trial::condition::Condition;
use vfbench_trial::metrics::Metrics;

/// A row of the paper's Table I. The brackets are labelled "variance" in the paper.
#[derive(Debug, Clone, Copy)]
pub struct PaperTableIRow {
    /// The condition.
    pub condition: Condition,
    /// The flexibility the paper rates it with.
    pub flexibility: &'static str,
    /// Manipulation time (s): mean (bracket).
    pub time_s: (f64, f64),
    /// NASA-TLX: mean (bracket).
    pub tlx: (f64, f64),
    /// SUS: mean (bracket).
    pub sus: (f64, f64),
}

/// Table I of the paper: manipulation time, NASA-TLX workload and SUS, mean (bracket).
pub const PAPER_TABLE_I: [PaperTableIRow; 3] = [
    PaperTableIRow { condition: Condition::ProbMultiModal, flexibility: "high", time_s: (27.8, 18.1), tlx: (5.9, 3.4), sus: (70.2, 15.6) },
    PaperTableIRow {
        condition: Condition::ProbVisualServoing,
        flexibility: "high",
        time_s: (29.0, 18.8),
        tlx: (6.5, 3.6),
        sus: (70.2, 15.8),
    },
    PaperTableIRow { condition: Condition::MultiModal, flexibility: "low", time_s: (22.9, 15.7), tlx: (4.7, 2.9), sus: (81.0, 12.4) },
];

/// Table II of the paper: (dependent variable, factor, df1, df2, F, p).
pub const PAPER_TABLE_II: [(&str, &str, &str, &str, &str, &str); 6] = [
    ("Manipulation time", "Fixture", "2", "28", "1.0764", "n.s."),
    ("Manipulation time", "Run", "2", "28", "1.5299", "n.s."),
    ("Manipulation time", "Fixture × Run", "8 (sic; 4 for 3 × 3 levels)", "56", "0.7131", "n.s."),
    ("Average TLX", "Fixture", "1.39 (GG)", "19.46 (GG)", "4.1347", "< .05"),
    ("Average TLX", "Run", "2", "28", "9.8455", "< .001"),
    ("Average TLX", "Fixture × Run", "8 (sic)", "56", "1.1958", "n.s."),
];

/// One condition's row of the simulated Table I and the study's other per-condition figures (summary.csv).
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
pub struct ConditionSummary {
    /// The condition.
    pub condition: Condition,
    /// Its trials (planned, run or failed).
    pub trials: usize,
    /// Those inserted.
    pub inserted: usize,
    /// inserted / trials.
    #[serde(deserialize_with = "vfbench_trial::table::f64_or_nan")]
    pub success_rate: f64,
    /// Over the successful trials.
    #[serde(deserialize_with = "vfbench_trial::table::f64_or_nan")]
    pub time_mean_s: f64,
    /// The manipulation time's variance over the inserted trials (s²).
    #[serde(deserialize_with = "vfbench_trial::table::f64_or_nan")]
    pub time_variance_s2: f64,
    /// … its standard deviation (s).
    #[serde(deserialize_with = "vfbench_trial::table::f64_or_nan")]
    pub time_sd_s: f64,
    /// … its median (s).
    #[serde(deserialize_with = "vfbench_trial::table::f64_or_nan")]
    pub time_median_s: f64,
    /// … its minimum (s).
    #[serde(deserialize_with = "vfbench_trial::table::f64_or_nan")]
    pub time_min_s: f64,
    /// … its maximum (s).
    #[serde(deserialize_with = "vfbench_trial::table::f64_or_nan")]
    pub time_max_s: f64,
    /// Over all trials that ran.
    #[serde(deserialize_with = "vfbench_trial::table::f64_or_nan")]
    pub effort_mean_n_s: f64,
    /// The effort's standard deviation over the trials that ran (N·s).
    #[serde(deserialize_with = "vfbench_trial::table::f64_or_nan")]
    pub effort_sd_n_s: f64,
    /// Jams per trial that ran.
    #[serde(deserialize_with = "vfbench_trial::table::f64_or_nan")]
    pub jams_per_trial: f64,
    /// Median final distance of the plug from the target's axis (mm).
    #[serde(deserialize_with = "vfbench_trial::table::f64_or_nan")]
    pub final_error_median_mm: f64,
    /// Median peak contact force (N).
    #[serde(deserialize_with = "vfbench_trial::table::f64_or_nan")]
    pub peak_contact_median_n: f64,
    /// The trajectory fixture's pull at the target (the paper's VI-D ≈ 0.03 N) over every
    /// trial that reached the target, failed ones included.
    pub trajectory_force_at_target_mean_n: Option<f64>,
    /// … over the inserted trials only (what the paper's number describes), and their count.
    #[serde(default)]
    pub trajectory_force_at_target_inserted_mean_n: Option<f64>,
    /// How many inserted trials reached the target's window.
    #[serde(default)]
    pub trajectory_force_at_target_inserted: usize,
    /// Median time to the first confirmed detection (s), over the trials with one.
    pub first_detection_median_s: Option<f64>,
    /// Detector, MLE, trajectory and MuJoCo errors the trials survived, summed.
    pub errors_survived: u64,
    /// Mean simulated time per operator phase over all trials that ran (s).
    #[serde(default)]
    pub phase_mean_s: vfbench_trial::metrics::PhaseTimes,
    /// The operator's looks and corrective sub-movements per trial (means over all trials).
    #[serde(default, deserialize_with = "vfbench_trial::table::f64_or_nan")]
    pub looks_per_trial: f64,
    /// Corrective sub-movements per trial.
    #[serde(default, deserialize_with = "vfbench_trial::table::f64_or_nan")]
    pub submovements_per_trial: f64,
    /// The false-fixture impulse (`Metrics::false_fixture_impulse_n_s`), mean and largest over
    /// the trials that measured it; absent where none did (records made before it existed).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub false_fixture_impulse_mean_n_s: Option<f64>,
    /// … and the largest.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub false_fixture_impulse_max_n_s: Option<f64>,
    /// The communication link's measures, in studies run over a link (`link_summary.rs`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub link: Option<crate::link_summary::LinkSummary>,
    /// The failed trials: (id, why).
    pub failures: Vec<(String, String)>,
}

/// The summary rows of `conditions` over `records`, in that order.
pub fn summarise(conditions: &[Condition], records: &[TrialRecord]) -> Vec<ConditionSummary> {
    conditions
        .iter()
        .map(|&c| {
            let rs: Vec<&TrialRecord> = records.iter().filter(|r| r.plan.condition == c).collect();
            let ran: Vec<&Metrics> = rs.iter().filter_map(|r| r.metrics.as_ref()).collect();
            let times: Vec<f64> = ran.iter().filter(|m| m.success).filter_map(|m| m.manipulation_time_s).collect();
            let effort: Vec<f64> = ran.iter().map(|m| m.effort_n_s).filter(|v| v.is_finite()).collect();
            let traj: Vec<f64> = ran.iter().filter_map(|m| m.trajectory_force_at_target_n).collect();
            let traj_inserted: Vec<f64> = ran.iter().filter(|m| m.success).filter_map(|m| m.trajectory_force_at_target_n).collect();
            let det: Vec<f64> = ran.iter().filter_map(|m| m.time_to_first_detection_s).collect();
            let inserted = ran.iter().filter(|m| m.success).count();
            let false_impulse: Vec<f64> = ran.iter().filter_map(|m| m.false_fixture_impulse_n_s).collect();
            let over_ran = |f: fn(&Metrics) -> f64| ran.iter().map(|m| f(m)).collect::<Vec<f64>>();
            ConditionSummary {
                condition: c,
                trials: rs.len(),
                inserted,
                success_rate: if rs.is_empty() { f64::NAN } else { inserted as f64 / rs.len() as f64 },
                time_mean_s: mean(&times),
                time_variance_s2: var(&times),
                time_sd_s: var(&times).sqrt(),
                time_median_s: median(&times),
                time_min_s: times.iter().copied().fold(f64::NAN, f64::min),
                time_max_s: times.iter().copied().fold(f64::NAN, f64::max),
                effort_mean_n_s: mean(&effort),
                effort_sd_n_s: var(&effort).sqrt(),
                jams_per_trial: mean(&over_ran(|m| m.jams as f64)),
                final_error_median_mm: median(&over_ran(|m| m.final_position_error_mm)),
                peak_contact_median_n: median(&over_ran(|m| m.peak_contact_force_n)),
                trajectory_force_at_target_mean_n: if traj.is_empty() { None } else { Some(mean(&traj)) },
                trajectory_force_at_target_inserted_mean_n: if traj_inserted.is_empty() { None } else { Some(mean(&traj_inserted)) },
                trajectory_force_at_target_inserted: traj_inserted.len(),
                first_detection_median_s: if det.is_empty() { None } else { Some(median(&det)) },
                errors_survived: ran.iter().map(|m| (m.detector_errors + m.mle_errors + m.trajectory_errors + m.sim_warnings) as u64).sum(),
                phase_mean_s: vfbench_trial::metrics::PhaseTimes {
                    approach: mean(&over_ran(|m| m.phase_time_s.approach)),
                    align: mean(&over_ran(|m| m.phase_time_s.align)),
                    insert: mean(&over_ran(|m| m.phase_time_s.insert)),
                    back_off: mean(&over_ran(|m| m.phase_time_s.back_off)),
                    holding: mean(&over_ran(|m| m.phase_time_s.holding)),
                },
                looks_per_trial: mean(&over_ran(|m| m.operator_work.looks as f64)),
                submovements_per_trial: mean(&over_ran(|m| m.operator_work.submovements as f64)),
                false_fixture_impulse_mean_n_s: (!false_impulse.is_empty()).then(|| mean(&false_impulse)),
                false_fixture_impulse_max_n_s: false_impulse.iter().copied().reduce(f64::max),
                link: crate::link_summary::LinkSummary::of(&ran.iter().filter_map(|m| m.link.as_ref()).collect::<Vec<_>>()),
                failures: rs.iter().filter(|r| !r.success()).map(|r| (r.plan.id.clone(), r.reason().to_string())).collect(),
            }
        })
        .collect()
}

/// summary.csv: one row per condition, columns from [`ConditionSummary`]'s serde form.
pub fn write_summary_csv(summary: &[ConditionSummary], path: &Path) -> Result<()> {
    // Every field present (Options as null): the columns; the false-fixture impulse's only where
    // some row has it.
    let mut template = summarise(&[Condition::NoFixture], &[]).remove(0);
    if summary.iter().any(|r| r.false_fixture_impulse_mean_n_s.is_some()) {
        template.false_fixture_impulse_mean_n_s = Some(0.0);
        template.false_fixture_impulse_max_n_s = Some(0.0);
    }
    if summary.iter().any(|r| r.link.is_some()) {
        template.link = Some(crate::link_summary::LinkSummary::default());
    }
    vfbench_trial::table::write_csv(path, &template, summary, &[])
}
