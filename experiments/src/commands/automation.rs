//! `vfbench automation`: the follow-up's automated trajectory fixture, hands off, on every
//! fixture set at each speed ([`crate::automation`]); writes OUT/runs.jsonl (one run per line,
//! what the page and a README's quoted figures read) and OUT/automation.{md,json} (the page, its
//! command and the pass's provenance).

use std::path::Path;

use anyhow::Result;

use crate::automation::{markdown, run, AutomationRun, RUNS_FILE, SETS, SPEEDS_M_PER_S};

/// Runs every set at every speed (one after the other, each deterministic) and writes the page
/// and its JSON (the runs and the pass's provenance); returns the page.
pub fn execute(out: &Path, command: &str) -> Result<String> {
    crate::batch::ensure_writable(out)?;
    let provenance = vfbench_study::provenance::Provenance::collect();
    let root = vfbench_sim::repo_root();
    let mut runs: Vec<AutomationRun> = Vec::new();
    let total = SETS.len() * SPEEDS_M_PER_S.len();
    for set in SETS {
        for speed in SPEEDS_M_PER_S {
            let r = run(&root, set, speed)?;
            log::info!(
                "run {} of {total}: set {set} at {speed} m/s, {}, SD [{:.2} {:.2} {:.2}] mm",
                runs.len() + 1,
                if r.reached_end { "end reached" } else { "end not reached" },
                r.deviation.sd_mm[0],
                r.deviation.sd_mm[1],
                r.deviation.sd_mm[2]
            );
            runs.push(r);
        }
    }
    let md = format!(
        "{}\nComputed by binary revision `{}` at repository revision `{}`{} on {}.\n",
        markdown(&runs, command),
        provenance.binary_revision,
        provenance.git_revision,
        if provenance.git_dirty { " (uncommitted changes)" } else { "" },
        provenance.date_utc
    );
    vfbench_trial::files::write_whole(&out.join("automation.md"), &md)?;
    let lines: Vec<String> = runs.iter().map(serde_json::to_string).collect::<Result<_, _>>()?;
    vfbench_trial::files::write_whole(&out.join(RUNS_FILE), lines.join("\n") + "\n")?;
    let json = serde_json::json!({ "command": command, "provenance": provenance, "runs": RUNS_FILE });
    vfbench_trial::files::write_whole(&out.join("automation.json"), serde_json::to_string_pretty(&json)? + "\n")?;
    Ok(format!("{md}\nwrote {}/{{{RUNS_FILE},automation.md,automation.json}}\n", out.display()))
}
