//! The interface between the trial and a fixture design: what a design sees each tick
//! ([`FixtureInput`]), what it returns ([`FixtureForces`]), and the bounds on its wrench.

use nalgebra::Vector6;
use vfbench_controller::manifold::Pose;

/// The fixture wrench is bounded at this force (N): a fixture that jumps to a wrong target
/// must not yank the arm. Assumption: the paper gives no bound; 15 N is several times the
/// guidance forces of Fig. 6 and well under the LWR's payload force.
pub const MAX_FIXTURE_FORCE_N: f64 = 15.0;
/// … and this torque (N·m): the controller's default bound.
pub const MAX_FIXTURE_TORQUE_NM: f64 = 4.0;
/// What the fixtures see at one tick.
pub struct FixtureInput<'a> {
    /// Simulated time and the loop's period (s).
    pub t_s: f64,
    /// … the loop's period (s).
    pub dt_s: f64,
    /// The end-effector pose.
    pub x_ee: &'a Pose,
    /// The end-effector twist (world frame: linear m/s, angular rad/s).
    pub v_ee: &'a Vector6<f64>,
    /// The tracked connectors' Gaussians (insertion poses), for `Vision::Tracked`.
    pub experts: &'a vfbench_controller::fixture::CheckedExperts,
    /// The expected target of (18): the board centre at insertion height.
    pub x_expected: &'a Pose,
    /// ref. [3]'s current vision target, for `Vision::ProgrammedTarget`.
    pub vision_target: Option<&'a Pose>,
}

/// The fixtures' output at one tick.
#[derive(Debug, Clone, Copy)]
pub struct FixtureForces {
    /// ŵ_VF (world frame): what the remote robot gets from the fixtures.
    pub wrench_world: Vector6<f64>,
    /// ‖w_VS‖ and ‖w_PB‖ (N), each fixture alone before the product (NaN where there is none).
    pub visual_n: f64,
    /// … and ‖w_PB‖ (N).
    pub trajectory_n: f64,
    /// ‖ŵ − w_VS‖ (N): what the trajectory fixture adds to the visual one (P = 2 only).
    pub trajectory_added_n: Option<f64>,
    /// The trajectory fixture failed to give an expert this tick (counted in the metrics).
    pub trajectory_error: bool,
}
