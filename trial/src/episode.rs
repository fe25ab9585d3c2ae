//! One trial of the closed loop at 1 kHz, as DESIGN.md draws it: every tick observes both arms,
//! captures and delivers CAM1 frames (perception and tracking), computes the condition's
//! fixture wrench, couples the input device and the remote LWR (1)–(2), lets the simulated
//! operator act on the handle, actuates both arms through τ = Jᵀw plus gravity compensation,
//! steps MuJoCo and scores the step. Each stage is a method below or a type of its own module.

use std::time::Instant;

use anyhow::{Context, Result};
use nalgebra::{Vector3, Vector6};
use serde::Serialize;
use vfbench_controller::fixture::FixtureOutput;
use vfbench_controller::manifold::{Pose, Quat};
use vfbench_controller::teleop::{couple, joint_torques, CouplingWrenches, FrameMap, TeleopParams};
use vfbench_sim::models::{self, cubesat};
use vfbench_sim::{ArmId, ArmState, ContactPairId, Sim};

use crate::condition::{Design, Fixtures};
use crate::config::{Outputs, SwitchTrigger, TrialConfig};
use crate::console::ConsoleStage;
use crate::designs::{FixtureForces, FixtureInput};
use crate::geometry::{insertion_state, to_isometry, to_pose};
use crate::judge::{End, Judge};
use crate::metrics::{ForceSample, Metrics, Running, StageCosts, TickSample};
use crate::operator::{Eyes, Operator, Participant, PerceptionMode, Phase, Senses};
use crate::perception::Perception;
use crate::recording::{Recorder, StateSample};
use crate::seeds::{self, Stream};
use crate::start::place_start;
pub use crate::start::{check_start, start_offset_of, MIN_START_CLEARANCE_M};
use crate::task::{layout_of, site_of, socket_index, task_of, Task};

/// Null-space joint damping of both arms (N·m·s/rad). Assumption: enough to stop the LWR's
/// redundant elbow drifting under τ = Jᵀw, small beside the task-space damping.
pub const NULL_SPACE_DAMPING: f64 = 2.0;
/// Paths and forces are kept every this many milliseconds of simulated time.
const KEEP_EVERY_MS: u64 = 10;

/// What a trial gives: its metrics, the person who did it, and what was kept.
#[derive(Debug, Clone, Serialize)]
pub struct TrialResult {
    /// The trial's metrics.
    pub metrics: Metrics,
    /// The participant who played it.
    pub participant: Participant,
    /// The stages' wall-clock costs.
    pub costs: StageCosts,
    /// The trial's wall time (s).
    pub wall_time_s: f64,
    /// The remote end-effector path (t, pose) every 10 ms of the approach, if kept
    /// (demonstrations: the trajectory fixture guides towards the insertion region, Section V).
    #[serde(skip)]
    pub path: Vec<(f64, Pose)>,
    /// Forces every 10 ms, if kept.
    #[serde(skip)]
    pub forces: Vec<ForceSample>,
}

/// Runs one trial.
pub fn run_trial(config: &TrialConfig, fixtures: &Fixtures, outputs: &Outputs) -> Result<TrialResult> {
    Episode::new(config, fixtures, outputs)?.run()
}

/// Both arms at one instant, as the loop uses them.
struct Observation {
    remote: ArmState,
    input: ArmState,
    x_ee: Pose,
    x_in: Pose,
    v_ee: Vector6<f64>,
    v_in: Vector6<f64>,
}

/// One trial in progress: the scene, the stages and the running metrics.
pub struct Episode<'f> {
    sim: Sim,
    remote: ArmId,
    input: ArmId,
    contact: ContactPairId,
    steps: u64,
    /// Ticks run so far.
    ticks_run: u64,
    dt_s: f64,
    design: Design<'f>,
    perception: Perception,
    operator: Operator,
    /// The console's views, with `PerceptionMode::ConsoleViews`.
    console: Option<ConsoleStage>,
    teleop: TeleopParams,
    frames: FrameMap,
    task: Task,
    judge: Judge,
    metrics: Metrics,
    running: Running,
    costs: StageCosts,
    outputs: Outputs,
    recorder: Option<Recorder>,
    /// The communication link, with `TrialSettings::link` (`link.rs`).
    link: Option<crate::link::TrialLink>,
    last_output: Option<FixtureOutput>,
    path: Vec<(f64, Pose)>,
    forces: Vec<ForceSample>,
    wall: Instant,
    /// Steering from outside (`steering.rs`): the share of the fixture wrench applied, and the
    /// loop's state after the last tick.
    steer: crate::steering::Steer,
}

impl<'f> Episode<'f> {
    /// Loads the scene, places both arms at the start, and sets up every stage.
    pub fn new(config: &TrialConfig, fixtures: &'f Fixtures, outputs: &Outputs) -> Result<Episode<'f>> {
        let wall = Instant::now();
        let settings = &config.settings;
        settings.validate().map_err(anyhow::Error::msg).context("bad trial settings")?;
        let design = config.condition.design(fixtures, settings.gating_length_xy_m, &settings.designs)?;
        let mut sim = Sim::load(vfbench_sim::default_scene_path())?;
        if settings.lighting != crate::lighting::Lighting::Nominal {
            crate::lighting::Lights::of(&sim)?.apply(&mut sim, settings.lighting)?;
        }
        let remote = sim.arm("remote_")?;
        let input = sim.arm("input_")?;
        let contact = sim.watch_contacts(sim.body("remote_plug")?, sim.body("backplane")?)?;
        let start_offset_xy_m = start_offset_of(settings, config.seed);
        place_start(&mut sim, &remote, &input, settings.start_height_m, start_offset_xy_m)?;
        log::debug!(
            target: crate::TRACE_TARGET,
            "start: {:.1} mm above the board centre, offset [{:.1} {:.1}] mm",
            settings.start_height_m * 1e3,
            start_offset_xy_m[0] * 1e3,
            start_offset_xy_m[1] * 1e3
        );
        let (judge, task) = task_of(&sim, settings)?;
        let target_site = task.target_site;
        // ref. [3]'s vision target is the target as programmed before the trial.
        let perception =
            Perception::new(&sim, settings, config.seed, design.detector.clone(), design.vision, target_site, remote.ee_site())?;
        let frames = FrameMap {
            remote_from_input: Pose::new(
                Vector3::from(models::REMOTE_BASE_POS_M) - Vector3::from(models::INPUT_BASE_POS_M),
                Quat::IDENTITY,
            ),
        };
        let (operator, console) = operator_of(&sim, config, remote.ee_site(), &target_site, &frames)?;
        let recorder = match &outputs.rrd_path {
            Some(path) => {
                Some(Recorder::create(path, &sim, design.trajectory(), &serde_json::to_string_pretty(config)?, outputs.rrd_until_s)?)
            }
            None => None,
        };
        let dt_s = sim.timestep_s();
        let link = match &settings.link {
            Some(l) => {
                let remote_start = to_pose(&sim.arm_state(&remote)?.world_from_ee);
                Some(crate::link::TrialLink::new(l, crate::seeds::stream_seed(config.seed, crate::seeds::Stream::Link), remote_start)?)
            }
            None => None,
        };
        // On the operator's side the detections come from images sent down with the telemetry.
        let mut perception = perception;
        if let Some(l) = link.as_ref().filter(|l| l.fixture_side() != crate::link::FixtureSide::Remote) {
            perception.delay_by(l.one_way_down_s());
        }
        let mut episode = Episode {
            steps: (settings.time_limit_s / dt_s).round() as u64,
            ticks_run: 0,
            dt_s,
            sim,
            remote,
            input,
            contact,
            design,
            perception,
            operator,
            console,
            teleop: TeleopParams { feedback: settings.feedback.teleop(), ..TeleopParams::default() },
            frames,
            task,
            judge,
            metrics: Metrics::default(),
            running: Running::new(),
            costs: StageCosts::default(),
            outputs: outputs.clone(),
            recorder,
            link,
            last_output: None,
            path: Vec::new(),
            forces: Vec::new(),
            wall,
            steer: crate::steering::Steer::default(),
        };
        episode.steer.hands_off = settings.hands_off;
        Ok(episode)
    }

    /// Ticks until the trial ends or runs out of time.
    pub fn run(mut self) -> Result<TrialResult> {
        let end = self.advance(self.steps)?.unwrap_or(End::Timeout);
        self.finish(end)
    }

    /// Ticks up to `max_ticks` times; returns why the trial ended, `End::Timeout` once its time
    /// limit's ticks are spent, or None while it runs on.
    pub fn advance(&mut self, max_ticks: u64) -> Result<Option<End>> {
        for _ in 0..max_ticks {
            if self.ticks_run >= self.steps {
                return Ok(Some(End::Timeout));
            }
            if let Some(end) = self.tick()? {
                return Ok(Some(end));
            }
        }
        Ok((self.ticks_run >= self.steps).then_some(End::Timeout))
    }

    /// One millisecond of the loop. Returns why the trial ended, if it did.
    pub fn tick(&mut self) -> Result<Option<End>> {
        self.ticks_run += 1;
        let t = self.sim.time_s();
        self.switch_target_if_due(t)?;
        let obs = self.observe()?;
        self.keep_path(t, &obs);
        self.perception.capture(&mut self.sim, t, &mut self.costs)?;
        let trace_target = self.outputs.trace.then_some(&self.task.target_site);
        self.perception.deliver(t, self.recorder.as_mut(), trace_target, &mut self.costs)?;
        // The fixtures on the operator's side act on the input device, against the remote as
        // the downlink delivered it or against the input device's own pose (`link.rs`); on the
        // robot's side, on the remote.
        let sensed = match self.link.as_ref().map(crate::link::TrialLink::fixture_side) {
            Some(crate::link::FixtureSide::Operator) => self.link.as_ref().map(|l| (*l.shown_remote(), *l.shown_twist())),
            Some(crate::link::FixtureSide::OperatorInput) => {
                Some((self.frames.input_pose_in_remote(&obs.x_in), self.frames.input_to_remote(&obs.v_in)))
            }
            Some(crate::link::FixtureSide::Remote) | None => None,
        };
        let on_operator_side = sensed.is_some();
        let (fixture, w_vf_remote) = match sensed {
            Some((x_sensed, v_sensed)) => (self.fixtures(&x_sensed, &v_sensed)?, Vector6::zeros()),
            None => {
                let f = self.fixtures(&obs.x_ee, &obs.v_ee)?;
                let w = f.wrench_world;
                (f, w)
            }
        };
        let mut coupling = match &mut self.link {
            None => couple(&self.teleop, &self.frames, &obs.x_ee, &obs.v_ee, &obs.x_in, &obs.v_in, &w_vf_remote)?,
            Some(link) => {
                link.couple(t, self.dt_s, &self.teleop, &self.frames, (&obs.x_ee, &obs.v_ee), (&obs.x_in, &obs.v_in), &w_vf_remote)?
            }
        };
        if on_operator_side {
            coupling.input += self.frames.remote_to_input(&fixture.wrench_world);
        }
        self.trace(t, &obs, &fixture, &coupling)?;
        // What the operator's console shows of the remote: now, as the link last delivered it, or
        // where a predictive display puts it.
        let shown_remote = self.link.as_ref().map_or(obs.x_ee, |l| l.console_remote(&self.frames, &obs.x_in));
        if let Some(console) = &mut self.console {
            console.observe(t, to_isometry(&shown_remote));
        }
        let w_hand = match self.steer.person.as_mut() {
            _ if self.steer.hands_off => Vector6::zeros(),
            Some(hand) => hand.act(self.dt_s, &obs.x_in, &obs.v_in),
            None => self.operator.act(&mut Senses {
                time_s: t,
                dt_s: self.dt_s,
                target_truth: &self.task.target_site,
                target_layout: &self.task.target_layout,
                eyes: self.console.as_mut().map(|c| c as &mut dyn Eyes),
                board_z_m: cubesat::BOARD_TOP_Z_M,
                remote_ee: &shown_remote,
                input_ee: &obs.x_in,
                input_twist: &obs.v_in,
                felt_wrench: &coupling.input,
            }),
        };
        self.keep_state(t, &obs, &fixture, &w_hand)?;
        self.steer.observed(t, &obs.x_ee, &obs.v_ee, &fixture, [&w_hand, &coupling.input]);
        self.actuate(&obs, &coupling, &w_hand)?;
        let c0 = Instant::now();
        if let Err(e) = self.sim.step() {
            return Ok(Some(End::Simulation(e.to_string())));
        }
        self.costs.physics.add(c0.elapsed());
        self.score(t, &obs, &fixture, &w_hand)
    }

    /// The operator changes their mind (the paper's flexibility: users switched targets).
    fn switch_target_if_due(&mut self, t: f64) -> Result<()> {
        if let Some((t_switch, label)) = self.task.switch_to {
            let arrived = match self.task.switch_trigger {
                SwitchTrigger::Time => true,
                SwitchTrigger::Arrival => self.operator.phase == Phase::Align,
            };
            if t >= t_switch && arrived {
                self.task.switch_to = None;
                self.metrics.switched_at_s = Some(t);
                self.task.target = label;
                self.task.target_site = site_of(&self.judge, label)?;
                self.task.target_index = socket_index(label)?;
                self.task.target_layout = layout_of(label)?;
                if let Some(console) = &mut self.console {
                    console.set_target(to_isometry(&self.task.target_site));
                }
                self.operator.switch_target();
            }
        }
        Ok(())
    }

    fn observe(&mut self) -> Result<Observation> {
        let remote = self.sim.arm_state(&self.remote)?;
        let input = self.sim.arm_state(&self.input)?;
        Ok(Observation {
            x_ee: to_pose(&remote.world_from_ee),
            x_in: to_pose(&input.world_from_ee),
            v_ee: remote.jacobian_ee * remote.qd,
            v_in: input.jacobian_ee * input.qd,
            remote,
            input,
        })
    }

    /// The condition's fixture wrench (`condition.rs`) for the remote at `x_ee`, `v_ee`, times
    /// the share a steering agent set.
    fn fixtures(&mut self, x_ee: &Pose, v_ee: &Vector6<f64>) -> Result<FixtureForces> {
        let c0 = Instant::now();
        let vision_target = self.perception.vision_target().copied();
        let input = FixtureInput {
            t_s: self.sim.time_s(),
            dt_s: self.dt_s,
            x_ee,
            v_ee,
            experts: self.perception.experts(),
            x_expected: &self.task.x_expected,
            vision_target: vision_target.as_ref(),
        };
        let keep = if self.recorder.is_some() { Some(&mut self.last_output) } else { None };
        let forces = self.design.wrench(&input, keep)?;
        self.costs.controller.add(c0.elapsed());
        // The arbitration's share, where a steering agent set one (`steering.rs`).
        Ok(self.steer.scaled(forces))
    }

    /// τ = Jᵀw + gravity compensation for both arms; the hand acts on the input device.
    fn actuate(&mut self, obs: &Observation, coupling: &CouplingWrenches, w_hand: &Vector6<f64>) -> Result<()> {
        let (r, i) = (&obs.remote, &obs.input);
        let tau_remote = r.bias_torque + joint_torques(&r.jacobian_ee, &coupling.remote, &r.qd, NULL_SPACE_DAMPING);
        let tau_input = i.bias_torque + joint_torques(&i.jacobian_ee, &(coupling.input + w_hand), &i.qd, NULL_SPACE_DAMPING);
        self.sim.set_arm_torque(&self.remote, &tau_remote)?;
        self.sim.set_arm_torque(&self.input, &tau_input)?;
        Ok(())
    }

    /// The step's metrics, and whether the trial has ended (ground truth, never seen by the
    /// operator).
    fn score(&mut self, t: f64, obs: &Observation, fixture: &FixtureForces, w_hand: &Vector6<f64>) -> Result<Option<End>> {
        let warnings = self.sim.take_warnings();
        for w in &warnings {
            log::warn!("t {:.3} s: MuJoCo warning: {}", w.time_s, w.message);
        }
        let contact_n = self.sim.contact(self.contact)?.net_force_n;
        self.steer.view.contact_force_n = contact_n;
        self.metrics.observe(
            &TickSample {
                t_s: t,
                dt_s: self.dt_s,
                x_ee: &obs.x_ee,
                target_site: &self.task.target_site,
                sockets_xy_m: &self.task.sockets_xy_m,
                target_index: self.task.target_index,
                height_above_board_m: obs.x_ee.position.z - cubesat::BOARD_TOP_Z_M,
                fixture,
                hand_force_n: w_hand.fixed_rows::<3>(0).norm(),
                contact_n,
                sim_warnings: warnings.len(),
                phase: self.operator.phase,
            },
            &mut self.running,
        );
        if contact_n > crate::judge::MAX_PLAUSIBLE_CONTACT_N {
            return Ok(Some(End::Implausible(format!(
                "a contact force of {contact_n:.3e} N between plug and board (the bound is {:.0e} N)",
                crate::judge::MAX_PLAUSIBLE_CONTACT_N
            ))));
        }
        let end = self.judge.judge(t, &obs.x_ee, self.task.target, &self.task.target_site, self.operator.phase, self.operator.jams);
        if end == Some(End::Inserted) {
            self.metrics.manipulation_time_s = self.metrics.manipulation_start_s.map(|t0| t - t0);
        }
        Ok(end)
    }

    /// Sets the share α of the fixture wrench applied from the next tick on (`steering.rs`).
    /// Refused outside [0, `MAX_FIXTURE_SCALE`] or not finite (the share is then unchanged).
    pub fn set_fixture_scale(&mut self, alpha: f64) -> std::result::Result<(), crate::ranges::ConfigError> {
        self.steer.set_scale(alpha)
    }

    /// The share α applied now.
    pub fn fixture_scale(&self) -> f64 {
        self.steer.scale()
    }

    /// The loop's state after the last tick (zero before the first).
    pub fn view(&self) -> crate::steering::TickView {
        self.steer.view(&self.task.x_expected.position, self.metrics.effort_n_s)
    }

    /// A person drives the input device from the next tick on (`person.rs`), with this
    /// participant's hand; [`Episode::set_device_input`] moves their hand's set-point.
    pub fn drive_by_person(&mut self) {
        self.steer.person = Some(crate::person::PersonHand::new(self.operator.participant));
    }

    /// Nobody holds the input device from the next tick on (the follow-up's full automation:
    /// the fixtures move the remote robot alone, the device follows through the coupling).
    pub fn release_handle(&mut self) {
        self.steer.hands_off = true;
    }

    /// The person's device input from the next tick on (nothing before `drive_by_person`).
    pub fn set_device_input(&mut self, input: crate::person::DeviceInput) {
        if let Some(hand) = &mut self.steer.person {
            hand.set_input(input);
        }
    }

    /// The expected target of (18), the board centre at insertion height, that
    /// [`TickView::tool_from_board_m`](crate::steering::TickView) is relative to.
    pub fn expected_target(&self) -> Pose {
        self.task.x_expected
    }

    /// The connector to insert into now (a timed switch changes it).
    pub fn target(&self) -> char {
        self.task.target
    }

    /// The ticks the trial has before its time limit (one per simulation step).
    pub fn ticks_allowed(&self) -> u64 {
        self.steps
    }

    /// An image from a camera of the scene (`cam1`, the in-hand camera; `scene`) as the remote
    /// is now. Drawing reads the simulation's state and changes nothing of the trial; the first
    /// call makes the renderer, of that size for the whole episode.
    pub fn render(&mut self, camera: &str, width: u32, height: u32) -> Result<crate::steering::RgbImage> {
        self.steer.render(&mut self.sim, camera, width, height)
    }

    /// Ends the trial for `end` and gives its result (after [`Episode::tick`] returned an end,
    /// or `End::Timeout` when the ticks ran out).
    pub fn finish(mut self, end: End) -> Result<TrialResult> {
        self.perception.finish(&mut self.costs)?;
        if let Some(rec) = self.recorder.take() {
            rec.finish(self.sim.time_s(), self.sim.contact(self.contact)?.net_force_n)?;
        }
        let remote = self.sim.arm_state(&self.remote)?;
        let tip = remote.world_from_ee.translation.vector;
        let at_end = insertion_state(&to_pose(&remote.world_from_ee), &self.task.target_site);
        self.metrics.success = end == End::Inserted;
        self.metrics.reason = end.to_string();
        self.metrics.jams = self.operator.jams;
        self.metrics.operator_work = self.operator.work();
        self.metrics.time_to_first_detection_s = self.perception.first_detection_s;
        self.metrics.detector_errors = self.perception.errors.detector;
        self.metrics.mle_errors = self.perception.errors.mle;
        self.metrics.link = self.link.as_ref().map(crate::link::TrialLink::metrics);
        self.metrics.finish(&self.running, self.sim.time_s(), [tip.x, tip.y], &at_end);
        Ok(TrialResult {
            metrics: self.metrics,
            participant: self.operator.participant,
            costs: self.costs,
            wall_time_s: self.wall.elapsed().as_secs_f64(),
            path: self.path,
            forces: self.forces,
        })
    }

    // What is kept and shown; none of it changes the numbers.

    fn keep_path(&mut self, t: f64, obs: &Observation) {
        if self.outputs.record_path && crate::trace::on_grid(t, KEEP_EVERY_MS) && self.operator.phase == Phase::Approach {
            self.path.push((t, obs.x_ee));
        }
    }

    fn keep_state(&mut self, t: f64, obs: &Observation, fixture: &FixtureForces, w_hand: &Vector6<f64>) -> Result<()> {
        let contact_n = self.sim.contact(self.contact)?.net_force_n;
        let hand_n = w_hand.fixed_rows::<3>(0).norm();
        if let Some(rec) = self.recorder.as_mut() {
            rec.observe_contact(contact_n);
            rec.log_operator(t, self.operator.phase.name(), self.operator.jams)?;
        }
        if let Some(rec) = self.recorder.as_mut().filter(|r| r.wants_state(t)) {
            let out = self.last_output.as_ref();
            rec.log_state(
                &self.sim,
                &StateSample {
                    t_s: t,
                    ee: &obs.x_ee,
                    tracks: self.perception.tracker().tracks(),
                    moe: out.and_then(|o| o.moe.as_ref()),
                    fused_wrench: &fixture.wrench_world,
                    fused_cov: out.and_then(|o| o.fused_cov()),
                    visual_n: fixture.visual_n,
                    trajectory_n: fixture.trajectory_n,
                    contact_n,
                    hand_n,
                    stiffness_vs: out.filter(|o| o.moe.is_some()).map(|o| &o.stiffness_vs),
                    // The person has a perceived target from their first look on.
                    perceived_target: self.operator.last_look_s().map(|_| self.operator.perceived_target()),
                },
            )?;
        }
        if self.outputs.record_forces && crate::trace::on_grid(t, KEEP_EVERY_MS) {
            let finite = |v: f64| v.is_finite().then_some(v);
            self.forces.push(ForceSample {
                t_s: t,
                height_m: obs.x_ee.position.z - cubesat::BOARD_TOP_Z_M,
                fused_n: fixture.wrench_world.fixed_rows::<3>(0).norm(),
                visual_n: finite(fixture.visual_n),
                trajectory_n: finite(fixture.trajectory_n),
                contact_n,
                hand_n,
                network_energy_j: self.link.as_ref().map(crate::link::TrialLink::network_energy_j),
            });
        }
        Ok(())
    }

    fn trace(&self, t: f64, obs: &Observation, fixture: &FixtureForces, coupling: &CouplingWrenches) -> Result<()> {
        if self.outputs.trace && crate::trace::due(t) {
            crate::trace::state(&crate::trace::TraceState {
                t_s: t,
                x_ee: &obs.x_ee,
                target_site: &self.task.target_site,
                vision_target: self.perception.vision_target(),
                tracks: self.perception.tracker().tracks(),
                fixture_wrench: &fixture.wrench_world,
                coupling_wrench: &coupling.coupling,
                contact_n: self.sim.contact(self.contact)?.net_force_n,
                operator: &self.operator,
            });
        }
        Ok(())
    }
}

/// The simulated person: a participant drawn from the population, and the console's views
/// they read (operator v3) or none (operator v2's error model).
fn operator_of(
    sim: &Sim,
    config: &TrialConfig,
    ee_site: vfbench_sim::SiteId,
    target_site: &Pose,
    frames: &FrameMap,
) -> Result<(Operator, Option<ConsoleStage>)> {
    let settings = &config.settings;
    // Over a link the effect of a hand's motion reaches the console a round trip later: the
    // command travels up, the views come down (`link.rs`). The person knows the link's delay
    // (a console shows it) and waits for it between corrections.
    // With a predictive display the tool is shown where the command puts it: no wait.
    let round_trip_s = match &settings.link {
        Some(link) => {
            let round_trip_s = link.round_trip()?;
            if link.predictive_display {
                0.0
            } else {
                round_trip_s
            }
        }
        None => 0.0,
    };
    let camera_lag_s = crate::operator::motor::console_lag_s(settings.camera_latency_s);
    let console_lag_s = camera_lag_s + round_trip_s;
    let fitts = settings.operator_motor.law(settings.calibration.fitts_b_s_per_bit, console_lag_s);
    let participant = Participant {
        look_dwell_s: settings.calibration.look_dwell_s,
        ..Participant::sample(&mut seeds::rng(config.participant_seed(), Stream::Participant), &fitts, &settings.population)
    };
    let mut operator = Operator::new(participant, frames.remote_from_input.inverse(), seeds::stream_seed(config.seed, Stream::Operator));
    if settings.operator_delay_adaptation {
        operator = operator.with_delay_adaptation(camera_lag_s, round_trip_s);
    }
    Ok(match settings.operator_perception {
        PerceptionMode::ErrorModel => (operator, None),
        PerceptionMode::ConsoleViews => {
            let geometry = crate::console::view_geometry(sim, ee_site, settings.camera_size_px, Default::default())?;
            let stage = ConsoleStage::new(geometry, to_isometry(target_site), seeds::rng(config.seed, Stream::Eyes));
            (operator.with_console_views(stage.believed_geometry(), console_lag_s), Some(stage))
        }
    })
}
