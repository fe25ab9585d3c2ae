//! What a trial is: its condition, its two seeds and its settings ([`TrialConfig`]); and what is
//! observed of it without changing its numbers ([`Outputs`]).
//!
//! A study's template of every trial is a [`TrialSettings`]: the study sets the condition and
//! the seeds per trial and copies nothing else.

use serde::{Deserialize, Serialize};
use vfbench_sim::models::cubesat;

use crate::camera::CameraModel;
use crate::condition::Condition;
use crate::operator::{Calibration, Population};
use crate::ranges::{self, ConfigError};

/// Upper bound of the camera image (pixels): the models' offscreen buffer.
pub const MAX_CAMERA_SIZE_PX: [u32; 2] = [640, 480];

/// The radius of the disc the default start is drawn in (m): operator v3's randomised start
/// (trial/src/operator/README.md), so that the approach is not the same movement every trial.
pub const DEFAULT_START_SPREAD_M: f64 = 0.05;

/// One trial: a condition, the seeds, the settings.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TrialConfig {
    /// The fixture design.
    pub condition: Condition,
    /// The trial's seed: the operator's moment-to-moment noise (the looks' errors, motor
    /// noise, tremor phases) and the camera noise (`seeds.rs`).
    pub seed: u64,
    /// The participant's seed: the person's parameters (the same person across the trials of a
    /// study). None: drawn from `seed`.
    #[serde(default)]
    pub participant_seed: Option<u64>,
    /// Every setting of the trial.
    #[serde(default)]
    pub settings: TrialSettings,
}

/// Everything a trial depends on besides its condition and seeds. Missing fields of a
/// configuration file take the defaults.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct TrialSettings {
    /// The operator's target connector (VI-C: the front-left F).
    pub target: char,
    /// Optionally switch to another connector at a time (s) of the trial …
    pub switch_to: Option<(f64, char)>,
    /// … then, or at the operator's first arrival above their target after it.
    pub switch_trigger: SwitchTrigger,
    /// CAM1's frame rate (Hz).
    pub camera_rate_hz: f64,
    /// CAM1's delay from capture to delivery (s).
    pub camera_latency_s: f64,
    /// CAM1 image size (pixels, at most [`MAX_CAMERA_SIZE_PX`]).
    pub camera_size_px: [u32; 2],
    /// The camera model (blur, noise).
    pub camera: CameraModel,
    /// A covered lens: every frame black.
    pub lens_covered: bool,
    /// Gating length l_x = l_y of (8) (m). The paper's 0.06 is for its board; ours has
    /// same-orientation neighbours 30–48 mm apart, and with l = 6 cm the MoE never singles one
    /// out (controller/README.md). Default 0.01: a neighbour 48 mm away keeps a weight of 1e-4.
    pub gating_length_xy_m: f64,
    /// The trial ends as a failure after this much simulated time (s).
    pub time_limit_s: f64,
    /// Start: plug this high above the board centre (m).
    pub start_height_m: f64,
    /// Offset of the start pose from above the board centre (m, world x and y).
    pub start_offset_xy_m: [f64; 2],
    /// Randomised starts: each trial's start is moved from `start_offset_xy_m` by a point drawn
    /// uniformly in a disc of this radius (m; `seeds::Stream::Start` of the trial seed). Default
    /// 5 cm (operator v3); 0 (operator v2): every trial starts at the same pose.
    pub start_spread_m: f64,
    /// The operator's calibrated parameters.
    pub calibration: Calibration,
    /// Who the operators are: the ranges their parameters are drawn from (`population.rs`).
    pub population: Population,
    /// What the input device feeds back to the hand (controller/src/teleop.rs): the coupling
    /// force (default) or (2) read literally.
    pub feedback: CouplingFeedback,
    /// What the detector believes of the board's height and of CAM1's pose, against the truth
    /// (default exact).
    pub camera_calibration_error: CalibrationError,
    /// Corrupted detections at stated rates (default none).
    pub corruption: Corruption,
    /// The parameters of the designs that have their own (`designs/`).
    pub designs: crate::designs::DesignParams,
    /// Render and detect at all (demonstrations without fixtures are recorded without camera).
    pub camera_enabled: bool,
    /// The scene's lights during the trial (`detector_eval::Lighting`; default as written).
    pub lighting: crate::lighting::Lighting,
    /// How the operator perceives: `console-views` (operator v3, the default: readings of the
    /// console's views) or `error-model` (operator v2, retired).
    pub operator_perception: crate::operator::PerceptionMode,
    /// Which Fitts' law the operators move by (`operator/motor.rs`): `literature` (operator v3,
    /// the default: MacKenzie & Ware 1993 with the console's lag) or `fitted-fitts` (operator
    /// v2: the calibrated slope).
    pub operator_motor: crate::operator::MotorModel,
    /// Which trained trajectory fixtures the trial's design uses (`fixture_sets.rs`): 0 (the
    /// default) the pair committed at models/fixtures/, k the pair at models/fixtures/sets/k/.
    /// A study spreading its participants over sets sets it per trial.
    pub trajectory_fixture_set: u32,
    /// Which tracked connectors get a fixture (`vfbench_controller::tracking::Confirmation`):
    /// `first-detection` (the paper's, the default), or a confirmation rule.
    pub track_confirmation: TrackConfirmation,
    /// A Mahalanobis gate for associating a detection with a track (χ², 6 degrees of freedom;
    /// `vfbench_controller::tracking::TrackerParams::gate_chi2`): none (the paper's distance
    /// gate only, the default), or a bound such as 22.5 (χ²₆ at 0.999).
    pub track_gate_chi2: Option<f64>,
    /// A communication link between the input device and the remote robot (`link.rs`): none
    /// (the default, the undelayed coupling), or a delayed, jittery, lossy link and the coupling
    /// that keeps it stable.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub link: Option<crate::link::LinkSettings>,
    /// Nobody holds the input device for the whole trial (the follow-up's full automation,
    /// `Episode::release_handle` from the first tick): the operator's wrench is zero, the
    /// fixtures move the remote robot alone. Default false (the operator holds it).
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub hands_off: bool,
    /// Over a link, the operators lower their on-line correction's gain to keep its phase
    /// margin (McRuer and Jex's crossover model; `operator/hand.rs`). Default false (the gain
    /// the participant has without a link, whatever the delay).
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub operator_delay_adaptation: bool,
}

/// When a tracked connector counts as one and gets a fixture, as a setting. The paper's rule is
/// the default; the others are named variants (radar and vision tracking's confirmation):
/// `{"m-of-n": {"m": 3, "n": 5}}`, `{"score": {"p_detect": 0.9, "p_false_alarm": 0.003,
/// "confirm_llr": 8, "delete_llr": -1}}`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, Default)]
#[serde(rename_all = "kebab-case", deny_unknown_fields)]
pub enum TrackConfirmation {
    /// Every track from its first detection (Section IV-A).
    #[default]
    FirstDetection,
    /// M of the last N frames' updates associated a detection (N ≤ 32).
    MOfN {
        /// Hits needed …
        m: u32,
        /// … within this many updates.
        n: u32,
    },
    /// The track's log-likelihood ratio reaches `confirm_llr`.
    Score {
        /// P_d.
        p_detect: f64,
        /// P_fa.
        p_false_alarm: f64,
        /// Confirmed at this score.
        confirm_llr: f64,
        /// A tentative track below this is deleted.
        delete_llr: f64,
    },
}

impl TrackConfirmation {
    /// The tracker's rule.
    pub fn rule(&self) -> vfbench_controller::tracking::Confirmation {
        use vfbench_controller::tracking::Confirmation;
        match *self {
            TrackConfirmation::FirstDetection => Confirmation::FirstDetection,
            TrackConfirmation::MOfN { m, n } => Confirmation::MOfN { m, n },
            TrackConfirmation::Score { p_detect, p_false_alarm, confirm_llr, delete_llr } => {
                Confirmation::Score { p_detect, p_false_alarm, confirm_llr, delete_llr }
            }
        }
    }
}

impl Default for TrialSettings {
    fn default() -> Self {
        TrialSettings {
            target: 'F',
            switch_to: None,
            switch_trigger: SwitchTrigger::Time,
            camera_rate_hz: 30.0,
            camera_latency_s: 0.033,
            camera_size_px: MAX_CAMERA_SIZE_PX,
            camera: CameraModel::default(),
            lens_covered: false,
            gating_length_xy_m: 0.01,
            time_limit_s: 90.0,
            start_height_m: 0.2,
            start_offset_xy_m: [0.0, 0.0],
            start_spread_m: DEFAULT_START_SPREAD_M,
            calibration: Calibration::default(),
            population: Population::default(),
            feedback: CouplingFeedback::Coupling,
            designs: crate::designs::DesignParams::default(),
            corruption: Corruption::default(),
            camera_calibration_error: CalibrationError::default(),
            camera_enabled: true,
            lighting: crate::lighting::Lighting::Nominal,
            operator_perception: crate::operator::PerceptionMode::ConsoleViews,
            operator_motor: crate::operator::MotorModel::Literature,
            trajectory_fixture_set: 0,
            track_confirmation: TrackConfirmation::FirstDetection,
            track_gate_chi2: None,
            link: None,
            hands_off: false,
            operator_delay_adaptation: false,
        }
    }
}

/// A calibration error of the camera model: the detector intersects its rays with a board top
/// `board_height_m` higher than the true one, and believes CAM1 at its true pose composed with
/// this offset (camera frame: position in m, rotation as x-y-z Euler angles in degrees). The
/// paper's detector takes both as exact; so does the default.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, Default)]
#[serde(default, deny_unknown_fields)]
pub struct CalibrationError {
    /// The board believed this much higher than it is (m).
    pub board_height_m: f64,
    /// CAM1 believed at its true pose moved by this (m, camera frame).
    pub camera_position_m: [f64; 3],
    /// … and turned by these angles (deg, about the camera's x, y, z).
    pub camera_rotation_deg: [f64; 3],
}

impl CalibrationError {
    /// true_camera_from_believed_camera.
    pub fn offset(&self) -> nalgebra::Isometry3<f64> {
        let [rx, ry, rz] = self.camera_rotation_deg.map(f64::to_radians);
        let [x, y, z] = self.camera_position_m;
        nalgebra::Isometry3::from_parts(nalgebra::Translation3::new(x, y, z), nalgebra::UnitQuaternion::from_euler_angles(rx, ry, rz))
    }
}

/// Detections corrupted on purpose, to measure what a design does when perception fails (the
/// sweeps of robustness). Each delivered frame independently: with `missed_frame_rate` the
/// detector's result is dropped (the frame shows nothing), with `false_positive_rate` a phantom
/// connector is added, uniform over the board's top (±40 mm × ±35 mm around its centre, where the
/// six sockets are), with a socket's yaw (±90°) and a sample spread of 0.2 mm. Zero rates draw
/// nothing: the other streams, and every number, stay as without corruption.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, Default)]
#[serde(default, deny_unknown_fields)]
pub struct Corruption {
    /// The probability that a delivered frame's detections are all lost.
    pub missed_frame_rate: f64,
    /// The probability that a frame gains one phantom connector.
    pub false_positive_rate: f64,
}

/// When a switch of target (`TrialSettings::switch_to`) happens.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "kebab-case")]
pub enum SwitchTrigger {
    /// At the switch time.
    #[default]
    Time,
    /// At the first instant at or after the switch time when the operator has arrived above
    /// their target and begun to align: a change of mind near the board, the switch the
    /// paper's users made (VI-C).
    Arrival,
}

/// What (2) feeds back to the hand (`vfbench_controller::teleop::Feedback`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "kebab-case")]
pub enum CouplingFeedback {
    /// The position-computed coupling force: the hand feels the fixture (the study's setting).
    #[default]
    Coupling,
    /// −α Ad_ir w_ee,remote with the fixture inside w_ee,remote: (2) read literally.
    RemoteWrench,
}

impl CouplingFeedback {
    /// The controller's feedback law for this setting.
    pub fn teleop(self) -> vfbench_controller::teleop::Feedback {
        match self {
            CouplingFeedback::Coupling => vfbench_controller::teleop::Feedback::Coupling,
            CouplingFeedback::RemoteWrench => vfbench_controller::teleop::Feedback::RemoteWrench,
        }
    }
}

/// What is observed of a trial. None of it changes the trial's numbers (tested).
#[derive(Debug, Clone, Default)]
pub struct Outputs {
    /// Log a state line every [`crate::trace::PERIOD_S`] of simulated time (target
    /// `vfbench_trial::trace`, level debug).
    pub trace: bool,
    /// Keep the remote end-effector path every 10 ms of the approach (demonstrations).
    pub record_path: bool,
    /// Keep the forces every 10 ms (the report's forces figure).
    pub record_forces: bool,
    /// Write a rerun recording of the trial here (`recording/`).
    pub rrd_path: Option<std::path::PathBuf>,
    /// End the recording at this simulated time (s); the trial runs on. A viewer opened on the
    /// file shows this moment (the layout follows the data's end).
    pub rrd_until_s: Option<f64>,
}

impl TrialConfig {
    /// A trial of `condition` with default settings.
    pub fn new(condition: Condition, seed: u64) -> TrialConfig {
        TrialConfig { condition, seed, participant_seed: None, settings: TrialSettings::default() }
    }

    /// The seed of the participant's parameters.
    pub fn participant_seed(&self) -> u64 {
        self.participant_seed.unwrap_or(self.seed)
    }
}

impl Default for TrialConfig {
    fn default() -> Self {
        TrialConfig::new(Condition::ProbMultiModal, 1)
    }
}

impl TrialSettings {
    /// A clear error for values no trial can run with (checked before any work starts): every
    /// number against its range in `ranges.rs`, then what must hold together.
    pub fn validate(&self) -> Result<(), ConfigError> {
        ranges::TIME_LIMIT_S.check(self.time_limit_s)?;
        ranges::CAMERA_RATE_HZ.check(self.camera_rate_hz)?;
        ranges::CAMERA_LATENCY_S.check(self.camera_latency_s)?;
        ranges::START_HEIGHT_M.check(self.start_height_m)?;
        ranges::START_OFFSET_XY_M.check_each(&self.start_offset_xy_m)?;
        ranges::START_SPREAD_M.check(self.start_spread_m)?;
        ranges::GATING_LENGTH_XY_M.check(self.gating_length_xy_m)?;
        ranges::FITTS_B_S_PER_BIT.check(self.calibration.fitts_b_s_per_bit)?;
        ranges::LOOK_DWELL_S.check(self.calibration.look_dwell_s)?;
        ranges::BLUR_SIGMA_PX.check(self.camera.blur_sigma_px)?;
        ranges::NOISE_SIGMA.check(self.camera.noise_sigma)?;
        self.population.validate()?;
        let e = &self.camera_calibration_error;
        ranges::BOARD_HEIGHT_ERROR_M.check(e.board_height_m)?;
        ranges::CAMERA_POSITION_ERROR_M.check_each(&e.camera_position_m)?;
        ranges::CAMERA_ROTATION_ERROR_DEG.check_each(&e.camera_rotation_deg)?;
        ranges::MISSED_FRAME_RATE.check(self.corruption.missed_frame_rate)?;
        ranges::FALSE_POSITIVE_RATE.check(self.corruption.false_positive_rate)?;
        self.designs.validate()?;
        if self.trajectory_fixture_set > ranges::MAX_FIXTURE_SETS {
            return Err(ConfigError::invalid(
                "trial.trajectory_fixture_set",
                format!("must be within 0..={} (0: the committed fixtures), got {}", ranges::MAX_FIXTURE_SETS, self.trajectory_fixture_set),
            ));
        }
        if let Some(g) = self.track_gate_chi2 {
            if !(g.is_finite() && g > 0.0) {
                return Err(ConfigError::invalid(
                    "trial.track_gate_chi2",
                    format!("must be a positive number (χ², 6 degrees of freedom), got {g}"),
                ));
            }
        }
        if let Some(link) = &self.link {
            link.validate()?;
        }
        if !self.track_confirmation.rule().is_valid() {
            return Err(ConfigError::invalid(
                "trial.track_confirmation",
                format!(
                    "{:?}: m-of-n needs 1 ≤ m ≤ n ≤ 32; score needs 0 < p_false_alarm < p_detect < 1 and finite delete_llr < confirm_llr",
                    self.track_confirmation
                ),
            ));
        }
        let [w, h] = self.camera_size_px;
        let [max_w, max_h] = MAX_CAMERA_SIZE_PX;
        if w == 0 || h == 0 || w > max_w || h > max_h {
            return Err(ConfigError::invalid(
                "trial.camera_size_px",
                format!("must be within 1..={max_w} × 1..={max_h} px (the models' offscreen buffer), got {w} × {h}"),
            ));
        }
        let labels: Vec<char> = cubesat::SOCKETS.iter().map(|s| s.label).collect();
        for (path, label) in std::iter::once(("trial.target", self.target)).chain(self.switch_to.map(|s| ("trial.switch_to", s.1))) {
            if !labels.contains(&label) {
                return Err(ConfigError::invalid(path, format!("unknown connector {label:?}: the board has {labels:?}")));
            }
        }
        if let Some((t, _)) = self.switch_to {
            if !(t.is_finite() && t >= 0.0) {
                return Err(ConfigError::invalid("trial.switch_to", format!("the switch time must be ≥ 0 s, got {t}")));
            }
        }
        Ok(())
    }
}
