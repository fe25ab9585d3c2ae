//! The trajectory fixture's training data and model: demonstrations recorded from simulated
//! operators, time-normalised by dynamic time warping, a GMM on R¹ × R³ × S³ fitted by EM, stored
//! as text under models/fixtures/ (`vfbench train-fixture` regenerates it).

use std::path::{Path, PathBuf};

use anyhow::{Context, Result};
use vfbench_controller::gmm::Gmm;
use vfbench_controller::mixture::MeanSettings;
use vfbench_controller::trajectory::{TrajectoryFixture, DEFAULT_SAMPLES};

use crate::condition::Fixtures;
use crate::velocity_fields;

/// Where trajectory fixture set `set`'s files live (`fixture_sets.rs`): models/fixtures/ for 0,
/// models/fixtures/sets/SET/ else.
pub fn set_dir(root: &Path, set: u32) -> PathBuf {
    let base = root.join("models").join("fixtures");
    if set == 0 {
        base
    } else {
        base.join("sets").join(set.to_string())
    }
}

/// The first demonstration seed of set `set` towards `target`: the committed pair's bases
/// (10 000 towards E, 20 000 towards F) plus 1000 per set, so no two sets share a demonstration
/// (a set has at most 1000).
pub fn demo_seed_base(target: char, set: u32) -> u64 {
    let base = if target == 'E' { 10_000 } else { 20_000 };
    base + 1000 * u64::from(set)
}

/// Where the committed (set 0) fixture for a target connector lives.
pub fn fixture_path(root: &Path, target: char) -> std::path::PathBuf {
    fixture_path_in(&set_dir(root, 0), target)
}

/// The fixture towards `target` in a set's folder.
pub fn fixture_path_in(dir: &Path, target: char) -> std::path::PathBuf {
    dir.join(format!("trajectory_towards_{target}.gmm"))
}

fn load_one(dir: &Path, target: char) -> Result<Option<TrajectoryFixture>> {
    let path = fixture_path_in(dir, target);
    if !path.exists() {
        return Ok(None);
    }
    let text = std::fs::read_to_string(&path).with_context(|| format!("reading {}", path.display()))?;
    let gmm = Gmm::from_text(&text).with_context(|| format!("parsing {}", path.display()))?;
    Ok(Some(TrajectoryFixture::from_gmm(&gmm, DEFAULT_SAMPLES, (0.0, 1.0), &MeanSettings::default())?))
}

/// The fixtures towards E (probabilistic multi-modal) and F (ref. [3] baseline), if trained.
pub fn load_fixtures(root: &Path) -> Result<Fixtures> {
    load_fixtures_from(&set_dir(root, 0))
}

/// The fixtures of one set's folder (`fixture_sets.rs`), if trained.
pub fn load_fixtures_from(dir: &Path) -> Result<Fixtures> {
    Ok(Fixtures {
        towards_e: load_one(dir, 'E')?,
        towards_f: load_one(dir, 'F')?,
        velocity_field_towards_e: velocity_fields::load_in(dir, 'E')?,
    })
}

use rand::Rng;
use vfbench_controller::gmm::{EmSettings, TimedPose};
use vfbench_controller::manifold::Pose;

use crate::condition::Condition;
use crate::config::{Outputs, TrialConfig, TrialSettings};
use crate::episode::run_trial;
use crate::seeds::{self, Stream};

/// Records `n` demonstrations towards `target`: simulated operators (participants drawn per
/// demonstration) without any fixture and without camera rendering (nothing would use it),
/// starting 15–25 cm above the board at ±5 cm offsets, the remote end-effector path every 10 ms
/// during the approach: from the start to where the operator, judging from afar, thinks the
/// pre-insertion pose is. Their end points scatter by the perception error at a distance (a few
/// millimetres), the variability a fixture learnt from people's approaches carries. Seeds are
/// `seed_base + i`; every other setting (the operator's perception and motor law) is `base`'s.
pub fn record(target: char, n: usize, seed_base: u64, base: &TrialSettings) -> Result<Vec<Vec<(f64, Pose)>>> {
    let mut demos = Vec::with_capacity(n);
    for i in 0..n {
        let seed = seed_base + i as u64;
        let mut rng = seeds::rng(seed, Stream::DemoStart);
        let mut config = TrialConfig::new(Condition::NoFixture, seed);
        config.settings = base.clone();
        let s = &mut config.settings;
        s.target = target;
        s.switch_to = None;
        s.start_spread_m = 0.0;
        s.camera_enabled = false;
        s.time_limit_s = DEMO_TIME_LIMIT_S;
        s.start_height_m = rng.random_range(0.15..0.25);
        s.start_offset_xy_m = [rng.random_range(-0.05..0.05), rng.random_range(-0.05..0.05)];
        let r = run_trial(&config, &Fixtures::default(), &Outputs { record_path: true, ..Outputs::default() })?;
        if r.path.len() >= 20 {
            demos.push(r.path);
        }
    }
    Ok(demos)
}

/// A demonstration's approach ends well within this (s); the rest of the trial is not kept.
pub const DEMO_TIME_LIMIT_S: f64 = 12.0;

/// Resamples a path to `m` points equally spaced in time (linear in position, slerp in rotation).
fn resample(path: &[(f64, Pose)], m: usize) -> Vec<Pose> {
    let (t0, t1) = (path[0].0, path[path.len() - 1].0);
    let mut out = Vec::with_capacity(m);
    let mut j = 0;
    for i in 0..m {
        let t = t0 + (t1 - t0) * i as f64 / (m - 1) as f64;
        while j + 1 < path.len() - 1 && path[j + 1].0 < t {
            j += 1;
        }
        let (ta, a) = path[j];
        let (tb, b) = path[(j + 1).min(path.len() - 1)];
        let s = if tb > ta { ((t - ta) / (tb - ta)).clamp(0.0, 1.0) } else { 0.0 };
        out.push(vfbench_controller::manifold::interpolate(&a, &b, s));
    }
    out
}

/// Dynamic time warping of `x` onto `reference` (position distance): for each point of x, the
/// reference index it aligns with, monotone, both ends matched.
pub fn dtw(reference: &[Pose], x: &[Pose]) -> Vec<usize> {
    let (n, m) = (reference.len(), x.len());
    let inf = f64::INFINITY;
    let mut cost = vec![inf; (n + 1) * (m + 1)];
    cost[0] = 0.0;
    for i in 1..=n {
        for j in 1..=m {
            let d = (reference[i - 1].position - x[j - 1].position).norm();
            let best = cost[(i - 1) * (m + 1) + j].min(cost[i * (m + 1) + j - 1]).min(cost[(i - 1) * (m + 1) + j - 1]);
            cost[i * (m + 1) + j] = d + best;
        }
    }
    // Backtrack.
    let mut map = vec![0usize; m];
    let (mut i, mut j) = (n, m);
    while i > 0 && j > 0 {
        map[j - 1] = i - 1;
        let diag = cost[(i - 1) * (m + 1) + j - 1];
        let up = cost[(i - 1) * (m + 1) + j];
        let left = cost[i * (m + 1) + j - 1];
        if diag <= up && diag <= left {
            i -= 1;
            j -= 1;
        } else if up < left {
            i -= 1;
        } else {
            j -= 1;
        }
    }
    map
}

/// Time-normalised data (t ∈ [0, 1] from DTW against the first demonstration).
pub fn normalise(demos: &[Vec<(f64, Pose)>], points_per_demo: usize) -> Vec<TimedPose> {
    let resampled: Vec<Vec<Pose>> = demos.iter().map(|d| resample(d, points_per_demo)).collect();
    let Some(reference) = resampled.first() else { return Vec::new() };
    let mut data = Vec::new();
    for d in &resampled {
        let map = dtw(reference, d);
        for (k, pose) in d.iter().enumerate() {
            data.push(TimedPose { t: map[k] as f64 / (points_per_demo - 1) as f64, pose: *pose });
        }
    }
    data
}

/// What [`train`] trains: which set, from how many demonstrations, with how many components,
/// demonstrated by operators with which settings.
pub struct Training<'a> {
    /// The fixture set trained (0: models/fixtures/).
    pub set: u32,
    /// Demonstrations per target.
    pub demos: usize,
    /// GMM components.
    pub components: usize,
    /// The demonstrators' settings.
    pub demonstrators: &'a TrialSettings,
    /// What made the files (the binary's revision), written into their first line.
    pub made_by: String,
}

/// Records, normalises, fits and writes the fixture towards `target` into its set's folder
/// (`fixture_sets.rs`; demonstration seeds from [`demo_seed_base`]);
/// returns a summary line.
pub fn train(root: &Path, target: char, training: &Training) -> Result<String> {
    let (n_demos, components) = (training.demos, training.components);
    let seed_base = demo_seed_base(target, training.set);
    let demos = record(target, n_demos, seed_base, training.demonstrators)?;
    let data = normalise(&demos, 100);
    let (gmm, report) = Gmm::fit(&data, components, &EmSettings::default())?;
    let header = format!(
        "# trained by `vfbench train-fixture` ({}): set {}, {} demonstrations towards {target} (seeds {}..{}; operators: perception {}, motor {}), DTW to the first, {} points, K = {components}, EM {} iterations, log-likelihood {:.1}\n",
        training.made_by,
        training.set,
        demos.len(),
        seed_base,
        seed_base + n_demos as u64,
        serde_json::to_value(training.demonstrators.operator_perception)?.as_str().unwrap_or("?"),
        serde_json::to_value(training.demonstrators.operator_motor)?.as_str().unwrap_or("?"),
        data.len(),
        report.log_likelihood.len() - 1,
        report.log_likelihood.last().copied().unwrap_or(f64::NAN)
    );
    write_trained(&fixture_path_in(&set_dir(root, training.set), target), &header, &gmm.to_text())
}

/// Writes a trained model (its `#` header line, then its text) into its set's folder, made if
/// missing; returns the header as a summary line.
fn write_trained(path: &Path, header: &str, body: &str) -> Result<String> {
    if let Some(dir) = path.parent() {
        crate::files::create_dir_all(dir)?;
    }
    crate::files::write_whole(path, format!("{header}{body}"))?;
    Ok(header.trim_start_matches("# ").trim().to_string())
}

/// Records the demonstrations of the trajectory fixture towards `target` of `training.set`
/// (the same seeds), learns the model and writes it; returns a summary line.
pub fn train_velocity_field(root: &Path, target: char, training: &Training) -> Result<String> {
    let seed_base = demo_seed_base(target, training.set);
    let demos = record(target, training.demos, seed_base, training.demonstrators)?;
    let model = velocity_fields::learn(&demos)?;
    let header = format!(
        "# trained by `vfbench train-fixture --velocity-field` ({}): set {}, {} demonstrations towards {target} (seeds {}..{}), one sample per {} m of path, GMM of (x, ẋ) with {} components ({} EM iterations), the goal at rest and {} reference poses\n",
        training.made_by,
        training.set,
        demos.len(),
        seed_base,
        seed_base + training.demos as u64,
        velocity_fields::SUBSAMPLE_SPACING_M,
        velocity_fields::COMPONENTS,
        velocity_fields::EM_ITERATIONS,
        model.references.len(),
    );
    write_trained(&velocity_fields::velocity_field_path_in(&set_dir(root, training.set), target), &header, &model.to_text())
}
