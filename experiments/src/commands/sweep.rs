//! `vfbench sweep`: a study per point of a grid of configuration values.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use anyhow::{Context, Result};
use vfbench_study::shard::Shard;
use vfbench_study::study::{RunOptions, StudyConfig};

use crate::batch::Batch;
use crate::sweep::{
    analyse, breakdown_markdown, breakdowns, figures, markdown, merge_shards, points, run, write_points_csv, write_trials_csv, PointRow,
    Vary,
};

/// What `vfbench sweep` varies and how it runs.
pub struct SweepArgs {
    /// The varied parameters.
    pub vary: Vec<Vary>,
    /// Run only this shard of every point.
    pub shard: Option<Shard>,
    /// Shard folders (each holding every point's shard) merged into `out` first.
    pub merge_shards: Vec<PathBuf>,
    /// Study folders whose records stand in for the same trials.
    pub reuse: Vec<PathBuf>,
    /// Draw the figures.
    pub figures: bool,
}

/// Runs every point of the grid over `base` into `out/POINT` and writes sweep.md, points.csv and
/// trials.csv; a shard writes its records only.
pub fn execute(batch: &Batch, base: &StudyConfig, out: &Path, args: SweepArgs) -> Result<String> {
    base.validate().context("bad base configuration")?;
    // Every point is checked before any runs.
    let grid = points(base, &args.vary)?;
    crate::batch::check_reuse(&args.reuse)?;
    batch.check_fixture_sets(base)?;
    crate::batch::ensure_writable(out)?;
    log::info!("{} points × {} trials into {}", grid.len(), base.plan().len(), out.display());
    if !args.merge_shards.is_empty() {
        let merged = merge_shards(base, &args.vary, out, &args.merge_shards)?;
        log::info!("merged the shards of {merged} points into {}", out.display());
    }
    let options = RunOptions { shard: args.shard, reuse: args.reuse, ..batch.options() };
    let done = run(base, &args.vary, out, &options, &batch.runner(), &batch.command)?;
    if let Some(shard) = args.shard {
        let trials: usize = done.iter().map(|(_, r)| r.len()).sum();
        return Ok(format!(
            "shard {}/{} of {} points ({trials} trials) in {}; merge with --merge-shards\n",
            shard.index,
            shard.count,
            done.len(),
            out.display()
        ));
    }
    let rows: Vec<PointRow> = done.iter().flat_map(|(p, r)| analyse(p, r)).collect();
    let wall_s = batch.wall_s();
    let mut md = markdown(&args.vary, &rows, &batch.command, wall_s);
    if let (Some(found), [one]) = (breakdowns(&args.vary, &rows), args.vary.as_slice()) {
        md.push_str(&breakdown_markdown(one, &found));
    }
    if args.figures {
        match figures(out, &args.vary, &rows) {
            Ok(files) => {
                for f in files {
                    let _ = write!(md, "\n![{f}]({f})\n\n*Each measure against the varied parameter (other parameters at their first value), one series per condition, 95 % bootstrap intervals over participants.*\n");
                }
            }
            Err(e) => log::warn!("figures skipped: {e:#}"),
        }
    }
    vfbench_trial::files::write_whole(&out.join("sweep.md"), &md)?;
    write_points_csv(&out.join("points.csv"), &rows)?;
    write_trials_csv(&out.join("trials.csv"), &done)?;
    Ok(format!("{md}\nwrote {}/sweep.{{md,json}}, points.csv, trials.csv ({:.1} min)\n", out.display(), wall_s / 60.0))
}
