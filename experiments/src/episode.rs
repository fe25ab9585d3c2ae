//! One trial of the closed loop at 1 kHz: physics, CAM1 at the camera rate through the camera
//! model and the detector, MLE and tracking, the fixtures of the condition, the teleoperation
//! coupling (1)–(2) between the input device and the remote LWR (both gravity compensated, both
//! torque controlled through τ = Jᵀw), and the simulated operator's hand on the input device.

use std::collections::VecDeque;
use std::time::Instant;

use anyhow::{Context, Result};
use nalgebra::{Isometry3, Vector3, Vector6};
use serde::Serialize;
use vfbench_controller::baseline::{baseline_wrench, BaselineParams};
use vfbench_controller::fixture::{ControllerParams, VirtualFixtureController};
use vfbench_controller::gaussian::{Gaussian, MleSettings};
use vfbench_controller::manifold::{Pose, Quat};
use vfbench_controller::teleop::{couple, joint_torques, FrameMap, TeleopParams};
use vfbench_controller::tracking::{Tracker, TrackerParams};
use vfbench_controller::trajectory::TrajectoryFixture;
use vfbench_detector::DetectorParams;
use vfbench_sim::models::{self, cubesat};
use vfbench_sim::{ArmId, Channels, Frame, Renderer, Sim};

use crate::camera::CameraModel;
use crate::operator::{Calibration, Operator, Participant, Perception, Phase};
use crate::perception::{detect_in_world, housing_top_z_m, ToolMask, WorldDetection};

/// The study's conditions (Table I) and a floor without fixtures.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, serde::Deserialize, clap::ValueEnum)]
#[serde(rename_all = "kebab-case")]
pub enum Condition {
    /// Visual MoE × trajectory fixture (P = 2), Section V.
    ProbMultiModal,
    /// Visual MoE only (P = 1), Section IV.
    ProbVisualServoing,
    /// The Multi-Modal baseline of ref. [3]: one programmed vision target (F), fixed threshold,
    /// hand-designed arbitration with a trajectory fixture towards F.
    MultiModal,
    /// No fixture at all.
    NoFixture,
}

impl Condition {
    pub const ALL: [Condition; 4] = [Condition::ProbMultiModal, Condition::ProbVisualServoing, Condition::MultiModal, Condition::NoFixture];
    pub fn name(&self) -> &'static str {
        match self {
            Condition::ProbMultiModal => "prob-multi-modal",
            Condition::ProbVisualServoing => "prob-visual-servoing",
            Condition::MultiModal => "multi-modal",
            Condition::NoFixture => "no-fixture",
        }
    }
}

/// Everything a trial depends on besides its seed. Missing fields of a configuration file take
/// the defaults of [`TrialConfig::new`].
#[derive(Debug, Clone, Serialize, serde::Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct TrialConfig {
    pub condition: Condition,
    /// The trial's seed: the operator's moment-to-moment noise (perception draws, tremor
    /// phases, dwell), the camera noise.
    pub seed: u64,
    /// The participant's seed: the person's parameters (the same person across the trials of
    /// a study). None: drawn from `seed`.
    #[serde(default)]
    pub participant_seed: Option<u64>,
    /// The operator's target connector (VI-C: the front-left F).
    pub target: char,
    /// Optionally switch to another connector at a time (s) of the trial.
    pub switch_to: Option<(f64, char)>,
    pub camera_rate_hz: f64,
    pub camera_latency_s: f64,
    /// CAM1 image size (pixels, at most the models' 640 × 480 offscreen buffer).
    #[serde(default = "camera_size")]
    pub camera_size_px: [u32; 2],
    pub camera: CameraModel,
    /// A covered lens: every frame black.
    pub lens_covered: bool,
    /// Gating length l_x = l_y of (8) (m). The paper's 0.06 is for its board; ours has
    /// same-orientation neighbours 30–48 mm apart, and with l = 6 cm the MoE never singles one
    /// out (controller/README.md). Default 0.01: a neighbour 48 mm away keeps a weight of 1e-4.
    #[serde(default = "gating_length")]
    pub gating_length_xy_m: f64,
    pub time_limit_s: f64,
    /// Start: plug this high above the board centre (m).
    pub start_height_m: f64,
    pub calibration: Calibration,
    /// Print a line every 0.25 s of simulated time to stderr (debugging).
    #[serde(default)]
    pub trace: bool,
    /// Render and detect at all (demonstrations without fixtures are recorded without camera).
    #[serde(default = "yes")]
    pub camera_enabled: bool,
    /// Offset of the start pose from above the board centre (m, world x and y).
    #[serde(default)]
    pub start_offset_xy_m: [f64; 2],
    /// Record the remote end-effector path every 10 ms (demonstrations).
    #[serde(default)]
    pub record_path: bool,
    /// Record the forces every 10 ms (figures).
    #[serde(default)]
    pub record_forces: bool,
    /// Write a rerun recording of the trial here (`src/recording.rs`). Output only: it does not
    /// change the trial's numbers.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rrd_path: Option<std::path::PathBuf>,
}

/// The forces at one instant (N), for figures.
#[derive(Debug, Clone, Copy, Serialize)]
pub struct ForceSample {
    pub t_s: f64,
    /// Plug tip height above the board (m).
    pub height_m: f64,
    /// ‖ŵ_VF‖: what the remote robot gets from the fixtures.
    pub fused_n: f64,
    /// ‖w_VS‖ and ‖w_PB‖ of the probabilistic conditions, each fixture alone before the
    /// product (NaN otherwise).
    pub visual_n: f64,
    pub trajectory_n: f64,
    pub contact_n: f64,
    /// ‖hand force‖ on the input device.
    pub hand_n: f64,
}

fn yes() -> bool {
    true
}

fn gating_length() -> f64 {
    0.01
}

fn camera_size() -> [u32; 2] {
    [640, 480]
}

impl Default for TrialConfig {
    fn default() -> Self {
        TrialConfig::new(Condition::ProbMultiModal, 1)
    }
}

impl TrialConfig {
    /// A clear error for values no trial can run with (checked before any work starts).
    pub fn validate(&self) -> Result<(), String> {
        let positive = |name: &str, v: f64| {
            if v.is_finite() && v > 0.0 {
                Ok(())
            } else {
                Err(format!("{name} must be positive and finite, got {v}"))
            }
        };
        positive("time_limit_s", self.time_limit_s)?;
        positive("camera_rate_hz", self.camera_rate_hz)?;
        positive("start_height_m", self.start_height_m)?;
        positive("gating_length_xy_m", self.gating_length_xy_m)?;
        positive("calibration.fitts_b_s_per_bit", self.calibration.fitts_b_s_per_bit)?;
        positive("calibration.align_dwell_s", self.calibration.align_dwell_s)?;
        if !(self.camera_latency_s.is_finite() && self.camera_latency_s >= 0.0) {
            return Err(format!("camera_latency_s must be ≥ 0, got {}", self.camera_latency_s));
        }
        let [w, h] = self.camera_size_px;
        if w == 0 || h == 0 || w > 640 || h > 480 {
            return Err(format!("camera_size_px must be within 1..=640 × 1..=480 (the models' offscreen buffer), got {w} × {h}"));
        }
        let labels: Vec<char> = cubesat::SOCKETS.iter().map(|s| s.label).collect();
        for label in std::iter::once(self.target).chain(self.switch_to.map(|s| s.1)) {
            if !labels.contains(&label) {
                return Err(format!("unknown connector {label:?}: the board has {labels:?}"));
            }
        }
        if !(self.camera.blur_sigma_px.is_finite()
            && self.camera.blur_sigma_px >= 0.0
            && self.camera.noise_sigma.is_finite()
            && self.camera.noise_sigma >= 0.0)
        {
            return Err("camera blur and noise must be ≥ 0".into());
        }
        Ok(())
    }

    pub fn new(condition: Condition, seed: u64) -> TrialConfig {
        TrialConfig {
            condition,
            seed,
            participant_seed: None,
            target: 'F',
            switch_to: None,
            camera_rate_hz: 30.0,
            camera_latency_s: 0.033,
            camera_size_px: camera_size(),
            camera: CameraModel::default(),
            lens_covered: false,
            gating_length_xy_m: gating_length(),
            time_limit_s: 90.0,
            start_height_m: 0.2,
            calibration: Calibration::default(),
            trace: false,
            camera_enabled: true,
            start_offset_xy_m: [0.0, 0.0],
            record_path: false,
            record_forces: false,
            rrd_path: None,
        }
    }
}

/// Mean and worst of a stage's wall-clock cost.
#[derive(Debug, Clone, Copy, Default, Serialize)]
pub struct Cost {
    pub calls: u64,
    pub mean_us: f64,
    pub max_us: f64,
    #[serde(skip)]
    total_us: f64,
}

impl Cost {
    fn add(&mut self, us: f64) {
        self.calls += 1;
        self.total_us += us;
        self.max_us = self.max_us.max(us);
        self.mean_us = self.total_us / self.calls as f64;
    }
    pub fn total_s(&self) -> f64 {
        self.total_us * 1e-6
    }
}

#[derive(Debug, Clone, Default, Serialize)]
pub struct StageCosts {
    pub physics: Cost,
    pub render: Cost,
    pub detection: Cost,
    pub controller: Cost,
}

/// The per-trial metrics.
#[derive(Debug, Clone, Serialize)]
pub struct TrialResult {
    pub condition: Condition,
    pub seed: u64,
    pub success: bool,
    /// Why the trial ended ("inserted", "timeout", "wrong socket E", "simulation: …").
    pub reason: String,
    /// From the plug first 10 cm above the board to successful insertion (s); None if never.
    pub manipulation_time_s: Option<f64>,
    pub sim_time_s: f64,
    /// Final lateral position and angle error of the plug tip against the target socket.
    pub final_position_error_m: f64,
    pub final_angle_error_deg: f64,
    /// Where the plug tip ended (world x, y in m).
    pub final_tip_xy_m: [f64; 2],
    pub peak_contact_force_n: f64,
    pub mean_contact_force_n: f64,
    /// ∫ ‖hand force‖ dt on the input device (N·s): the operator's effort.
    pub effort_n_s: f64,
    pub jams: u32,
    /// Mean force (N) the trajectory fixture adds to the visual one at the target (P = 2 only):
    /// ‖ŵ − w_VS‖ over the last 0.5 s before insertion.
    pub trajectory_force_at_target_n: Option<f64>,
    pub time_to_first_detection_s: Option<f64>,
    pub participant: Participant,
    pub costs: StageCosts,
    pub wall_time_s: f64,
    /// The remote end-effector path (t, pose) every 10 ms during the approach (the trajectory
    /// fixture guides towards the insertion region, Section V), if recorded.
    #[serde(skip)]
    pub path: Vec<(f64, Pose)>,
    /// Forces every 10 ms, if recorded.
    #[serde(skip)]
    pub forces: Vec<ForceSample>,
}

/// Trained trajectory fixtures: towards E for the probabilistic condition (VI-C) and towards F
/// for the ref. [3] baseline ("guided directly to F").
pub struct Fixtures {
    pub towards_e: Option<TrajectoryFixture>,
    pub towards_f: Option<TrajectoryFixture>,
}

fn to_pose(iso: &Isometry3<f64>) -> Pose {
    Pose::new(iso.translation.vector, Quat::from_nalgebra(&iso.rotation))
}

/// Socket body frame → insertion pose of the end effector (the socket site): up by the floor,
/// turned by 180° about x.
pub fn insertion_offset() -> Pose {
    Pose::new(Vector3::new(0.0, 0.0, cubesat::FLOOR_M), Quat::from_axis_angle(&Vector3::x(), std::f64::consts::PI))
}

/// Success: plug tip within the paper's tolerance of the target socket's insertion pose and at
/// ≥ 95% of full depth. Returns (lateral error, angle error, depth fraction).
pub fn insertion_state(ee: &Pose, site: &Pose) -> (f64, f64, f64) {
    let local = site.rotation.inv().rotate(&(ee.position - site.position));
    let lateral = (local.x * local.x + local.y * local.y).sqrt();
    // Site z points into the cavity; the tip is at full depth at local z = 0.
    let depth = (cubesat::CAVITY_DEPTH_M + local.z) / cubesat::CAVITY_DEPTH_M;
    let angle = (site.rotation.inv() * ee.rotation).angle();
    (lateral, angle, depth)
}

fn place_start(sim: &mut Sim, remote: &ArmId, input: &ArmId, height_m: f64, offset_xy_m: [f64; 2]) -> Result<()> {
    sim.reset_to_keyframe("home")?;
    let b = cubesat::BACKPLANE_POS_M;
    let start = Isometry3::from_parts(
        nalgebra::Translation3::new(b[0] + offset_xy_m[0], b[1] + offset_xy_m[1], cubesat::BOARD_TOP_Z_M + height_m),
        nalgebra::UnitQuaternion::from_axis_angle(&Vector3::z_axis(), std::f64::consts::FRAC_PI_2)
            * nalgebra::UnitQuaternion::from_axis_angle(&Vector3::x_axis(), std::f64::consts::PI),
    );
    let q = crate::ik::solve(sim, remote, &start).context("placing the remote arm at the start pose")?;
    sim.set_arm_state(remote, &q, &vfbench_sim::ArmVector::zeros())?;
    sim.set_arm_state(input, &q, &vfbench_sim::ArmVector::zeros())?;
    sim.refresh()?;
    Ok(())
}

/// Runs one trial.
pub fn run_trial(config: &TrialConfig, fixtures: &Fixtures) -> Result<TrialResult> {
    use rand::SeedableRng;
    let wall = Instant::now();
    let scene = vfbench_sim::default_scene_path();
    let mut sim = Sim::load(&scene)?;
    let remote = sim.arm("remote_")?;
    let input = sim.arm("input_")?;
    let cam = sim.camera("cam1")?;
    let plug = sim.body("remote_plug")?;
    let board = sim.body("backplane")?;
    let contact = sim.watch_contacts(plug, board);
    place_start(&mut sim, &remote, &input, config.start_height_m, config.start_offset_xy_m)?;
    let sim = &mut sim;
    let mut renderer = Renderer::new(sim, config.camera_size_px[0], config.camera_size_px[1])?;

    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(config.participant_seed.unwrap_or(config.seed));
    let participant = Participant::sample(&mut rng, &config.calibration);
    let frames = FrameMap {
        remote_from_input: Pose::new(Vector3::from(models::REMOTE_BASE_POS_M) - Vector3::from(models::INPUT_BASE_POS_M), Quat::IDENTITY),
    };
    let mut operator = Operator::new(participant, frames.remote_from_input.inverse(), config.seed.wrapping_mul(0x9E37_79B9_7F4A_7C15));
    let teleop = TeleopParams::default();
    // Fixture forces bounded at 15 N: a fixture that jumps to a wrong target must not yank the arm.
    let mut controller_params = ControllerParams { max_force_n: 15.0, ..Default::default() };
    controller_params.moe.gating_lengths[0] = config.gating_length_xy_m;
    controller_params.moe.gating_lengths[1] = config.gating_length_xy_m;
    let controller = VirtualFixtureController::new(controller_params)?;
    let baseline = BaselineParams::default();
    let mut tracker = Tracker::new(TrackerParams::default());
    let (det_params, multi) = match config.condition {
        Condition::MultiModal => (DetectorParams::single_threshold(DetectorParams::default().nominal_threshold), false),
        _ => (DetectorParams::default(), true),
    };
    let trajectory = match config.condition {
        Condition::ProbMultiModal => fixtures.towards_e.as_ref(),
        Condition::MultiModal => fixtures.towards_f.as_ref(),
        _ => None,
    };
    let mut recorder = match &config.rrd_path {
        Some(path) => Some(crate::recording::Recorder::create(path, sim, trajectory, &serde_json::to_string_pretty(config)?)?),
        None => None,
    };
    let mut last_output: Option<vfbench_controller::fixture::FixtureOutput> = None;
    let socket_pose = |sim: &Sim, label: char| -> Result<Pose> { Ok(to_pose(&sim.site_pose(sim.site(&format!("socket_{label}"))?))) };
    let mut target_label = config.target;
    let mut target_site = socket_pose(sim, target_label)?;
    let all_sites: Vec<(char, Pose)> = cubesat::SOCKETS.iter().map(|s| Ok((s.label, socket_pose(sim, s.label)?))).collect::<Result<_>>()?;
    // The expected target of (18): the board centre at insertion height, supplied externally.
    let b = cubesat::BACKPLANE_POS_M;
    let x_targ = Pose::new(Vector3::new(b[0], b[1], cubesat::BOARD_TOP_Z_M + cubesat::FLOOR_M), target_site.rotation);
    let nominal_vision_target = target_site; // ref. [3]: programmed in advance
    let mut vision_target: Option<Pose> = None;

    let dt = sim.timestep_secs();
    let steps = (config.time_limit_s / dt).round() as u64;
    let capture_period = 1.0 / config.camera_rate_hz.max(1e-3);
    let mut next_capture = 0.0;
    let mut pending: VecDeque<(Frame, Isometry3<f64>)> = VecDeque::new();
    let mut experts: Vec<Gaussian> = Vec::with_capacity(32);
    let mut costs = StageCosts::default();
    let mut cam_rng = rand_chacha::ChaCha8Rng::seed_from_u64(config.seed ^ 0xC0FFEE);
    let mut t_10cm: Option<f64> = None;
    let mut first_detection: Option<f64> = None;
    let mut success_since: Option<f64> = None;
    let (mut peak_contact, mut contact_sum, mut contact_n) = (0.0f64, 0.0f64, 0u64);
    let mut effort = 0.0;
    let mut traj_force: VecDeque<(f64, f64)> = VecDeque::new();
    let mut result_reason = String::from("timeout");
    let mut success = false;
    let mut manipulation_time = None;
    let board_z = cubesat::BOARD_TOP_Z_M;
    let mut switched = false;
    let mut path: Vec<(f64, Pose)> = Vec::new();
    let mut forces: Vec<ForceSample> = Vec::new();

    for _ in 0..steps {
        let t = sim.time_secs();
        if let Some((t_switch, label)) = config.switch_to {
            if !switched && t >= t_switch {
                switched = true;
                target_label = label;
                target_site = socket_pose(sim, label)?;
                operator.switch_target();
            }
        }
        let rs = sim.arm_state(&remote);
        let is = sim.arm_state(&input);
        let x_ee = to_pose(&rs.world_from_ee);
        let x_in = to_pose(&is.world_from_ee);
        let v_r: Vector6<f64> = rs.jacobian_ee * rs.qd;
        if config.record_path && (t * 1000.0).round() as u64 % 10 == 0 && operator.phase == Phase::Approach {
            path.push((t, x_ee));
        }
        let v_i: Vector6<f64> = is.jacobian_ee * is.qd;

        // Camera: capture at the camera rate, deliver after the latency.
        if config.camera_enabled && t + 1e-9 >= next_capture {
            next_capture += capture_period;
            let c0 = Instant::now();
            let mut frame = renderer.render(sim, cam, Channels::Rgb)?;
            if config.lens_covered {
                frame.rgb.iter_mut().for_each(|v| *v = 0);
            }
            costs.render.add(c0.elapsed().as_secs_f64() * 1e6);
            let ee_at_capture = sim.site_pose(remote.ee_site());
            pending.push_back((frame, ee_at_capture));
        }
        while pending.front().map(|f| f.0.time_secs + config.camera_latency_s <= t + 1e-9).unwrap_or(false) {
            let Some((frame, ee_at_capture)) = pending.pop_front() else { break };
            let c0 = Instant::now();
            let mask = ToolMask::new(&frame, &ee_at_capture, 6.0);
            // Wider than the rejection mask: a connector this close to the tool may be rejected,
            // so it does not count as seen-and-missing.
            let hidden = ToolMask::new(&frame, &ee_at_capture, 12.0);
            let dets: Vec<WorldDetection> =
                detect_in_world(&frame, &config.camera, &mut cam_rng, &det_params, housing_top_z_m(), Some(&mask)).unwrap_or_default();
            if let Some(rec) = recorder.as_mut().filter(|r| r.wants_image(frame.time_secs)) {
                let rects: Vec<[(f64, f64); 4]> = dets.iter().flat_map(|d| d.detection.rects.iter().map(|r| r.corners_px)).collect();
                rec.log_image(frame.time_secs, &frame.gray(), [frame.width, frame.height], &rects)?;
            }
            if multi {
                let measurements: Vec<Gaussian> = dets
                    .iter()
                    .filter_map(|d| {
                        let poses: Vec<Pose> = d.samples.iter().map(to_pose).collect();
                        Gaussian::mle(&poses, &MleSettings::default()).ok().map(|e| e.gaussian.right_compose(&insertion_offset()))
                    })
                    .collect();
                // A track counts as missed only if its connector projects well inside the image.
                let cam_from_world = frame.world_from_camera.inverse();
                let k = frame.intrinsics;
                // A connector hidden behind the tool is not missing: its track is kept (up to
                // max_unseen). One that simply left the field of view counts as missed, so the
                // fixtures of connectors no longer seen disappear (Section IV-A).
                let outline = crate::perception::connector_model().outline_m;
                let from_site = insertion_offset().inverse();
                let in_view = |g: &Gaussian| {
                    let socket = g.mean.compose(&from_site);
                    // A 5 × 3 grid over the outline (corners, edges, slot): the tool hides a
                    // connector if it covers any of them.
                    let (c0, c1, c3) = (outline[0], outline[1], outline[3]);
                    let hidden_by_tool = (0..5).any(|i| {
                        (0..3).any(|j| {
                            let local = c0 + (c1 - c0) * (i as f64 / 4.0) + (c3 - c0) * (j as f64 / 2.0);
                            let world = socket.position + socket.rotation.rotate(&local);
                            let p = cam_from_world * nalgebra::Point3::from(world);
                            p.z > 0.0 && k.and_then(|k| k.project(&p.coords)).map(|(u, v)| hidden.covers(u, v)).unwrap_or(false)
                        })
                    });
                    !hidden_by_tool
                };
                tracker.update_with_visibility(&measurements, in_view);
                if first_detection.is_none() && !tracker.tracks().is_empty() {
                    first_detection = Some(t);
                }
            } else {
                // ref. [3]: the one detection nearest the programmed target, if within 15 mm.
                let best = dets
                    .iter()
                    .filter_map(|d| d.samples.first().map(|s| to_pose(s).compose(&insertion_offset())))
                    .map(|p| ((p.position - nominal_vision_target.position).norm(), p))
                    .filter(|(d, _)| *d < 0.015)
                    .min_by(|a, b| a.0.total_cmp(&b.0));
                if config.trace {
                    eprintln!(
                        "      frame: {} detections, best {:?} mm",
                        dets.len(),
                        best.map(|b| (b.0 * 1e3, (b.1.rotation.inv() * target_site.rotation).angle().to_degrees()))
                    );
                }
                if let Some((_, p)) = best {
                    vision_target = Some(p);
                    first_detection.get_or_insert(t);
                }
            }
            costs.detection.add(c0.elapsed().as_secs_f64() * 1e6);
        }

        // Fixtures.
        let c0 = Instant::now();
        let mut w_vf = Vector6::zeros();
        let (mut f_vs, mut f_pb) = (f64::NAN, f64::NAN);
        match config.condition {
            Condition::ProbMultiModal | Condition::ProbVisualServoing => {
                experts.clear();
                experts.extend(tracker.tracks().iter().take(vfbench_controller::moe::MAX_EXPERTS).map(|tr| tr.gaussian));
                let out = controller.tick(&x_ee, &experts, Some(&x_targ), trajectory)?;
                w_vf = out.wrench_world;
                f_vs = out.wrench_vs_world.fixed_rows::<3>(0).norm();
                if trajectory.is_some() {
                    f_pb = out.wrench_pb_world.fixed_rows::<3>(0).norm();
                }
                // Kept for the recording only: a FixtureOutput is a kilobyte to copy every tick.
                if recorder.is_some() {
                    last_output = Some(out);
                }
                if trajectory.is_some() {
                    let lateral = ((x_ee.position - target_site.position).xy()).norm();
                    if lateral < 0.002 && x_ee.position.z - target_site.position.z < 0.02 {
                        let diff = (out.wrench_world - out.wrench_vs_world).fixed_rows::<3>(0).norm();
                        traj_force.push_back((t, diff));
                        while traj_force.front().map(|(tt, _)| *tt < t - 0.5).unwrap_or(false) {
                            traj_force.pop_front();
                        }
                    }
                }
            }
            Condition::MultiModal => {
                let traj_target = trajectory.and_then(|tf| tf.expert(&x_ee).ok()).map(|g| g.mean);
                w_vf = baseline_wrench(&x_ee, vision_target.as_ref(), traj_target.as_ref(), &baseline)?;
                vfbench_controller::fixture::bound_wrench(&mut w_vf, 15.0, 4.0);
            }
            Condition::NoFixture => {}
        }
        costs.controller.add(c0.elapsed().as_secs_f64() * 1e6);

        // Teleoperation and the operator.
        let w = couple(&teleop, &frames, &x_ee, &v_r, &x_in, &v_i, &w_vf)?;
        if config.trace && (t * 1000.0).round() as u64 % 250 == 0 {
            let e = x_ee.position - target_site.position;
            let tilt = x_ee.rotation.rotate(&Vector3::z()).angle(&target_site.rotation.rotate(&Vector3::z())).to_degrees();
            let vision = vision_target.map(|v| (v.rotation.inv() * target_site.rotation).angle().to_degrees()).unwrap_or(f64::NAN);
            eprintln!(
                "t {t:6.2} {:?} ee-target [{:7.2} {:7.2} {:7.2}] mm angle {:6.2} tilt {tilt:5.2} vision {vision:5.2} deg tracks {} w_vf [{:6.2} {:6.2} {:6.2}] coupling [{:6.2} {:6.2} {:6.2}] contact {:.2}",
                operator.phase,
                e.x * 1e3, e.y * 1e3, e.z * 1e3,
                insertion_state(&x_ee, &target_site).1.to_degrees(),
                tracker.tracks().len(),
                w_vf[0], w_vf[1], w_vf[2], w.coupling[0], w.coupling[1], w.coupling[2],
                sim.contact(contact).net_force_n
            );
            let pt = operator.perceived_target().position - target_site.position;
            let c = operator.correction();
            eprintln!(
                "      operator: perceived target [{:6.2} {:6.2}] mm, correction [{:6.2} {:6.2}] mm",
                pt.x * 1e3,
                pt.y * 1e3,
                c.x * 1e3,
                c.y * 1e3
            );
            for tr in tracker.tracks() {
                let d = tr.gaussian.mean.position - target_site.position;
                eprintln!(
                    "      track {} [{:7.2} {:7.2} {:7.2}] mm angle {:6.1} deg hits {} missed {} sd {:.2} mm",
                    tr.id,
                    d.x * 1e3,
                    d.y * 1e3,
                    d.z * 1e3,
                    (target_site.rotation.inv() * tr.gaussian.mean.rotation).angle().to_degrees(),
                    tr.hits,
                    tr.missed,
                    tr.gaussian.cov[(0, 0)].sqrt() * 1e3
                );
            }
        }
        let w_hand = operator.act(&Perception {
            time_secs: t,
            target_truth: &target_site,
            board_z_m: board_z,
            remote_ee: &x_ee,
            input_ee: &x_in,
            input_twist: &v_i,
            felt_wrench: &w.input,
        });
        effort += w_hand.fixed_rows::<3>(0).norm() * dt;
        if let Some(rec) = recorder.as_mut().filter(|r| r.wants_state(t)) {
            rec.log_state(
                sim,
                &crate::recording::StateSample {
                    t_s: t,
                    ee: &x_ee,
                    tracks: tracker.tracks(),
                    moe: last_output.as_ref().and_then(|o| o.moe.as_ref()),
                    fused_wrench: &w_vf,
                    fused_cov: last_output.as_ref().and_then(|o| o.fused_cov.as_ref()),
                    visual_n: f_vs,
                    trajectory_n: f_pb,
                    contact_n: sim.contact(contact).net_force_n,
                    hand_n: w_hand.fixed_rows::<3>(0).norm(),
                },
            )?;
        }
        if config.record_forces && (t * 1000.0).round() as u64 % 10 == 0 {
            forces.push(ForceSample {
                t_s: t,
                height_m: x_ee.position.z - board_z,
                fused_n: w_vf.fixed_rows::<3>(0).norm(),
                visual_n: f_vs,
                trajectory_n: f_pb,
                contact_n: sim.contact(contact).net_force_n,
                hand_n: w_hand.fixed_rows::<3>(0).norm(),
            });
        }
        let tau_r = rs.bias_torque + joint_torques(&rs.jacobian_ee, &w.remote, &rs.qd, 2.0);
        let tau_i = is.bias_torque + joint_torques(&is.jacobian_ee, &(w.input + w_hand), &is.qd, 2.0);
        sim.set_arm_torque(&remote, &tau_r)?;
        sim.set_arm_torque(&input, &tau_i)?;
        let c0 = Instant::now();
        if let Err(e) = sim.step() {
            result_reason = format!("simulation: {e}");
            break;
        }
        costs.physics.add(c0.elapsed().as_secs_f64() * 1e6);

        // Metrics and the end of the trial (ground truth, never seen by the operator).
        let reading = sim.contact(contact);
        peak_contact = peak_contact.max(reading.net_force_n);
        contact_sum += reading.net_force_n;
        contact_n += 1;
        let height = x_ee.position.z - board_z;
        if t_10cm.is_none() && height <= 0.10 {
            t_10cm = Some(t);
        }
        let (lateral, angle, depth) = insertion_state(&x_ee, &target_site);
        if depth >= 0.95 && lateral <= 0.7e-3 && angle <= 4f64.to_radians() {
            let since = *success_since.get_or_insert(t);
            if t - since >= 0.1 {
                success = true;
                result_reason = "inserted".into();
                manipulation_time = t_10cm.map(|t0| t - t0);
                break;
            }
        } else {
            success_since = None;
        }
        for (label, site) in &all_sites {
            if *label != target_label {
                let (l, _, d) = insertion_state(&x_ee, site);
                if d >= 0.95 && l <= 1e-3 {
                    result_reason = format!("wrong socket {label}");
                }
            }
        }
        if result_reason.starts_with("wrong socket") {
            break;
        }
        if operator.phase == Phase::Holding && operator.jams > 12 {
            result_reason = "gave up after 12 jams".into();
            break;
        }
    }
    if let Some(rec) = recorder {
        rec.finish()?;
    }
    let rs = sim.arm_state(&remote);
    let final_tip = rs.world_from_ee.translation.vector;
    let (lateral, angle, _) = insertion_state(&to_pose(&rs.world_from_ee), &target_site);
    Ok(TrialResult {
        condition: config.condition,
        seed: config.seed,
        success,
        reason: result_reason,
        manipulation_time_s: manipulation_time,
        sim_time_s: sim.time_secs(),
        final_position_error_m: lateral,
        final_angle_error_deg: angle.to_degrees(),
        final_tip_xy_m: [final_tip.x, final_tip.y],
        peak_contact_force_n: peak_contact,
        mean_contact_force_n: if contact_n > 0 { contact_sum / contact_n as f64 } else { 0.0 },
        effort_n_s: effort,
        jams: operator.jams,
        trajectory_force_at_target_n: if traj_force.is_empty() {
            None
        } else {
            Some(traj_force.iter().map(|(_, f)| f).sum::<f64>() / traj_force.len() as f64)
        },
        time_to_first_detection_s: first_detection,
        participant,
        costs,
        wall_time_s: wall.elapsed().as_secs_f64(),
        path,
        forces,
    })
}
