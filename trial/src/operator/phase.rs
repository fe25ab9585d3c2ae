//! The simulated person's phases of a trial.

use serde::Serialize;

/// What the simulated person is doing.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub enum Phase {
    /// Moving towards the target from the start.
    Approach,
    /// Looking and correcting above the target.
    Align,
    /// Pushing the plug in.
    Insert,
    /// Backing off after a jam.
    BackOff,
    /// Holding the plug in the socket with a light push.
    Holding,
}

impl Phase {
    /// Lower-case name (recordings, traces).
    pub fn name(&self) -> &'static str {
        match self {
            Phase::Approach => "approach",
            Phase::Align => "align",
            Phase::Insert => "insert",
            Phase::BackOff => "back-off",
            Phase::Holding => "holding",
        }
    }
}
