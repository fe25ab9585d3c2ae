//! The "Multi-Modal" baseline of the paper's ref. [3] (Mühlbauer et al., IROS 2022): one vision
//! target chosen in advance (detected upstream with a single fixed grayscale threshold), a
//! constant-stiffness visual-servoing fixture towards it, a trajectory fixture, and a
//! hand-designed arbitration by distance to the vision target:
//!
//! w = β(d) w_VS + (1 − β(d)) w_PB,  β(d) = smoothstep((d_far − d) / (d_far − d_near))
//!
//! smoothstep(s) = 3s² − 2s³ on [0, 1]: β = 1 within d_near, 0 beyond d_far, C¹ in between, so the
//! hand-over between modalities never jumps. Ref. [3] describes a distance-based switch from
//! trajectory to vision guidance near the board; the exact function is not published, and a
//! smoothstep is the simplest continuous choice with flat ends (no force change while the operator
//! is well inside either phase).

use nalgebra::{Matrix6, Vector6};

use crate::error::ControllerError;
use crate::manifold::Pose;
use crate::teleop::displacement;

/// The Multi-Modal baseline's arbitration (ref. [3]): vision's weight from the distance to its target.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BaselineParams {
    /// Full vision weight within this distance (m). Default 0.02.
    pub d_near_m: f64,
    /// No vision weight beyond this distance (m). Default 0.10 (CAM1 resolves the target well
    /// from about 10 cm).
    pub d_far_m: f64,
    /// Constant stiffness of the vision fixture (world frame; z row zero so the operator inserts).
    pub k_vision: Matrix6<f64>,
    /// Constant stiffness of the trajectory fixture.
    pub k_trajectory: Matrix6<f64>,
}

impl Default for BaselineParams {
    fn default() -> Self {
        BaselineParams {
            d_near_m: 0.02,
            d_far_m: 0.10,
            k_vision: Matrix6::from_diagonal(&Vector6::new(1500.0, 1500.0, 0.0, 20.0, 20.0, 20.0)),
            k_trajectory: Matrix6::from_diagonal(&Vector6::new(300.0, 300.0, 300.0, 5.0, 5.0, 5.0)),
        }
    }
}

impl BaselineParams {
    /// d_near < d_far, both finite and non-negative; stiffnesses finite.
    pub fn validate(&self) -> Result<(), ControllerError> {
        if !(self.d_near_m.is_finite() && self.d_far_m.is_finite() && 0.0 <= self.d_near_m && self.d_near_m < self.d_far_m) {
            return Err(ControllerError::InvalidParameter {
                name: "d_near_m/d_far_m",
                reason: format!("need 0 ≤ d_near < d_far, finite (m); got {} and {}", self.d_near_m, self.d_far_m),
            });
        }
        if !self.k_vision.iter().chain(self.k_trajectory.iter()).all(|v| v.is_finite()) {
            return Err(ControllerError::InvalidParameter { name: "k_vision/k_trajectory", reason: "must be finite".into() });
        }
        Ok(())
    }
}

/// smoothstep(s) = 3s² − 2s³ clamped to [0, 1].
pub fn smoothstep(s: f64) -> f64 {
    let s = s.clamp(0.0, 1.0);
    s * s * (3.0 - 2.0 * s)
}

/// The baseline's arbitration weight of the vision fixture.
pub fn vision_weight(distance_m: f64, p: &BaselineParams) -> f64 {
    smoothstep((p.d_far_m - distance_m) / (p.d_far_m - p.d_near_m).max(1e-9))
}

/// The baseline wrench (world frame). Either input may be missing; both missing gives zero.
pub fn baseline_wrench(
    x_ee: &Pose,
    vision_target: Option<&Pose>,
    trajectory_target: Option<&Pose>,
    p: &BaselineParams,
) -> Result<Vector6<f64>, ControllerError> {
    if !x_ee.is_finite() {
        return Err(ControllerError::NonFinite("end-effector pose"));
    }
    p.validate()?;
    let vision = vision_target.filter(|t| t.is_finite());
    let traj = trajectory_target.filter(|t| t.is_finite());
    let w_vs = vision.map(|t| p.k_vision * displacement(x_ee, t));
    let w_pb = traj.map(|t| p.k_trajectory * displacement(x_ee, t));
    Ok(match (vision, w_vs, w_pb) {
        (Some(t), Some(wv), Some(wp)) => {
            let beta = vision_weight((t.position - x_ee.position).norm(), p);
            beta * wv + (1.0 - beta) * wp
        }
        (Some(t), Some(wv), None) => vision_weight((t.position - x_ee.position).norm(), p) * wv,
        (_, _, Some(wp)) => wp,
        _ => Vector6::zeros(),
    })
}
