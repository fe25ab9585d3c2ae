//! One simulated person: the parameters of their hand, their eyes and their decisions, each with
//! its source or named as an assumption, drawn per participant from the participant seed.

use rand::Rng;
use rand_distr::{Distribution, Normal};
use serde::Serialize;

use super::motor::FittsLaw;
use super::population::{draw, Population};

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
    /// … its damping (N·m·s/rad).
    pub hand_damping_rot: f64,
    /// Physiological tremor 8–12 Hz, 50–200 µm RMS (DESIGN.md).
    pub tremor_rms_m: f64,
    /// … and frequency (Hz).
    pub tremor_hz: f64,
    /// Visual feedback delay ≈ 200 ms (DESIGN.md).
    pub visual_delay_s: f64,
    /// Fitts' law MT = a + b·log2(D/W + 1) for every planned movement: the approach, the
    /// back-off after a jam and each corrective sub-movement (Meyer et al. 1988 derive Fitts'
    /// law from such sub-movements). a and the population's b come from the trial's motor model
    /// (`motor.rs`): operator v2's a = 0.3 s and calibrated b (`vfbench calibrate`,
    /// results/calibration/), or MacKenzie & Ware's (1993) measured law with the console's lag.
    pub fitts_a_s: f64,
    /// b (s/bit).
    pub fitts_b_s_per_bit: f64,
    /// Visual estimates: σ = floor + slope·(height of the plug above the board) per axis, for
    /// the target's position from afar and for the plug's offset from the socket in a close
    /// look. Assumption: sub-millimetre at the board through cameras at a console.
    pub perception_floor_m: f64,
    /// … and its slope (m per m of height).
    pub perception_slope: f64,
    /// A look's yaw error floor (rad).
    pub perception_yaw_floor_rad: f64,
    /// Gain of the on-line visual correction (1/s): a slow integrator on the delayed error
    /// between where the hand means the plug to be and where it is seen.
    pub visual_gain_per_s: f64,
    /// Insertion speed along the axis (m/s).
    pub insert_speed_m_per_s: f64,
    /// Yielding to haptic guidance (m per N·s): the hand's intended position drifts along the
    /// lateral force the handle exerts on it, at this rate per newton. Assumption (no source
    /// gives it): 0.5–2 mm/s per N, so that a 1 N pull is followed at about the speed of the
    /// visual correction of a 1 mm error.
    pub yield_m_per_n_s: f64,
    /// How long one look at the plug and the socket lasts before the person acts on it (s):
    /// fixation durations in scene viewing average about 0.3 s, most within 0.2–0.4 s
    /// (Rayner 1998, Henderson 2003).
    pub fixation_s: f64,
    /// The error of a close look grows with the offset judged: σ gains this fraction of the
    /// offset (a Weber fraction). Assumption: 5–15 %, the range of Weber fractions for
    /// judging lengths and separations.
    pub offset_weber_fraction: f64,
    /// Signal-dependent motor noise: a sub-movement's endpoint error has a standard deviation
    /// of this fraction of its amplitude (Harris & Wolpert 1998: noise proportional to the
    /// motor command). The fraction is an assumption: 5–10 %.
    pub motor_noise_fraction: f64,
    /// The person starts the insertion when their belief gives at least this probability that
    /// the plug is within the socket's capture range (a speed–accuracy criterion). Assumption:
    /// 0.7–0.9 between people; no study of this task gives it.
    pub insert_criterion: f64,
    /// Time added to each look of the alignment and the descent before the person acts on it
    /// (s): the calibrated parameter of operator v3 (`Calibration::look_dwell_s`), the same for
    /// everyone; 0 unless a calibration set it. Not drawn.
    #[serde(skip_serializing_if = "is_zero")]
    pub look_dwell_s: f64,
}

fn is_zero(v: &f64) -> bool {
    *v == 0.0
}

/// The calibrated parameters (`vfbench calibrate` fits one of them on the Multi-Modal baseline's
/// mean manipulation time of Table I, on a calibration population disjoint from the study's):
/// operator v2 fits Fitts' slope, operator v3 (whose Fitts' law comes from the literature,
/// `motor.rs`) the look dwell.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Calibration {
    /// The population's mean Fitts slope (s/bit); each person's is this × U(0.7, 1.3). Used
    /// only by `operator_motor = fitted-fitts`.
    pub fitts_b_s_per_bit: f64,
    /// Time added to every look of the alignment and the descent (s; 0: none). Operator v3's
    /// one fittable parameter: what a person takes beyond a fixation to judge an alignment in
    /// two camera images, which no measurement of this console gives.
    #[serde(default)]
    pub look_dwell_s: f64,
    /// The study seed of the calibration population b was fitted on
    /// ([`crate::seeds::CALIBRATION_SEED`]): a study under this seed would evaluate the fit
    /// on the data it was fitted to, and is refused.
    #[serde(default = "default_population_seed")]
    pub population_seed: u64,
}

fn default_population_seed() -> u64 {
    crate::seeds::CALIBRATION_SEED
}

impl Default for Calibration {
    /// The value results/calibration/ fitted (see its README for the command and the residual).
    fn default() -> Self {
        Calibration { fitts_b_s_per_bit: DEFAULT_FITTS_B_S_PER_BIT, look_dwell_s: 0.0, population_seed: crate::seeds::CALIBRATION_SEED }
    }
}

/// The fitted Fitts slope (results/calibration/README.md).
pub const DEFAULT_FITTS_B_S_PER_BIT: f64 = 3.857;

impl Participant {
    /// Draws a participant of `population` moving by the population's Fitts' law `fitts` (the
    /// default population's draws are the ranges documented on the fields above).
    pub fn sample(rng: &mut impl Rng, fitts: &FittsLaw, population: &Population) -> Participant {
        let k = 1.5 * draw(rng, population.hand_stiffness_n_per_m);
        let k_rot = draw(rng, population.hand_stiffness_rot);
        let normal = |rng: &mut dyn rand::RngCore, mean: f64, sd: f64| Normal::new(mean, sd).map(|n| n.sample(rng)).unwrap_or(mean);
        let [delay_lo, delay_hi] = population.visual_delay_range_s;
        Participant {
            hand_stiffness_n_per_m: k,
            hand_damping_n_s_per_m: 0.05 * k,
            hand_stiffness_rot: k_rot,
            hand_damping_rot: 0.05 * k_rot,
            tremor_rms_m: draw(rng, population.tremor_rms_m),
            tremor_hz: draw(rng, population.tremor_hz),
            visual_delay_s: normal(rng, population.visual_delay_mean_s, population.visual_delay_sd_s).clamp(delay_lo, delay_hi),
            fitts_a_s: fitts.a_s,
            fitts_b_s_per_bit: fitts.b_s_per_bit * population.fitts_b_scale * draw(rng, population.fitts_b_spread),
            perception_floor_m: draw(rng, population.perception_floor_m),
            perception_slope: draw(rng, population.perception_slope),
            perception_yaw_floor_rad: draw(rng, population.perception_yaw_floor_deg).to_radians(),
            visual_gain_per_s: draw(rng, population.visual_gain_per_s),
            insert_speed_m_per_s: draw(rng, population.insert_speed_m_per_s),
            yield_m_per_n_s: draw(rng, population.yield_m_per_n_s),
            fixation_s: draw(rng, population.fixation_s),
            offset_weber_fraction: draw(rng, population.offset_weber_fraction),
            motor_noise_fraction: draw(rng, population.motor_noise_fraction),
            insert_criterion: draw(rng, population.insert_criterion),
            look_dwell_s: 0.0,
        }
    }

    /// σ of a visual estimate per axis at `height_m` above the board, of an offset of
    /// `offset_m` (zero for the target's position from afar).
    pub fn look_sd_m(&self, height_m: f64, offset_m: f64) -> f64 {
        self.perception_floor_m + self.perception_slope * height_m.max(0.0) + self.offset_weber_fraction * offset_m.abs()
    }

    /// Fitts' law: the duration of a movement of `distance_m` to a target of `width_m` (s).
    pub fn movement_time_s(&self, distance_m: f64, width_m: f64) -> f64 {
        (self.fitts_a_s + self.fitts_b_s_per_bit * (distance_m / width_m + 1.0).log2()).max(0.2)
    }
}
