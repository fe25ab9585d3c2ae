//! A study past one machine: its deterministic plan split into N shards, each run on its own
//! (`vfbench study --shard K/N --out RUN/shards/K`, e.g. one Slurm array task per shard,
//! scripts/slurm/); `merge.rs` joins the shards into the folder a single-machine run writes
//! (`vfbench merge --out RUN RUN/shards/*`).
//!
//! Shard K of N holds the trials whose position i in the plan (0-based) has i mod N = K − 1: each
//! shard gets every N-th trial, so shards mix conditions and participants and take about the
//! same time. A trial's numbers depend only on its config and seed (`seeds.rs`), so which shard
//! runs it changes nothing. A shard folder is a study folder (lock, resume, `--retry-failed`)
//! whose `study.json` names its shard; the merge refuses shards of different configurations,
//! plans, revisions or shard counts, and reports missing or duplicated shards and trials by id.

use serde::{Deserialize, Serialize};

/// Shard `index` (1-based) of `count`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Shard {
    /// Which shard (1-based).
    pub index: usize,
    /// Of how many.
    pub count: usize,
}

/// Most shards of one study (a Slurm array of this size is already unusual).
pub const MAX_SHARDS: usize = 10_000;

impl std::str::FromStr for Shard {
    type Err = String;
    /// "K/N" with 1 ≤ K ≤ N ≤ [`MAX_SHARDS`].
    fn from_str(s: &str) -> Result<Shard, String> {
        let (k, n) = s.split_once('/').ok_or_else(|| format!("a shard is K/N (e.g. 2/8), got {s:?}"))?;
        let parse = |v: &str, what: &str| v.trim().parse::<usize>().map_err(|_| format!("shard {what} {v:?} is not a whole number"));
        let shard = Shard { index: parse(k, "index")?, count: parse(n, "count")? };
        shard.validate()?;
        Ok(shard)
    }
}

impl std::fmt::Display for Shard {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}/{}", self.index, self.count)
    }
}

impl Shard {
    /// Whether 1 ≤ count ≤ `MAX_SHARDS` and 1 ≤ index ≤ count (the error says which is not).
    pub fn validate(&self) -> Result<(), String> {
        if self.count == 0 || self.count > MAX_SHARDS {
            return Err(format!("the shard count must be within 1..={MAX_SHARDS}, got {}", self.count));
        }
        if self.index == 0 || self.index > self.count {
            return Err(format!("the shard index must be within 1..={}, got {}", self.count, self.index));
        }
        Ok(())
    }

    /// Whether the trial at `position` (0-based) of the plan belongs to this shard.
    pub fn holds(&self, position: usize) -> bool {
        position % self.count == self.index - 1
    }
}
