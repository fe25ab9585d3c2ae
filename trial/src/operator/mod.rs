//! The simulated operator: a model of a person holding the haptic input device, whose timing
//! comes from what they perceive and how they move, not from a scripted wait.
//!
//! It perceives in one of two ways ([`PerceptionMode`]):
//! - *error model* (operator v2, retired; the results of record format 2): the remote tool as seen in the camera
//!   views after a visual delay, the target through estimates whose error grows with the distance
//!   to the board and with the offset judged, and the force on the input handle. It reads the
//!   socket's true pose only inside its looks ([`Work::looks`] counts them);
//! - *console views* (operator v3, the default): a look is the readings of the console's views
//!   ([`vision`], `console.rs`), from which the person locates the plug's tip and the socket
//!   ([`locate`]); between looks the plug is known only through the hand and the coupling. The
//!   socket's yaw still comes through the error model (around the layout's yaw).
//!
//! Never the controller's state.
//!
//! **Motor model.** The hand is an impedance (stiffness K_h, damping D_h) around an intended
//! handle pose. The intention follows minimum-jerk segments (Flash & Hogan 1985),
//! x(τ) = x0 + (xf − x0)(10τ³ − 15τ⁴ + 6τ⁵), each lasting MT = a + b·log2(D/W + 1) (Fitts),
//! plus an on-line visual correction of the delayed error between intention and tool (offsets
//! below the just-noticeable one are left alone), yielding to the felt lateral force (the
//! fixture's pull reaches the hand through the coupling) and physiological tremor.
//!
//! **Phases.**
//! - *Approach*: one look from the start gives the target's position (σ grows with the height);
//!   a movement to 15 mm above it.
//! - *Align*: intermittent looks and corrective sub-movements (the optimized sub-movement model
//!   of Meyer et al. 1988). A look lasts a fixation and measures the plug's offset from the
//!   socket with noise σ = floor + slope·h + Weber·‖offset‖; the person accumulates looks in a
//!   Kalman belief ([`belief`]) that also knows their own movements (efference copy) and lets
//!   the offset drift between looks. After each look: if P(‖offset‖ < capture range) reaches the
//!   person's criterion, insert; else, if the believed offset exceeds the hand's tremor, make a
//!   sub-movement of −offset whose endpoint error is proportional to its amplitude (Harris &
//!   Wolpert 1998), then look again. A fixture that holds the plug on the socket leaves nothing to
//!   correct and every look finds it there; one that pulls it elsewhere makes work.
//! - *Insert*: down the axis at the person's speed; a *jam* (the plug sits at the socket, the
//!   hand is ahead of it and it does not go down) makes the person *back off* to 15 mm and align
//!   afresh.
//!
//! Through the console's views the phases gain what a person at a console does (README.md):
//! a search for the target among the connectors before the far look ([`search`]), an approach
//! aimed short and completed by a second movement ([`APPROACH_UNDERSHOOT_FRACTION`]), and
//! corrections on the way down, moving and waiting ([`DESCENT_CORRECTION_MAX_M`]).

mod approach;
pub mod belief;
mod hand;
pub mod locate;
mod looks;
mod min_jerk;
pub mod motor;
mod participant;
mod phase;
pub mod population;
pub mod search;
pub mod vision;

use nalgebra::{Vector2, Vector3, Vector6};
use rand::Rng;
use serde::Serialize;

use vfbench_controller::manifold::Pose;

use crate::geometry::to_isometry;
use belief::AlignmentBelief;
pub use hand::crossover_gain_scale;
use min_jerk::MinJerk;
pub use motor::{FittsLaw, MotorModel};
pub use participant::{Calibration, Participant, DEFAULT_FITTS_B_S_PER_BIT};
pub use phase::Phase;
pub use population::Population;
use vision::{Reading, ViewGeometry};

/// The capture range the person aims for (m): the paper's position tolerance, 0.7 mm (VI-C),
/// which the participants were told.
pub const AIM_TOLERANCE_M: f64 = 0.7e-3;
/// Height above the target where alignment happens (m). Assumption: high enough to clear the
/// socket's rim with the plug's 2 mm chamfered tip, low enough to judge the alignment.
pub const PRE_INSERT_M: f64 = 0.015;
/// The drift a person allows for between looks (m/√s): tremor, the coupling's give and a
/// fixture's pull move the plug without their command. Assumption: 0.1 mm/√s (0.1 mm in a
/// second), of the size of the tremor.
pub const DRIFT_M_PER_SQRT_S: f64 = 0.1e-3;
/// The on-line correction's bound per axis (m). Assumption: a person servoing through a camera
/// view corrects what is in the view; 2 cm is two thirds of the sockets' 30 mm spacing, so a
/// correction never carries the plug to a neighbouring socket by itself.
pub const MAX_CORRECTION_M: f64 = 0.02;
/// How much older than the visual delay the kept history of seen poses reaches (s): enough for
/// a delay drawn anywhere in the populations' ranges plus a look's fixation to find its image.
pub const HISTORY_MARGIN_S: f64 = 0.4;
/// Through the console's views, the approach's primary movement aims short of its goal by this
/// fraction of the distance, and a second movement takes the plug the rest of the way. Aimed
/// movements undershoot when overshooting costs more than a second movement (Elliott, Helsen &
/// Chua 2001, the two-component model a century after Woodworth): here an overshoot drives the
/// plug into the board. The fraction is an assumption: 15 % keeps the primary's overshoot of
/// the heavy input device (≈ 10 mm from 20 cm) above the housings.
pub const APPROACH_UNDERSHOOT_FRACTION: f64 = 0.15;
/// The largest offset a person corrects while going down (m): beyond it they stop and align
/// afresh. Assumption: the socket's chamfer and capture (2 × the 0.7 mm tolerance) is what a
/// correction on the way down can still make good.
pub const DESCENT_CORRECTION_MAX_M: f64 = 2.0 * AIM_TOLERANCE_M;
/// A person gives up refining after this many looks in one alignment and inserts anyway.
/// Assumption: patience of about ten seconds of looking.
pub const MAX_LOOKS_PER_ALIGNMENT: u32 = 30;
/// After a jam the person knows they missed: the belief restarts centred with this σ (m).
/// Assumption: twice the capture range.
pub const AFTER_JAM_SD_M: f64 = 2.0 * AIM_TOLERANCE_M;
/// Before the first look, the person knows where their connector is only from the task and
/// the board's layout: within about a centimetre (assumption). The prior of the far look.
pub const LAYOUT_PRIOR_SD_M: f64 = 0.01;
/// Where the plug is, felt through the hand and the coupling, before a look: within a few
/// millimetres (the coupling's give under a fixture's pull; assumption). The plug's prior in a look.
pub const HAND_PRIOR_SD_M: f64 = 0.003;
/// The socket's prior in a close look, about where the person believes it to be: wide enough
/// that one look's readings, not the prior, set the estimate (assumption).
pub const SOCKET_LOOK_PRIOR_SD_M: f64 = 0.005;

/// How the operator perceives the plug and the socket.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, serde::Deserialize, clap::ValueEnum)]
#[serde(rename_all = "kebab-case")]
pub enum PerceptionMode {
    /// Operator v2 (retired; the results under results/ that name format 2 and no perception):
    /// a look reads the socket's true pose and the plug's (delayed) true pose through an error
    /// model (`Participant::look_sd_m`).
    ErrorModel,
    /// Operator v3, the default: a look is the readings of the console's views (`vision.rs`,
    /// `console.rs`); between looks the person knows the plug only through the hand and the
    /// coupling. The socket's yaw still comes through the error model.
    #[default]
    ConsoleViews,
}

/// One look at the console: the readings of the plug's tip and of the socket's opening in
/// the images as they were `delay_s` ago.
pub struct Look<'a> {
    /// The plug's readings.
    pub plug: &'a [Reading],
    /// The socket's readings.
    pub socket: &'a [Reading],
}

/// What the person's eyes get from the console (the perception stage, `console::ConsoleStage`).
pub trait Eyes {
    /// One look, `delay_s` after what it shows.
    fn look(&mut self, delay_s: f64) -> Look<'_>;
}

/// What the operator is doing within an alignment.
#[derive(Debug, Clone, Copy, PartialEq)]
enum AlignStep {
    /// Looking until this time; the look's estimate arrives then.
    Fixating { until_s: f64 },
    /// A corrective sub-movement is under way (the plan's end).
    Moving,
}

/// What the operator senses of the world at one instant (built by the episode).
pub struct Senses<'a> {
    /// Simulated time (s).
    pub time_s: f64,
    /// The loop's period (s): the model's timestep; the on-line correction integrates over it.
    pub dt_s: f64,
    /// The true insertion pose of the person's target: read only inside a look, through its
    /// error model ([`PerceptionMode::ErrorModel`] only).
    pub target_truth: &'a Pose,
    /// The target's insertion pose as the board's layout gives it (the task's description, not
    /// the simulator): the prior of the far look ([`PerceptionMode::ConsoleViews`]).
    pub target_layout: &'a Pose,
    /// The console's views ([`PerceptionMode::ConsoleViews`]; None with the error model).
    pub eyes: Option<&'a mut dyn Eyes>,
    /// Height of the board surface (m): a person sees how far the plug is from the board.
    pub board_z_m: f64,
    /// The remote tool pose now (the operator sees it delayed through its history;
    /// [`PerceptionMode::ErrorModel`] only).
    pub remote_ee: &'a Pose,
    /// The input handle pose and twist (felt by the hand).
    pub input_ee: &'a Pose,
    /// The input device's twist.
    pub input_twist: &'a Vector6<f64>,
    /// The wrench the input device exerts on the hand (input world frame): what the hand feels.
    pub felt_wrench: &'a Vector6<f64>,
}

/// How much of each kind of work the person did (counts over the trial).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Work {
    /// Looks taken: the far look of each approach, every close look and, through the console's
    /// views, each connector inspected while searching for the target.
    pub looks: u32,
    /// Corrective sub-movements made during alignments.
    pub submovements: u32,
    /// Alignments begun (one per approach and one after each back-off).
    pub alignments: u32,
}

/// The operator's state.
pub struct Operator {
    /// The person's parameters.
    pub participant: Participant,
    /// What they are doing.
    pub phase: Phase,
    /// Jams so far.
    pub jams: u32,
    work: Work,
    last_look_s: Option<f64>,
    plan: Option<MinJerk>,
    perceived_target: Pose,
    /// The yaw of the perceived target against the one looked at: a precision-weighted mean of
    /// the looks' yaw errors (Σ e/σ², Σ 1/σ²).
    yaw_evidence: (f64, f64),
    belief: AlignmentBelief,
    belief_time_s: f64,
    looks_this_alignment: u32,
    align: AlignStep,
    /// σ of the far look that aimed the approach: the first alignment's prior.
    approach_sd_m: f64,
    correction: Vector3<f64>,
    history: std::collections::VecDeque<(f64, Pose)>,
    phase_start: f64,
    stall_since: Option<f64>,
    tremor_phase: [f64; 3],
    rng: rand_chacha::ChaCha8Rng,
    /// remote_world_from_input_world, to express the hand's goal on the input device.
    input_from_remote: Pose,
    /// The target changed: re-plan from wherever the tool is.
    retarget: bool,
    /// The views as the person knows them: Some in [`PerceptionMode::ConsoleViews`].
    geometry: Option<ViewGeometry>,
    /// The target as the layout gives it (the far look's prior, the yaw looks' reference).
    target_layout: Pose,
    /// The socket's height from the looks: a precision-weighted mean (Σ z/σ², Σ 1/σ²).
    socket_z_evidence: (f64, f64),
    /// While inserting through the views: the plug's height in the last looks (time, m), and
    /// when the next look is due.
    insert_heights: std::collections::VecDeque<(f64, f64)>,
    next_insert_look_s: f64,
    /// The console's lag (s): the images a look reads are this much older than the person's own
    /// visual delay (0 with the error model, whose looks are of the simulator).
    console_lag_s: f64,
    /// While searching the views for a new target ([`PerceptionMode::ConsoleViews`]): when the
    /// target is found and the far look is taken.
    searching_until_s: Option<f64>,
    /// The approach's goal while its primary movement, aimed short, is under way.
    approach_goal: Option<Pose>,
    /// While inserting through the views: no correction before this time (move and wait).
    next_descent_correction_s: f64,
    /// The on-line correction's gain relative to the participant's (`hand.rs`): 1, or lowered
    /// for a delayed loop by [`Operator::with_delay_adaptation`].
    visual_gain_scale: f64,
}

fn above(p: &Pose, h: f64) -> Pose {
    Pose::new(p.position + Vector3::new(0.0, 0.0, h), p.rotation)
}

fn lateral(v: Vector2<f64>) -> Vector3<f64> {
    Vector3::new(v.x, v.y, 0.0)
}

impl Operator {
    /// A person `participant` at the console, with the input-from-remote frame map, their random stream from `seed`.
    pub fn new(participant: Participant, input_from_remote: Pose, seed: u64) -> Operator {
        use rand::SeedableRng;
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
        let tremor_phase = [rng.random_range(0.0..6.3), rng.random_range(0.0..6.3), rng.random_range(0.0..6.3)];
        Operator {
            participant,
            phase: Phase::Approach,
            jams: 0,
            work: Work::default(),
            last_look_s: None,
            plan: None,
            perceived_target: Pose::IDENTITY,
            yaw_evidence: (0.0, 0.0),
            belief: AlignmentBelief::new(AFTER_JAM_SD_M),
            belief_time_s: 0.0,
            looks_this_alignment: 0,
            align: AlignStep::Moving,
            approach_sd_m: AFTER_JAM_SD_M,
            correction: Vector3::zeros(),
            history: std::collections::VecDeque::with_capacity(512),
            phase_start: 0.0,
            stall_since: None,
            tremor_phase,
            rng,
            input_from_remote,
            retarget: true,
            geometry: None,
            target_layout: Pose::IDENTITY,
            socket_z_evidence: (0.0, 0.0),
            insert_heights: std::collections::VecDeque::with_capacity(16),
            next_insert_look_s: 0.0,
            console_lag_s: 0.0,
            searching_until_s: None,
            approach_goal: None,
            next_descent_correction_s: 0.0,
            visual_gain_scale: 1.0,
        }
    }

    /// The operator v3's perception: looks through the console's views `geometry`, shown
    /// `console_lag_s` after the scene, the plug known between looks through the hand (the
    /// episode passes [`Senses::eyes`]); each new target is searched for among the board's
    /// connectors before the far look ([`search`]).
    pub fn with_console_views(mut self, geometry: ViewGeometry, console_lag_s: f64) -> Operator {
        self.geometry = Some(geometry);
        self.console_lag_s = console_lag_s.max(0.0);
        self
    }

    /// How long one look of the alignment or the descent takes before the person acts on it
    /// (s): a fixation plus the calibrated dwell (`Calibration::look_dwell_s`, 0 unless fitted).
    fn look_s(&self) -> f64 {
        self.participant.fixation_s + self.participant.look_dwell_s
    }

    /// Where the person means the plug to be at `t`: their plan's pose, or the plug as seen
    /// when they have no plan.
    fn intended_at(&self, t: f64, seen: &Pose) -> Pose {
        self.plan.map(|p| p.at(t)).unwrap_or(*seen)
    }

    /// How old the image a look reads is (s): the person's visual delay plus the console's lag.
    fn image_age_s(&self) -> f64 {
        self.participant.visual_delay_s + self.console_lag_s
    }

    /// How this operator perceives.
    pub fn perception_mode(&self) -> PerceptionMode {
        if self.geometry.is_some() {
            PerceptionMode::ConsoleViews
        } else {
            PerceptionMode::ErrorModel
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

    /// Looks, sub-movements and alignments so far.
    pub fn work(&self) -> Work {
        self.work
    }

    /// When the person last looked at the target (the last time the socket's pose was read).
    pub fn last_look_s(&self) -> Option<f64> {
        self.last_look_s
    }

    /// Tells the operator to go for another connector (the paper's flexibility: users switched
    /// targets near the board).
    pub fn switch_target(&mut self) {
        self.retarget = true;
    }

    fn delayed_remote(&self, now: f64) -> Option<Pose> {
        self.seen_at(now - self.participant.visual_delay_s)
    }

    fn seen_at(&self, want: f64) -> Option<Pose> {
        self.history.iter().rev().find(|(t, _)| *t <= want).map(|(_, p)| *p).or_else(|| self.history.front().map(|(_, p)| *p))
    }

    fn plan_to(&mut self, from: Pose, to: Pose, t: f64, width_m: f64) {
        let duration = self.participant.movement_time_s((to.position - from.position).norm(), width_m);
        self.plan = Some(MinJerk { from, to, t0: t, duration });
    }

    fn begin_alignment(&mut self, t: f64, prior_sd_m: f64) {
        self.phase = Phase::Align;
        self.phase_start = t;
        self.belief = AlignmentBelief::new(prior_sd_m);
        self.belief_time_s = t;
        self.looks_this_alignment = 0;
        self.align = AlignStep::Fixating { until_s: t + self.look_s() };
        self.work.alignments += 1;
    }

    /// One decision of the alignment at the end of a fixation (see the module docs). Every plan
    /// made here starts from the plug where the person sees it (a sub-movement is planned from
    /// the perceived current position, Meyer et al. 1988), and the on-line correction restarts
    /// from zero: what the hand was holding against (a fixture's pull) is let go at each look,
    /// and only what the person then sees is corrected.
    /// `look` is the look's measured offset and its SD; `true_offset` (the error model's, for
    /// the trace) the offset it was measured from.
    fn after_look(&mut self, t: f64, look: (Vector2<f64>, f64), true_offset: Option<Vector2<f64>>, seen: &Pose, intended: &Pose) {
        // The plug as seen, at the planned height and rotation: where every plan below starts.
        let cmd = &Pose::new(Vector3::new(seen.position.x, seen.position.y, intended.position.z), intended.rotation);
        self.correction = Vector3::zeros();
        let (measured, sd) = look;
        self.looks_this_alignment += 1;
        self.belief.diffuse(DRIFT_M_PER_SQRT_S * DRIFT_M_PER_SQRT_S, t - self.belief_time_s);
        self.belief_time_s = t;
        self.belief.update(measured, sd);
        // Where the person now believes the socket to be: the plug as seen, less the offset.
        let offset = self.belief.mean_m();
        let believed_socket = seen.position.xy() - offset;
        self.perceived_target.position.x = believed_socket.x;
        self.perceived_target.position.y = believed_socket.y;
        let rotation = self.perceived_target.rotation;
        let p_in = self.belief.p_within(AIM_TOLERANCE_M);
        log::debug!(
            target: crate::TRACE_TARGET,
            "t {t:6.2} look {}: offset seen [{:5.2} {:5.2}] measured [{:5.2} {:5.2}] ± {:.2} mm, belief [{:5.2} {:5.2}] ± {:.2} mm, P(in) {p_in:.2}",
            self.looks_this_alignment,
            true_offset.map_or(f64::NAN, |o| o.x * 1e3),
            true_offset.map_or(f64::NAN, |o| o.y * 1e3),
            measured.x * 1e3,
            measured.y * 1e3,
            sd * 1e3,
            offset.x * 1e3,
            offset.y * 1e3,
            self.belief.sd_m() * 1e3
        );
        if p_in >= self.participant.insert_criterion || self.looks_this_alignment >= MAX_LOOKS_PER_ALIGNMENT {
            // Down the axis from the intention, taking out the offset still believed.
            let end = Pose::new(
                Vector3::new(cmd.position.x - offset.x, cmd.position.y - offset.y, self.perceived_target.position.z - 0.001),
                rotation,
            );
            let duration = (cmd.position - end.position).norm() / self.participant.insert_speed_m_per_s;
            self.plan = Some(MinJerk { from: *cmd, to: end, t0: t, duration });
            self.phase = Phase::Insert;
            self.phase_start = t;
            self.stall_since = None;
            self.insert_heights.clear();
            self.next_insert_look_s = t + self.look_s();
        } else if offset.norm() > (2.0 * self.participant.tremor_rms_m).max(self.belief.sd_m()) {
            // An offset the person is sure of (larger than their uncertainty about it and than
            // their tremor): a corrective sub-movement of −offset, endpoint error ∝ amplitude.
            let amplitude = offset.norm();
            let motor_sd = self.participant.motor_noise_fraction * amplitude;
            let error = self.gaussian2(motor_sd);
            let to = Pose::new(cmd.position - lateral(offset) + lateral(error), rotation);
            self.plan_to(*cmd, to, t, 2.0 * AIM_TOLERANCE_M);
            self.belief.predict_move(-offset, motor_sd);
            self.align = AlignStep::Moving;
            self.work.submovements += 1;
        } else {
            // Nothing worth a movement: look again (the orientation follows the new estimate).
            self.plan = Some(MinJerk { from: *cmd, to: Pose::new(cmd.position, rotation), t0: t, duration: self.look_s() });
            self.align = AlignStep::Fixating { until_s: t + self.look_s() };
        }
    }

    /// The hand's wrench on the input handle (input world frame).
    ///
    /// With the error model, the history is of the remote tool (seen after the visual delay);
    /// with the console's views, of the hand's pose through the coupling (felt now; a look
    /// places CAM1 where the hand was when its image was taken).
    pub fn act(&mut self, s: &mut Senses) -> Vector6<f64> {
        let t = s.time_s;
        let seen = self.see_the_tool(t, s);
        let height = seen.position.z - s.board_z_m;
        if self.retarget {
            self.retarget = false;
            self.start_approach(t, s, &seen, height);
        }
        self.step_phase(t, s, &seen, height);
        let cmd = self.intended_at(t, &seen);
        self.correct_online(s, &cmd, &seen, height);
        let mut goal_remote = Pose::new(cmd.position + self.correction + self.tremor_at(t), cmd.rotation);
        if self.phase == Phase::Holding {
            // Keep a light push into the socket.
            goal_remote.position.z = self.perceived_target.position.z - 0.002;
        }
        self.hand_wrench(s, &self.input_from_remote.compose(&goal_remote))
    }

    /// Where the person sees the tool now, kept in the history of seen poses. With the error
    /// model, the remote tool after the visual delay; with the console's views, the hand's pose
    /// through the coupling.
    fn see_the_tool(&mut self, t: f64, s: &Senses) -> Pose {
        let now = match self.geometry {
            Some(_) => self.input_from_remote.inverse().compose(s.input_ee),
            None => *s.remote_ee,
        };
        self.history.push_back((t, now));
        while self.history.len() > 2 && self.history[1].0 < t - self.image_age_s() - HISTORY_MARGIN_S {
            self.history.pop_front();
        }
        match self.geometry {
            Some(_) => now,
            None => self.delayed_remote(t).unwrap_or(now),
        }
    }

    /// One step of the phases: approach and back-off end in an alignment, the alignment looks
    /// and corrects, the insertion watches for a jam or the plug's arrival.
    fn step_phase(&mut self, t: f64, s: &mut Senses, seen: &Pose, height: f64) {
        let cmd = self.intended_at(t, seen);
        match self.phase {
            Phase::Approach => match self.searching_until_s {
                Some(until_s) if t >= until_s => {
                    self.searching_until_s = None;
                    self.aim_approach(t, s, seen, height);
                }
                Some(_) => {}
                None if self.plan.map(|p| p.done(t)).unwrap_or(true) => match self.approach_goal.take() {
                    Some(goal) => {
                        let from = self.intended_at(t, seen);
                        self.plan_to(from, goal, t, 0.005);
                    }
                    None => self.begin_alignment(t, self.approach_sd_m),
                },
                None => {}
            },
            Phase::BackOff => {
                if self.plan.map(|p| p.done(t)).unwrap_or(true) {
                    self.begin_alignment(t, AFTER_JAM_SD_M);
                }
            }
            Phase::Align => match self.align {
                AlignStep::Fixating { until_s } if t >= until_s => {
                    let (look, true_offset) = match (self.geometry, s.eyes.as_deref_mut()) {
                        (Some(g), Some(eyes)) => (self.look_at_offset_views(t, &g, eyes, s.board_z_m), None),
                        _ => {
                            let true_offset = (seen.position - s.target_truth.position).xy();
                            (self.look_at_offset(t, s.target_truth, seen, height), Some(true_offset))
                        }
                    };
                    self.after_look(t, look, true_offset, seen, &cmd)
                }
                AlignStep::Moving if self.plan.map(|p| p.done(t)).unwrap_or(true) => {
                    self.align = AlignStep::Fixating { until_s: t + self.look_s() };
                }
                _ => {}
            },
            Phase::Insert => self.watch_insertion(t, s, seen, &cmd),
            Phase::Holding => {}
        }
    }

    /// The insertion, watched: the plug's arrival ends it (holding), a jam backs off.
    fn watch_insertion(&mut self, t: f64, s: &mut Senses, seen: &Pose, cmd: &Pose) {
        let seen = *seen;
        let geometry = self.geometry;
        // Jam, as a person sees and feels it: the plug sits at the socket (within 2 mm
        // above its rim or in it), the hand is ahead of it by more than 1.5 mm, and the
        // plug has not gone down by 0.3 mm in the last 0.3 s — for 0.3 s. The plug's
        // height: with the error model, the delayed true one; through the views, the
        // socket's believed height plus the plug's height over it in the last look (a
        // look per fixation while inserting).
        let heights = match (geometry, s.eyes.as_deref_mut()) {
            (Some(g), Some(eyes)) => self.watch_descent(t, &g, eyes),
            _ => Some((seen.position.z, self.seen_at(t - self.participant.visual_delay_s - 0.3).unwrap_or(seen).position.z)),
        };
        // No look on the way down yet, or one that stopped the insertion (`correct_descent`).
        let Some((plug_z, plug_z_before)) = heights.filter(|_| self.phase == Phase::Insert) else {
            self.stall_since = None;
            return;
        };
        let lag = plug_z - cmd.position.z;
        let above_target = plug_z - self.perceived_target.position.z;
        let descent = plug_z_before - plug_z;
        // Through the views the plug's height carries the look's error, which may leave it
        // between "reached" and "held back": then the person's plan has ended, the plug does
        // not go further and nothing holds the hand back, and they take it as in. And with
        // the plan ended and the hand held back, it is a jam wherever the looks put the
        // plug (it may sit on a housing's top, off the socket).
        let plan_ended_in_views = geometry.is_some() && self.plan.is_none_or(|p| p.done(t));
        let reached = above_target <= 0.0004 || (plan_ended_in_views && descent < 0.0003 && lag <= 0.0015);
        let at_socket = above_target < vfbench_sim::models::cubesat::CAVITY_DEPTH_M + 0.002;
        if reached {
            self.phase = Phase::Holding;
        } else if lag > 0.0015 && descent < 0.0003 && (at_socket || plan_ended_in_views) {
            let since = *self.stall_since.get_or_insert(t);
            if t - since > 0.3 {
                self.jams += 1;
                let back = Pose::new(
                    Vector3::new(seen.position.x, seen.position.y, self.perceived_target.position.z + PRE_INSERT_M),
                    cmd.rotation,
                );
                self.plan_to(seen, back, t, 0.002);
                self.phase = Phase::BackOff;
                self.phase_start = t;
            }
        } else {
            self.stall_since = None;
        }
    }
}
