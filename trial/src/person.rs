//! A person at a keyboard, a mouse or a gamepad instead of the simulated operator (`vfbench
//! play`, play/): the person moves where their hand wants the handle to be, and the hand holds
//! the input device there with the participant's impedance.
//!
//! A browser cannot push back, so the person's device is a rate controller: each of six axes
//! a ∈ [−1, 1] (x, y, z in the remote world frame, then rotations about its x, y and z) moves
//! the hand's set-point at
//!
//! ```text
//! v = v_max · sign(a) · max(0, |a| − d) / (1 − d)        (d: the dead zone)
//! ```
//!
//! and the hand acts on the handle as the simulated operator's does (`operator/hand.rs`), a
//! spring and damper towards the set-point with the participant's endpoint stiffness and damping.
//! The fixture's pull and the coupling's force therefore still move the handle away from where
//! the person steers it, as they would move a hand that holds a haptic handle; the page shows
//! that force (`vfbench play` draws the felt force as a gauge and an arrow). The set-point is
//! kept within [`MAX_LEAD_M`] of the handle, as a hand stays on it.
//!
//! A person's trial has no simulated operator: its phases and jams stay at their start, so the
//! jam count is 0 and a switch of target on the operator's arrival (`SwitchTrigger::Arrival`)
//! never comes; a timed switch does, and the page shows the new target.
//!
//! Assumptions (no measurement of people behind them; stated so that a study can vary them):
//! the top rate [`MAX_RATE_M_PER_S`] is a slow, careful hand motion of a few centimetres a second,
//! a tenth of it with the fine modifier; the rotation rate [`MAX_RATE_RAD_PER_S`]; the dead zone
//! [`DEAD_ZONE`] covers a gamepad stick's rest offset (a key gives 0 or ±1).

use nalgebra::{UnitQuaternion, Vector3, Vector6};
use vfbench_controller::manifold::{Pose, Quat};

use crate::operator::Participant;
use crate::ranges::{ConfigError, Range};

/// The set-point's top speed (m/s) at full deflection.
pub const MAX_RATE_M_PER_S: f64 = 0.04;
/// The set-point's top rotation rate (rad/s) at full deflection.
pub const MAX_RATE_RAD_PER_S: f64 = 0.3;
/// The rates' share with the fine modifier held.
pub const FINE_SHARE: f64 = 0.1;
/// The dead zone of every axis (a share of full deflection).
pub const DEAD_ZONE: f64 = 0.1;
/// How far the set-point may lead the handle (m): a hand stays on the handle it holds.
pub const MAX_LEAD_M: f64 = 0.03;

/// An axis's valid range, for its errors.
pub const AXIS: Range =
    Range { path: "axes", low: -1.0, low_open: false, high: 1.0, unit: "(a share of full deflection)", absolute: false };

/// What the person's device gives: six axes and the fine modifier.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct DeviceInput {
    /// x, y, z (the remote world frame), then rotations about x, y, z; each in [−1, 1].
    pub axes: [f64; 6],
    /// The fine modifier (a tenth of the rates).
    pub fine: bool,
}

impl DeviceInput {
    /// The input, refused (with the axis's bound) when an axis is outside [−1, 1] or not finite.
    pub fn new(axes: [f64; 6], fine: bool) -> Result<DeviceInput, ConfigError> {
        AXIS.check_each(&axes)?;
        Ok(DeviceInput { axes, fine })
    }

    /// The set-point's twist (m/s, rad/s) that this input asks for.
    pub fn rate(&self) -> Vector6<f64> {
        let share = if self.fine { FINE_SHARE } else { 1.0 };
        Vector6::from_fn(|k, _| {
            let top = if k < 3 { MAX_RATE_M_PER_S } else { MAX_RATE_RAD_PER_S };
            share * top * shaped(self.axes[k])
        })
    }
}

/// An axis after the dead zone: 0 inside it, then linear to ±1 at full deflection.
pub fn shaped(a: f64) -> f64 {
    let beyond = (a.abs() - DEAD_ZONE).max(0.0) / (1.0 - DEAD_ZONE);
    a.signum() * beyond.min(1.0)
}

/// The person's hand: its set-point in the input device's world frame and the device input that
/// moves it.
#[derive(Debug, Clone, PartialEq)]
pub struct PersonHand {
    participant: Participant,
    /// None until the first tick takes the handle where it is.
    set_point: Option<Pose>,
    input: DeviceInput,
}

impl PersonHand {
    /// A hand with `participant`'s impedance, at rest until an input arrives.
    pub fn new(participant: Participant) -> PersonHand {
        PersonHand { participant, set_point: None, input: DeviceInput::default() }
    }

    /// The input from now on.
    pub fn set_input(&mut self, input: DeviceInput) {
        self.input = input;
    }

    /// The set-point now (None before the first tick), in the input device's world frame.
    pub fn set_point(&self) -> Option<&Pose> {
        self.set_point.as_ref()
    }

    /// One tick of `dt_s`: the set-point moved by the input's rate (kept within [`MAX_LEAD_M`]
    /// of the handle at `input_ee`), and the hand's wrench on the handle towards it.
    pub fn act(&mut self, dt_s: f64, input_ee: &Pose, input_twist: &Vector6<f64>) -> Vector6<f64> {
        let rate = self.input.rate();
        let mut goal = *self.set_point.get_or_insert(*input_ee);
        goal.position += Vector3::new(rate[0], rate[1], rate[2]) * dt_s;
        let lead = goal.position - input_ee.position;
        if lead.norm() > MAX_LEAD_M {
            goal.position = input_ee.position + lead * (MAX_LEAD_M / lead.norm());
        }
        let turn = UnitQuaternion::from_scaled_axis(Vector3::new(rate[3], rate[4], rate[5]) * dt_s);
        goal.rotation = Quat::from_nalgebra(&(turn * goal.rotation.to_nalgebra()));
        self.set_point = Some(goal);
        spring_towards(&self.participant, &goal, input_ee, input_twist)
    }
}

/// The hand's wrench towards `goal`: the participant's stiffness and damping, as the simulated
/// operator's hand (`operator/hand.rs`).
fn spring_towards(p: &Participant, goal: &Pose, input_ee: &Pose, input_twist: &Vector6<f64>) -> Vector6<f64> {
    let force = (goal.position - input_ee.position) * p.hand_stiffness_n_per_m
        - Vector3::new(input_twist[0], input_twist[1], input_twist[2]) * p.hand_damping_n_s_per_m;
    let dq = goal.rotation.to_nalgebra() * input_ee.rotation.to_nalgebra().inverse();
    let torque =
        dq.scaled_axis() * p.hand_stiffness_rot - Vector3::new(input_twist[3], input_twist[4], input_twist[5]) * p.hand_damping_rot;
    Vector6::new(force.x, force.y, force.z, torque.x, torque.y, torque.z)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn participant() -> Participant {
        use crate::operator::{Calibration, MotorModel, Population};
        let fitts = MotorModel::FittedFitts.law(Calibration::default().fitts_b_s_per_bit, 0.033);
        let drawn = Participant::sample(&mut crate::seeds::rng(1, crate::seeds::Stream::Participant), &fitts, &Population::default());
        Participant { hand_stiffness_n_per_m: 600.0, hand_damping_n_s_per_m: 30.0, hand_stiffness_rot: 2.0, hand_damping_rot: 0.1, ..drawn }
    }

    #[test]
    fn the_dead_zone_and_full_deflection_shape_the_rate() {
        assert_eq!(shaped(0.05), 0.0);
        assert_eq!(shaped(-0.1), 0.0);
        assert!((shaped(0.55) - 0.5).abs() < 1e-12);
        assert_eq!(shaped(1.0), 1.0);
        assert_eq!(shaped(-1.0), -1.0);
        let full = DeviceInput::new([1.0, 0.0, -1.0, 0.0, 0.0, 1.0], false).unwrap().rate();
        assert_eq!(full, Vector6::new(MAX_RATE_M_PER_S, 0.0, -MAX_RATE_M_PER_S, 0.0, 0.0, MAX_RATE_RAD_PER_S));
        let fine = DeviceInput::new([1.0, 0.0, 0.0, 0.0, 0.0, 0.0], true).unwrap().rate();
        assert!((fine[0] - FINE_SHARE * MAX_RATE_M_PER_S).abs() < 1e-15);
    }

    #[test]
    fn out_of_range_or_nan_axes_are_refused_with_the_bound() {
        for bad in [1.5, -1.01, f64::NAN, f64::INFINITY] {
            let e = DeviceInput::new([0.0, bad, 0.0, 0.0, 0.0, 0.0], false).unwrap_err().to_string();
            assert!(e.contains("axes") && e.contains("[-1, 1]"), "{e}");
        }
    }

    #[test]
    fn a_held_key_moves_the_set_point_at_the_rate_and_the_hand_pulls_towards_it() {
        let mut hand = PersonHand::new(participant());
        let at = Pose::new(Vector3::new(0.1, 0.2, 0.3), Quat::IDENTITY);
        // At rest the hand holds the handle where it is: no force.
        assert_eq!(hand.act(1e-3, &at, &Vector6::zeros()), Vector6::zeros());
        hand.set_input(DeviceInput::new([1.0, 0.0, 0.0, 0.0, 0.0, 0.0], false).unwrap());
        for _ in 0..500 {
            hand.act(1e-3, &at, &Vector6::zeros());
        }
        // 0.5 s at the top rate: 20 mm ahead, within the lead limit; the spring's force is k·20 mm.
        let sp = hand.set_point().unwrap().position;
        assert!((sp.x - (0.1 + 0.5 * MAX_RATE_M_PER_S)).abs() < 1e-9, "{sp}");
        let w = hand.act(0.0, &at, &Vector6::zeros());
        assert!((w[0] - 600.0 * 0.5 * MAX_RATE_M_PER_S).abs() < 1e-6, "{w}");
        // Held on, the set-point stops MAX_LEAD_M ahead of a handle that does not follow.
        for _ in 0..2000 {
            hand.act(1e-3, &at, &Vector6::zeros());
        }
        assert!((hand.set_point().unwrap().position.x - (0.1 + MAX_LEAD_M)).abs() < 1e-9);
    }

    #[test]
    fn a_turn_rotates_the_set_point_about_the_world_axis() {
        let mut hand = PersonHand::new(participant());
        let at = Pose::new(Vector3::zeros(), Quat::IDENTITY);
        hand.set_input(DeviceInput::new([0.0, 0.0, 0.0, 0.0, 0.0, 1.0], false).unwrap());
        for _ in 0..1000 {
            hand.act(1e-3, &at, &Vector6::zeros());
        }
        let angle = hand.set_point().unwrap().rotation.to_nalgebra().angle();
        assert!((angle - MAX_RATE_RAD_PER_S).abs() < 1e-9, "{angle}");
        let w = hand.act(0.0, &at, &Vector6::zeros());
        assert!((w[5] - 2.0 * MAX_RATE_RAD_PER_S).abs() < 1e-9 && w[3].abs() < 1e-12, "{w}");
    }
}
