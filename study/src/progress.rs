//! A study's progress on the terminal or in the log.

use std::time::Instant;

use crate::record::TrialRecord;

/// The study's progress: a bar with the ETA on a terminal (indicatif), a log line every 10 %
/// otherwise. The ETA counts only the trials of this pass.
pub(crate) struct Progress {
    bar: indicatif::ProgressBar,
    total: usize,
    already: usize,
    start: Instant,
    logged_tenths: std::cell::Cell<usize>,
}

impl Progress {
    pub(crate) fn new(total: usize, already: usize, show: bool) -> Progress {
        let bar = if show && std::io::IsTerminal::is_terminal(&std::io::stderr()) {
            let bar = indicatif::ProgressBar::new(total as u64);
            if let Ok(style) =
                indicatif::ProgressStyle::with_template("{bar:30} {pos}/{len} trials  elapsed {elapsed_precise}  ETA {eta_precise}  {msg}")
            {
                bar.set_style(style);
            }
            bar
        } else {
            indicatif::ProgressBar::hidden()
        };
        bar.set_position(already as u64);
        bar.reset_eta();
        Progress { bar, total, already, start: Instant::now(), logged_tenths: std::cell::Cell::new(10 * already / total.max(1)) }
    }

    pub(crate) fn done(&self, r: &TrialRecord) {
        self.bar.inc(1);
        self.bar.set_message(format!("last: {} {}", r.plan.id, r.reason()));
        let done = self.bar.position() as usize;
        let tenths = 10 * done / self.total.max(1);
        if self.bar.is_hidden() && tenths > self.logged_tenths.get() {
            self.logged_tenths.set(tenths);
            let elapsed_s = self.start.elapsed().as_secs_f64();
            let fresh = done.saturating_sub(self.already).max(1);
            let eta_s = elapsed_s / fresh as f64 * (self.total - done) as f64;
            log::info!("{done}/{} trials, elapsed {elapsed_s:.0} s, ETA {eta_s:.0} s", self.total);
        }
    }

    pub(crate) fn finish(&self) {
        self.bar.finish_and_clear();
    }
}
