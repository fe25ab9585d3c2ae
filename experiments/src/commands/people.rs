//! `vfbench people`: the trials people played with `vfbench play` beside a simulated study
//! (nothing is run): Table I with the NASA-TLX and SUS filled, each metric's difference with a
//! bootstrap interval (`vfbench_report::people`).

use std::path::{Path, PathBuf};

use anyhow::{bail, Context, Result};
use vfbench_report::people::{people_page, people_rows};
use vfbench_study::study::{read_complete, read_records, TrialRecord};

/// The bootstrap's seed (the page states the Monte-Carlo error of the bounds it leaves).
pub const SEED: u64 = 1;

/// Reads the person folders `people` and the simulated study folder `simulated`; writes
/// OUT/people.{md,json}.
pub fn execute(people: &[PathBuf], simulated: &Path, out: &Path, command: &str) -> Result<String> {
    if people.is_empty() {
        bail!("no person folder given (--person DIR, a folder `vfbench play` wrote)");
    }
    let mut played: Vec<TrialRecord> = Vec::new();
    for folder in people {
        if !folder.join("study.json").exists() {
            bail!("{}: no study.json there: not a folder `vfbench play` wrote", folder.display());
        }
        let records = read_records(&folder.join("trials.jsonl")).with_context(|| format!("reading {}", folder.display()))?;
        if records.values().any(|r| r.person.is_none()) {
            bail!("{}: holds trials of the simulated operator, not a person's", folder.display());
        }
        played.extend(records.into_values());
    }
    let (_, simulated_records) =
        read_complete(simulated).with_context(|| format!("reading the simulated study {}", simulated.display()))?;
    let rows = people_rows(&played, &simulated_records, SEED);
    let provenance = vfbench_study::provenance::Provenance::collect();
    let sources: Vec<String> = people.iter().map(|p| format!("`{}`", vfbench_trial::files::name_in_repository(p))).collect();
    let header = format!(
        "Command: `{command}`. People: {}; simulated: `{}`. Read by binary revision `{}` at repository revision `{}`{} on {}.",
        sources.join(", "),
        vfbench_trial::files::name_in_repository(simulated),
        provenance.binary_revision,
        provenance.git_revision,
        if provenance.git_dirty { " (uncommitted changes)" } else { "" },
        provenance.date_utc
    );
    let md = people_page(&rows, &header);
    crate::batch::ensure_writable(out)?;
    vfbench_trial::files::write_whole(&out.join("people.md"), &md)?;
    let json = serde_json::json!({ "command": command, "provenance": provenance, "seed": SEED, "rows": rows });
    vfbench_trial::files::write_whole(&out.join("people.json"), serde_json::to_string_pretty(&json)? + "\n")?;
    Ok(format!("{md}\nwrote {}/people.{{md,json}}\n", out.display()))
}
