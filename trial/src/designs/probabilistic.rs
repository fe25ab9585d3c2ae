//! The paper's design (Sections IV–V): the tracked connectors' Gaussians become a Mixture of
//! Experts (7)–(10) whose fused covariance sets the visual fixture's stiffness (11); with a
//! trajectory fixture the two are fused by the Product of Experts (16):
//!
//! ŵ = (Σ_p Σ_p⁻¹)⁻¹ Σ_p Σ_p⁻¹ w_p,   w_p = K_p (μ_p ⊟ x_ee),   K_VS = K ⊙ clamp(η (Σ_VS⁻¹ − κ), 0, 1)
//!
//! P = 2 (`prob-multi-modal`) with the trajectory fixture towards E, P = 1
//! (`prob-visual-servoing`) without. The ablation `constant-stiffness` is P = 1 with K_VS = K
//! whatever Σ_VS: the same mixture and attractor, without (11), to isolate what the
//! uncertainty-dependent stiffness buys.
//!
//! A variant of the paper's two (`trial.designs.paper.unseen_target_weight`, off by default):
//! the MoE with the unseen-target hypothesis (`vfbench_controller::moe::UnseenTargetParams`), so
//! that a tracked connector far from the tip does not take the fixture over with full stiffness
//! when the operator's target is one the tracker does not have. It changes nothing for the
//! ablation, whose stiffness does not read the covariance.

use serde::{Deserialize, Serialize};
use vfbench_controller::fixture::{ControllerParams, FixtureOutput, VirtualFixtureController};
use vfbench_controller::stiffness::StiffnessRule;
use vfbench_controller::trajectory::TrajectoryFixture;
use vfbench_controller::ControllerError;

use super::{FixtureDesign, FixtureForces, FixtureInput, MAX_FIXTURE_FORCE_N};
use crate::ranges::{self, ConfigError};

/// The paper's fixture: the controller crate's MoE/PoE.
pub struct Probabilistic<'f> {
    controller: VirtualFixtureController,
    trajectory: Option<&'f TrajectoryFixture>,
}

impl<'f> Probabilistic<'f> {
    /// The paper's design with gating length `gating_length_xy_m` in x and y (8), κ and η of
    /// (11) from `p`, and the trajectory fixture if P = 2.
    pub fn paper(gating_length_xy_m: f64, p: &PaperParams, trajectory: Option<&'f TrajectoryFixture>) -> Result<Self, ControllerError> {
        let mut params = Self::params(gating_length_xy_m);
        params.stiffness.kappa = p.kappa;
        params.stiffness.eta = p.eta;
        params.moe.unseen_target = p.unseen_target_weight.map(vfbench_controller::moe::UnseenTargetParams::with_prior_weight);
        Self::with(params, trajectory)
    }

    /// The ablation: P = 1 with a constant stiffness (translation and rotation diagonals).
    pub fn constant_stiffness(gating_length_xy_m: f64, p: &ConstantStiffnessParams) -> Result<Self, ControllerError> {
        let mut params = Self::params(gating_length_xy_m);
        params.stiffness.rule = StiffnessRule::Constant;
        let (t, r) = (p.k_translation_n_per_m, p.k_rotation_nm_per_rad);
        params.stiffness.k_full = nalgebra::Matrix6::from_diagonal(&nalgebra::Vector6::new(t, t, t, r, r, r));
        Self::with(params, None)
    }

    fn params(gating_length_xy_m: f64) -> ControllerParams {
        let mut params = ControllerParams { max_force_n: MAX_FIXTURE_FORCE_N, ..Default::default() };
        params.moe.gating_lengths[0] = gating_length_xy_m;
        params.moe.gating_lengths[1] = gating_length_xy_m;
        params
    }

    fn with(params: ControllerParams, trajectory: Option<&'f TrajectoryFixture>) -> Result<Self, ControllerError> {
        Ok(Probabilistic { controller: VirtualFixtureController::new(params)?, trajectory })
    }
}

impl FixtureDesign for Probabilistic<'_> {
    fn tick(&mut self, input: &FixtureInput, keep: Option<&mut Option<FixtureOutput>>) -> Result<FixtureForces, ControllerError> {
        let out = self.controller.tick_checked(input.x_ee, input.experts, Some(input.x_expected), self.trajectory)?;
        let mut forces = super::no_forces();
        forces.wrench_world = out.wrench_world;
        forces.visual_n = out.wrench_vs_world.fixed_rows::<3>(0).norm();
        if self.trajectory.is_some() {
            forces.trajectory_n = out.wrench_pb_world.fixed_rows::<3>(0).norm();
            forces.trajectory_added_n = Some((out.wrench_world - out.wrench_vs_world).fixed_rows::<3>(0).norm());
        }
        if let Some(slot) = keep {
            *slot = Some(out);
        }
        Ok(forces)
    }

    fn trajectory(&self) -> Option<&TrajectoryFixture> {
        self.trajectory
    }
}

/// κ and η of (11) for the paper's two conditions (`trial.designs.paper`): the paper's
/// hand-set values by default (κ = 3e3, η = 1e-6; controller/README.md), what `vfbench tune`
/// searches. κ is a precision (1/m² for the translation entries, 1/rad² for the rotation ones),
/// η its reciprocal's unit; full stiffness is reached at a precision of κ + 1/η.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct PaperParams {
    /// κ of (11) (precision units).
    pub kappa: f64,
    /// η of (11).
    pub eta: f64,
    /// h_∅ of the unseen-target hypothesis (`vfbench_controller::moe::UnseenTargetParams`), for
    /// the variant; none (the default): the paper's MoE. 1e-6 is the value studied
    /// (results/operator-v3/perception/README.md).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub unseen_target_weight: Option<f64>,
}

impl Default for PaperParams {
    fn default() -> Self {
        let s = vfbench_controller::stiffness::StiffnessParams::default();
        PaperParams { kappa: s.kappa, eta: s.eta, unseen_target_weight: None }
    }
}

impl PaperParams {
    /// Whether κ, η and the hypothesis' weight are in range.
    pub fn validate(&self) -> Result<(), ConfigError> {
        ranges::KAPPA.check(self.kappa)?;
        ranges::ETA.check(self.eta)?;
        match self.unseen_target_weight {
            Some(h) => ranges::UNSEEN_TARGET_WEIGHT.check(h),
            None => Ok(()),
        }
    }
}

/// The ablation's stiffness: the paper's full K (the controller's default K of (11), reached
/// there at high precision), now whatever the precision; the insertion row stays zero.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ConstantStiffnessParams {
    /// K's translation diagonal (N/m).
    pub k_translation_n_per_m: f64,
    /// K's rotation diagonal (N·m/rad).
    pub k_rotation_nm_per_rad: f64,
}

impl Default for ConstantStiffnessParams {
    fn default() -> Self {
        let k = vfbench_controller::stiffness::StiffnessParams::default().k_full;
        ConstantStiffnessParams { k_translation_n_per_m: k[(0, 0)], k_rotation_nm_per_rad: k[(3, 3)] }
    }
}

impl ConstantStiffnessParams {
    /// Whether both are in range.
    pub fn validate(&self) -> Result<(), ConfigError> {
        super::validate_stiffness("constant_stiffness", self.k_translation_n_per_m, self.k_rotation_nm_per_rad)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use vfbench_controller::fixture::CheckedExperts;
    use vfbench_controller::manifold::{Cov6, Pose, Quat};
    use vfbench_controller::Gaussian;

    const STILL: nalgebra::Vector6<f64> = nalgebra::Vector6::new(0.0, 0.0, 0.0, 0.0, 0.0, 0.0);

    /// The wrench at 1 mm beside one connector whose Gaussian has variance `var` per axis.
    fn wrench(design: &mut Probabilistic, var: f64) -> nalgebra::Vector6<f64> {
        let socket = Pose::new(nalgebra::Vector3::new(0.5, 0.0, 0.1), Quat::IDENTITY);
        let mut experts = CheckedExperts::new();
        experts.replace([Gaussian::new(socket, Cov6::from_diagonal_element(var))]);
        let x = Pose::new(nalgebra::Vector3::new(0.501, 0.0, 0.11), Quat::IDENTITY);
        let input =
            FixtureInput { t_s: 0.0, dt_s: 1e-3, x_ee: &x, v_ee: &STILL, experts: &experts, x_expected: &socket, vision_target: None };
        design.tick(&input, None).expect("tick").wrench_world
    }

    #[test]
    fn the_ablation_pulls_alike_whatever_the_covariance_and_the_paper_does_not() {
        let mut constant = Probabilistic::constant_stiffness(0.01, &ConstantStiffnessParams::default()).expect("design");
        let (precise, vague) = (wrench(&mut constant, 1e-8), wrench(&mut constant, 1e-3));
        assert!((precise - vague).norm() < 1e-9, "{precise:?} vs {vague:?}");
        // 1500 N/m × 1 mm towards the socket in x.
        assert!((precise[0] + 1.5).abs() < 1e-6, "{precise:?}");
        let mut paper = Probabilistic::paper(0.01, &PaperParams::default(), None).expect("design");
        let (precise, vague) = (wrench(&mut paper, 1e-8), wrench(&mut paper, 1e-3));
        assert!((precise[0] + 1.5).abs() < 1e-6, "{precise:?}");
        assert!(vague[0].abs() < 1e-9, "(11) gives no stiffness at σ ≈ 3 cm (precision 1e3 < κ): {vague:?}");
    }
}
