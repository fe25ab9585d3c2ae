//! `vfbench designs`: every fixture design on the default study and on the flexibility
//! experiment.

use std::path::{Path, PathBuf};

use anyhow::{Context, Result};
use vfbench_study::study::{run_or_read, RunOptions, StudyConfig};

use crate::batch::Batch;
use crate::comparison::{flexibility_design, markdown, study, Comparison, Family};

/// What `vfbench designs` may reuse and skip.
pub struct DesignsArgs {
    /// Study folders whose records stand in for the same trials of the designs' study.
    pub reuse_study: Vec<PathBuf>,
    /// … and of the flexibility experiment.
    pub reuse_flexibility: Vec<PathBuf>,
    /// Skip the flexibility experiment.
    pub no_flexibility: bool,
    /// The study whose settings (operator, fixture sets, size, seed) the designs are compared
    /// under (`vfbench designs --config`; default: the default study).
    pub base: StudyConfig,
    /// Which designs (`vfbench designs --family`).
    pub family: Family,
}

/// Runs the designs' study (`out/study`) and flexibility experiment (`out/flexibility`) and
/// writes designs.{md,json}.
pub fn execute(batch: &Batch, out: &Path, args: DesignsArgs) -> Result<String> {
    crate::batch::check_reuse(&args.reuse_study)?;
    crate::batch::check_reuse(&args.reuse_flexibility)?;
    let config = study(&args.base, args.family);
    config.validate().context("the designs' study")?;
    batch.check_fixture_sets(&config)?;
    crate::batch::ensure_writable(out)?;
    let runner = batch.runner();
    let folder = out.join("study");
    let options = RunOptions { reuse: args.reuse_study, keep_forces: true, ..batch.options() };
    log::info!("{} trials of every design into {}", config.plan().len(), folder.display());
    let (manifest, records) = run_or_read(&config, &folder, &options, &runner, &batch.command)?;
    vfbench_report::report::write_outputs(&folder, &manifest, &records, batch.wall_s(), true)?;
    let flexibility = if args.no_flexibility {
        Vec::new()
    } else {
        let design = flexibility_design(&args.base, args.family);
        design.validate().context("the designs' flexibility experiment")?;
        let flex_out = out.join("flexibility");
        let options = RunOptions { reuse: args.reuse_flexibility, ..batch.options() };
        let run = crate::flexibility::run(&design, &flex_out, &options, &runner, &batch.command)?;
        crate::flexibility::write_outputs(&flex_out, &design, &run, &batch.command, batch.wall_s())?;
        run.rows
    };
    let revision = format!("{}{}", manifest.git_revision, if manifest.git_dirty { " (dirty)" } else { "" });
    let comparison = Comparison {
        study: crate::sensitivity::analyse("designs", &vfbench_trial::files::name_in_repository(&folder), &revision, &config, &records),
        flexibility,
    };
    let wall_s = batch.wall_s();
    let md = markdown(&comparison, args.family, &batch.command, wall_s);
    vfbench_trial::files::write_whole(&out.join("designs.md"), &md)?;
    let provenance = vfbench_study::provenance::Provenance::collect();
    let mut json =
        serde_json::json!({ "command": batch.command, "provenance": provenance, "wall_time_s": wall_s, "comparison": comparison });
    if args.family != Family::Paper {
        json["family"] = serde_json::to_value(args.family)?;
    }
    vfbench_trial::files::write_whole(&out.join("designs.json"), serde_json::to_string_pretty(&json)? + "\n")?;
    Ok(format!("{md}\nwrote {}/designs.{{md,json}} ({:.1} min)\n", out.display(), wall_s / 60.0))
}
