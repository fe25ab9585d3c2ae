//! `vfbench track-oc`: the tracker's operating characteristic per confirmation rule
//! ([`crate::track_oc`]), on synthetic streams (no trial is run).

use std::path::Path;

use anyhow::Result;

use crate::track_oc::{characteristic, markdown};

/// Detection probabilities and phantom rates of the page.
pub const P_DETECTS: [f64; 4] = [0.5, 0.7, 0.9, 0.97];
/// The phantom rates per frame measured.
pub const PHANTOM_RATES: [f64; 3] = [0.03, 0.1, 0.3];
/// Streams per connector row (binomial standard error ≤ 0.25 points) and frames per phantom row
/// (30 minutes at 30 Hz).
pub const STREAMS: usize = 40_000;
/// Frames of each phantom stream (30 min at 30 Hz).
pub const FRAMES: usize = 30 * 1800;

/// Writes OUT/track_oc.{md,json}; returns the page.
pub fn execute(out: &Path, command: &str) -> Result<String> {
    crate::batch::ensure_writable(out)?;
    let (trues, falses) = characteristic(&P_DETECTS, &PHANTOM_RATES, STREAMS, FRAMES);
    let provenance = vfbench_study::provenance::Provenance::collect();
    let md = format!(
        "{}\nComputed by binary revision `{}` at repository revision `{}`{} on {}.\n",
        markdown(&trues, &falses, command),
        provenance.binary_revision,
        provenance.git_revision,
        if provenance.git_dirty { " (uncommitted changes)" } else { "" },
        provenance.date_utc
    );
    let md = match crate::track_oc::figure(&out.join("track_oc.png"), &trues, &falses) {
        Ok(()) => md + "\n![track_oc.png](track_oc.png)\n\n*Left: a connector's probability of confirmation within the rule's window against its detection probability per frame (dots measured, lines the formula; the score rule's line joins its measurements). Right: false tracks confirmed per second from uniform phantoms.*\n",
        Err(e) => {
            log::warn!("figure skipped: {e:#}");
            md
        }
    };
    vfbench_trial::files::write_whole(&out.join("track_oc.md"), &md)?;
    let json = serde_json::json!({ "command": command, "provenance": provenance, "connector": trues, "phantoms": falses });
    vfbench_trial::files::write_whole(&out.join("track_oc.json"), serde_json::to_string_pretty(&json)? + "\n")?;
    Ok(format!("{md}\nwrote {}/track_oc.{{md,json}}\n", out.display()))
}
