//! The operator's hand: the on-line correction towards what is seen, the tremor, and the
//! hand's impedance on the input handle.
//!
//! **Adapting to a delay (an option, off by default).** The on-line correction is an integrator
//! of the seen error with gain k, closed through the person's own delay τ₀ (their visual delay
//! and the console's lag): near its crossover the loop is k e^(−sτ₀)/s, McRuer and Jex's
//! crossover model (1967), with crossover frequency k and phase margin π/2 − kτ₀. A link adds
//! its round trip T to the delay. Kept at k, the margin falls to π/2 − k(τ₀ + T), below zero
//! beyond T = π/(2k) − τ₀: with the default population's τ₀ of about 0.23 s (a 0.2 s visual
//! delay and the camera's latency), from 0.55 s at k = 2 /s and from 1.3 s at k = 1 /s.
//! The crossover model's adjustment rule is that people lower their crossover frequency as the
//! effective delay grows, keeping a margin. [`crossover_gain_scale`] keeps the undelayed
//! margin: k' = k τ₀/(τ₀ + T). That the margin is held exactly, and for round trips of seconds,
//! is this model's assumption; the crossover model's measurements are of delays of a fraction
//! of a second.

use nalgebra::{UnitQuaternion, Vector3, Vector6};

use vfbench_controller::manifold::Pose;

use super::*;

/// τ₀/(τ₀ + T): the gain that keeps the correction loop's phase margin π/2 − kτ at its
/// undelayed value when a round trip T is added to the person's own delay τ₀ (the module's
/// note). 1 without a round trip or without an own delay to compare it with.
pub fn crossover_gain_scale(own_delay_s: f64, round_trip_s: f64) -> f64 {
    if own_delay_s > 0.0 && round_trip_s > 0.0 && (own_delay_s + round_trip_s).is_finite() {
        own_delay_s / (own_delay_s + round_trip_s)
    } else {
        1.0
    }
}

impl Operator {
    /// The person adapts the on-line correction to a loop delayed by `round_trip_s` beyond
    /// their own (the module's note): its gain scaled by [`crossover_gain_scale`], τ₀ the
    /// participant's visual delay plus `console_lag_s`, the console's own lag without the link.
    pub fn with_delay_adaptation(mut self, console_lag_s: f64, round_trip_s: f64) -> Operator {
        self.visual_gain_scale = crossover_gain_scale(self.participant.visual_delay_s + console_lag_s, round_trip_s);
        self
    }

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
        let gain_per_s = self.participant.visual_gain_per_s * self.visual_gain_scale;
        self.correction += (gain_per_s * excess + self.participant.yield_m_per_n_s * felt_xy) * s.dt_s;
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

#[cfg(test)]
mod tests {
    use super::crossover_gain_scale;

    #[test]
    fn the_adapted_gain_keeps_the_undelayed_phase_margin() {
        // By hand: own delay 0.25 s, round trip 1 s: 0.25/1.25 = 0.2.
        assert!((crossover_gain_scale(0.25, 1.0) - 0.2).abs() < 1e-15);
        // The margin π/2 − kτ at k₀ = 1.5 /s, τ₀ = 0.25 s, and with the link at the adapted k.
        let (k0, tau0, trip) = (1.5, 0.25, 2.0);
        let margin = |k: f64, tau: f64| std::f64::consts::FRAC_PI_2 - k * tau;
        let k = k0 * crossover_gain_scale(tau0, trip);
        assert!((margin(k, tau0 + trip) - margin(k0, tau0)).abs() < 1e-12);
        // Unadapted, the loop has no margin left: π/2 − 1.5 × 2.25 < 0.
        assert!(margin(k0, tau0 + trip) < 0.0);
        // No link, or nothing to compare with: unchanged.
        assert_eq!(crossover_gain_scale(0.25, 0.0), 1.0);
        assert_eq!(crossover_gain_scale(0.0, 1.0), 1.0);
    }
}
