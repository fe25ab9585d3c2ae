//! The trajectory fixtures a study can spread its trials over: set 0 is the pair committed at
//! models/fixtures/ (trained at revision `4f3e66c`, models/fixtures/README.md), set k ≥ 1 the pair
//! at models/fixtures/sets/k/, each trained by `vfbench train-fixture --set k` on its own draw of
//! demonstrations. A study with `trajectory_fixture_sets = N` gives participant p the set
//! ((p − 1) mod N) + 1, so that the demonstrations a fixture was learnt from are a random factor of
//! the study rather than one EM run.

use std::path::{Path, PathBuf};

use anyhow::Result;

use crate::condition::Fixtures;
use crate::demos::{self, set_dir};
pub use crate::ranges::MAX_FIXTURE_SETS;

/// A trial asked for a set that is not on disk.
#[derive(Debug, thiserror::Error)]
#[error("trajectory fixture set {set} is not trained ({}); run `vfbench train-fixture --set {set}`", dir.display())]
pub struct MissingSet {
    /// The set's number.
    pub set: u32,
    /// Its folder.
    pub dir: PathBuf,
}

/// Every set found on disk, by number.
pub struct FixtureSets {
    root: PathBuf,
    sets: Vec<Option<Fixtures>>,
}

impl FixtureSets {
    /// Set 0 and every set k ≤ [`MAX_FIXTURE_SETS`] whose folder exists.
    pub fn load(root: &Path) -> Result<FixtureSets> {
        let mut sets = vec![Some(demos::load_fixtures_from(&set_dir(root, 0))?)];
        for set in 1..=MAX_FIXTURE_SETS {
            let dir = set_dir(root, set);
            sets.push(if dir.is_dir() { Some(demos::load_fixtures_from(&dir)?) } else { None });
        }
        Ok(FixtureSets { root: root.to_path_buf(), sets })
    }

    /// Only `fixtures`, as set 0 (tests).
    pub fn single(fixtures: Fixtures) -> FixtureSets {
        FixtureSets { root: PathBuf::new(), sets: vec![Some(fixtures)] }
    }

    /// Set `set`'s fixtures, or which folder is missing.
    pub fn get(&self, set: u32) -> Result<&Fixtures, MissingSet> {
        self.sets.get(set as usize).and_then(Option::as_ref).ok_or_else(|| MissingSet { set, dir: set_dir(&self.root, set) })
    }
}

impl From<Fixtures> for FixtureSets {
    fn from(fixtures: Fixtures) -> FixtureSets {
        FixtureSets::single(fixtures)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::demos::demo_seed_base;

    #[test]
    fn sets_live_apart_and_their_demonstrations_do_not_overlap() {
        let root = Path::new("r");
        assert_eq!(set_dir(root, 0), Path::new("r/models/fixtures"));
        assert_eq!(set_dir(root, 3), Path::new("r/models/fixtures/sets/3"));
        // 1000 seeds per set, and the E bases never reach the F ones.
        assert_eq!(demo_seed_base('E', 0), 10_000);
        assert_eq!(demo_seed_base('F', 2), 22_000);
        assert!(demo_seed_base('E', MAX_FIXTURE_SETS) + 1000 <= demo_seed_base('F', 0));
    }

    #[test]
    fn a_missing_set_names_its_folder_and_the_command() {
        let sets = FixtureSets::single(Fixtures::default());
        assert!(sets.get(0).is_ok());
        let e = sets.get(4).err().map(|e| e.to_string()).unwrap_or_default();
        assert!(e.contains("set 4") && e.contains("sets/4") && e.contains("--set 4"), "{e}");
    }
}
