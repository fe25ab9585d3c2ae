//! Where the population's Fitts' law comes from: fitted to the paper's time (operator v2), or
//! taken from a measurement of people with the console's lag in it (operator v3).
//!
//! Every planned movement of the operator lasts MT = a + b·log2(D/W + 1) (Fitts 1954, in the
//! Shannon form of MacKenzie 1992). Each person's b is the population's b × a spread
//! (`Population::fitts_b_scale`, `fitts_b_spread`).
//!
//! | model | a (s) | b (s/bit) | source |
//! |---|---|---|---|
//! | `fitted-fitts` | 0.3 (assumption) | `trial.calibration.fitts_b_s_per_bit` (fitted: results/calibration/) | – |
//! | `literature` | 0.230 | 1/2.88 + 1.03 · lag_s | a and the lag term: MacKenzie & Ware 1993 (CHI '93, pp. 488–493), target acquisition with lags of 8.3–225 ms, MT = 230 + (169 + 1.03·LAG)·ID ms (lag multiplies the index of difficulty); the slope without lag: a Fitts tapping task through a replica-master teleoperator (Draper, Jared & Noakes 1999, Oak Ridge), 2.88 bit/s against 16.98 bit/s by hand |
//!
//! Why not the hand's or the mouse's slope (0.06–0.17 s/bit): the person moves a robot arm by an
//! arm, and the teleoperator measurement above found the information rate 5.9 times lower than
//! by hand. The lag of the console ([`console_lag_s`]) is the delay of the camera images shown
//! to the person, the same camera stream the detector reads (`trial.camera_latency_s`); the
//! person's own visuomotor delay is inside the measured slopes already.

use serde::{Deserialize, Serialize};

/// Which Fitts' law the population moves by.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize, clap::ValueEnum)]
#[serde(rename_all = "kebab-case")]
pub enum MotorModel {
    /// Operator v2 (retired): a = 0.3 s, b the calibrated slope.
    FittedFitts,
    /// Operator v3, the default: a teleoperator's measured slope with MacKenzie & Ware's (1993)
    /// intercept and lag term at the console's lag; nothing fitted.
    #[default]
    Literature,
}

/// A population's Fitts' law MT = a + b·log2(D/W + 1).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct FittsLaw {
    /// Fitts' intercept a (s).
    pub a_s: f64,
    /// Fitts' slope b (s/bit).
    pub b_s_per_bit: f64,
}

/// The intercept of MacKenzie & Ware (1993) (s).
pub const MACKENZIE_WARE_A_S: f64 = 0.230;
/// The slope of a teleoperator with a replica master, without lag (s/bit): the inverse of the
/// 2.88 bit/s information rate Draper, Jared & Noakes (1999) measured.
pub const TELEOPERATOR_B_S_PER_BIT: f64 = 1.0 / 2.88;
/// Their slope's growth with lag (s/bit per s of lag: 1.03 ms/bit per ms).
pub const MACKENZIE_WARE_LAG_PER_BIT: f64 = 1.03;
/// The intercept of operator v2 (s). Assumption: the reaction and the start of a movement.
pub const FITTED_FITTS_A_S: f64 = 0.3;

/// The teleoperator's law at a lag of `lag_s` (s): MacKenzie & Ware's (1993) intercept and lag
/// term on the teleoperator's slope.
pub fn teleoperator_with_lag(lag_s: f64) -> FittsLaw {
    FittsLaw { a_s: MACKENZIE_WARE_A_S, b_s_per_bit: TELEOPERATOR_B_S_PER_BIT + MACKENZIE_WARE_LAG_PER_BIT * lag_s.max(0.0) }
}

/// The lag between the scene and its image on the console (s): the camera stream's latency.
pub fn console_lag_s(camera_latency_s: f64) -> f64 {
    camera_latency_s.max(0.0)
}

impl MotorModel {
    /// The population's law: the fitted slope `fitted_b_s_per_bit` (v2) or the literature's at
    /// the console's lag `lag_s`.
    pub fn law(self, fitted_b_s_per_bit: f64, lag_s: f64) -> FittsLaw {
        match self {
            MotorModel::FittedFitts => FittsLaw { a_s: FITTED_FITTS_A_S, b_s_per_bit: fitted_b_s_per_bit },
            MotorModel::Literature => teleoperator_with_lag(lag_s),
        }
    }

    /// Whether a number of this model was fitted to the paper's time.
    pub fn is_fitted(self) -> bool {
        self == MotorModel::FittedFitts
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_literature_law_is_the_teleoperators_rate_with_the_lag_term() {
        // By hand: no lag, b = 1/2.88 = 0.34722 s/bit, the information rate of Draper et al.
        let law = teleoperator_with_lag(0.0);
        assert!((law.b_s_per_bit - 0.347_222).abs() < 1e-6);
        // The default console (33 ms): b = 0.347222 + 1.03 × 0.033 = 0.381212 s/bit; the
        // approach of 185 mm to a 5 mm window, ID = log2(38) = 5.2479 bits, takes
        // 0.230 + 0.381212 × 5.2479 = 2.2306 s.
        let law = teleoperator_with_lag(0.033);
        assert!((law.b_s_per_bit - 0.381_212).abs() < 1e-6, "{}", law.b_s_per_bit);
        let mt = law.a_s + law.b_s_per_bit * (0.185f64 / 0.005 + 1.0).log2();
        assert!((mt - 2.2306).abs() < 1e-3, "{mt}");
        // MacKenzie & Ware's lag term: 225 ms adds 1.03 × 0.225 = 0.23175 s/bit.
        assert!((teleoperator_with_lag(0.225).b_s_per_bit - law.b_s_per_bit - (0.23175 - 0.03399)).abs() < 1e-9);
    }

    #[test]
    fn the_fitted_law_is_the_calibration_and_the_literature_law_ignores_it() {
        assert_eq!(MotorModel::FittedFitts.law(3.857, 0.033), FittsLaw { a_s: 0.3, b_s_per_bit: 3.857 });
        assert_eq!(MotorModel::Literature.law(3.857, 0.033), MotorModel::Literature.law(1.0, 0.033));
        assert!(MotorModel::FittedFitts.is_fitted() && !MotorModel::Literature.is_fitted());
    }
}
