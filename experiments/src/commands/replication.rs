//! `vfbench replication`: complete study folders of one design under different seeds, read
//! (nothing is run), and how often each test of Table II rejected.

use std::path::{Path, PathBuf};

use anyhow::Result;

use crate::replication::{check_one_design, markdown, powers, read_replication};

/// Reads every folder in `studies`, checks they are one design, and writes
/// replication.{md,json} into `out`.
pub fn execute(out: &Path, studies: &[PathBuf], command: &str) -> Result<String> {
    let read: Vec<_> = studies.iter().map(|f| read_replication(f)).collect::<Result<_>>()?;
    check_one_design(&read)?;
    let replications: Vec<_> = read.into_iter().map(|(_, r)| r).collect();
    let powers = powers(&replications);
    let provenance = vfbench_study::provenance::Provenance::collect();
    let md = format!(
        "{}\nRead by binary revision `{}` at repository revision `{}`{} on {}.\n",
        markdown(command, &replications, &powers),
        provenance.binary_revision,
        provenance.git_revision,
        if provenance.git_dirty { " (uncommitted changes)" } else { "" },
        provenance.date_utc
    );
    crate::batch::ensure_writable(out)?;
    let md_path = out.join("replication.md");
    vfbench_trial::files::write_whole(&md_path, &md)?;
    let json_path = out.join("replication.json");
    let json = serde_json::json!({
        "command": command,
        "provenance": vfbench_study::provenance::Provenance::collect(),
        "git_revision": provenance.git_revision,
        "git_dirty": provenance.git_dirty,
        "binary_revision": provenance.binary_revision,
        "date_utc": provenance.date_utc,
        "replications": replications,
        "powers": powers,
    });
    vfbench_trial::files::write_whole(&json_path, serde_json::to_string_pretty(&json)? + "\n")?;
    Ok(format!("{md}\nwrote {}/replication.{{md,json}}\n", out.display()))
}
