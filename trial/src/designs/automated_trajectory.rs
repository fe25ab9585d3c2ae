//! The follow-up's automated trajectory fixture (arXiv 2506.10239, Sections VI-D and VIII-D) on
//! the CubeSat task: the trajectory fixture towards F with a constant spring, pushed along the
//! demonstrated direction by the velocity controller of the DS fixture:
//!
//! w̃ = K_PB Log_{x_ee}(μ_PB) + D (ẋ_aut δ̃ − ẋ_ee)   (3), (35)–(36)
//!
//! It is the fixture alone, as the follow-up evaluates it in VIII-D ("again only controlling the
//! position", there at a constant 3000 N/m): no visual expert, so no camera is run. It is a design
//! for full automation of the approach (`Episode::release_handle`): the demonstrations end
//! millimetres above F's insertion pose (each set's end: results/framework/automation/), so the
//! automation stops there and the spring holds the plug above the socket. With an operator's hand it is not a design of
//! the studies (`Condition::AUTOMATION`): nothing aligns the plug to the socket for the last
//! millimetres. `vfbench automation` measures how closely the plug follows the fixture's
//! attractor (results/framework/automation/).

use nalgebra::{Matrix6, Vector3, Vector6};
use serde::{Deserialize, Serialize};
use vfbench_controller::fixture::{bound_wrench, tangent_wrench_to_world, trajectory_term, FixtureOutput};
use vfbench_controller::framework::automation_wrench;
use vfbench_controller::poe::POE_EPSILON;
use vfbench_controller::trajectory::TrajectoryFixture;
use vfbench_controller::ControllerError;

use super::{FixtureDesign, FixtureForces, FixtureInput, MAX_FIXTURE_FORCE_N, MAX_FIXTURE_TORQUE_NM};
use crate::ranges::{self, ConfigError};

/// The automated trajectory fixture.
pub struct AutomatedTrajectory<'f> {
    trajectory: &'f TrajectoryFixture,
    k: Matrix6<f64>,
    params: AutomatedTrajectoryParams,
}

impl<'f> AutomatedTrajectory<'f> {
    /// The fixture `trajectory` with the spring, speed and damping of `params` (checked).
    pub fn new(trajectory: &'f TrajectoryFixture, params: &AutomatedTrajectoryParams) -> Result<Self, ConfigError> {
        params.validate()?;
        let (t, r) = (params.k_translation_n_per_m, params.k_rotation_nm_per_rad);
        Ok(AutomatedTrajectory { trajectory, k: Matrix6::from_diagonal(&Vector6::new(t, t, t, r, r, r)), params: params.clone() })
    }
}

impl FixtureDesign for AutomatedTrajectory<'_> {
    fn tick(&mut self, input: &FixtureInput, _: Option<&mut Option<FixtureOutput>>) -> Result<FixtureForces, ControllerError> {
        let term = trajectory_term(input.x_ee, self.trajectory, &self.k, POE_EPSILON)?;
        let v_ee = Vector3::new(input.v_ee[0], input.v_ee[1], input.v_ee[2]);
        let push = automation_wrench(self.trajectory, input.x_ee, &v_ee, self.params.speed_m_per_s, self.params.damping_n_s_per_m)?;
        let mut w = tangent_wrench_to_world(input.x_ee, &term.wrench_tangent);
        let spring_n = w.fixed_rows::<3>(0).norm();
        for k in 0..3 {
            w[k] += push[k];
        }
        if w.iter().any(|v| !v.is_finite()) {
            return Err(ControllerError::NonFinite("automated trajectory wrench"));
        }
        bound_wrench(&mut w, MAX_FIXTURE_FORCE_N, MAX_FIXTURE_TORQUE_NM);
        let mut forces = super::no_forces();
        forces.wrench_world = w;
        forces.trajectory_n = spring_n;
        Ok(forces)
    }

    fn trajectory(&self) -> Option<&TrajectoryFixture> {
        Some(self.trajectory)
    }
}

/// The automated fixture's numbers (`trial.designs.automated_trajectory`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct AutomatedTrajectoryParams {
    /// K_PB's translation diagonal (N/m): 3000, the follow-up's VIII-D.
    pub k_translation_n_per_m: f64,
    /// K_PB's rotation diagonal (N·m/rad): 5, the P = 2 condition's (the follow-up's robot there
    /// controls the position only; this one must hold the plug's orientation too).
    pub k_rotation_nm_per_rad: f64,
    /// ẋ_aut of (36) (m/s). The follow-up gives none; 0.05 m/s, the DS fixture's stabilizing
    /// speed here (`velocity_fields::DS_STABILIZING`), an operator's careful approach.
    pub speed_m_per_s: f64,
    /// D of (32) (N·s/m): the DS fixture's, `velocity_fields::DS_DAMPING_N_S_PER_M`.
    pub damping_n_s_per_m: f64,
}

impl Default for AutomatedTrajectoryParams {
    fn default() -> Self {
        AutomatedTrajectoryParams {
            k_translation_n_per_m: 3000.0,
            k_rotation_nm_per_rad: 5.0,
            speed_m_per_s: crate::velocity_fields::DS_STABILIZING.speed_m_per_s,
            damping_n_s_per_m: crate::velocity_fields::DS_DAMPING_N_S_PER_M,
        }
    }
}

impl AutomatedTrajectoryParams {
    /// Whether the spring, the speed and the damping are in range.
    pub fn validate(&self) -> Result<(), ConfigError> {
        super::validate_stiffness("automated_trajectory", self.k_translation_n_per_m, self.k_rotation_nm_per_rad)?;
        ranges::AUTOMATION_SPEED_M_PER_S.check(self.speed_m_per_s)?;
        ranges::AUTOMATION_DAMPING_N_S_PER_M.check(self.damping_n_s_per_m)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use vfbench_controller::fixture::CheckedExperts;
    use vfbench_controller::manifold::{Cov6, Pose, Quat};
    use vfbench_controller::Gaussian;

    /// A straight descent along −z from 20 cm to 0 in 11 samples.
    fn descent() -> TrajectoryFixture {
        let samples = (0..11)
            .map(|i| Gaussian::new(Pose::new(Vector3::new(0.0, 0.0, 0.2 - 0.02 * f64::from(i)), Quat::IDENTITY), Cov6::identity() * 1e-4))
            .collect();
        TrajectoryFixture::from_samples(samples).expect("fixture")
    }

    fn wrench(design: &mut AutomatedTrajectory, x: &Pose, v: &Vector6<f64>) -> Vector6<f64> {
        let experts = CheckedExperts::new();
        let input = FixtureInput { t_s: 0.0, dt_s: 1e-3, x_ee: x, v_ee: v, experts: &experts, x_expected: x, vision_target: None };
        design.tick(&input, None).expect("tick").wrench_world
    }

    #[test]
    fn the_spring_pulls_onto_the_path_and_the_push_drives_along_it_until_its_end() {
        let traj = descent();
        let mut design = AutomatedTrajectory::new(&traj, &AutomatedTrajectoryParams::default()).expect("design");
        // 2 mm beside the path at rest: 3000 N/m × 2 mm = 6 N back in x, D ẋ_aut = 150 × 0.05 = 7.5 N down.
        let w = wrench(&mut design, &Pose::new(Vector3::new(0.002, 0.0, 0.11), Quat::IDENTITY), &Vector6::zeros());
        assert!((w[0] + 6.0).abs() < 1e-9 && w[1].abs() < 1e-12 && (w[2] + 7.5).abs() < 1e-9, "{w}");
        // Moving down at the automation's speed: the push is spent, the spring alone remains.
        let moving = Vector6::new(0.0, 0.0, -0.05, 0.0, 0.0, 0.0);
        let w = wrench(&mut design, &Pose::new(Vector3::new(0.0, 0.0, 0.11), Quat::IDENTITY), &moving);
        assert!(w.norm() < 1e-9, "{w}");
        // At the path's end nothing pushes on: the spring holds the last sample.
        let w = wrench(&mut design, &Pose::new(Vector3::new(0.0, 0.0, -0.001), Quat::IDENTITY), &Vector6::zeros());
        assert!((w[2] - 3.0).abs() < 1e-9 && w[0].abs() < 1e-12, "{w}");
    }

    #[test]
    fn a_bad_speed_is_refused_by_name() {
        let traj = descent();
        let p = AutomatedTrajectoryParams { speed_m_per_s: -0.1, ..Default::default() };
        let err = AutomatedTrajectory::new(&traj, &p).err().expect("refused").to_string();
        assert!(err.contains("trial.designs.automated_trajectory.speed_m_per_s"), "{err}");
    }
}
