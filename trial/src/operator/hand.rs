//! The operator's hand: the on-line correction towards what is seen, the tremor, and the
//! hand's impedance on the input handle.

use nalgebra::{UnitQuaternion, Vector3, Vector6};

use vfbench_controller::manifold::Pose;

use super::*;

impl Operator {
    /// On-line visual correction: integrates the (delayed) lateral error between intention and
    /// tool beyond the just-noticeable one, and yields to the lateral force felt on the handle.
    pub(super) fn correct_online(&mut self, s: &Senses, cmd: &Pose, seen: &Pose, height: f64) {
        let err = cmd.position - seen.position;
        // Offsets below the just-noticeable one (taken equal to the perception error σ at this
        // height) are not corrected: near the target a fixture may pull the tool by less than
        // that without the person fighting it; a larger pull is resisted by the excess.
        let xy = Vector3::new(err.x, err.y, 0.0);
        let jnd = self.participant.look_sd_m(height, 0.0);
        let excess = if xy.norm() > jnd { xy * (1.0 - jnd / xy.norm()) } else { Vector3::zeros() };
        // Height is left to the planned motion: a person hovering above a board does not servo
        // millimetres of height (and a delayed height loop through the soft hand-device chain
        // was seen to limit-cycle at ≈ 0.7 Hz after back-offs).
        // Yielding: the intention follows the lateral force felt on the handle (expressed in
        // the remote world, the frame the person reasons in through the camera views).
        let felt = self.input_from_remote.rotation.inv().rotate(&Vector3::new(s.felt_wrench[0], s.felt_wrench[1], 0.0));
        let felt_xy = Vector3::new(felt.x, felt.y, 0.0);
        self.correction += (self.participant.visual_gain_per_s * excess + self.participant.yield_m_per_n_s * felt_xy) * s.dt_s;
        self.correction = self.correction.map(|c| c.clamp(-MAX_CORRECTION_M, MAX_CORRECTION_M));
    }

    /// Tremor: three independent sinusoids at the participant's frequency.
    pub(super) fn tremor_at(&self, t: f64) -> Vector3<f64> {
        let amp = self.participant.tremor_rms_m * std::f64::consts::SQRT_2;
        let w = 2.0 * std::f64::consts::PI * self.participant.tremor_hz;
        Vector3::new(
            amp * (w * t + self.tremor_phase[0]).sin(),
            amp * (w * t * 1.07 + self.tremor_phase[1]).sin(),
            amp * (w * t * 0.93 + self.tremor_phase[2]).sin(),
        )
    }

    /// The hand's impedance on the handle towards `goal` (input world frame).
    pub(super) fn hand_wrench(&self, s: &Senses, goal: &Pose) -> Vector6<f64> {
        let p = &self.participant;
        let dp = goal.position - s.input_ee.position;
        let force =
            dp * p.hand_stiffness_n_per_m - Vector3::new(s.input_twist[0], s.input_twist[1], s.input_twist[2]) * p.hand_damping_n_s_per_m;
        let dq: UnitQuaternion<f64> = goal.rotation.to_nalgebra() * s.input_ee.rotation.to_nalgebra().inverse();
        let torque = dq.scaled_axis() * p.hand_stiffness_rot
            - Vector3::new(s.input_twist[3], s.input_twist[4], s.input_twist[5]) * p.hand_damping_rot;
        Vector6::new(force.x, force.y, force.z, torque.x, torque.y, torque.z)
    }
}
