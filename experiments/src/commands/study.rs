//! `vfbench study` and `vfbench merge`: a study run (or one shard of it) and its report.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use anyhow::{Context, Result};
use vfbench_report::report::{fmt, write_outputs, ConditionSummary};
use vfbench_study::study::{run_study, RunOptions, StudyConfig, StudyManifest};

use crate::batch::Batch;

/// What `vfbench study` does beyond the configuration: the runner's options.
pub struct StudyArgs {
    /// Trial ids to record for rerun (`--rrd`).
    pub rrd: Vec<String>,
    /// Run failed trials again.
    pub retry_failed: bool,
    /// Run only this shard of the plan.
    pub shard: Option<vfbench_study::shard::Shard>,
    /// Folders whose matching trials are taken instead of run.
    pub reuse: Vec<PathBuf>,
    /// Draw the report's figures (and keep each trial's forces for them until the report).
    pub figures: bool,
}

/// Runs `study` into `out` and writes its report; a shard writes its records only.
pub fn execute(batch: &Batch, study: &StudyConfig, out: &Path, args: StudyArgs) -> Result<String> {
    study.validate().context("bad study configuration")?;
    crate::batch::check_reuse(&args.reuse)?;
    batch.check_fixture_sets(study)?;
    crate::batch::ensure_writable(out)?;
    log::info!("{} trials on {} threads into {}", study.plan().len(), batch.threads, out.display());
    // The forces figure's trials are known only once all have run: every trial keeps its forces
    // until the report (which draws the figure) removes the others; none without figures.
    let options = RunOptions {
        rrd: args.rrd,
        retry_failed: args.retry_failed,
        shard: args.shard,
        reuse: args.reuse,
        keep_forces: args.figures,
        ..batch.options()
    };
    let records = run_study(study, out, &options, &batch.runner(), &batch.command)?;
    let trials_wall = batch.wall_s();
    if let Some(shard) = args.shard {
        let failed = records.iter().filter(|r| r.failure.is_some()).count();
        return Ok(format!(
            "shard {shard}: {} trials in {} ({failed} failed) in {:.1} min; merge the shards with `vfbench merge --out RUN SHARD_FOLDERS...`\n",
            records.len(),
            out.display(),
            trials_wall / 60.0
        ));
    }
    let manifest = StudyManifest::read(&out.join("study.json"))?;
    let summary = write_outputs(out, &manifest, &records, trials_wall, args.figures)?;
    let mut text = summary_lines(&summary);
    let _ = writeln!(text, "wrote {}/report.md ({:.1} min)", out.display(), batch.wall_s() / 60.0);
    Ok(text)
}

/// One line per condition: inserted, time and effort.
pub fn summary_lines(summary: &[ConditionSummary]) -> String {
    let mut text = String::new();
    for s in summary {
        let _ = writeln!(
            text,
            "{:<22} inserted {:>3}/{:<3} time mean {:>6} s (SD {:>5}) median {:>6} s  effort {:>6} N·s",
            s.condition.name(),
            s.inserted,
            s.trials,
            fmt(s.time_mean_s, 1),
            fmt(s.time_sd_s, 1),
            fmt(s.time_median_s, 1),
            fmt(s.effort_mean_n_s, 1)
        );
    }
    text
}

/// Merges shard folders into `out` (a new folder) and writes the study's report.
pub fn merge(out: &Path, shards: &[PathBuf], figures: bool) -> Result<String> {
    let merged = vfbench_study::merge::collect(shards)?;
    crate::batch::ensure_writable(out)?;
    vfbench_study::merge::write_merged(out, shards, &merged)?;
    let summary = write_outputs(out, &merged.manifest, &merged.records, merged.trials_wall_s, figures)?;
    Ok(format!("merged {} shards, {} trials, into {} ({} conditions)\n", shards.len(), merged.records.len(), out.display(), summary.len()))
}
