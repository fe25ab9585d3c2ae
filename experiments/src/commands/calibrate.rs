//! `vfbench calibrate`: the operator's one fitted parameter on the calibration population.

use std::path::Path;

use anyhow::{bail, Result};
use vfbench_study::study::{run_study, StudyConfig};

use crate::batch::Batch;
use crate::calibrate::{fit, markdown, population, shared_seeds, Evaluation, Target};

/// Fits Fitts' b from the two starting slopes `start` (s/bit) and writes calibration.{md,json}
/// into `out`, one study folder per evaluated b (`out/b_B`).
pub fn execute(batch: &Batch, out: &Path, start: &[f64]) -> Result<String> {
    let (b0, b1) = match start {
        &[b0, b1] if b0 > 0.0 && b1 > 0.0 && b0 != b1 && b0.is_finite() && b1.is_finite() => (b0, b1),
        _ => bail!("--start takes two different positive slopes (s/bit), got {start:?}"),
    };
    let study = StudyConfig::default();
    let target = Target::paper();
    // The seeds do not depend on b: checked once.
    let shared = shared_seeds(&study, &population(&study, b0));
    if !shared.is_empty() {
        bail!("the calibration population shares {} seeds with the default study", shared.len());
    }
    crate::batch::ensure_writable(out)?;
    let runner = batch.runner();
    let found = fit(target, b0, b1, |b| {
        let calibration = population(&study, b);
        let folder = out.join(format!("b_{b:.3}"));
        let records = run_study(&calibration, &folder, &batch.options(), &runner, &batch.command)?;
        let e = Evaluation::of(target, b, &vfbench_report::report::summarise(&calibration.conditions, &records)[0]);
        log::info!(
            "b {b:.3} s/bit: {}/{} inserted, time mean {:.2} s (SD {:.2}), residual {:+.2} s",
            e.inserted,
            e.trials,
            e.time_mean_s,
            e.time_sd_s,
            e.residual_s
        );
        Ok(e)
    })?;
    let wall_s = batch.wall_s();
    let provenance = vfbench_study::provenance::Provenance::collect();
    let md = markdown(&found, &provenance, wall_s);
    std::fs::write(out.join("calibration.md"), &md)?;
    let json = serde_json::json!({ "provenance": provenance, "population_seed": study.trial.calibration.population_seed, "wall_time_s": wall_s, "fit": found });
    std::fs::write(out.join("calibration.json"), serde_json::to_string_pretty(&json)? + "\n")?;
    Ok(format!("{md}\nwrote {}/calibration.{{json,md}}\n", out.display()))
}
