//! The study's conditions, and the one place that decides what each runs: its detector, what it
//! does with the detections, and how it arbitrates between the fixtures ([`Design`]).
//!
//! | condition | detector | vision | fixtures and arbitration |
//! |---|---|---|---|
//! | `prob-multi-modal` | Algorithm 1, 7 thresholds | every connector tracked, MoE (7)–(10) | PoE (16) of the MoE and the trajectory fixture towards E |
//! | `prob-visual-servoing` | Algorithm 1, 7 thresholds | every connector tracked, MoE | the MoE alone (P = 1) |
//! | `multi-modal` (ref. [3]) | one fixed threshold | the detection nearest the programmed F | hand-designed switch between vision and the trajectory fixture towards F |
//! | `no-fixture` | Algorithm 1 (tracked, for the metrics only) | – | none |
//! | `constant-stiffness` (ablation) | Algorithm 1, 7 thresholds | every connector tracked, MoE | the MoE alone with K_VS = K, without (11) |
//! | `likelihood-library` (ref. [2]) | Algorithm 1 (tracked, for the metrics only) | – | the trajectory fixtures towards E and F, weighted by the pose's likelihood |
//! | `hard-switch` (ref. [7]) | Algorithm 1, 7 thresholds | every connector tracked | the nearest one's constant-stiffness fixture alone, an energy tank on the switch |
//! | `scaled-sum` (ref. [15]) | Algorithm 1, 7 thresholds | every connector tracked | every connector's constant-stiffness fixture at once, each scaled by a hand-set factor of its distance |
//! | `framework-visual-servoing` (arXiv 2506.10239) | Algorithm 1, 7 thresholds | every connector tracked, MoE | the MoE with the follow-up's coupled stiffness |
//! | `framework-ds-visual-servoing` | Algorithm 1, 7 thresholds | every connector tracked, MoE | PoE of the dynamical-system fixture towards E and the coupled MoE |
//! | `framework-semi-automated` | Algorithm 1, 7 thresholds | every connector tracked, MoE | PoE of the DS fixture, the trajectory fixture towards E with (34), and the coupled MoE |
//! | `framework-automated-trajectory` | – (CAM1 not run) | – | the trajectory fixture towards F at the follow-up's 3000 N/m, pushed along by (35)–(36): full automation of the approach only |
//!
//! Each design's tick is a [`FixtureDesign`] in `designs/`.

use serde::{Deserialize, Serialize};
use vfbench_controller::baseline::BaselineParams;
use vfbench_controller::fixture::FixtureOutput;
use vfbench_controller::trajectory::TrajectoryFixture;
use vfbench_controller::ControllerError;
use vfbench_detector::DetectorParams;

use crate::designs::automated_trajectory::AutomatedTrajectory;
use crate::designs::framework::Framework;
use crate::designs::hand_designed::HandDesigned;
use crate::designs::hard_switch::HardSwitch;
use crate::designs::likelihood_library::LikelihoodLibrary;
use crate::designs::probabilistic::Probabilistic;
use crate::designs::scaled_sum::ScaledSum;
use crate::designs::{DesignParams, FixtureDesign, FixtureForces, FixtureInput, NoFixture};

/// ref. [3]'s vision target: the detection nearest the programmed target counts only within
/// this distance (m). Assumption: half the 30 mm spacing of neighbouring sockets.
pub const BASELINE_ACCEPT_RADIUS_M: f64 = 0.015;

/// The study's conditions (Table I) and a floor without fixtures.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize, clap::ValueEnum)]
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
    /// Ablation: the paper's visual MoE (P = 1) with a constant stiffness instead of (11).
    ConstantStiffness,
    /// ref. [2]: the trajectory fixtures towards E and F as a library, weighted by the pose's
    /// likelihood under each.
    LikelihoodLibrary,
    /// ref. [7]: the nearest tracked connector's fixture alone, switched by hard assignment and
    /// made passive by an energy tank.
    HardSwitch,
    /// ref. [15]: every tracked connector's fixture at once, each scaled by a hand-set factor.
    ScaledSum,
    /// The follow-up (arXiv 2506.10239): the MoE with the coupled stiffness (17)–(24).
    FrameworkVisualServoing,
    /// The follow-up: the dynamical-system fixture towards E and the coupled MoE (VIII-F).
    FrameworkDsVisualServoing,
    /// The follow-up: DS, trajectory fixture towards E with (34), and the coupled MoE (VIII-G).
    FrameworkSemiAutomated,
    /// The follow-up: the trajectory fixture towards F automated by (35)–(36), alone (VIII-D),
    /// for full automation of the approach (`designs/automated_trajectory.rs`).
    FrameworkAutomatedTrajectory,
}

impl Condition {
    /// The study's four: the paper's three and no fixture (the regression batch runs these).
    pub const STUDY: [Condition; 4] =
        [Condition::ProbMultiModal, Condition::ProbVisualServoing, Condition::MultiModal, Condition::NoFixture];

    /// The follow-up's designs (`designs/framework.rs`), compared in results/framework/ rather
    /// than with the RA-L paper's family (`vfbench designs`).
    pub const FRAMEWORK: [Condition; 3] =
        [Condition::FrameworkVisualServoing, Condition::FrameworkDsVisualServoing, Condition::FrameworkSemiAutomated];

    /// The designs for full automation only (nobody's hand on the device), in no study's family:
    /// `vfbench automation` runs them.
    pub const AUTOMATION: [Condition; 1] = [Condition::FrameworkAutomatedTrajectory];

    /// Every registered design, in the order tables list them.
    pub const ALL: [Condition; 12] = [
        Condition::ProbMultiModal,
        Condition::ProbVisualServoing,
        Condition::MultiModal,
        Condition::NoFixture,
        Condition::ConstantStiffness,
        Condition::LikelihoodLibrary,
        Condition::HardSwitch,
        Condition::ScaledSum,
        Condition::FrameworkVisualServoing,
        Condition::FrameworkDsVisualServoing,
        Condition::FrameworkSemiAutomated,
        Condition::FrameworkAutomatedTrajectory,
    ];

    /// The condition's name in configurations and tables (`prob-multi-modal`, …).
    pub fn name(&self) -> &'static str {
        match self {
            Condition::ProbMultiModal => "prob-multi-modal",
            Condition::ProbVisualServoing => "prob-visual-servoing",
            Condition::MultiModal => "multi-modal",
            Condition::NoFixture => "no-fixture",
            Condition::ConstantStiffness => "constant-stiffness",
            Condition::LikelihoodLibrary => "likelihood-library",
            Condition::HardSwitch => "hard-switch",
            Condition::ScaledSum => "scaled-sum",
            Condition::FrameworkVisualServoing => "framework-visual-servoing",
            Condition::FrameworkDsVisualServoing => "framework-ds-visual-servoing",
            Condition::FrameworkSemiAutomated => "framework-semi-automated",
            Condition::FrameworkAutomatedTrajectory => "framework-automated-trajectory",
        }
    }

    /// A fixed code for seeding (independent of the condition's position in a study).
    pub fn seed_code(&self) -> u64 {
        match self {
            Condition::ProbMultiModal => 1,
            Condition::ProbVisualServoing => 2,
            Condition::MultiModal => 3,
            Condition::NoFixture => 4,
            Condition::ConstantStiffness => 5,
            Condition::LikelihoodLibrary => 6,
            Condition::HardSwitch => 7,
            Condition::ScaledSum => 8,
            Condition::FrameworkVisualServoing => 9,
            Condition::FrameworkDsVisualServoing => 10,
            Condition::FrameworkSemiAutomated => 11,
            Condition::FrameworkAutomatedTrajectory => 12,
        }
    }

    /// The trajectory fixture this condition needs, if any: towards E for the probabilistic
    /// multi-modal condition (VI-C), towards F for ref. [3] ("guided directly to F").
    pub fn trajectory_target(&self) -> Option<char> {
        match self {
            Condition::ProbMultiModal | Condition::FrameworkSemiAutomated => Some('E'),
            Condition::MultiModal | Condition::FrameworkAutomatedTrajectory => Some('F'),
            Condition::FrameworkVisualServoing | Condition::FrameworkDsVisualServoing => None,
            Condition::ProbVisualServoing
            | Condition::NoFixture
            | Condition::ConstantStiffness
            | Condition::LikelihoodLibrary
            | Condition::HardSwitch
            | Condition::ScaledSum => None,
        }
    }

    /// Whether the condition's design reads trained trajectory fixtures (so which fixture set a
    /// trial uses matters): its own one, or ref. [2]'s library of both.
    pub fn uses_trained_fixtures(&self) -> bool {
        self.trajectory_target().is_some() || *self == Condition::LikelihoodLibrary || self.uses_velocity_field()
    }

    /// Whether the condition's design has the dynamical-system fixture towards E
    /// (`velocity_fields.rs`).
    pub fn uses_velocity_field(&self) -> bool {
        matches!(self, Condition::FrameworkDsVisualServoing | Condition::FrameworkSemiAutomated)
    }

    /// What this condition runs (`designs/`). A condition whose trajectory fixture is not
    /// trained is an error: it would silently become another condition.
    /// `gating_length_xy_m` is the MoE's gating length (`trial.gating_length_xy_m`), `params` the
    /// designs' parameters (`trial.designs`).
    pub fn design<'f>(&self, fixtures: &'f Fixtures, gating_length_xy_m: f64, params: &DesignParams) -> Result<Design<'f>, DesignError> {
        let trajectory = match self.trajectory_target() {
            Some(target) => Some(fixtures.towards(target).ok_or(DesignError::MissingTrajectory { condition: *self, target })?),
            None => None,
        };
        let gating = gating_length_xy_m;
        let tracked =
            |fixture: Box<dyn FixtureDesign + 'f>| Design { detector: DetectorParams::default(), vision: Vision::Tracked, fixture };
        Ok(match self {
            Condition::ProbMultiModal | Condition::ProbVisualServoing => {
                tracked(Box::new(Probabilistic::paper(gating, &params.paper, trajectory)?))
            }
            Condition::ConstantStiffness => tracked(Box::new(Probabilistic::constant_stiffness(gating, &params.constant_stiffness)?)),
            Condition::MultiModal => Design {
                detector: DetectorParams::single_threshold(DetectorParams::default().nominal_threshold),
                vision: Vision::ProgrammedTarget { accept_radius_m: BASELINE_ACCEPT_RADIUS_M },
                fixture: Box::new(HandDesigned { params: BaselineParams::default(), trajectory }),
            },
            Condition::LikelihoodLibrary => {
                let mut library = Vec::new();
                for target in LIBRARY_TARGETS {
                    library.push(fixtures.towards(target).ok_or(DesignError::MissingTrajectory { condition: *self, target })?);
                }
                tracked(Box::new(LikelihoodLibrary::new(&library, &params.likelihood_library)?))
            }
            Condition::HardSwitch => tracked(Box::new(HardSwitch::new(&params.hard_switch)?)),
            Condition::ScaledSum => tracked(Box::new(ScaledSum::new(&params.scaled_sum)?)),
            Condition::FrameworkVisualServoing | Condition::FrameworkDsVisualServoing | Condition::FrameworkSemiAutomated => {
                let velocity_field = if self.uses_velocity_field() {
                    Some(fixtures.velocity_field_towards_e.clone().ok_or(DesignError::MissingVelocityField { condition: *self })?)
                } else {
                    None
                };
                tracked(Box::new(Framework::new(gating, &params.paper, velocity_field, trajectory)?))
            }
            Condition::FrameworkAutomatedTrajectory => Design {
                detector: DetectorParams::default(),
                vision: Vision::Unused,
                fixture: Box::new(AutomatedTrajectory::new(
                    trajectory.ok_or(DesignError::MissingTrajectory { condition: *self, target: 'F' })?,
                    &params.automated_trajectory,
                )?),
            },
            // Nothing of a trial without a fixture reads CAM1 (the simulated person has eyes
            // of their own, `operator/`): the camera is neither rendered nor run.
            Condition::NoFixture => Design { detector: DetectorParams::default(), vision: Vision::Unused, fixture: Box::new(NoFixture) },
        })
    }
}

/// The library of ref. [2]'s design: every trained trajectory fixture.
pub const LIBRARY_TARGETS: [char; 2] = ['E', 'F'];

/// Trained trajectory fixtures (`demos.rs`, models/fixtures/).
#[derive(Default)]
pub struct Fixtures {
    /// The trained fixture towards E.
    pub towards_e: Option<TrajectoryFixture>,
    /// … towards F.
    pub towards_f: Option<TrajectoryFixture>,
    /// The dynamical-system fixture towards E (`velocity_fields.rs`), if trained.
    pub velocity_field_towards_e: Option<vfbench_controller::framework::DsFixture>,
}

impl Fixtures {
    /// The fixture towards `target` (E or F), if trained.
    pub fn towards(&self, target: char) -> Option<&TrajectoryFixture> {
        match target {
            'E' => self.towards_e.as_ref(),
            'F' => self.towards_f.as_ref(),
            _ => None,
        }
    }
}

/// Why a condition's design could not be built.
#[derive(Debug, thiserror::Error)]
pub enum DesignError {
    /// The condition's dynamical-system fixture is not trained.
    #[error(
        "condition {} needs the dynamical-system fixture towards E (models/fixtures/ds_towards_E.txt, or the set's folder); run `vfbench train-fixture --velocity-field`",
        condition.name()
    )]
    MissingVelocityField {
        /// The condition.
        condition: Condition,
    },
    /// The condition's trajectory fixture is not trained.
    #[error(
        "condition {} needs the trajectory fixture towards {target} (models/fixtures/trajectory_towards_{target}.gmm); run `vfbench train-fixture`",
        condition.name()
    )]
    MissingTrajectory {
        /// The condition.
        condition: Condition,
        /// The target its fixture leads to.
        target: char,
    },
    /// The controller refused the design's parameters.
    #[error(transparent)]
    Controller(#[from] ControllerError),
    /// A design's parameter is out of its range.
    #[error(transparent)]
    Params(#[from] crate::ranges::ConfigError),
}

/// What a condition does with the detections.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Vision {
    /// Every detected connector becomes a tracked Gaussian (IV-A): the MoE's experts.
    Tracked,
    /// ref. [3]: the one detection nearest the programmed target, if within the radius.
    ProgrammedTarget {
        /// A detection farther than this from the programmed target is ignored (m).
        accept_radius_m: f64,
    },
    /// The design reads no detections: CAM1 is not rendered and the detector not run (the
    /// trial's detection metrics stay empty).
    Unused,
}

/// What a condition runs: its perception and its fixture design.
pub struct Design<'f> {
    /// Algorithm 1's parameters for this condition.
    pub detector: DetectorParams,
    /// What the condition reads of the camera.
    pub vision: Vision,
    /// The fixture design.
    pub fixture: Box<dyn FixtureDesign + 'f>,
}

impl Design<'_> {
    /// The trajectory fixture the design draws on, if any.
    pub fn trajectory(&self) -> Option<&TrajectoryFixture> {
        self.fixture.trajectory()
    }

    /// The fixture wrench of one tick. `keep` receives the controller's full output when a
    /// recording wants it.
    pub fn wrench(&mut self, input: &FixtureInput, keep: Option<&mut Option<FixtureOutput>>) -> Result<FixtureForces, ControllerError> {
        self.fixture.tick(input, keep)
    }
}

#[cfg(test)]
mod tests {
    use super::Condition;

    #[test]
    fn every_registered_design_has_its_own_name_and_seed_code() {
        use clap::ValueEnum;
        let all = Condition::ALL;
        assert_eq!(all.len(), Condition::value_variants().len(), "Condition::ALL lists every variant");
        for (i, a) in all.iter().enumerate() {
            for b in &all[..i] {
                assert_ne!(a.name(), b.name());
                assert_ne!(a.seed_code(), b.seed_code(), "{} and {} share a seed code", a.name(), b.name());
            }
            // The CLI and the files spell it the same way.
            assert_eq!(a.to_possible_value().map(|v| v.get_name().to_string()), Some(a.name().to_string()));
            assert_eq!(serde_json::to_value(a).ok(), Some(serde_json::Value::String(a.name().into())));
        }
        // The paper's codes never change: the committed studies' seeds derive from them.
        assert_eq!(Condition::STUDY.map(|c| c.seed_code()), [1, 2, 3, 4],);
    }
}
