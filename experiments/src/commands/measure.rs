//! `vfbench bench`, `vfbench bench-loop` and `vfbench eval-detector`: measurements written as a
//! report ({name}.md and {name}.json).

use std::path::Path;

use anyhow::Result;
use vfbench_trial::Condition;

use crate::batch::{ensure_writable, write_report};

/// The simulation's benchmarks on `scene` into `out/sim.{md,json}`.
pub fn bench(scene: &Path, quick: bool, out: &Path) -> Result<String> {
    ensure_writable(out)?;
    let report = crate::bench::run(scene, quick)?;
    let md = crate::bench::markdown(&report);
    write_report(out, "sim", &md, &report)?;
    Ok(format!("{md}\nwrote {}/sim.{{json,md}}\n", out.display()))
}

/// The closed loop's real-time factor over `trials` seeds and the machine's limit (measured by
/// `limit_round`, a child process in the binary) into `out/closed_loop[_WxH].{md,json}`.
pub fn bench_loop(
    condition: Condition,
    trials: u64,
    camera_size_px: [u32; 2],
    out: &Path,
    limit_round: crate::bench::LimitProbe,
) -> Result<String> {
    ensure_writable(out)?;
    vfbench_trial::rasteriser::rasterise_in_drawing_thread();
    let seeds: Vec<u64> = (1..=trials).collect();
    let report = crate::bench::run_loop(condition, &seeds, camera_size_px, limit_round)?;
    let name = if camera_size_px == [640, 480] {
        "closed_loop".to_string()
    } else {
        format!("closed_loop_{}x{}", camera_size_px[0], camera_size_px[1])
    };
    let md = crate::bench::loop_markdown(&report);
    write_report(out, &name, &md, &report)?;
    Ok(format!("{md}\nwrote {}/{name}.{{json,md}}\n", out.display()))
}

/// The detector's accuracy on renders of `scene` into `out/eval.{md,json}` and its figure.
pub fn eval_detector(scene: &Path, quick: bool, out: &Path) -> Result<String> {
    ensure_writable(out)?;
    let report = crate::detector_eval::run(scene, quick)?;
    let caption = crate::detector_eval::figures(&report, out)?;
    let md = format!("{}\n![detector_accuracy.png](detector_accuracy.png)\n\n*{caption}*\n", crate::detector_eval::markdown(&report));
    write_report(out, "eval", &md, &report)?;
    Ok(format!("{md}\nwrote {}/eval.{{json,md}}\n", out.display()))
}
