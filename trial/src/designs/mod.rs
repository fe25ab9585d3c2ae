//! Fixture designs as plug-ins: what a design receives each tick and what it returns
//! ([`FixtureDesign`]), one file per design, and the registry that builds a study's condition
//! into one (`Condition::design` in `condition.rs`).
//!
//! | design (condition name) | source | file |
//! |---|---|---|
//! | `prob-multi-modal`, `prob-visual-servoing` | the paper: MoE (7)–(10), stiffness (11), PoE (16) | [`probabilistic`] |
//! | `constant-stiffness` | ablation of the paper's: the MoE with K_VS = K, without (11) | [`probabilistic`] |
//! | `multi-modal` | ref. [3]: hand-designed switch between vision and trajectory | [`hand_designed`] |
//! | `hard-switch` | ref. [7] (Selvaggio et al. 2016): the nearest detection's fixture alone, the switch made passive by an energy tank | [`hard_switch`] |
//! | `likelihood-library` | ref. [2] (Raiola et al. 2018): a library of GMM guiding fixtures weighted by the pose's likelihood | [`likelihood_library`] |
//! | `scaled-sum` | ref. [15] (Abi-Farraj et al. 2020): every detection's fixture at once, each scaled by a hand-set factor | [`scaled_sum`] |
//! | `framework-visual-servoing`, `framework-ds-visual-servoing`, `framework-semi-automated` | the follow-up (arXiv 2506.10239): coupled stiffness (17)–(24), DS fixture (25)–(32), (34), PoE (16) | [`framework`] |
//! | `framework-automated-trajectory` | the follow-up: the trajectory fixture automated by (35)–(36), for full automation | [`automated_trajectory`] |
//! | `no-fixture` | – | this file |
//!
//! **Adding a design** (trial/README.md has a worked example): write `designs/NAME.rs` with
//! a type that implements [`FixtureDesign`] and a serde parameter struct, add its parameters to
//! [`DesignParams`], and register it: a `Condition` variant (its name, a new seed code, its
//! perception: tracked connectors, ref. [3]'s programmed target, or none, which spares the
//! camera) and one arm in `Condition::design` that builds it.

pub mod automated_trajectory;
pub mod framework;
pub mod hand_designed;
pub mod hard_switch;
mod interface;
pub mod likelihood_library;
pub mod probabilistic;
pub mod scaled_sum;

use serde::{Deserialize, Serialize};
use vfbench_controller::fixture::FixtureOutput;
use vfbench_controller::trajectory::TrajectoryFixture;
use vfbench_controller::ControllerError;

use crate::ranges::{self, ConfigError};
pub use interface::{FixtureForces, FixtureInput, MAX_FIXTURE_FORCE_N, MAX_FIXTURE_TORQUE_NM};

/// A fixture design: the wrench on the remote robot each tick of the 1 kHz loop.
///
/// It receives ([`FixtureInput`]) the tracked connectors' Gaussians (insertion poses with their
/// covariances), ref. [3]'s programmed vision target if the design asked for it, the expected
/// target of (18), the end-effector pose and twist and the time; the trajectory fixtures it was
/// built with are its own. It returns ([`FixtureForces`]) the wrench and what the metrics and
/// figures read of it, and fills `keep` with the controller's full output when a recording asks
/// (it is a kilobyte: not copied otherwise). `tick` runs in the loop: no allocation, no look-up
/// by name.
pub trait FixtureDesign {
    /// The wrench of one tick (see the trait's description).
    fn tick(&mut self, input: &FixtureInput, keep: Option<&mut Option<FixtureOutput>>) -> Result<FixtureForces, ControllerError>;

    /// The trajectory fixture the design draws on, if any (recordings show it).
    fn trajectory(&self) -> Option<&TrajectoryFixture> {
        None
    }
}

/// The one check of a design's spring constants: positive, finite and below the bounds of
/// `ranges.rs`; the error names the design's path (`trial.designs.NAME.…`).
pub fn validate_stiffness(design: &'static str, k_translation_n_per_m: f64, k_rotation_nm_per_rad: f64) -> Result<(), ConfigError> {
    let Some([t, r]) = ranges::stiffness_ranges(design) else {
        return Err(ConfigError::invalid(format!("trial.designs.{design}"), "not a design with a spring"));
    };
    t.check(k_translation_n_per_m)?;
    r.check(k_rotation_nm_per_rad)
}

/// The forces of a tick without any fixture.
pub fn no_forces() -> FixtureForces {
    FixtureForces {
        wrench_world: nalgebra::Vector6::zeros(),
        visual_n: f64::NAN,
        trajectory_n: f64::NAN,
        trajectory_added_n: None,
        trajectory_error: false,
    }
}

/// No fixture at all.
pub struct NoFixture;

impl FixtureDesign for NoFixture {
    fn tick(&mut self, _: &FixtureInput, _: Option<&mut Option<FixtureOutput>>) -> Result<FixtureForces, ControllerError> {
        Ok(no_forces())
    }
}

/// The parameters of the designs that have their own (serde: `trial.designs` of a
/// configuration; missing fields take the defaults). The paper's and ref. [3]'s parameters are
/// the controller's defaults (controller/README.md).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
#[serde(default, deny_unknown_fields)]
pub struct DesignParams {
    /// κ, η of (11) for `prob-multi-modal` and `prob-visual-servoing`.
    pub paper: probabilistic::PaperParams,
    /// The ablation's constant K.
    pub constant_stiffness: probabilistic::ConstantStiffnessParams,
    /// ref. [2]'s.
    pub likelihood_library: likelihood_library::LibraryParams,
    /// ref. [7]'s.
    pub hard_switch: hard_switch::HardSwitchParams,
    /// ref. [15]'s.
    pub scaled_sum: scaled_sum::ScaledSumParams,
    /// The follow-up's automated trajectory fixture's (VI-D).
    pub automated_trajectory: automated_trajectory::AutomatedTrajectoryParams,
}

impl DesignParams {
    /// Whether every design's parameters are in range (the error names the design).
    pub fn validate(&self) -> Result<(), ConfigError> {
        self.paper.validate()?;
        self.constant_stiffness.validate()?;
        self.hard_switch.validate()?;
        self.scaled_sum.validate()?;
        self.automated_trajectory.validate()?;
        self.likelihood_library.validate()
    }
}

#[cfg(test)]
mod tests {
    #[test]
    fn every_designs_spring_is_checked_by_name() {
        let mut p = super::DesignParams::default();
        assert_eq!(p.validate(), Ok(()));
        p.scaled_sum.k_translation_n_per_m = f64::NAN;
        assert!(p.validate().is_err_and(|e| e.to_string().contains("designs.scaled_sum") && e.to_string().contains("NaN")));
        let mut p = super::DesignParams::default();
        p.hard_switch.k_rotation_nm_per_rad = 2e3;
        assert!(p.validate().is_err_and(|e| e.to_string().contains("designs.hard_switch")));
        let mut p = super::DesignParams::default();
        p.likelihood_library.k_translation_n_per_m = 0.0;
        assert!(p.validate().is_err_and(|e| e.to_string().contains("designs.likelihood_library")));
        let mut p = super::DesignParams::default();
        p.constant_stiffness.k_translation_n_per_m = -1.0;
        assert!(p.validate().is_err_and(|e| e.to_string().contains("designs.constant_stiffness")));
        let mut p = super::DesignParams::default();
        p.paper.eta = 0.0;
        assert!(p.validate().is_err_and(|e| e.to_string().contains("designs.paper")));
    }
}
