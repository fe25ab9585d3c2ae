//! Damped least-squares inverse kinematics on the simulator's Jacobian, for placing an arm at a
//! pose (benchmarks, test set-ups). Not used inside the 1 kHz loop.

use nalgebra::{Isometry3, Matrix6, Vector6};
use vfbench_sim::{ArmId, ArmVector, Sim, SimError};

/// Why inverse kinematics found no pose.
#[derive(Debug, thiserror::Error)]
pub enum IkError {
    /// The iteration stopped at its cap.
    #[error("inverse kinematics did not converge: residual {residual:.3e} after {iterations} iterations")]
    NoConvergence {
        /// The pose error left (tangent norm).
        residual: f64,
        /// Iterations run.
        iterations: usize,
    },
    /// The simulation's own error.
    #[error(transparent)]
    Sim(#[from] SimError),
}

/// Moves `arm` (joint positions, zero velocity) so that its `ee` site reaches `target`, starting
/// from its current configuration. Residual: position (m) and rotation vector (rad) stacked.
pub fn solve(sim: &mut Sim, arm: &ArmId, target: &Isometry3<f64>) -> Result<ArmVector, IkError> {
    let max_iterations = 200;
    let mut q = sim.arm_state(arm)?.q;
    let mut residual = f64::INFINITY;
    for _ in 0..max_iterations {
        sim.set_arm_state(arm, &q, &ArmVector::zeros())?;
        sim.refresh()?;
        let s = sim.arm_state(arm)?;
        let ep = target.translation.vector - s.world_from_ee.translation.vector;
        let er = (target.rotation * s.world_from_ee.rotation.inverse()).scaled_axis();
        let e = Vector6::new(ep.x, ep.y, ep.z, er.x, er.y, er.z);
        residual = e.norm();
        if residual < 1e-10 {
            return Ok(q);
        }
        let j = s.jacobian_ee;
        let jjt = j * j.transpose() + Matrix6::identity() * 1e-6;
        let Some(inv) = jjt.try_inverse() else { break };
        let step = j.transpose() * inv * e;
        // Limit the step so that far targets are approached gradually.
        let scale = (0.2 / step.amax()).min(1.0);
        q += step * scale;
    }
    Err(IkError::NoConvergence { residual, iterations: max_iterations })
}
