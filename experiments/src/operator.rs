//! The simulated operator: a scripted model of a person holding the haptic input device.
//!
//! It perceives what a person at the console would (DESIGN.md): the remote tool as seen in the
//! camera views after a visual delay, the target with an error that shrinks as the plug nears
//! the board, and the force on the input handle through its own arm's compliance. It never reads
//! the simulator's state for decisions other than through that perception model.
//!
//! Motor model: the hand is an impedance (stiffness K_h, damping D_h) around a desired handle
//! pose. The desired pose follows minimum-jerk plans (Flash & Hogan 1985),
//! x(τ) = x0 + (xf − x0)(10τ³ − 15τ⁴ + 6τ⁵), with durations from Fitts' law MT = a + b·log2(D/W + 1),
//! plus a slow visual correction loop on the delayed view of the tool and physiological tremor.
//! Phases: approach → align → insert; a jam (the plug stops while the hand keeps pushing) makes
//! it back off and try again.

use nalgebra::{UnitQuaternion, Vector3, Vector6};
use rand::Rng;
use rand_distr::{Distribution, Normal};
use serde::Serialize;

use vfbench_controller::manifold::{Pose, Quat};

/// One simulated participant's parameters, drawn from documented distributions.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Participant {
    /// Hand endpoint stiffness (N/m): 200–800 N/m in reaching (Mussa-Ivaldi, Hogan & Bizzi
    /// 1985), raised by 1.5× for a grip on a haptic handle.
    pub hand_stiffness_n_per_m: f64,
    /// Damping ≈ 5% of stiffness, in seconds (Selen et al. 2009).
    pub hand_damping_n_s_per_m: f64,
    /// Rotational grip stiffness (N·m/rad) and damping: assumption, the same 5% rule.
    pub hand_stiffness_rot: f64,
    pub hand_damping_rot: f64,
    /// Physiological tremor 8–12 Hz, 50–200 µm RMS (DESIGN.md).
    pub tremor_rms_m: f64,
    pub tremor_hz: f64,
    /// Visual feedback delay ≈ 200 ms.
    pub visual_delay_s: f64,
    /// Fitts' law MT = a + b·log2(D/W + 1). Teleoperation through a 1:1 coupling with camera
    /// views is slower than direct reaching; b is the calibrated parameter (README).
    pub fitts_a_s: f64,
    pub fitts_b_s_per_bit: f64,
    /// Perception of the target: σ = floor + slope·(height of the plug above the board).
    pub perception_floor_m: f64,
    pub perception_slope: f64,
    pub perception_yaw_floor_rad: f64,
    /// Gain of the visual correction loop (1/s): a slow integrator on the perceived error.
    pub visual_gain_per_s: f64,
    /// Insertion speed along the axis (m/s).
    pub insert_speed_m_per_s: f64,
    /// How long this person looks, on average, before starting the insertion (s): the
    /// calibration's mean × a log-normal factor (σ_log 0.5, mean 1) between people. Each trial
    /// multiplies it by another log-normal factor (σ_log 0.4, mean 1): task times of people are
    /// right-skewed, between and within persons.
    pub align_dwell_s: f64,
    /// Yielding to haptic guidance (m per N·s): the hand's intended position drifts along the
    /// lateral force the handle exerts on it, at this rate per newton. Assumption (no source
    /// gives it): 0.5–2 mm/s per N, so that a 1 N pull is followed at about the speed of the
    /// visual correction of a 1 mm error.
    pub yield_m_per_n_s: f64,
}

impl Participant {
    /// Draws a participant. `fitts_b_s_per_bit` and `align_dwell_s` are the calibration knobs.
    pub fn sample(rng: &mut impl Rng, calibration: &Calibration) -> Participant {
        let k = 1.5 * rng.random_range(200.0..800.0);
        let k_rot = rng.random_range(1.0..3.0);
        let n01 = |rng: &mut dyn rand::RngCore, mean: f64, sd: f64| Normal::new(mean, sd).map(|n| n.sample(rng)).unwrap_or(mean);
        Participant {
            hand_stiffness_n_per_m: k,
            hand_damping_n_s_per_m: 0.05 * k,
            hand_stiffness_rot: k_rot,
            hand_damping_rot: 0.05 * k_rot,
            tremor_rms_m: rng.random_range(50e-6..200e-6),
            tremor_hz: rng.random_range(8.0..12.0),
            visual_delay_s: n01(rng, 0.2, 0.03).clamp(0.12, 0.3),
            fitts_a_s: 0.3,
            fitts_b_s_per_bit: calibration.fitts_b_s_per_bit * rng.random_range(0.7..1.3),
            perception_floor_m: rng.random_range(0.4e-3..0.9e-3),
            perception_slope: rng.random_range(0.01..0.03),
            perception_yaw_floor_rad: rng.random_range(0.3..1.0f64).to_radians(),
            visual_gain_per_s: rng.random_range(1.0..2.0),
            insert_speed_m_per_s: rng.random_range(3e-3..8e-3),
            align_dwell_s: calibration.align_dwell_s * mean_one_lognormal(rng, 0.5),
            yield_m_per_n_s: rng.random_range(0.5e-3..2e-3),
        }
    }
}

/// exp(N(−σ²/2, σ²)): a log-normal factor of mean 1.
pub fn mean_one_lognormal(rng: &mut (impl Rng + ?Sized), sigma_log: f64) -> f64 {
    let z: f64 = rng.sample(rand_distr::StandardNormal);
    (sigma_log * z - 0.5 * sigma_log * sigma_log).exp()
}

/// The calibrated parameters (the Multi-Modal baseline's 22.9 s mean manipulation time of
/// ref. [3], Table I, is the one target; see README).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Calibration {
    pub fitts_b_s_per_bit: f64,
    pub align_dwell_s: f64,
}

impl Default for Calibration {
    fn default() -> Self {
        Calibration { fitts_b_s_per_bit: 1.2, align_dwell_s: 12.0 }
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub enum Phase {
    Approach,
    Align,
    Insert,
    BackOff,
    Holding,
}

#[derive(Debug, Clone, Copy)]
struct MinJerk {
    from: Pose,
    to: Pose,
    t0: f64,
    duration: f64,
}

impl MinJerk {
    fn at(&self, t: f64) -> Pose {
        let tau = ((t - self.t0) / self.duration.max(1e-6)).clamp(0.0, 1.0);
        let s = tau * tau * tau * (10.0 - 15.0 * tau + 6.0 * tau * tau);
        let p = self.from.position + (self.to.position - self.from.position) * s;
        let q = self.from.rotation.to_nalgebra().slerp(&self.to.rotation.to_nalgebra(), s);
        Pose::new(p, Quat::from_nalgebra(&q))
    }
    fn done(&self, t: f64) -> bool {
        t >= self.t0 + self.duration
    }
}

/// What the operator senses of the world at one instant (built by the episode).
pub struct Senses<'a> {
    pub time_secs: f64,
    /// The true pose the remote plug should reach for each candidate target (insertion poses);
    /// the operator only ever sees them through its perception error.
    pub target_truth: &'a Pose,
    /// Height of the board surface (m): a person sees how far the plug is from the board.
    pub board_z_m: f64,
    /// The remote tool pose now (the operator sees it delayed through `history`).
    pub remote_ee: &'a Pose,
    /// The input handle pose and twist (felt by the hand).
    pub input_ee: &'a Pose,
    pub input_twist: &'a Vector6<f64>,
    /// The wrench the input device exerts on the hand (input world frame): what the hand feels.
    pub felt_wrench: &'a Vector6<f64>,
}

/// The operator's state.
pub struct Operator {
    pub participant: Participant,
    pub phase: Phase,
    pub jams: u32,
    plan: Option<MinJerk>,
    perceived_target: Pose,
    correction: Vector3<f64>,
    history: std::collections::VecDeque<(f64, Pose)>,
    phase_start: f64,
    stall_since: Option<f64>,
    tremor_phase: [f64; 3],
    rng: rand_chacha::ChaCha8Rng,
    /// remote_world_from_input_world, to express the hand's goal on the input device.
    input_from_remote: Pose,
    /// Distance above the target where alignment happens (m).
    pre_insert_m: f64,
    /// The target changed: re-plan from wherever the tool is.
    retarget: bool,
    /// This trial's alignment dwell (s).
    dwell_s: f64,
}

fn above(p: &Pose, h: f64) -> Pose {
    Pose::new(p.position + Vector3::new(0.0, 0.0, h), p.rotation)
}

impl Operator {
    pub fn new(participant: Participant, input_from_remote: Pose, seed: u64) -> Operator {
        use rand::SeedableRng;
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
        let tremor_phase = [rng.random_range(0.0..6.3), rng.random_range(0.0..6.3), rng.random_range(0.0..6.3)];
        let dwell_s = participant.align_dwell_s * mean_one_lognormal(&mut rng, 0.4);
        Operator {
            participant,
            phase: Phase::Approach,
            jams: 0,
            plan: None,
            perceived_target: Pose::IDENTITY,
            correction: Vector3::zeros(),
            history: std::collections::VecDeque::with_capacity(512),
            phase_start: 0.0,
            stall_since: None,
            tremor_phase,
            rng,
            input_from_remote,
            pre_insert_m: 0.015,
            retarget: true,
            dwell_s,
        }
    }

    /// The accumulated visual correction and yielding of the intention (m, remote world).
    pub fn correction(&self) -> Vector3<f64> {
        self.correction
    }

    /// The target as this person currently perceives it.
    pub fn perceived_target(&self) -> &Pose {
        &self.perceived_target
    }

    /// Tells the operator to go for another connector (the paper's flexibility: users switched
    /// targets near the board).
    pub fn switch_target(&mut self) {
        self.retarget = true;
    }

    fn look(&mut self, truth: &Pose, height_m: f64) -> Pose {
        let p = &self.participant;
        let sigma = p.perception_floor_m + p.perception_slope * height_m.max(0.0);
        // A non-finite σ (it cannot be with the sampled parameters) means a perfect look.
        let e = match Normal::new(0.0, sigma) {
            Ok(n) => Vector3::new(n.sample(&mut self.rng), n.sample(&mut self.rng), 0.0),
            Err(_) => Vector3::zeros(),
        };
        let yaw_sigma = p.perception_yaw_floor_rad + 0.05 * height_m.max(0.0);
        let yaw = Normal::new(0.0, yaw_sigma).map(|n| n.sample(&mut self.rng)).unwrap_or(0.0);
        let dq = Quat::from_axis_angle(&Vector3::z(), yaw);
        Pose::new(truth.position + e, dq * truth.rotation)
    }

    fn delayed_remote(&self, now: f64) -> Option<Pose> {
        self.seen_at(now - self.participant.visual_delay_s)
    }

    fn seen_at(&self, want: f64) -> Option<Pose> {
        self.history.iter().rev().find(|(t, _)| *t <= want).map(|(_, p)| *p).or_else(|| self.history.front().map(|(_, p)| *p))
    }

    fn plan_to(&mut self, from: Pose, to: Pose, t: f64, width_m: f64) {
        let d = (to.position - from.position).norm();
        let p = &self.participant;
        let duration = (p.fitts_a_s + p.fitts_b_s_per_bit * (d / width_m + 1.0).log2()).max(0.2);
        self.plan = Some(MinJerk { from, to, t0: t, duration });
    }

    /// The hand's wrench on the input handle (input world frame).
    pub fn act(&mut self, s: &Senses) -> Vector6<f64> {
        let t = s.time_secs;
        self.history.push_back((t, *s.remote_ee));
        while self.history.len() > 2 && self.history[1].0 < t - self.participant.visual_delay_s - 0.4 {
            self.history.pop_front();
        }
        let seen = self.delayed_remote(t).unwrap_or(*s.remote_ee);
        let height = seen.position.z - s.board_z_m;
        if self.retarget {
            self.retarget = false;
            self.perceived_target = self.look(s.target_truth, height);
            let goal = above(&self.perceived_target, self.pre_insert_m);
            let from = self.plan.map(|p| p.at(t)).unwrap_or(seen);
            self.plan_to(from, goal, t, 0.005);
            self.phase = Phase::Approach;
            self.phase_start = t;
        }
        let cmd = self.plan.map(|p| p.at(t)).unwrap_or(seen);
        match self.phase {
            // At the end of the approach, and after backing off from a jam: look again (from
            // close: a finer estimate) and move onto the refined pre-insertion pose.
            Phase::Approach | Phase::BackOff => {
                if self.plan.map(|p| p.done(t)).unwrap_or(true) {
                    self.perceived_target = self.look(s.target_truth, height);
                    self.plan_to(cmd, above(&self.perceived_target, self.pre_insert_m), t, 0.002);
                    self.phase = Phase::Align;
                    self.phase_start = t;
                }
            }
            Phase::Align => {
                let settled = self.plan.map(|p| p.done(t)).unwrap_or(true) && t - self.phase_start > self.dwell_s;
                if settled {
                    let start = cmd;
                    let end = Pose::new(self.perceived_target.position - Vector3::new(0.0, 0.0, 0.001), self.perceived_target.rotation);
                    let duration = (start.position - end.position).norm() / self.participant.insert_speed_m_per_s;
                    self.plan = Some(MinJerk { from: start, to: end, t0: t, duration });
                    self.phase = Phase::Insert;
                    self.phase_start = t;
                    self.stall_since = None;
                }
            }
            Phase::Insert => {
                // Jam, as a person sees and feels it: the plug sits at the socket (within 2 mm
                // above its rim or in it), the hand is ahead of it by more than 1.5 mm, and the
                // plug has not gone down by 0.3 mm in the last 0.3 s — for 0.3 s.
                let lag = seen.position.z - cmd.position.z;
                let above_target = seen.position.z - self.perceived_target.position.z;
                let before = self.seen_at(t - self.participant.visual_delay_s - 0.3).unwrap_or(seen);
                let descent = before.position.z - seen.position.z;
                let reached = above_target <= 0.0004;
                let at_socket = above_target < vfbench_sim::models::cubesat::CAVITY_DEPTH_M + 0.002;
                if reached {
                    self.phase = Phase::Holding;
                } else if lag > 0.0015 && descent < 0.0003 && at_socket {
                    let since = *self.stall_since.get_or_insert(t);
                    if t - since > 0.3 {
                        self.jams += 1;
                        let back = above(&self.perceived_target, self.pre_insert_m);
                        self.plan_to(seen, back, t, 0.002);
                        self.phase = Phase::BackOff;
                        self.phase_start = t;
                    }
                } else {
                    self.stall_since = None;
                }
            }
            Phase::Holding => {}
        }
        // Visual correction: integrate the delayed error between intention and tool.
        let dt = 1e-3;
        let err = cmd.position - seen.position;
        // Offsets below the just-noticeable one (taken equal to the perception error σ at this
        // height) are not corrected: near the target a fixture may pull the tool by less than
        // that without the person fighting it; a larger pull is resisted by the excess.
        let xy = Vector3::new(err.x, err.y, 0.0);
        let jnd = self.participant.perception_floor_m + self.participant.perception_slope * height.max(0.0);
        let excess = if xy.norm() > jnd { xy * (1.0 - jnd / xy.norm()) } else { Vector3::zeros() };
        // Height is left to the planned motion: a person hovering above a board does not servo
        // millimetres of height (and a delayed height loop through the soft hand-device chain
        // was seen to limit-cycle at ≈ 0.7 Hz after back-offs).
        // Yielding: the intention follows the lateral force felt on the handle (expressed in
        // the remote world, the frame the person reasons in through the camera views).
        let felt = self.input_from_remote.rotation.inv().rotate(&Vector3::new(s.felt_wrench[0], s.felt_wrench[1], 0.0));
        let felt_xy = Vector3::new(felt.x, felt.y, 0.0);
        self.correction += (self.participant.visual_gain_per_s * excess + self.participant.yield_m_per_n_s * felt_xy) * dt;
        self.correction = self.correction.map(|c| c.clamp(-0.02, 0.02));
        // Tremor: three independent sinusoids at the participant's frequency.
        let amp = self.participant.tremor_rms_m * std::f64::consts::SQRT_2;
        let w = 2.0 * std::f64::consts::PI * self.participant.tremor_hz;
        let tremor = Vector3::new(
            amp * (w * t + self.tremor_phase[0]).sin(),
            amp * (w * t * 1.07 + self.tremor_phase[1]).sin(),
            amp * (w * t * 0.93 + self.tremor_phase[2]).sin(),
        );
        let mut goal_remote = Pose::new(cmd.position + self.correction + tremor, cmd.rotation);
        if self.phase == Phase::Holding {
            // Keep a light push into the socket.
            goal_remote.position.z = self.perceived_target.position.z - 0.002;
        }
        let goal = self.input_from_remote.compose(&goal_remote);
        // Hand impedance on the handle.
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
