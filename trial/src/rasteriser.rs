//! llvmpipe's rasteriser threads: a setting of the whole process, read by Mesa once, when the
//! first GL context is made (`LP_NUM_THREADS`; OSMesa keeps one screen per process).
//!
//! Mesa's default is one rasteriser thread per core beside the thread that draws. A frame drawn
//! alone finishes a little sooner that way, but costs more CPU: on this project's 2-core machine a
//! CAM1 640×480 frame took 5.5–5.8 ms of CPU with the default against 3.7–4.1 ms rasterised in
//! the drawing thread (`LP_NUM_THREADS=0`), for 3.0–3.9 against 3.4–4.1 ms of wall time (process
//! CPU time over 300 frames; trial/README.md). Wherever frames are drawn beside other work
//! — a study's workers, or a single trial's render and detection threads beside its physics —
//! that CPU is what the cores lack, so the binary rasterises in the drawing thread for every
//! command that runs trials. The frames are the same either way (llvmpipe's tiles are
//! independent; the `committed` tests (tests/committed.rs) rerun, at Mesa's default, trials that
//! study workers recorded in the drawing thread).
//!
//! A user's own `LP_NUM_THREADS` is never overridden. [`with_mesa_default`] gives a child
//! process the setting the user started with, so that a benchmark can measure the render as a
//! program left at Mesa's default draws it.

use std::ffi::OsString;
use std::process::Command;
use std::sync::OnceLock;

const VAR: &str = "LP_NUM_THREADS";

/// The user's `LP_NUM_THREADS` at the first call of [`rasterise_in_drawing_thread`].
static USER_SETTING: OnceLock<Option<OsString>> = OnceLock::new();

/// Sets `LP_NUM_THREADS=0` unless the user set it; returns whether it did. Call before the first
/// GL context and before any other thread exists (it changes the environment).
pub fn rasterise_in_drawing_thread() -> bool {
    let user = USER_SETTING.get_or_init(|| std::env::var_os(VAR));
    if user.is_some() {
        return false;
    }
    // SAFETY: the caller calls this before other threads exist, so nothing reads the environment
    // concurrently.
    unsafe { std::env::set_var(VAR, "0") };
    true
}

/// `cmd` with the rasteriser setting the user started with: the user's value, or none (Mesa's
/// default) when [`rasterise_in_drawing_thread`] set it. Unchanged if that was never called.
pub fn with_mesa_default(cmd: &mut Command) -> &mut Command {
    match USER_SETTING.get() {
        Some(Some(value)) => cmd.env(VAR, value),
        Some(None) => cmd.env_remove(VAR),
        None => cmd,
    }
}

/// How this process rasterises, for reports: "in the drawing thread" for 0, else the setting.
pub fn describe() -> String {
    describe_setting(std::env::var(VAR).ok().as_deref())
}

fn describe_setting(value: Option<&str>) -> String {
    match value.map(str::trim) {
        None | Some("") => "llvmpipe's default rasteriser threads (one per core)".into(),
        Some("0") => "rasterised in the drawing thread (LP_NUM_THREADS=0)".into(),
        Some(n) => format!("{n} rasteriser threads (LP_NUM_THREADS={n})"),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn settings_are_named() {
        assert!(describe_setting(None).contains("default"));
        assert!(describe_setting(Some("0")).contains("drawing thread"));
        assert!(describe_setting(Some("3")).contains("LP_NUM_THREADS=3"));
    }
}
