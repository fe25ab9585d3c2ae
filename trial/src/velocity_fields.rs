//! The dynamical-system fixture's training data and model (the follow-up, arXiv 2506.10239,
//! Section V and Appendix E): the same simulated demonstrations as the trajectory fixture towards
//! the same connector (`demos.rs`, the same seeds), subsampled every 5 cm of path (the
//! follow-up's VIII-C), each sample's velocity from the raw path around it (±50 ms; the
//! follow-up takes the time differences between its 5 cm samples, whose mean over the last 5 cm
//! would give the demonstrations' end a velocity the operator no longer had there), a GMM of
//! (x, ẋ) with 5 components fitted by EM, the goal (below), and a reference of up to
//! [`REFERENCE_POINTS`] poses: the goal and sample poses spread over the demonstrations
//! (farthest-point, at least [`REFERENCE_SPACING_M`] apart). The file (`ds_towards_E.txt`
//! beside the set's trajectory fixtures) holds the GMM, the goal and the reference poses; the
//! KMP is learnt from them when the file is loaded (at most a 120 × 120 solve, milliseconds).
//!
//! **The approach's goal, at rest, and three choices of ours.** The demonstrations end where
//! the operator hands over to the alignment, and the field must bring a hand to rest there. As
//! first built (the follow-up's l = 0.1 m, references spread from the first sample, every
//! sample from where the hand moves at 5 mm/s), it did not: from the starts of six held-out
//! demonstrations (seeds 10 900–10 905) the fields of sets 0, 1 and 3 crossed the end height
//! 2–37 mm beside the ends and came to rest 1 cm lower or, set 0's, at z = −0.151 m. GMR's
//! mixture still descends at ~2.4 cm/s at the demonstrations' end (their recording stops before
//! the hand does), and the KMP carries that ~l past the data with enough confidence to hold off
//! the stabilizing policy. Three changes, each chosen on starts 10 900–10 911 with the six
//! sets' fields trained by a prototype of this file (the same demonstrations and settings; its
//! speed for the trim over ±5 samples of the trimmed path): all 72 then ended within 1 mm of the
//! goal; with the other two but l = 0.1 m, set 2's field left 5 of the 12 starts 72–103 mm
//! from it (sets 3 and 5: all within 1 mm):
//! - the goal, the mean of the demonstrations' end positions, is the KMP's first reference
//!   pose, taught at rest (velocity 0, the GMM's pose-space covariance there), and the
//!   farthest-point selection of the others starts from it;
//! - the kernel's length is the reference spacing, 5 cm: with the follow-up's 0.1 m (a length
//!   for its transport motions across a ~1 m workspace) neighbours 5 cm apart correlate at
//!   0.88, and the nearly interpolating KMP (λΣ ~ 1e-4 against kernel values ~1) rings between
//!   the goal at rest and the descent beside it, pointing upwards where no demonstration did;
//! - each demonstration's data begin where it reaches half its peak speed
//!   ([`ACCELERATION_TRIM`]): the slow start of a movement from rest otherwise makes the region
//!   above the starts a standstill.
//!
//! They are evaluated on other starts in `trial/tests/velocity_field.rs`.
//!
//! Hyperparameters, from the follow-up where it gives them:
//! - KMP λ = 0.05, λ_c = 10 and α = 0.1: its positional DS of VIII-C (its l = 0.1 m is not
//!   used, above).
//! - the velocity controller's damping D = 150 N·s/m (32): its velocity-controlled fixtures'
//!   gain in VIII-D.
//! - the stabilizing policy's speed 0.05 m/s and variance 0.05 m²: not given for a robot (Fig. 4
//!   uses 0.1 on a 2-D toy); 0.05 m² is half the KMP's prior variance α, so far from the data
//!   the stabilizing policy has two thirds of the weight and near the data (variance ~1e-4 m²)
//!   almost none; 0.05 m/s is the speed of an operator's careful approach.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use anyhow::{bail, Context, Result};
use nalgebra::{Matrix6, Vector3, Vector6};
use vfbench_controller::framework::{DsFixture, JointComponent, JointGmm, Kmp, KmpParams, KmpReference, StabilizingPolicy};
use vfbench_controller::manifold::Pose;

/// The KMP's hyperparameters: the follow-up's λ, λ_c and α for its positional DS (VIII-C); the
/// length scale equal to the reference spacing (the module's note).
pub const DS_KMP: KmpParams = KmpParams { length_scale: REFERENCE_SPACING_M, lambda: 0.05, lambda_c: 10.0, alpha: 0.1 };
/// D of (32) (N·s/m): the follow-up's velocity-controller gain (VIII-D).
pub const DS_DAMPING_N_S_PER_M: f64 = 150.0;
/// The stabilizing policy (28)–(31) (the module's note).
pub const DS_STABILIZING: StabilizingPolicy = StabilizingPolicy { speed_m_per_s: 0.05, variance_m2: 0.05 };
/// The follow-up's subsampling of demonstrations: one sample per 5 cm of path (VIII-C).
pub const SUBSAMPLE_SPACING_M: f64 = 0.05;
/// A hand slower than this (m/s) has not started its approach.
pub const MOVING_M_PER_S: f64 = 0.005;
/// A demonstration's data begin where its speed first reaches this share of its peak (the
/// acceleration from rest left out; the module's note).
pub const ACCELERATION_TRIM: f64 = 0.5;
/// The reference poses are at least this far apart (m), the kernel's length: neighbours then
/// correlate at most e^(−1/2) and the KMP's Gram matrix stays well conditioned.
pub const REFERENCE_SPACING_M: f64 = 0.05;
/// Half the window of a sample's velocity (s).
pub const VELOCITY_WINDOW_S: f64 = 0.05;
/// Components of the GMM of (x, ẋ) (the follow-up's M = 5).
pub const COMPONENTS: usize = 5;
/// Poses of the KMP's reference.
pub const REFERENCE_POINTS: usize = 40;
/// EM iterations.
pub const EM_ITERATIONS: usize = 200;
/// The variance added to each component's diagonal (m², (m/s)²).
const EM_REGULARISATION: f64 = 1e-6;

/// The file of the DS towards `target` in a set's folder.
pub fn velocity_field_path_in(dir: &Path, target: char) -> PathBuf {
    dir.join(format!("ds_towards_{target}.txt"))
}

/// A path's samples every `spacing_m` of travelled distance (the first and the last always),
/// each with its velocity: the time difference of the raw path over ±[`VELOCITY_WINDOW_S`]
/// around the sample (clipped at the path's ends), not the mean to the next sample 5 cm on; the
/// last sample, the approach's end, at rest.
pub fn subsample_with_velocities(path: &[(f64, Pose)], spacing_m: f64) -> Vec<Vector6<f64>> {
    let velocity_at = |i: usize| {
        let t = path[i].0;
        let before = path[..=i].iter().rev().find(|(tb, _)| t - tb >= VELOCITY_WINDOW_S).unwrap_or(&path[0]);
        let after = path[i..].iter().find(|(ta, _)| ta - t >= VELOCITY_WINDOW_S).unwrap_or(&path[path.len() - 1]);
        if after.0 > before.0 {
            (after.1.position - before.1.position) / (after.0 - before.0)
        } else {
            Vector3::zeros()
        }
    };
    // The field's data start where the hand has reached half its peak speed: the still samples
    // before the movement, and its acceleration from rest, would teach the field to stay (or
    // creep) where the demonstrations began, a standstill the stabilizing policy then cannot
    // leave (it pulls towards the closest reference pose, and there the field says "slow").
    let speeds: Vec<f64> = (0..path.len()).map(|i| velocity_at(i).norm()).collect();
    let peak = speeds.iter().copied().fold(0.0, f64::max);
    let threshold = (ACCELERATION_TRIM * peak).max(MOVING_M_PER_S);
    let Some(first) = speeds.iter().position(|&v| v >= threshold) else { return Vec::new() };
    let mut kept: Vec<usize> = Vec::new();
    let mut travelled = 0.0;
    for i in first..path.len() {
        if i > first {
            travelled += (path[i].1.position - path[i - 1].1.position).norm();
        }
        if i == first || travelled >= spacing_m || i + 1 == path.len() {
            kept.push(i);
            travelled = 0.0;
        }
    }
    let mut out = Vec::with_capacity(kept.len());
    let last = path.len() - 1;
    for i in kept {
        // The approach ends at the last sample: the pre-insertion pose, where the operator
        // hands over to the alignment. It is the field's goal, so it is taught at rest (the
        // recording stops while the hand still moves, ~3 cm/s).
        let (p, v) = (path[i].1.position, if i == last { Vector3::zeros() } else { velocity_at(i) });
        out.push(Vector6::new(p.x, p.y, p.z, v.x, v.y, v.z));
    }
    out
}

/// The stored model: the GMM of (x, ẋ), the goal and the reference poses.
#[derive(Debug, Clone, PartialEq)]
pub struct VelocityFieldModel {
    /// The GMM (Appendix E's joint encoding).
    pub gmm: JointGmm,
    /// The approach's goal, the mean of the demonstrations' end positions: the KMP's reference
    /// at rest (the module's note).
    pub goal: Vector3<f64>,
    /// The KMP's other reference inputs, their velocities from GMR.
    pub references: Vec<Vector3<f64>>,
}

impl VelocityFieldModel {
    /// Text: `component w μ(6) Σ(36)` lines, one `goal x y z` line and `reference x y z` lines.
    pub fn to_text(&self) -> String {
        let mut s = String::new();
        for c in &self.gmm.components {
            let _ = write!(s, "component {:e}", c.weight);
            for v in c.mean.iter().chain(c.cov.iter()) {
                let _ = write!(s, " {v:e}");
            }
            s.push('\n');
        }
        let _ = writeln!(s, "goal {:e} {:e} {:e}", self.goal.x, self.goal.y, self.goal.z);
        for r in &self.references {
            let _ = writeln!(s, "reference {:e} {:e} {:e}", r.x, r.y, r.z);
        }
        s
    }

    /// Parses [`VelocityFieldModel::to_text`] (`#` lines are comments).
    pub fn from_text(text: &str) -> Result<VelocityFieldModel> {
        let mut components = Vec::new();
        let mut references = Vec::new();
        let mut goal = None;
        for (n, line) in text.lines().enumerate().filter(|(_, l)| !l.trim_start().starts_with('#') && !l.trim().is_empty()) {
            let mut words = line.split_whitespace();
            let kind = words.next().unwrap_or_default();
            let values: Vec<f64> = words.map(str::parse).collect::<Result<_, _>>().with_context(|| format!("line {}: a number", n + 1))?;
            match (kind, values.len()) {
                ("component", 43) => components.push(JointComponent {
                    weight: values[0],
                    mean: Vector6::from_column_slice(&values[1..7]),
                    cov: Matrix6::from_column_slice(&values[7..43]),
                }),
                ("reference", 3) => references.push(Vector3::new(values[0], values[1], values[2])),
                ("goal", 3) if goal.is_none() => goal = Some(Vector3::new(values[0], values[1], values[2])),
                ("goal", 3) => bail!("line {}: a second `goal`", n + 1),
                _ => bail!(
                    "line {}: expected `component` and 43 numbers, or `goal` or `reference` and 3, got `{kind}` and {}",
                    n + 1,
                    values.len()
                ),
            }
        }
        if components.is_empty() {
            bail!("a velocity field needs at least one component");
        }
        let Some(goal) = goal else {
            bail!("no `goal` line: the file predates the goal at rest; make it again with `vfbench train-fixture --velocity-field`")
        };
        Ok(VelocityFieldModel { gmm: JointGmm { components }, goal, references })
    }

    /// Appendix E's reference at the stored poses (the goal at rest, the others from GMR), the
    /// KMP (8)–(9) on it, and the fixture.
    pub fn fixture(&self) -> Result<DsFixture> {
        let mut reference = KmpReference { inputs: Vec::new(), means: Vec::new(), covariances: Vec::new() };
        let (_, goal_cov) = self.gmm.reference_at(&self.goal)?;
        reference.inputs.push(self.goal);
        reference.means.push(Vector3::zeros());
        reference.covariances.push(goal_cov);
        for x in &self.references {
            let (v, cov) = self.gmm.reference_at(x)?;
            reference.inputs.push(*x);
            reference.means.push(v);
            reference.covariances.push(cov);
        }
        let kmp = Kmp::fit(&reference, DS_KMP)?;
        Ok(DsFixture::new(vec![kmp], DS_STABILIZING, DS_DAMPING_N_S_PER_M)?)
    }
}

/// Up to [`REFERENCE_POINTS`] − 1 sample positions by farthest-point selection (starting from
/// the goal: repeatedly the sample farthest from the goal and those chosen), none within
/// [`REFERENCE_SPACING_M`] of another or of the goal: Appendix E's subsampled reference, spread
/// over where the demonstrations went.
fn spread_references(data: &[Vector6<f64>], goal: &Vector3<f64>) -> Vec<Vector3<f64>> {
    let positions: Vec<Vector3<f64>> = data.iter().map(|v| Vector3::new(v[0], v[1], v[2])).collect();
    let mut chosen: Vec<Vector3<f64>> = Vec::new();
    while chosen.len() + 1 < REFERENCE_POINTS {
        let gap = |p: &Vector3<f64>| chosen.iter().map(|c| (c - p).norm()).fold((goal - p).norm(), f64::min);
        match positions.iter().max_by(|a, b| gap(a).total_cmp(&gap(b))) {
            Some(p) if gap(p) >= REFERENCE_SPACING_M => chosen.push(*p),
            _ => break,
        }
    }
    chosen
}

/// The goal: the mean of the demonstrations' end positions (None without demonstrations).
pub fn goal_of(demos: &[Vec<(f64, Pose)>]) -> Option<Vector3<f64>> {
    let ends: Vec<Vector3<f64>> = demos.iter().filter_map(|d| d.last().map(|(_, p)| p.position)).collect();
    (!ends.is_empty()).then(|| ends.iter().sum::<Vector3<f64>>() / ends.len() as f64)
}

/// Learns the model from recorded demonstrations (each a timed path).
pub fn learn(demos: &[Vec<(f64, Pose)>]) -> Result<VelocityFieldModel> {
    let per_demo: Vec<Vec<Vector6<f64>>> = demos.iter().map(|d| subsample_with_velocities(d, SUBSAMPLE_SPACING_M)).collect();
    let data: Vec<Vector6<f64>> = per_demo.iter().flatten().copied().collect();
    let gmm = JointGmm::fit(&data, COMPONENTS, EM_ITERATIONS, EM_REGULARISATION)?;
    let Some(goal) = goal_of(demos) else { bail!("no demonstrations to learn a velocity field from") };
    let references = spread_references(&data, &goal);
    Ok(VelocityFieldModel { gmm, goal, references })
}

/// The DS towards `target` in a set's folder, if trained.
pub fn load_in(dir: &Path, target: char) -> Result<Option<DsFixture>> {
    let path = velocity_field_path_in(dir, target);
    if !path.exists() {
        return Ok(None);
    }
    let text = std::fs::read_to_string(&path).with_context(|| format!("reading {}", path.display()))?;
    let model = VelocityFieldModel::from_text(&text).with_context(|| format!("parsing {}", path.display()))?;
    Ok(Some(model.fixture().with_context(|| format!("learning the KMP of {}", path.display()))?))
}
