//! Operator populations: the ranges each participant's parameters are drawn from.
//!
//! The study's population ([`Population::default`], named `default`) holds the ranges
//! `participant.rs` documents. The others move a few of them to what the sources report for
//! other people, so that a conclusion can be checked against who the operators are
//! (`vfbench sensitivity`, results/sensitivity/). The calibrated Fitts slope b is the default
//! population's; a population scales it (`fitts_b_scale`), it is not refitted.
//!
//! | name | what differs from `default` | source or assumption |
//! |---|---|---|
//! | `default` | – | `participant.rs` |
//! | `novice` | b × 1.4, motor noise 8–15 %, perception floor 0.6–1.2 mm | first hours on a teleoperation console: slower and noisier movements (assumption within the skill effects on Fitts' slope of MacKenzie 1992; motor noise falls with practice, Harris & Wolpert 1998) |
//! | `expert` | b × 0.7, motor noise 3–6 %, perception floor 0.3–0.6 mm, criterion 0.85–0.95 | trained operators: faster, steadier, and more careful before insertion (assumption) |
//! | `high-tremor` | tremor 0.2–0.5 mm RMS | enhanced physiological tremor (fatigue, stress, caffeine) grows the 8–12 Hz tremor several-fold (Elble 1996, assumption on the amount) |
//! | `long-delay` | visual delay 0.35 s (SD 0.05, within 0.25–0.5 s), fixations 0.3–0.5 s | older operators: slower visual processing and longer fixations (assumption; the 0.2 s of DESIGN.md is a young adult's) |

use serde::{Deserialize, Serialize};

use crate::ranges::ConfigError;

/// The ranges of one population. A range `[lo, hi]` is a uniform draw; the visual delay is a
/// normal draw clamped to its range. Missing fields of a configuration take the default's.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Population {
    /// The population's name (a label in the reports; `custom` for a hand-written one).
    pub name: String,
    /// Hand endpoint stiffness before the 1.5× grip factor (N/m).
    pub hand_stiffness_n_per_m: [f64; 2],
    /// Rotational grip stiffness (N·m/rad).
    pub hand_stiffness_rot: [f64; 2],
    /// Tremor RMS amplitude (m) and frequency (Hz).
    pub tremor_rms_m: [f64; 2],
    /// Each participant's value is drawn uniformly from this range: [`Participant::tremor_hz`].
    pub tremor_hz: [f64; 2],
    /// Visual delay: normal mean and SD (s), clamped to the range.
    pub visual_delay_mean_s: f64,
    /// … its SD (s),
    pub visual_delay_sd_s: f64,
    /// … and its range (s).
    pub visual_delay_range_s: [f64; 2],
    /// Each person's Fitts slope is calibration b × this × U(fitts_b_spread).
    pub fitts_b_scale: f64,
    /// … the spread's range.
    pub fitts_b_spread: [f64; 2],
    /// Each participant's value is drawn uniformly from this range: [`Participant::perception_floor_m`].
    pub perception_floor_m: [f64; 2],
    /// Each participant's value is drawn uniformly from this range: [`Participant::perception_slope`].
    pub perception_slope: [f64; 2],
    /// Yaw floor of a look (degrees).
    pub perception_yaw_floor_deg: [f64; 2],
    /// Each participant's value is drawn uniformly from this range: [`Participant::visual_gain_per_s`].
    pub visual_gain_per_s: [f64; 2],
    /// Each participant's value is drawn uniformly from this range: [`Participant::insert_speed_m_per_s`].
    pub insert_speed_m_per_s: [f64; 2],
    /// Each participant's value is drawn uniformly from this range: [`Participant::yield_m_per_n_s`].
    pub yield_m_per_n_s: [f64; 2],
    /// Each participant's value is drawn uniformly from this range: [`Participant::fixation_s`].
    pub fixation_s: [f64; 2],
    /// Each participant's value is drawn uniformly from this range: [`Participant::offset_weber_fraction`].
    pub offset_weber_fraction: [f64; 2],
    /// Each participant's value is drawn uniformly from this range: [`Participant::motor_noise_fraction`].
    pub motor_noise_fraction: [f64; 2],
    /// Each participant's value is drawn uniformly from this range: [`Participant::insert_criterion`].
    pub insert_criterion: [f64; 2],
}

impl Default for Population {
    /// The study's population: the ranges `participant.rs` documents with their sources.
    fn default() -> Self {
        Population {
            name: "default".into(),
            hand_stiffness_n_per_m: [200.0, 800.0],
            hand_stiffness_rot: [1.0, 3.0],
            tremor_rms_m: [50e-6, 200e-6],
            tremor_hz: [8.0, 12.0],
            visual_delay_mean_s: 0.2,
            visual_delay_sd_s: 0.03,
            visual_delay_range_s: [0.12, 0.3],
            fitts_b_scale: 1.0,
            fitts_b_spread: [0.7, 1.3],
            perception_floor_m: [0.4e-3, 0.9e-3],
            perception_slope: [0.01, 0.03],
            perception_yaw_floor_deg: [0.3, 1.0],
            visual_gain_per_s: [1.0, 2.0],
            insert_speed_m_per_s: [3e-3, 8e-3],
            yield_m_per_n_s: [0.5e-3, 2e-3],
            fixation_s: [0.2, 0.4],
            offset_weber_fraction: [0.05, 0.15],
            motor_noise_fraction: [0.05, 0.10],
            insert_criterion: [0.7, 0.9],
        }
    }
}

/// The named populations, in the order reports list them.
pub const NAMES: [&str; 5] = ["default", "novice", "expert", "high-tremor", "long-delay"];

impl Population {
    /// A named population (the module's table), or None.
    pub fn named(name: &str) -> Option<Population> {
        let base = Population { name: name.to_string(), ..Population::default() };
        Some(match name {
            "default" => base,
            "novice" => Population { fitts_b_scale: 1.4, motor_noise_fraction: [0.08, 0.15], perception_floor_m: [0.6e-3, 1.2e-3], ..base },
            "expert" => Population {
                fitts_b_scale: 0.7,
                motor_noise_fraction: [0.03, 0.06],
                perception_floor_m: [0.3e-3, 0.6e-3],
                insert_criterion: [0.85, 0.95],
                ..base
            },
            "high-tremor" => Population { tremor_rms_m: [0.2e-3, 0.5e-3], ..base },
            "long-delay" => Population {
                visual_delay_mean_s: 0.35,
                visual_delay_sd_s: 0.05,
                visual_delay_range_s: [0.25, 0.5],
                fixation_s: [0.3, 0.5],
                ..base
            },
            _ => return None,
        })
    }

    /// A clear error for ranges no person can be drawn from.
    pub fn validate(&self) -> Result<(), ConfigError> {
        let ranges: [(&str, [f64; 2], f64); 16] = [
            ("hand_stiffness_n_per_m", self.hand_stiffness_n_per_m, 1e4),
            ("hand_stiffness_rot", self.hand_stiffness_rot, 100.0),
            ("tremor_rms_m", self.tremor_rms_m, 0.01),
            ("tremor_hz", self.tremor_hz, 50.0),
            ("visual_delay_range_s", self.visual_delay_range_s, 2.0),
            ("fitts_b_spread", self.fitts_b_spread, 10.0),
            ("perception_floor_m", self.perception_floor_m, 0.01),
            ("perception_slope", self.perception_slope, 1.0),
            ("perception_yaw_floor_deg", self.perception_yaw_floor_deg, 45.0),
            ("visual_gain_per_s", self.visual_gain_per_s, 100.0),
            ("insert_speed_m_per_s", self.insert_speed_m_per_s, 0.1),
            ("yield_m_per_n_s", self.yield_m_per_n_s, 0.1),
            ("fixation_s", self.fixation_s, 5.0),
            ("offset_weber_fraction", self.offset_weber_fraction, 1.0),
            ("motor_noise_fraction", self.motor_noise_fraction, 1.0),
            ("insert_criterion", self.insert_criterion, 1.0),
        ];
        for (name, [lo, hi], max) in ranges {
            // A range may be a point (lo = hi); a draw from it is that value.
            if !(lo.is_finite() && hi.is_finite() && lo > 0.0 && lo <= hi && hi <= max) {
                return Err(ConfigError::invalid(
                    format!("trial.population.{name}"),
                    format!("must be a range 0 < lo ≤ hi ≤ {max}, got [{lo}, {hi}] (population {:?})", self.name),
                ));
            }
        }
        if self.insert_criterion[1] >= 1.0 {
            return Err(ConfigError::invalid(
                "trial.population.insert_criterion",
                format!("must stay below 1 (certainty is never reached) (population {:?})", self.name),
            ));
        }
        let [dlo, dhi] = self.visual_delay_range_s;
        let ok = |v: f64| v.is_finite() && v >= 0.0;
        if !(ok(self.visual_delay_mean_s) && ok(self.visual_delay_sd_s) && (dlo..=dhi).contains(&self.visual_delay_mean_s)) {
            return Err(ConfigError::invalid(
                "trial.population.visual_delay_mean_s",
                format!(
                    "({} s) must lie within visual_delay_range_s [{dlo}, {dhi}] s and its SD ({} s) be ≥ 0 (population {:?})",
                    self.visual_delay_mean_s, self.visual_delay_sd_s, self.name
                ),
            ));
        }
        if !(self.fitts_b_scale.is_finite() && self.fitts_b_scale > 0.0 && self.fitts_b_scale <= 10.0) {
            return Err(ConfigError::invalid(
                "trial.population.fitts_b_scale",
                format!("must be within (0, 10], got {} (population {:?})", self.fitts_b_scale, self.name),
            ));
        }
        Ok(())
    }
}

/// A uniform draw from `[lo, hi]` (the value itself for a point range).
pub(super) fn draw(rng: &mut impl rand::Rng, [lo, hi]: [f64; 2]) -> f64 {
    if lo < hi {
        rng.random_range(lo..hi)
    } else {
        lo
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_named_population_is_valid_and_named_as_asked() {
        for name in NAMES {
            let p = Population::named(name).expect("listed");
            assert_eq!(p.name, name);
            p.validate().unwrap_or_else(|e| panic!("{name}: {e}"));
        }
        assert!(Population::named("martian").is_none());
    }

    #[test]
    fn a_population_changes_only_the_parameters_it_names() {
        // The same participant seed drawn from two populations: the draws are consumed in the
        // same order, so what a population leaves alone is the same person's value.
        use crate::operator::{Calibration, MotorModel, Participant};
        use crate::seeds::{rng, Stream};
        let fitts = MotorModel::FittedFitts.law(Calibration::default().fitts_b_s_per_bit, 0.033);
        for seed in [1u64, 7, 12345] {
            let sample =
                |name: &str| Participant::sample(&mut rng(seed, Stream::Participant), &fitts, &Population::named(name).expect("named"));
            let (base, novice, tremor) = (sample("default"), sample("novice"), sample("high-tremor"));
            assert!((novice.fitts_b_s_per_bit / base.fitts_b_s_per_bit - 1.4).abs() < 1e-12);
            assert_eq!(novice.hand_stiffness_n_per_m, base.hand_stiffness_n_per_m);
            assert_eq!(novice.insert_criterion, base.insert_criterion);
            assert!(novice.motor_noise_fraction >= 0.08 && novice.motor_noise_fraction < 0.15);
            assert!(tremor.tremor_rms_m >= 0.2e-3 && tremor.tremor_rms_m < 0.5e-3);
            assert_eq!(tremor.fitts_b_s_per_bit, base.fitts_b_s_per_bit);
            assert!(base.tremor_rms_m >= 50e-6 && base.tremor_rms_m < 200e-6);
        }
    }

    #[test]
    fn bad_ranges_are_refused_with_their_name() {
        let p = Population { tremor_rms_m: [2e-4, 1e-4], ..Population::default() };
        assert!(p.validate().unwrap_err().to_string().contains("tremor_rms_m"));
        let p = Population { insert_criterion: [0.9, 1.0], ..Population::default() };
        assert!(p.validate().unwrap_err().to_string().contains("insert_criterion"));
        let p = Population { visual_delay_mean_s: 0.5, ..Population::default() };
        assert!(p.validate().unwrap_err().to_string().contains("visual_delay_mean_s"));
        let p = Population { fitts_b_scale: f64::NAN, ..Population::default() };
        assert!(p.validate().unwrap_err().to_string().contains("fitts_b_scale"));
    }
}
