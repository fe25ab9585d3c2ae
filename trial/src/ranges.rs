//! The valid range of every numeric trial setting, in one table ([`RANGES`]), and the one error
//! a bad setting gives ([`ConfigError`]: the setting's path, its bounds and unit, the value).
//!
//! A path is the setting's place in a study configuration (`trial.time_limit_s`), the same
//! path `vfbench sweep --vary` and `vfbench tune` name; an element of a list is `path[i]`. The
//! bounds are physical or practical limits far above any study's values, low enough that a
//! typo cannot allocate gigabytes or run for days. `TrialSettings::validate` checks every
//! setting against its entry; `vfbench tune` refuses a search box outside it.

/// A setting's valid values: `low ≤ v ≤ high` (or `low < v` where `low_open`), of `|v|` where
/// `absolute` (offsets and errors of either sign).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Range {
    /// The setting's path (`trial.…`).
    pub path: &'static str,
    /// Lower bound.
    pub low: f64,
    /// Whether the lower bound is excluded.
    pub low_open: bool,
    /// Upper bound (included).
    pub high: f64,
    /// Unit, for messages.
    pub unit: &'static str,
    /// Whether the bounds are on |v|.
    pub absolute: bool,
}

/// Why a configuration cannot run.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ConfigError {
    /// A number outside its range (or not finite).
    #[error("{path} must be within {interval} {unit}, got {value}")]
    OutOfRange {
        /// The setting.
        path: String,
        /// Its valid interval, as written.
        interval: String,
        /// Its unit.
        unit: &'static str,
        /// The value given.
        value: f64,
    },
    /// Settings that are each valid but not together, or a value that is not a number.
    #[error("{path}: {reason}")]
    Invalid {
        /// The setting.
        path: String,
        /// Why it cannot be.
        reason: String,
    },
}

impl ConfigError {
    /// An error of the setting at `path`.
    pub fn invalid(path: impl Into<String>, reason: impl Into<String>) -> ConfigError {
        ConfigError::Invalid { path: path.into(), reason: reason.into() }
    }

    /// The setting's path.
    pub fn path(&self) -> &str {
        match self {
            ConfigError::OutOfRange { path, .. } | ConfigError::Invalid { path, .. } => path,
        }
    }
}

impl Range {
    const fn open(path: &'static str, high: f64, unit: &'static str) -> Range {
        Range { path, low: 0.0, low_open: true, high, unit, absolute: false }
    }
    const fn closed(path: &'static str, high: f64, unit: &'static str) -> Range {
        Range { path, low: 0.0, low_open: false, high, unit, absolute: false }
    }
    const fn absolute(path: &'static str, high: f64, unit: &'static str) -> Range {
        Range { path, low: 0.0, low_open: false, high, unit, absolute: true }
    }

    /// Whether `value` is valid (a NaN or an infinity never is).
    pub fn contains(&self, value: f64) -> bool {
        let v = if self.absolute { value.abs() } else { value };
        let low_ok = if self.low_open { v > self.low } else { v >= self.low };
        v.is_finite() && low_ok && v <= self.high
    }

    /// The range as written in errors: `(0, 3600]`, or `|v| ≤ 0.2`.
    pub fn interval(&self) -> String {
        if self.absolute {
            format!("|v| ≤ {}", self.high)
        } else {
            format!("{}{}, {}]", if self.low_open { "(" } else { "[" }, self.low, self.high)
        }
    }

    /// `Ok` when `value` is valid, else the error naming the path, bounds and unit.
    pub fn check(&self, value: f64) -> Result<(), ConfigError> {
        self.check_at(self.path, value)
    }

    /// [`Range::check`] for the setting at `path` (an element `path[i]`, or a population's
    /// field under its own name).
    pub fn check_at(&self, path: &str, value: f64) -> Result<(), ConfigError> {
        if self.contains(value) {
            Ok(())
        } else {
            Err(ConfigError::OutOfRange { path: path.to_string(), interval: self.interval(), unit: self.unit, value })
        }
    }

    /// Every element of `values`, each as `path[i]`.
    pub fn check_each(&self, values: &[f64]) -> Result<(), ConfigError> {
        for (i, v) in values.iter().enumerate() {
            self.check_at(&format!("{}[{i}]", self.path), *v)?;
        }
        Ok(())
    }
}

/// Trajectory fixture sets at most (`fixture_sets.rs`; a study of the field would train a
/// handful): sets 0–9 keep their demonstration seeds apart (`demos::demo_seed_base`: 1000 per
/// set from 10 000 towards E and from 20 000 towards F).
pub const MAX_FIXTURE_SETS: u32 = 9;

/// A trial's simulated time limit.
pub const TIME_LIMIT_S: Range = Range::open("trial.time_limit_s", 3600.0, "s");
/// CAM1's frame rate.
pub const CAMERA_RATE_HZ: Range = Range::open("trial.camera_rate_hz", 1000.0, "Hz");
/// CAM1's delay.
pub const CAMERA_LATENCY_S: Range = Range::closed("trial.camera_latency_s", 10.0, "s");
/// The start height above the board.
pub const START_HEIGHT_M: Range = Range::open("trial.start_height_m", 0.5, "m");
/// The start's offset from above the board's centre.
pub const START_OFFSET_XY_M: Range = Range::absolute("trial.start_offset_xy_m", 0.2, "m");
/// The radius of randomised starts: at most the offsets' own bound.
pub const START_SPREAD_M: Range = Range::closed("trial.start_spread_m", 0.2, "m");
/// The gating length l_x = l_y of (8).
pub const GATING_LENGTH_XY_M: Range = Range::open("trial.gating_length_xy_m", 1.0, "m");
/// Operator v2's calibrated Fitts slope.
pub const FITTS_B_S_PER_BIT: Range = Range::open("trial.calibration.fitts_b_s_per_bit", 10.0, "s/bit");
/// The look dwell (operator v3's calibrated number).
pub const LOOK_DWELL_S: Range = Range::closed("trial.calibration.look_dwell_s", 10.0, "s");
/// The camera model's blur.
pub const BLUR_SIGMA_PX: Range = Range::closed("trial.camera.blur_sigma_px", 20.0, "px");
/// At most 32 grey levels: Algorithm 1 then takes 15 ms per frame, 29 ms with the largest blur
/// (within one camera period); each doubling past it costs about eightfold (64: 0.27 s per
/// frame; [`crate::cost`]).
pub const NOISE_SIGMA: Range = Range::closed("trial.camera.noise_sigma", 32.0, "grey levels");
/// The calibration error of the board's height.
pub const BOARD_HEIGHT_ERROR_M: Range = Range::absolute("trial.camera_calibration_error.board_height_m", 0.05, "m");
/// … of CAM1's position.
pub const CAMERA_POSITION_ERROR_M: Range = Range::absolute("trial.camera_calibration_error.camera_position_m", 0.05, "m");
/// … of CAM1's rotation.
pub const CAMERA_ROTATION_ERROR_DEG: Range = Range::absolute("trial.camera_calibration_error.camera_rotation_deg", 10.0, "°");
/// The probability of a missed frame.
pub const MISSED_FRAME_RATE: Range = Range::closed("trial.corruption.missed_frame_rate", 1.0, "(a probability)");
/// The probability of a phantom per frame.
pub const FALSE_POSITIVE_RATE: Range = Range::closed("trial.corruption.false_positive_rate", 1.0, "(a probability)");
/// κ of (11) may be zero or negative (every precision above it stiffens).
pub const KAPPA: Range = Range::absolute("trial.designs.paper.kappa", 1e12, "");
/// η of (11) must ramp upwards.
pub const ETA: Range = Range::open("trial.designs.paper.eta", 1.0, "");
/// The unseen-target hypothesis' weight h_∅ (`vfbench_controller::moe::UnseenTargetParams`): a
/// weight against gates that are at most 1.
pub const UNSEEN_TARGET_WEIGHT: Range = Range::open("trial.designs.paper.unseen_target_weight", 1.0, "");
/// A design's spring: far above the paper's K of 1500 N/m and 20 N·m/rad.
pub const K_TRANSLATION_N_PER_M: f64 = 1e5;
/// … and rotation (N·m/rad).
pub const K_ROTATION_NM_PER_RAD: f64 = 1e3;
/// ref. [15]'s scale length.
pub const SCALE_LENGTH_M: Range = Range::open("trial.designs.scaled_sum.scale_length_m", 1.0, "m");
/// ref. [7]'s tank.
pub const TANK_J: Range = Range::closed("trial.designs.hard_switch.tank_max_j", 100.0, "J");
/// ref. [7]'s switching hysteresis.
pub const HYSTERESIS_M: Range = Range::closed("trial.designs.hard_switch.hysteresis_m", 0.1, "m");
/// ref. [2]'s memory of the likelihood.
pub const MEMORY_S: Range = Range::closed("trial.designs.likelihood_library.memory_s", 60.0, "s");
/// ref. [2]'s fade distance.
pub const FADE_M: Range = Range::closed("trial.designs.likelihood_library.fade_m", 0.2, "m");

/// The follow-up's automation speed ẋ_aut (36): up to a fast hand's.
pub const AUTOMATION_SPEED_M_PER_S: Range = Range::open("trial.designs.automated_trajectory.speed_m_per_s", 0.5, "m/s");
/// … and its velocity controller's damping D (32).
pub const AUTOMATION_DAMPING_N_S_PER_M: Range = Range::open("trial.designs.automated_trajectory.damping_n_s_per_m", 1e3, "N·s/m");

/// The designs with a spring of their own (`trial.designs.NAME`), each checked by [`stiffness_ranges`].
pub const DESIGNS_WITH_SPRINGS: [&str; 5] =
    ["constant_stiffness", "hard_switch", "likelihood_library", "scaled_sum", "automated_trajectory"];

/// The spring constants of the design `design` (`trial.designs.NAME`).
pub fn stiffness_ranges(design: &'static str) -> Option<[Range; 2]> {
    let (t, r) = match design {
        "constant_stiffness" => {
            ("trial.designs.constant_stiffness.k_translation_n_per_m", "trial.designs.constant_stiffness.k_rotation_nm_per_rad")
        }
        "hard_switch" => ("trial.designs.hard_switch.k_translation_n_per_m", "trial.designs.hard_switch.k_rotation_nm_per_rad"),
        "likelihood_library" => {
            ("trial.designs.likelihood_library.k_translation_n_per_m", "trial.designs.likelihood_library.k_rotation_nm_per_rad")
        }
        "scaled_sum" => ("trial.designs.scaled_sum.k_translation_n_per_m", "trial.designs.scaled_sum.k_rotation_nm_per_rad"),
        "automated_trajectory" => {
            ("trial.designs.automated_trajectory.k_translation_n_per_m", "trial.designs.automated_trajectory.k_rotation_nm_per_rad")
        }
        _ => return None,
    };
    Some([Range::open(t, K_TRANSLATION_N_PER_M, "N/m"), Range::open(r, K_ROTATION_NM_PER_RAD, "N·m/rad")])
}

/// Every numeric trial setting with a range (the designs' springs through [`stiffness_ranges`]).
pub const RANGES: &[Range] = &[
    TIME_LIMIT_S,
    CAMERA_RATE_HZ,
    CAMERA_LATENCY_S,
    START_HEIGHT_M,
    START_OFFSET_XY_M,
    START_SPREAD_M,
    GATING_LENGTH_XY_M,
    FITTS_B_S_PER_BIT,
    LOOK_DWELL_S,
    BLUR_SIGMA_PX,
    NOISE_SIGMA,
    BOARD_HEIGHT_ERROR_M,
    CAMERA_POSITION_ERROR_M,
    CAMERA_ROTATION_ERROR_DEG,
    MISSED_FRAME_RATE,
    FALSE_POSITIVE_RATE,
    KAPPA,
    ETA,
    SCALE_LENGTH_M,
    TANK_J,
    HYSTERESIS_M,
    MEMORY_S,
    FADE_M,
    AUTOMATION_SPEED_M_PER_S,
    AUTOMATION_DAMPING_N_S_PER_M,
];

/// The numeric settings that are off (none) by default, with the range of their value when set.
pub const OPTIONAL: &[Range] = &[UNSEEN_TARGET_WEIGHT];

/// The range of the setting at `path` (an element `path[i]` has its list's range), if the
/// table has one.
pub fn of(path: &str) -> Option<Range> {
    let base = path.split_once('[').map_or(path, |(b, _)| b);
    RANGES
        .iter()
        .chain(OPTIONAL)
        .copied()
        .find(|r| r.path == base)
        .or_else(|| DESIGNS_WITH_SPRINGS.into_iter().filter_map(stiffness_ranges).flatten().find(|r| r.path == base))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn open_closed_and_absolute_bounds_are_as_written() {
        assert!(!TIME_LIMIT_S.contains(0.0) && TIME_LIMIT_S.contains(1e-9) && TIME_LIMIT_S.contains(3600.0));
        assert!(!TIME_LIMIT_S.contains(3600.0 + 1e-6) && !TIME_LIMIT_S.contains(f64::NAN) && !TIME_LIMIT_S.contains(f64::INFINITY));
        assert!(CAMERA_LATENCY_S.contains(0.0) && !CAMERA_LATENCY_S.contains(-1e-12));
        assert!(START_OFFSET_XY_M.contains(-0.2) && START_OFFSET_XY_M.contains(0.2) && !START_OFFSET_XY_M.contains(-0.21));
        let e = TIME_LIMIT_S.check(-1.0).unwrap_err();
        assert_eq!(e.to_string(), "trial.time_limit_s must be within (0, 3600] s, got -1");
        assert_eq!(START_OFFSET_XY_M.check_each(&[0.0, 0.3]).unwrap_err().path(), "trial.start_offset_xy_m[1]");
    }

    #[test]
    fn every_path_is_a_setting_of_the_default_configuration_and_its_default_is_valid() {
        // The default trial settings as a study configuration's `trial` (serde, not this table).
        let trial = serde_json::to_value(crate::TrialSettings::default()).unwrap();
        let mut paths: Vec<Range> = RANGES.to_vec();
        for d in DESIGNS_WITH_SPRINGS {
            paths.extend(stiffness_ranges(d).unwrap());
        }
        for r in paths {
            let mut node = &trial;
            for key in r.path.strip_prefix("trial.").unwrap().split('.') {
                node = node.get(key).unwrap_or_else(|| panic!("{} is not a trial setting", r.path));
            }
            let values: Vec<f64> = match node {
                serde_json::Value::Array(a) => a.iter().map(|v| v.as_f64().unwrap()).collect(),
                v => vec![v.as_f64().unwrap_or_else(|| panic!("{} is not a number", r.path))],
            };
            for v in values {
                assert!(r.contains(v), "{}: the default {v} is outside {}", r.path, r.interval());
            }
            assert_eq!(of(r.path), Some(r));
        }
        assert_eq!(of("trial.start_offset_xy_m[1]"), Some(START_OFFSET_XY_M));
        assert_eq!(of("trial.no_such"), None);
        // An optional setting is absent by default, under a parent that is a setting.
        for r in OPTIONAL {
            let (parent, key) = r.path.strip_prefix("trial.").unwrap().rsplit_once('.').unwrap();
            let node = parent.split('.').fold(&trial, |n, k| n.get(k).unwrap_or_else(|| panic!("{parent} is not a setting")));
            assert!(node.is_object() && node.get(key).is_none(), "{}: not off by default", r.path);
            assert_eq!(of(r.path), Some(*r));
        }
    }

    #[test]
    fn integer_overflow_is_a_panic_in_the_build_under_test_not_a_wrap() {
        // Cargo.toml keeps overflow checks on for the workspace's crates in release builds too.
        let count = std::hint::black_box(usize::MAX);
        let wrapped = std::panic::catch_unwind(|| count + std::hint::black_box(1));
        assert!(wrapped.is_err(), "usize::MAX + 1 wrapped to {wrapped:?}");
    }
}
