//! The baseline of ref. [3] (`multi-modal`): one vision target programmed before the trial (the
//! detection nearest it, from a single fixed threshold), a constant-stiffness visual fixture
//! towards it and a trajectory fixture, switched by the distance d to the vision target
//! (controller/src/baseline.rs):
//!
//! w = β(d) w_VS + (1 − β(d)) w_PB,   β(d) = smoothstep((d_far − d) / (d_far − d_near))

use vfbench_controller::baseline::{baseline_wrench, BaselineParams};
use vfbench_controller::fixture::{bound_wrench, FixtureOutput};
use vfbench_controller::trajectory::TrajectoryFixture;
use vfbench_controller::ControllerError;

use super::{FixtureDesign, FixtureForces, FixtureInput, MAX_FIXTURE_FORCE_N, MAX_FIXTURE_TORQUE_NM};

/// ref. [3]'s hand-designed arbitration between its vision target and its trajectory fixture.
pub struct HandDesigned<'f> {
    /// Its arbitration's distances and stiffnesses.
    pub params: BaselineParams,
    /// The trajectory fixture towards its programmed target.
    pub trajectory: Option<&'f TrajectoryFixture>,
}

impl FixtureDesign for HandDesigned<'_> {
    fn tick(&mut self, input: &FixtureInput, _: Option<&mut Option<FixtureOutput>>) -> Result<FixtureForces, ControllerError> {
        let mut forces = super::no_forces();
        let traj_target = match self.trajectory.map(|tf| tf.expert(input.x_ee)) {
            Some(Ok(g)) => Some(g.mean),
            Some(Err(_)) => {
                forces.trajectory_error = true;
                None
            }
            None => None,
        };
        let mut w = baseline_wrench(input.x_ee, input.vision_target, traj_target.as_ref(), &self.params)?;
        bound_wrench(&mut w, MAX_FIXTURE_FORCE_N, MAX_FIXTURE_TORQUE_NM);
        forces.wrench_world = w;
        Ok(forces)
    }

    fn trajectory(&self) -> Option<&TrajectoryFixture> {
        self.trajectory
    }
}
