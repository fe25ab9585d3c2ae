//! `vfbench tune`: CMA-ES on named parameters over a training population, then the hand-set
//! and the best values on a held-out one.

use std::path::{Path, PathBuf};

use anyhow::{Context, Result};
use vfbench_study::study::{run_or_read, write_trials_csv, RunOptions};

use crate::batch::Batch;
use crate::tune::{best, held_out, markdown, search, write_history_csv, TuneConfig};

/// Searches `tuning` into `out` (every evaluation's study in `out/evals/eNNN`, the held-out
/// studies in `out/held_out/`, reusing the `reuse` folders' records where they are the same
/// trials) and writes tune.{md,json}, history.csv and search.png.
pub fn execute(batch: &Batch, out: &Path, tuning: &TuneConfig, reuse: Vec<PathBuf>) -> Result<String> {
    tuning.validate().context("bad tuning configuration")?;
    crate::batch::check_reuse(&reuse)?;
    batch.check_fixture_sets(&tuning.train)?;
    batch.check_fixture_sets(&tuning.held_out)?;
    crate::batch::ensure_writable(out)?;
    let runner = batch.runner();
    vfbench_trial::files::create_dir_all(out)?;
    vfbench_trial::files::write_whole(&out.join("config.json"), serde_json::to_string_pretty(tuning)? + "\n")?;
    let options = batch.options();
    let history = search(tuning, |index, study| {
        let folder = out.join("evals").join(format!("e{index:03}"));
        vfbench_trial::files::create_dir_all(&folder)?;
        vfbench_trial::files::write_whole(&folder.join("config.json"), serde_json::to_string_pretty(study)? + "\n")?;
        let (_, records) = run_or_read(study, &folder, &options, &runner, &batch.command)?;
        let objective = tuning.objective.of(&records);
        log::info!(
            "evaluation {index}: objective {objective:.2} ({}/{} inserted)",
            records.iter().filter(|r| r.success()).count(),
            records.len()
        );
        Ok(records)
    })?;
    let best = best(&history).context("no evaluation")?.clone();
    // The held-out population: the hand-set values (reused from the committed study) and the best.
    let held_options = RunOptions { reuse, ..batch.options() };
    let hand_study = tuning.at(&history[0].values, &tuning.held_out)?;
    let (_, hand_records) = run_or_read(&hand_study, &out.join("held_out/hand_set"), &held_options, &runner, &batch.command)?;
    let tuned_records = if best.index == 0 {
        hand_records.clone()
    } else {
        let tuned_study = tuning.at(&best.values, &tuning.held_out)?;
        run_or_read(&tuned_study, &out.join("held_out/tuned"), &held_options, &runner, &batch.command)?.1
    };
    for (dir, records) in [("held_out/hand_set", &hand_records), ("held_out/tuned", &tuned_records)] {
        if out.join(dir).exists() {
            write_trials_csv(records, &out.join(dir).join("trials.csv"))?;
        }
    }
    let rows = held_out(&tuning.held_out, &hand_records, &tuned_records);
    let wall_s = batch.wall_s();
    let mut md = markdown(tuning, &history, &rows, &batch.command, wall_s);
    let objectives: Vec<f64> = history.iter().map(|e| e.objective + e.penalty).collect();
    match vfbench_report::figures::search_history(&out.join("search.png"), &objectives) {
        Ok(()) => md.push_str(crate::tune::SEARCH_FIGURE_MD),
        Err(e) => log::warn!("figure skipped: {e:#}"),
    }
    vfbench_trial::files::write_whole(&out.join("tune.md"), &md)?;
    write_history_csv(&out.join("history.csv"), tuning, &history)?;
    let provenance = vfbench_study::provenance::Provenance::collect();
    let json = serde_json::json!({
        "command": batch.command, "provenance": provenance, "wall_time_s": wall_s, "config": tuning,
        "history": history, "best": best, "held_out": rows,
    });
    vfbench_trial::files::write_whole(&out.join("tune.json"), serde_json::to_string_pretty(&json)? + "\n")?;
    Ok(format!("{md}\nwrote {}/tune.{{md,json}}, history.csv ({:.1} min)\n", out.display(), wall_s / 60.0))
}
