//! `vfbench automation`: the follow-up's automated trajectory fixture, hands off, on every
//! fixture set at each speed ([`crate::automation`]); writes OUT/automation.{md,json}.

use std::path::Path;

use anyhow::Result;

use crate::automation::{markdown, run, AutomationRun, SETS, SPEEDS_M_PER_S};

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
    let json = serde_json::json!({ "command": command, "provenance": provenance, "runs": runs });
    vfbench_trial::files::write_whole(&out.join("automation.json"), serde_json::to_string_pretty(&json)? + "\n")?;
    Ok(format!("{md}\nwrote {}/automation.{{md,json}}\n", out.display()))
}
