//! The trajectory fixture's training data and model: demonstrations recorded from simulated
//! operators, time-normalised by dynamic time warping, a GMM on R¹ × R³ × S³ fitted by EM, stored
//! as text under models/fixtures/ (`vfbench train-fixture` regenerates it).

use std::path::Path;

use anyhow::{Context, Result};
use vfbench_controller::gmm::Gmm;
use vfbench_controller::mixture::MeanSettings;
use vfbench_controller::trajectory::{TrajectoryFixture, DEFAULT_SAMPLES};

use crate::episode::Fixtures;

/// Where the trained fixture for a target connector lives.
pub fn fixture_path(root: &Path, target: char) -> std::path::PathBuf {
    root.join("models").join("fixtures").join(format!("trajectory_towards_{target}.gmm"))
}

fn load_one(root: &Path, target: char) -> Result<Option<TrajectoryFixture>> {
    let path = fixture_path(root, target);
    if !path.exists() {
        return Ok(None);
    }
    let text = std::fs::read_to_string(&path).with_context(|| format!("reading {}", path.display()))?;
    let gmm = Gmm::from_text(&text).with_context(|| format!("parsing {}", path.display()))?;
    Ok(Some(TrajectoryFixture::from_gmm(&gmm, DEFAULT_SAMPLES, (0.0, 1.0), &MeanSettings::default())?))
}

/// The fixtures towards E (probabilistic multi-modal) and F (ref. [3] baseline), if trained.
pub fn load_fixtures(root: &Path) -> Result<Fixtures> {
    Ok(Fixtures { towards_e: load_one(root, 'E')?, towards_f: load_one(root, 'F')? })
}
