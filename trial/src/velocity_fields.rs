//! The dynamical-system fixture's training data and model (the follow-up, arXiv 2506.10239,
//! Section V and Appendix E): the same simulated demonstrations as the trajectory fixture towards
//! the same connector (`demos.rs`, the same seeds), subsampled every 5 cm of path (the
//! follow-up's VIII-C), velocities from the time between the samples, a GMM of (x, ẋ) with 5
//! components fitted by EM, and a reference of [`REFERENCE_POINTS`] poses taken along the first
//! demonstrations. The file (`ds_towards_E.txt` beside the set's trajectory fixtures) holds the
//! GMM and the reference poses; the KMP is learnt from them when the file is loaded (a 100 × 100
//! solve, milliseconds).
//!
//! Hyperparameters, from the follow-up where it gives them:
//! - KMP λ = 0.05, λ_c = 10, α = 0.1 and l = 0.1 m: its positional DS of VIII-C.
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

use crate::demos::{self, demo_seed_base, set_dir, Training};

/// The follow-up's KMP hyperparameters for its positional DS (VIII-C).
pub const DS_KMP: KmpParams = KmpParams { length_scale: 0.1, lambda: 0.05, lambda_c: 10.0, alpha: 0.1 };
/// D of (32) (N·s/m): the follow-up's velocity-controller gain (VIII-D).
pub const DS_DAMPING_N_S_PER_M: f64 = 150.0;
/// The stabilizing policy (28)–(31) (the module's note).
pub const DS_STABILIZING: StabilizingPolicy = StabilizingPolicy { speed_m_per_s: 0.05, variance_m2: 0.05 };
/// The follow-up's subsampling of demonstrations: one sample per 5 cm of path (VIII-C).
pub const SUBSAMPLE_SPACING_M: f64 = 0.05;
/// Components of the GMM of (x, ẋ) (the follow-up's M = 5).
pub const COMPONENTS: usize = 5;
/// Poses of the KMP's reference.
pub const REFERENCE_POINTS: usize = 40;
/// EM iterations and the variance added to each component's diagonal (m², (m/s)²).
const EM_ITERATIONS: usize = 200;
const EM_REGULARISATION: f64 = 1e-6;

/// The file of the DS towards `target` in a set's folder.
pub fn velocity_field_path_in(dir: &Path, target: char) -> PathBuf {
    dir.join(format!("ds_towards_{target}.txt"))
}

/// A path's samples every `spacing_m` of travelled distance (the first and the last always),
/// each with the velocity to the next sample (the last: zero, the end of the approach).
pub fn subsample_with_velocities(path: &[(f64, Pose)], spacing_m: f64) -> Vec<Vector6<f64>> {
    let mut kept: Vec<(f64, Vector3<f64>)> = Vec::new();
    let mut travelled = 0.0;
    for (i, (t, pose)) in path.iter().enumerate() {
        if i > 0 {
            travelled += (pose.position - path[i - 1].1.position).norm();
        }
        if i == 0 || travelled >= spacing_m || i + 1 == path.len() {
            kept.push((*t, pose.position));
            travelled = 0.0;
        }
    }
    let mut out = Vec::with_capacity(kept.len());
    for k in 0..kept.len() {
        let (t, p) = kept[k];
        let v = match kept.get(k + 1) {
            Some((t1, p1)) if *t1 > t => (p1 - p) / (t1 - t),
            _ => Vector3::zeros(),
        };
        out.push(Vector6::new(p.x, p.y, p.z, v.x, v.y, v.z));
    }
    out
}

/// The stored model: the GMM of (x, ẋ) and the reference poses.
#[derive(Debug, Clone, PartialEq)]
pub struct VelocityFieldModel {
    /// The GMM (Appendix E's joint encoding).
    pub gmm: JointGmm,
    /// The KMP's reference inputs.
    pub references: Vec<Vector3<f64>>,
}

impl VelocityFieldModel {
    /// Text: `component w μ(6) Σ(36)` and `reference x y z` lines.
    pub fn to_text(&self) -> String {
        let mut s = String::new();
        for c in &self.gmm.components {
            let _ = write!(s, "component {:e}", c.weight);
            for v in c.mean.iter().chain(c.cov.iter()) {
                let _ = write!(s, " {v:e}");
            }
            s.push('\n');
        }
        for r in &self.references {
            let _ = writeln!(s, "reference {:e} {:e} {:e}", r.x, r.y, r.z);
        }
        s
    }

    /// Parses [`VelocityFieldModel::to_text`] (`#` lines are comments).
    pub fn from_text(text: &str) -> Result<VelocityFieldModel> {
        let mut components = Vec::new();
        let mut references = Vec::new();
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
                _ => bail!("line {}: expected `component` and 43 numbers or `reference` and 3, got `{kind}` and {}", n + 1, values.len()),
            }
        }
        if components.is_empty() || references.is_empty() {
            bail!("a velocity field needs at least one component and one reference pose");
        }
        Ok(VelocityFieldModel { gmm: JointGmm { components }, references })
    }

    /// Appendix E's reference at the stored poses, the KMP (8)–(9) on it, and the fixture.
    pub fn fixture(&self) -> Result<DsFixture> {
        let mut reference = KmpReference { inputs: Vec::new(), means: Vec::new(), covariances: Vec::new() };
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

/// Learns the model from recorded demonstrations (each a timed path).
pub fn learn(demos: &[Vec<(f64, Pose)>]) -> Result<VelocityFieldModel> {
    let per_demo: Vec<Vec<Vector6<f64>>> = demos.iter().map(|d| subsample_with_velocities(d, SUBSAMPLE_SPACING_M)).collect();
    let data: Vec<Vector6<f64>> = per_demo.iter().flatten().copied().collect();
    let gmm = JointGmm::fit(&data, COMPONENTS, EM_ITERATIONS, EM_REGULARISATION)?;
    let references: Vec<Vector3<f64>> = per_demo.iter().flatten().take(REFERENCE_POINTS).map(|v| Vector3::new(v[0], v[1], v[2])).collect();
    Ok(VelocityFieldModel { gmm, references })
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

/// Records the demonstrations of the trajectory fixture towards `target` of `training.set`
/// (the same seeds), learns the model and writes it; returns a summary line.
pub fn train(root: &Path, target: char, training: &Training) -> Result<String> {
    let seed_base = demo_seed_base(target, training.set);
    let demos = demos::record(target, training.demos, seed_base, training.demonstrators)?;
    let model = learn(&demos)?;
    let path = velocity_field_path_in(&set_dir(root, training.set), target);
    if let Some(dir) = path.parent() {
        crate::files::create_dir_all(dir)?;
    }
    let header = format!(
        "# trained by `vfbench train-fixture --velocity-field` ({}): set {}, {} demonstrations towards {target} (seeds {}..{}), one sample per {} m of path, GMM of (x, ẋ) with {COMPONENTS} components ({EM_ITERATIONS} EM iterations), {} reference poses\n",
        training.made_by,
        training.set,
        demos.len(),
        seed_base,
        seed_base + training.demos as u64,
        SUBSAMPLE_SPACING_M,
        model.references.len(),
    );
    crate::files::write_whole(&path, format!("{header}{}", model.to_text()))?;
    Ok(header.trim_start_matches("# ").trim().to_string())
}
