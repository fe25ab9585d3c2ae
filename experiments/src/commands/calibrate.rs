//! `vfbench calibrate`: the operator's one fitted parameter on the calibration population.

use std::path::Path;

use anyhow::{bail, Result};
use vfbench_study::study::{run_study, StudyConfig};

use crate::batch::Batch;
use crate::calibrate::{fit, markdown, population, shared_seeds, Evaluation, Parameter, Target};

/// Fits the parameter of `study`'s operator ([`Parameter::of`]) from the two starting values
/// `start` and writes calibration.{md,json} into `out`, one study folder per evaluated value
/// (`out/b_B` or `out/dwell_D`).
pub fn execute(batch: &Batch, out: &Path, start: &[f64], study: &StudyConfig) -> Result<String> {
    let parameter = Parameter::of(study);
    let (lo, hi) = parameter.range();
    let (b0, b1) = match start {
        &[b0, b1]
            if b0 != b1
                && (lo..=hi).contains(&b0)
                && (lo..=hi).contains(&b1)
                && (parameter == Parameter::LookDwell || b0 > 0.0 && b1 > 0.0) =>
        {
            (b0, b1)
        }
        _ => bail!("--start takes two different values of {} within [{lo}, {hi}] {}, got {start:?}", parameter.path(), parameter.unit()),
    };
    study.validate()?;
    let target = Target::paper();
    // The seeds do not depend on the parameter: checked once.
    let shared = shared_seeds(study, &population(study, parameter, b0));
    if !shared.is_empty() {
        bail!("the calibration population shares {} seeds with the default study", shared.len());
    }
    batch.check_fixture_sets(study)?;
    crate::batch::ensure_writable(out)?;
    let runner = batch.runner();
    let found = fit(target, parameter, b0, b1, |b| {
        let calibration = population(study, parameter, b);
        let folder = out.join(parameter.folder(b));
        let records = run_study(&calibration, &folder, &batch.options(), &runner, &batch.command)?;
        let e = Evaluation::of(target, b, &vfbench_report::report::summarise(&calibration.conditions, &records)[0]);
        log::info!(
            "{} {b:.3} {}: {}/{} inserted, time mean {:.2} s (SD {:.2}), residual {:+.2} s",
            parameter.symbol(),
            parameter.unit(),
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
    vfbench_trial::files::write_whole(&out.join("calibration.md"), &md)?;
    let json = serde_json::json!({ "provenance": provenance, "population_seed": study.trial.calibration.population_seed, "wall_time_s": wall_s, "fit": found });
    vfbench_trial::files::write_whole(&out.join("calibration.json"), serde_json::to_string_pretty(&json)? + "\n")?;
    Ok(format!("{md}\nwrote {}/calibration.{{json,md}}\n", out.display()))
}
