//! `vfbench sensitivity`: the default study under each named operator population, and which
//! conclusions hold in all.

use std::path::Path;

use anyhow::{anyhow, bail, Context, Result};
use vfbench_study::study::{run_or_read, StudyConfig};
use vfbench_trial::operator::{population::NAMES, Population};

use crate::batch::Batch;
use crate::sensitivity::{analyse, claims, consistency, figure, markdown};

/// Runs (or reads) `base` under every population named in `populations` (the `default` one is
/// read from `default_study`, the others go to `out/NAME`) and writes sensitivity.{md,json,png}.
pub fn execute(batch: &Batch, out: &Path, base: &StudyConfig, populations: &[String], default_study: &Path) -> Result<String> {
    let mut chosen = Vec::new();
    for name in populations {
        let population =
            Population::named(name).ok_or_else(|| anyhow!("unknown population {name:?}; the named ones are {}", NAMES.join(", ")))?;
        let mut study = base.clone();
        study.trial.population = population;
        study.validate().with_context(|| format!("population {name}"))?;
        batch.check_fixture_sets(&study)?;
        let folder = if name == "default" { default_study.to_path_buf() } else { out.join(name) };
        chosen.push((name.clone(), study, folder));
    }
    if chosen.is_empty() {
        bail!("--populations: name at least one");
    }
    crate::batch::ensure_writable(out)?;
    let runner = batch.runner();
    let mut results = Vec::new();
    for (name, study, folder) in &chosen {
        log::info!("population {name}: {}", folder.display());
        let (manifest, records) = run_or_read(study, folder, &batch.options(), &runner, &batch.command)?;
        results.push(analyse(name, &vfbench_trial::files::name_in_repository(folder), &manifest.git_revision, &manifest.config, &records));
    }
    let wall_s = batch.wall_s();
    let md = markdown(&results, &batch.command, wall_s);
    let json = serde_json::json!({
        "command": batch.command,
        "provenance": vfbench_study::provenance::Provenance::collect(),
        "provenance": vfbench_study::provenance::Provenance::collect(),
        "wall_time_s": wall_s,
        "populations": results,
        "consistency": consistency(&results),
        "claims": claims(&results),
    });
    vfbench_trial::files::write_whole(&out.join("sensitivity.json"), serde_json::to_string_pretty(&json)? + "\n")?;
    vfbench_trial::files::write_whole(&out.join("sensitivity.md"), &md)?;
    if let Err(e) = figure(&out.join("sensitivity.png"), &results) {
        log::warn!("sensitivity figure skipped: {e:#}");
    }
    Ok(format!("{md}\nwrote {}/sensitivity.{{json,md}}\n", out.display()))
}
