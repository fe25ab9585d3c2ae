//! ref. [15] (Abi-Farraj, Pacchierotti, Arenz, Neumann & Robuffo Giordano, "A haptic
//! shared-control architecture for guided multi-target robotic grasping", IEEE ToH 2020): every
//! target's fixture active at once, each weighted by a manually tuned scaling factor, the forces
//! summed. The paper summarises it so (Section II: "Manually tuned scaling factors allow them to
//! have all fixtures active at the same time"); the reference's own law was not available to us,
//! so this is our reading of that sentence, with the scaling a hand-set function of distance:
//!
//! s_m = exp(−‖(μ_m − x_ee)_xy‖² / (2 ρ²))          the scaling factor of connector m (ρ hand-set)
//! w = Σ_m s_m K (μ_m ⊟ x_ee)                         every fixture at once, the insertion axis free
//!
//! What separates it from the paper's MoE (7)–(10): the factors are not normalised (far from
//! every connector there is no force, between two they pull against each other), they do not
//! use the detections' covariances, and the stiffness is constant. ρ = 1 cm (the study's gating
//! length) and K (the hard switch's, 1500 N/m, 20 N·m/rad) are ours.

use nalgebra::Matrix6;
use serde::{Deserialize, Serialize};
use vfbench_controller::fixture::{bound_wrench, fixture_wrench_tangent, tangent_wrench_to_world, FixtureOutput};
use vfbench_controller::manifold::Pose;
use vfbench_controller::ControllerError;

use super::{FixtureDesign, FixtureForces, FixtureInput, MAX_FIXTURE_FORCE_N, MAX_FIXTURE_TORQUE_NM};
use crate::ranges::{self, ConfigError};

/// ref. [15]'s parameters (`trial.designs.scaled_sum`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ScaledSumParams {
    /// ρ: the distance over which a connector's scaling factor falls to e^(−1/2) (m).
    pub scale_length_m: f64,
    /// K of every fixture (translation x, y; rotation), the insertion axis free.
    pub k_translation_n_per_m: f64,
    /// … rotation (N·m/rad).
    pub k_rotation_nm_per_rad: f64,
}

impl Default for ScaledSumParams {
    fn default() -> Self {
        ScaledSumParams { scale_length_m: 0.01, k_translation_n_per_m: 1500.0, k_rotation_nm_per_rad: 20.0 }
    }
}

impl ScaledSumParams {
    /// Whether every parameter is in range.
    pub fn validate(&self) -> Result<(), ConfigError> {
        ranges::SCALE_LENGTH_M.check(self.scale_length_m)?;
        super::validate_stiffness("scaled_sum", self.k_translation_n_per_m, self.k_rotation_nm_per_rad)
    }
}

/// ref. [15] as we read it: every tracked connector's spring at once, each scaled by its distance.
pub struct ScaledSum {
    k: Matrix6<f64>,
    scale_length_m: f64,
}

impl ScaledSum {
    /// The design with `p`, refused if out of range.
    pub fn new(p: &ScaledSumParams) -> Result<Self, ControllerError> {
        p.validate().map_err(|e| ControllerError::InvalidParameter { name: "scaled_sum", reason: e.to_string() })?;
        let (t, r) = (p.k_translation_n_per_m, p.k_rotation_nm_per_rad);
        Ok(ScaledSum { k: Matrix6::from_diagonal(&nalgebra::Vector6::new(t, t, 0.0, r, r, r)), scale_length_m: p.scale_length_m })
    }

    /// s_m of a connector at `mu` seen from `x_ee`.
    pub fn scaling(&self, x_ee: &Pose, mu: &Pose) -> f64 {
        let d2 = (mu.position - x_ee.position).xy().norm_squared();
        (-0.5 * d2 / (self.scale_length_m * self.scale_length_m)).exp()
    }
}

impl FixtureDesign for ScaledSum {
    fn tick(&mut self, input: &FixtureInput, _: Option<&mut Option<FixtureOutput>>) -> Result<FixtureForces, ControllerError> {
        let x = input.x_ee;
        let mut w_tangent = nalgebra::Vector6::zeros();
        for g in input.experts.as_slice().iter().filter(|g| g.is_finite()) {
            w_tangent += self.scaling(x, &g.mean) * fixture_wrench_tangent(x, &g.mean, &self.k);
        }
        let mut w = tangent_wrench_to_world(x, &w_tangent);
        if w.iter().any(|v| !v.is_finite()) {
            return Err(ControllerError::NonFinite("the scaled sum's wrench"));
        }
        bound_wrench(&mut w, MAX_FIXTURE_FORCE_N, MAX_FIXTURE_TORQUE_NM);
        let mut forces = super::no_forces();
        forces.wrench_world = w;
        forces.visual_n = w.fixed_rows::<3>(0).norm();
        Ok(forces)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use vfbench_controller::fixture::CheckedExperts;
    use vfbench_controller::manifold::{Cov6, Quat};
    use vfbench_controller::Gaussian;

    const STILL: nalgebra::Vector6<f64> = nalgebra::Vector6::new(0.0, 0.0, 0.0, 0.0, 0.0, 0.0);

    fn at(x: f64, y: f64) -> Pose {
        Pose::new(nalgebra::Vector3::new(x, y, 0.1), Quat::IDENTITY)
    }

    fn tick(design: &mut ScaledSum, sockets: &[Pose], x: &Pose) -> nalgebra::Vector6<f64> {
        let mut experts = CheckedExperts::new();
        experts.replace(sockets.iter().map(|s| Gaussian::new(*s, Cov6::from_diagonal_element(1e-6))));
        let input = FixtureInput { t_s: 0.0, dt_s: 1e-3, x_ee: x, v_ee: &STILL, experts: &experts, x_expected: x, vision_target: None };
        design.tick(&input, None).expect("tick").wrench_world
    }

    #[test]
    fn every_fixture_pulls_at_once_scaled_by_its_distance() {
        let mut design = ScaledSum::new(&ScaledSumParams::default()).expect("design");
        // Two connectors 30 mm apart, the tool 4 mm from the first: by hand, each pulls with
        // 1500 N/m × its offset × exp(−d²/(2 ρ²)), ρ = 10 mm.
        let sockets = [at(0.0, 0.0), at(0.03, 0.0)];
        let x = at(0.004, 0.0);
        let expected = 1500.0 * (-0.004) * (-0.5f64 * 0.16).exp() + 1500.0 * 0.026 * (-0.5f64 * 6.76).exp();
        let w = tick(&mut design, &sockets, &x);
        assert!((w[0] - expected).abs() < 1e-9, "{} vs {expected}", w[0]);
        assert!(w[1].abs() < 1e-12 && w[2] == 0.0, "{w:?}");
        // Unlike a normalised mixture: midway they cancel, and far from both there is no force.
        let mid = tick(&mut design, &sockets, &at(0.015, 0.0));
        assert!(mid.fixed_rows::<3>(0).norm() < 1e-9, "{mid:?}");
        let far = tick(&mut design, &sockets, &at(0.015, 0.08));
        assert!(far.fixed_rows::<3>(0).norm() < 1e-9, "{far:?}");
        // Without detections, nothing.
        assert_eq!(tick(&mut design, &[], &x), nalgebra::Vector6::zeros());
    }

    #[test]
    fn bad_parameters_are_refused() {
        assert!(ScaledSum::new(&ScaledSumParams { scale_length_m: 0.0, ..ScaledSumParams::default() }).is_err());
        assert!(ScaledSum::new(&ScaledSumParams { k_translation_n_per_m: f64::NAN, ..ScaledSumParams::default() }).is_err());
    }
}
