//! The study's outputs: summary.csv, report.md and report.json, and the figures, from a study's
//! records. What they hold is built in `summary.rs` (Table I's numbers), `inference.rs` (Table
//! II's tests) and `page.rs` (report.md), re-exported here.

use std::path::Path;

use anyhow::{Context, Result};
use serde::Serialize;

pub use crate::inference::*;
pub use crate::link_summary::*;
pub use crate::page::*;
pub use crate::summary::*;
use vfbench_study::study::{StudyConfig, StudyManifest, TrialRecord};
use vfbench_trial::condition::Condition;

/// Everything `vfbench study` writes after the trials: CSVs, figures, report.{md,json}. The
/// figures use only what the trials recorded (trials.jsonl and the kept force series).
pub fn write_outputs(
    out: &Path,
    manifest: &StudyManifest,
    records: &[TrialRecord],
    wall_s: f64,
    with_figures: bool,
) -> Result<Vec<ConditionSummary>> {
    let config = &manifest.config;
    vfbench_study::study::write_trials_csv(records, &out.join("trials.csv"))?;
    let summary = summarise(&config.all_conditions(), records);
    write_summary_csv(&summary, &out.join("summary.csv"))?;
    let inferences = study_inferences(config, records);
    let mut figures = Vec::new();
    if with_figures {
        match make_figures(out, config, records, &summary) {
            Ok(f) => figures = f,
            Err(e) => log::warn!("figures skipped: {e:#}"),
        }
    }
    vfbench_trial::files::write_whole(&out.join("report.md"), markdown(manifest, records, &summary, &inferences, wall_s, &figures))?;
    #[derive(Serialize)]
    struct Report<'a> {
        summary: &'a [ConditionSummary],
        inferences: &'a [Inference],
    }
    vfbench_trial::files::write_whole(
        &out.join("report.json"),
        serde_json::to_string_pretty(&Report { summary: &summary, inferences: &inferences })?,
    )?;
    Ok(summary)
}

/// Why a trial is in the forces figure.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FigureTrial {
    /// The median manipulation time of the condition's inserted trials (the lower of the two
    /// middle ones for an even count; ties by trial id).
    MedianTime,
    /// The median trial's forces were not kept (a folder from before every trial kept its
    /// forces): the first trial in plan order whose forces were.
    FirstKept,
}

impl FigureTrial {
    /// How the page names the figure's trial.
    pub fn describe(self) -> &'static str {
        match self {
            FigureTrial::MedianTime => "the median time",
            FigureTrial::FirstKept => "not the median: the first trial whose forces were kept",
        }
    }
}

/// The trial of each condition (in `conditions`' order) the forces figure shows: the median-time
/// inserted one if `out/forces/` holds its forces, else the first one that does; a condition
/// with neither is left out.
pub fn forces_figure_trials<'r>(out: &Path, conditions: &[Condition], records: &'r [TrialRecord]) -> Vec<(&'r TrialRecord, FigureTrial)> {
    let kept = |r: &TrialRecord| vfbench_study::study::forces_path(out, &r.plan.id).exists();
    let mut chosen = Vec::new();
    for &c in conditions {
        let of_c: Vec<&TrialRecord> = records.iter().filter(|r| r.plan.condition == c).collect();
        let mut inserted: Vec<(f64, &TrialRecord)> = of_c
            .iter()
            .filter_map(|r| r.metrics.as_ref().filter(|m| m.success).and_then(|m| m.manipulation_time_s).map(|t| (t, *r)))
            .filter(|(t, _)| t.is_finite())
            .collect();
        inserted.sort_by(|a, b| a.0.total_cmp(&b.0).then_with(|| a.1.plan.id.cmp(&b.1.plan.id)));
        match inserted.get(inserted.len().saturating_sub(1) / 2).map(|(_, r)| *r).filter(|r| kept(r)) {
            Some(median) => chosen.push((median, FigureTrial::MedianTime)),
            None => {
                if let Some(first) = of_c.into_iter().find(|r| kept(r)) {
                    chosen.push((first, FigureTrial::FirstKept));
                }
            }
        }
    }
    chosen
}

/// Removes the kept forces of every trial of `out/forces/` but the figure's (once a study is
/// complete the others are not read again; 0.5 MB each).
fn prune_forces(out: &Path, chosen: &[(&TrialRecord, FigureTrial)]) -> Result<()> {
    let keep: std::collections::BTreeSet<std::path::PathBuf> =
        chosen.iter().map(|(r, _)| vfbench_study::study::forces_path(out, &r.plan.id)).collect();
    let Ok(entries) = std::fs::read_dir(out.join("forces")) else { return Ok(()) };
    for e in entries {
        let path = e?.path();
        if path.extension().is_some_and(|x| x == "json") && !keep.contains(&path) {
            std::fs::remove_file(&path).with_context(|| format!("removing {}", path.display()))?;
        }
    }
    Ok(())
}

fn make_figures(out: &Path, config: &StudyConfig, records: &[TrialRecord], summary: &[ConditionSummary]) -> Result<Vec<String>> {
    use vfbench_controller::manifold::Pose;
    use vfbench_controller::moe::{gate, MoeParams};
    let mut names = Vec::new();
    let groups: Vec<(Condition, Vec<f64>)> = summary
        .iter()
        .map(|s| {
            let times = records
                .iter()
                .filter(|r| r.plan.condition == s.condition)
                .filter_map(|r| r.metrics.as_ref())
                .filter(|m| m.success)
                .filter_map(|m| m.manipulation_time_s)
                .collect();
            (s.condition, times)
        })
        .collect();
    crate::figures::manipulation_time_boxplot(&out.join("manipulation_time.png"), &groups)?;
    names.push("manipulation_time.png".to_string());

    // The forces the trials kept while they ran (`study.rs`): each condition's median-time trial.
    let chosen = forces_figure_trials(out, &summary.iter().map(|s| s.condition).collect::<Vec<_>>(), records);
    prune_forces(out, &chosen)?;
    let mut traces = Vec::new();
    for (r, which) in chosen {
        match vfbench_study::study::read_forces(out, &r.plan.id) {
            Ok(forces) => {
                let time = r.metric(|m| m.manipulation_time_s).flatten().unwrap_or(f64::NAN);
                traces.push((r.plan.condition, format!("{} ({}, {time:.1} s; {})", r.plan.id, r.reason(), which.describe()), forces));
            }
            Err(e) => log::warn!("forces figure without {}: {e:#}", r.plan.id),
        }
    }
    if !traces.is_empty() {
        crate::figures::forces_over_trial(&out.join("forces.png"), &traces)?;
        names.push("forces.png".to_string());
    }

    // Fig. 5 with the board's connector poses (from the model's constants): the paper's
    // l = 6 cm and the study's.
    let sockets = vfbench_trial::geometry::analytic_sockets();
    let labels: Vec<(char, f64, f64)> = sockets.iter().map(|(l, p)| (*l, p.position.x, p.position.y)).collect();
    let b = vfbench_sim::models::cubesat::BACKPLANE_POS_M;
    let weights = |params: MoeParams| {
        let sockets = sockets.clone();
        move |x: f64, y: f64| {
            sockets
                .iter()
                .map(|(_, mu)| gate(&Pose::new(nalgebra::Vector3::new(x, y, mu.position.z), mu.rotation), mu, &params))
                .fold(0.0, f64::max)
        }
    };
    let paper = MoeParams::default();
    let mut ours = MoeParams::default();
    ours.gating_lengths[0] = config.trial.gating_length_xy_m;
    ours.gating_lengths[1] = config.trial.gating_length_xy_m;
    let panels: Vec<crate::figures::Panel> = vec![
        (format!("max h_m, l = {:.0} mm (paper)", paper.gating_lengths[0] * 1e3), Box::new(weights(paper))),
        (format!("max h_m, l = {:.0} mm (study)", ours.gating_lengths[0] * 1e3), Box::new(weights(ours))),
    ];
    crate::figures::gating_map(&out.join("gating_map.png"), (b[0], b[1]), 0.06, &labels, &panels)?;
    names.push("gating_map.png".to_string());
    Ok(names)
}
