//! `vfbench flexibility`: a change of target near the board, every condition.

use std::path::{Path, PathBuf};

use anyhow::{Context, Result};
use vfbench_study::study::RunOptions;

use crate::batch::Batch;
use crate::flexibility::{run, write_outputs, Design};

/// Runs the experiment `design` into `out` (reusing the records of the `reuse` folders where
/// they are the same trials) and writes flexibility.{md,json}.
pub fn execute(batch: &Batch, out: &Path, design: &Design, reuse: Vec<PathBuf>) -> Result<String> {
    design.validate().context("bad flexibility design")?;
    for &variant in &design.variants {
        for &to in design.targets(variant) {
            batch.check_fixture_sets(&design.study(variant, to))?;
        }
    }
    crate::batch::check_reuse(&reuse)?;
    crate::batch::ensure_writable(out)?;
    let options = RunOptions { reuse, ..batch.options() };
    let done = run(design, out, &options, &batch.runner(), &batch.command)?;
    let md = write_outputs(out, design, &done, &batch.command, batch.wall_s())?;
    Ok(format!("{md}\nwrote {}/flexibility.{{json,md}}\n", out.display()))
}
