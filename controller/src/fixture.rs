//! One controller tick: visual-servoing MoE → variable stiffness → trajectory fixture → PoE →
//! the fixture wrench w_VF of (1), bounded.
//!
//! Every fixture j gives (3) w_VF,j = K_VF,j Log_{x_ee}(μ_j) with the rotation part of the
//! logarithm doubled (full angle, so stiffness is in N·m/rad); its covariance Σ_j is moved to the
//! tangent space at x_ee by parallel transport, so that all experts of the product (16) live in
//! one space (near the attractor this is the paper's formulation; far from it, it is the
//! consistent one). The variable stiffness (11) is computed from Σ_VS in that space. The fused
//! wrench's rotation part, ee-local, is rotated into the world frame at the very end: this is the
//! single place where tangent coordinates become a world-frame torque.

use nalgebra::{Matrix6, Vector3, Vector6};

use crate::error::ControllerError;
use crate::gaussian::Gaussian;
use crate::manifold::{transport_cov, Cov6, Pose, Tangent};
use crate::moe::{MoeOutput, MoeParams, VisualServoingMoe};
use crate::poe::{regularized_precision, InformationSum, POE_EPSILON};
use crate::stiffness::{stiffness_from_precision, StiffnessParams};
use crate::trajectory::TrajectoryFixture;

// The input checks, where the tick and its callers have always found them.
pub use crate::check::{check_covariance, check_unit, is_positive_definite};
pub use crate::tolerance::{SYMMETRY_TOLERANCE, UNIT_QUATERNION_TOLERANCE};

/// Parameters of the whole fixture controller.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ControllerParams {
    /// The visual-servoing MoE (7)–(10), (17), (18).
    pub moe: MoeParams,
    /// The variable stiffness (11).
    pub stiffness: StiffnessParams,
    /// Constant stiffness K_PB of the trajectory fixture. The paper does not give it. Default
    /// diag(300 N/m, 300, 300, 5 N·m/rad, 5, 5): guidance an operator can override with a few
    /// newtons at centimetre offsets; the check of Section VI-D is reported in the README.
    pub k_trajectory: Matrix6<f64>,
    /// Bound on the fused force (N) and torque (N·m). Defaults 40 N and 4 N·m: beyond what the
    /// task needs, within what the LWR and a hand on the input device tolerate.
    pub max_force_n: f64,
    /// … and on its torque (N·m).
    pub max_torque_nm: f64,
    /// ε: the variance added to a covariance's diagonal before it is inverted, for the
    /// stiffness (11) and the product (16) alike. Default [`POE_EPSILON`] = 1e-14, far below the
    /// MLE's variance floor (1e-8 m², 1e-6 rad²): it changes no regular covariance beyond
    /// rounding and lets a singular one give full stiffness in its certain directions.
    pub covariance_epsilon: f64,
}

impl Default for ControllerParams {
    fn default() -> Self {
        ControllerParams {
            moe: MoeParams::default(),
            stiffness: StiffnessParams::default(),
            k_trajectory: Matrix6::from_diagonal(&Vector6::new(300.0, 300.0, 300.0, 5.0, 5.0, 5.0)),
            max_force_n: 40.0,
            max_torque_nm: 4.0,
            covariance_epsilon: POE_EPSILON,
        }
    }
}

/// Largest ε accepted: above it the regularisation would change the covariances the MLE
/// produces (variance floor 1e-8 m²) by more than 1 %.
pub const MAX_COVARIANCE_EPSILON: f64 = 1e-10;

fn invalid(name: &'static str, reason: &str) -> ControllerError {
    ControllerError::InvalidParameter { name, reason: reason.into() }
}

impl ControllerParams {
    /// Checks every parameter; [`VirtualFixtureController::new`] calls it.
    pub fn validate(&self) -> Result<(), ControllerError> {
        self.moe.validate()?;
        let s = &self.stiffness;
        if !s.k_full.iter().all(|v| v.is_finite()) || (0..6).any(|i| s.k_full[(i, i)] < 0.0) {
            return Err(invalid("stiffness.k_full", "must be finite with a non-negative diagonal (N/m, N·m/rad)"));
        }
        if !s.kappa.is_finite() {
            return Err(invalid("stiffness.kappa", "must be finite (a precision, 1/m² or 1/rad²)"));
        }
        if !(s.eta.is_finite() && s.eta >= 0.0) {
            return Err(invalid("stiffness.eta", "must be non-negative and finite"));
        }
        if !self.k_trajectory.iter().all(|v| v.is_finite()) || (0..6).any(|i| self.k_trajectory[(i, i)] < 0.0) {
            return Err(invalid("k_trajectory", "must be finite with a non-negative diagonal (N/m, N·m/rad)"));
        }
        if !(self.max_force_n.is_finite() && self.max_force_n >= 0.0 && self.max_torque_nm.is_finite() && self.max_torque_nm >= 0.0) {
            return Err(invalid("max_force_n/max_torque_nm", "must be non-negative and finite"));
        }
        if !(self.covariance_epsilon.is_finite() && (0.0..=MAX_COVARIANCE_EPSILON).contains(&self.covariance_epsilon)) {
            return Err(invalid("covariance_epsilon", "must lie in [0, 1e-10] (a variance)"));
        }
        Ok(())
    }
}

/// Everything a tick computed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FixtureOutput {
    /// ŵ_VF in the world frame: [force (N); torque about the end effector (N·m)], bounded.
    pub wrench_world: Vector6<f64>,
    /// The product's information sum (None if no fixture was active): Σ̂_VF of (16) is
    /// [`FixtureOutput::fused_cov`], computed when asked (the loop needs only the wrench).
    pub product: Option<InformationSum>,
    /// The MoE's unimodal result and gating (None: no visual expert active).
    pub moe: Option<MoeOutput>,
    /// K_VS of (11).
    pub stiffness_vs: Matrix6<f64>,
    /// Each fixture's own wrench (world frame), before fusion.
    pub wrench_vs_world: Vector6<f64>,
    /// The trajectory fixture's wrench (world frame), before fusion.
    pub wrench_pb_world: Vector6<f64>,
    /// The trajectory fixture's expert at x_ee.
    pub trajectory_expert: Option<Gaussian>,
    /// True if the bound cut the wrench.
    pub saturated: bool,
}

impl FixtureOutput {
    /// Σ̂_VF of (16) in the tangent space at x_ee (None if no fixture was active). The tick
    /// solved the same information sum for the wrench, so the solve cannot fail here; only the
    /// inverse is added.
    pub fn fused_cov(&self) -> Option<Cov6> {
        self.product.as_ref().and_then(|p| p.fuse().ok().flatten()).map(|f| f.cov)
    }
}

/// The trajectory fixture's expert of the product at x_ee: its GMR Gaussian (13)–(15), the
/// wrench (3) of the constant stiffness K_PB towards its mean, and its covariance moved to
/// x_ee's tangent space with the precision the product (16) uses.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TrajectoryTerm {
    /// The trajectory expert p(x | x_ee) at its own pose.
    pub expert: Gaussian,
    /// w_PB = K_PB Log_{x_ee}(μ_PB) (tangent coordinates at x_ee).
    pub wrench_tangent: Vector6<f64>,
    /// Σ_PB transported to x_ee.
    pub cov_at_ee: Cov6,
    /// (Σ_PB + εI)⁻¹ at x_ee.
    pub precision: Cov6,
}

/// [`TrajectoryTerm`] at x_ee for `traj` with stiffness `k_trajectory` and the regularising ε.
pub fn trajectory_term(
    x_ee: &Pose,
    traj: &TrajectoryFixture,
    k_trajectory: &Matrix6<f64>,
    epsilon: f64,
) -> Result<TrajectoryTerm, ControllerError> {
    let expert = traj.expert(x_ee)?;
    let cov_at_ee = transport_cov(&expert.mean, x_ee, &expert.cov);
    let wrench_tangent = fixture_wrench_tangent(x_ee, &expert.mean, k_trajectory);
    let precision =
        regularized_precision(&cov_at_ee, epsilon).ok_or(ControllerError::NotPositiveDefinite("the trajectory expert's covariance"))?;
    Ok(TrajectoryTerm { expert, wrench_tangent, cov_at_ee, precision })
}

/// The fixture wrench of (3) in tangent coordinates at x_ee: K (Log with doubled rotation).
pub fn fixture_wrench_tangent(x_ee: &Pose, attractor: &Pose, k: &Matrix6<f64>) -> Vector6<f64> {
    let mut d: Tangent = x_ee.log(attractor);
    for i in 3..6 {
        d[i] *= 2.0;
    }
    k * d
}

/// Tangent-space wrench at x_ee → world frame (rotate the torque by R(q_ee)).
pub fn tangent_wrench_to_world(x_ee: &Pose, w: &Vector6<f64>) -> Vector6<f64> {
    let t = x_ee.rotation.rotate(&Vector3::new(w[3], w[4], w[5]));
    Vector6::new(w[0], w[1], w[2], t.x, t.y, t.z)
}

/// Scales force and torque parts down to their bounds; returns whether it did.
pub fn bound_wrench(w: &mut Vector6<f64>, max_force_n: f64, max_torque_nm: f64) -> bool {
    let mut cut = false;
    for (start, max) in [(0usize, max_force_n), (3, max_torque_nm)] {
        let n = (w[start] * w[start] + w[start + 1] * w[start + 1] + w[start + 2] * w[start + 2]).sqrt();
        if n > max {
            let s = max / n;
            for i in start..start + 3 {
                w[i] *= s;
            }
            cut = true;
        }
    }
    cut
}

/// What the tick requires of the end effector and the expected target: finite, unit quaternions.
fn check_poses(x_ee: &Pose, x_target: Option<&Pose>) -> Result<(), ControllerError> {
    if !x_ee.is_finite() {
        return Err(ControllerError::NonFinite("end-effector pose"));
    }
    check_unit(&x_ee.rotation, "the end-effector rotation")?;
    if let Some(t) = x_target {
        check_unit(&t.rotation, "the expected target's rotation")?;
    }
    Ok(())
}

/// What the tick requires of a (finite) expert: a unit quaternion and a covariance that passes
/// [`check_covariance`].
fn check_expert(g: &Gaussian) -> Result<(), ControllerError> {
    check_unit(&g.mean.rotation, "an expert's mean rotation")?;
    check_covariance(&g.cov, "an expert's covariance")
}

/// Experts checked once when they change (at the camera rate) instead of at every tick: each
/// finite, with a unit quaternion and a symmetric positive definite covariance
/// ([`check_covariance`]). [`VirtualFixtureController::tick_checked`] takes them without checking
/// again; [`VirtualFixtureController::tick`] checks a plain slice itself.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct CheckedExperts {
    experts: Vec<Gaussian>,
}

impl CheckedExperts {
    /// An empty set with room for [`crate::moe::MAX_EXPERTS`] experts (allocated once).
    pub fn new() -> CheckedExperts {
        CheckedExperts { experts: Vec::with_capacity(crate::moe::MAX_EXPERTS) }
    }

    /// Replaces the set with the valid ones of `gaussians` (at most [`crate::moe::MAX_EXPERTS`],
    /// in order); returns how many were refused, so that the caller can count them. No
    /// allocation once the capacity is reached.
    pub fn replace(&mut self, gaussians: impl IntoIterator<Item = Gaussian>) -> usize {
        self.experts.clear();
        let mut refused = 0;
        for g in gaussians {
            let ok = g.is_finite() && check_expert(&g).is_ok();
            if !ok {
                refused += 1;
            } else if self.experts.len() < crate::moe::MAX_EXPERTS {
                self.experts.push(g);
            }
        }
        refused
    }

    /// The experts, in the order given.
    pub fn as_slice(&self) -> &[Gaussian] {
        &self.experts
    }
}

/// The whole fixture of one tick: the MoE, the stiffness (11), the trajectory fixture and the product (16), the wrench bounded.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct VirtualFixtureController {
    /// Its parameters (checked when it was made).
    pub params: ControllerParams,
    moe: VisualServoingMoe,
}

impl VirtualFixtureController {
    /// A controller with `params`, refused if any is out of range.
    pub fn new(params: ControllerParams) -> Result<Self, ControllerError> {
        params.validate()?;
        Ok(VirtualFixtureController { params, moe: VisualServoingMoe::new(params.moe)? })
    }

    /// One tick. `experts`: the tracked connectors as attractor Gaussians (world frame; P ≥ 0 of
    /// them). `x_target`: expected target for the initialization expert. `trajectory`: the
    /// position-based fixture, if used (P = 2). Allocation-free.
    pub fn tick(
        &self,
        x_ee: &Pose,
        experts: &[Gaussian],
        x_target: Option<&Pose>,
        trajectory: Option<&TrajectoryFixture>,
    ) -> Result<FixtureOutput, ControllerError> {
        check_poses(x_ee, x_target)?;
        for e in experts.iter().filter(|e| e.is_finite()) {
            check_expert(e)?;
        }
        self.tick_with_checked_inputs(x_ee, experts, x_target, trajectory)
    }

    /// [`VirtualFixtureController::tick`] with experts checked when they were made.
    pub fn tick_checked(
        &self,
        x_ee: &Pose,
        experts: &CheckedExperts,
        x_target: Option<&Pose>,
        trajectory: Option<&TrajectoryFixture>,
    ) -> Result<FixtureOutput, ControllerError> {
        check_poses(x_ee, x_target)?;
        self.tick_with_checked_inputs(x_ee, experts.as_slice(), x_target, trajectory)
    }

    /// (7)–(16) once every input is checked.
    fn tick_with_checked_inputs(
        &self,
        x_ee: &Pose,
        experts: &[Gaussian],
        x_target: Option<&Pose>,
        trajectory: Option<&TrajectoryFixture>,
    ) -> Result<FixtureOutput, ControllerError> {
        let eps = self.params.covariance_epsilon;
        let mut product = InformationSum::default();
        let mut out = FixtureOutput {
            wrench_world: Vector6::zeros(),
            product: None,
            moe: None,
            stiffness_vs: Matrix6::zeros(),
            wrench_vs_world: Vector6::zeros(),
            wrench_pb_world: Vector6::zeros(),
            trajectory_expert: None,
            saturated: false,
        };
        if let Some(moe) = self.moe.evaluate(x_ee, experts, x_target)? {
            let cov_at_ee = transport_cov(&moe.gaussian.mean, x_ee, &moe.gaussian.cov);
            // One precision serves both the stiffness (11) and the product (16).
            let precision = regularized_precision(&cov_at_ee, eps).ok_or(ControllerError::NotPositiveDefinite("Σ_VS"))?;
            let k_vs = stiffness_from_precision(&precision, &self.params.stiffness);
            let w = fixture_wrench_tangent(x_ee, &moe.gaussian.mean, &k_vs);
            out.stiffness_vs = k_vs;
            out.wrench_vs_world = tangent_wrench_to_world(x_ee, &w);
            out.moe = Some(moe);
            product.add(&w, &precision, &cov_at_ee);
        }
        if let Some(traj) = trajectory {
            let term = trajectory_term(x_ee, traj, &self.params.k_trajectory, eps)?;
            out.wrench_pb_world = tangent_wrench_to_world(x_ee, &term.wrench_tangent);
            out.trajectory_expert = Some(term.expert);
            product.add(&term.wrench_tangent, &term.precision, &term.cov_at_ee);
        }
        if let Some(fused_wrench) = product.fused_wrench()? {
            let mut w = tangent_wrench_to_world(x_ee, &fused_wrench);
            if w.iter().any(|v| !v.is_finite()) {
                return Err(ControllerError::NonFinite("fused wrench"));
            }
            out.saturated = bound_wrench(&mut w, self.params.max_force_n, self.params.max_torque_nm);
            out.wrench_world = w;
            out.product = Some(product);
        }
        Ok(out)
    }
}
