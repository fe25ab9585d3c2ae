//! The study's conditions, and the one place that decides what each runs: its detector, what it
//! does with the detections, and how it arbitrates between the fixtures ([`Design`]).
//!
//! | condition | detector | vision | fixtures and arbitration |
//! |---|---|---|---|
//! | `prob-multi-modal` | Algorithm 1, 7 thresholds | every connector tracked, MoE (7)–(10) | PoE (16) of the MoE and the trajectory fixture towards E |
//! | `prob-visual-servoing` | Algorithm 1, 7 thresholds | every connector tracked, MoE | the MoE alone (P = 1) |
//! | `multi-modal` (ref. [3]) | one fixed threshold | the detection nearest the programmed F | hand-designed switch between vision and the trajectory fixture towards F |
//! | `no-fixture` | Algorithm 1 (tracked, for the metrics only) | – | none |

use nalgebra::Vector6;
use serde::{Deserialize, Serialize};
use vfbench_controller::baseline::{baseline_wrench, BaselineParams};
use vfbench_controller::fixture::{bound_wrench, ControllerParams, FixtureOutput, VirtualFixtureController};
use vfbench_controller::manifold::Pose;
use vfbench_controller::trajectory::TrajectoryFixture;
use vfbench_controller::ControllerError;
use vfbench_detector::DetectorParams;

/// The fixture wrench is bounded at this force (N): a fixture that jumps to a wrong target
/// must not yank the arm. Assumption: the paper gives no bound; 15 N is several times the
/// guidance forces of Fig. 6 and well under the LWR's payload force.
pub const MAX_FIXTURE_FORCE_N: f64 = 15.0;
/// … and this torque (N·m): the controller's default bound.
pub const MAX_FIXTURE_TORQUE_NM: f64 = 4.0;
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

    /// A fixed code for seeding (independent of the condition's position in a study).
    pub fn seed_code(&self) -> u64 {
        match self {
            Condition::ProbMultiModal => 1,
            Condition::ProbVisualServoing => 2,
            Condition::MultiModal => 3,
            Condition::NoFixture => 4,
        }
    }

    /// The trajectory fixture this condition needs, if any: towards E for the probabilistic
    /// multi-modal condition (VI-C), towards F for ref. [3] ("guided directly to F").
    pub fn trajectory_target(&self) -> Option<char> {
        match self {
            Condition::ProbMultiModal => Some('E'),
            Condition::MultiModal => Some('F'),
            Condition::ProbVisualServoing | Condition::NoFixture => None,
        }
    }

    /// What this condition runs. A condition whose trajectory fixture is not trained is an
    /// error: it would silently become another condition.
    pub fn design<'f>(&self, fixtures: &'f Fixtures, gating_length_xy_m: f64) -> Result<Design<'f>, DesignError> {
        let trajectory = match self.trajectory_target() {
            Some(target) => Some(fixtures.towards(target).ok_or(DesignError::MissingTrajectory { condition: *self, target })?),
            None => None,
        };
        let tracked = |arbitration| Design { detector: DetectorParams::default(), vision: Vision::Tracked, arbitration };
        Ok(match self {
            Condition::ProbMultiModal | Condition::ProbVisualServoing => {
                let mut params = ControllerParams { max_force_n: MAX_FIXTURE_FORCE_N, ..Default::default() };
                params.moe.gating_lengths[0] = gating_length_xy_m;
                params.moe.gating_lengths[1] = gating_length_xy_m;
                tracked(Arbitration::ProductOfExperts { controller: Box::new(VirtualFixtureController::new(params)?), trajectory })
            }
            Condition::MultiModal => Design {
                detector: DetectorParams::single_threshold(DetectorParams::default().nominal_threshold),
                vision: Vision::ProgrammedTarget { accept_radius_m: BASELINE_ACCEPT_RADIUS_M },
                arbitration: Arbitration::HandDesigned { params: Box::new(BaselineParams::default()), trajectory },
            },
            Condition::NoFixture => tracked(Arbitration::None),
        })
    }
}

/// Trained trajectory fixtures (`demos.rs`, models/fixtures/).
#[derive(Default)]
pub struct Fixtures {
    pub towards_e: Option<TrajectoryFixture>,
    pub towards_f: Option<TrajectoryFixture>,
}

impl Fixtures {
    pub fn towards(&self, target: char) -> Option<&TrajectoryFixture> {
        match target {
            'E' => self.towards_e.as_ref(),
            'F' => self.towards_f.as_ref(),
            _ => None,
        }
    }
}

#[derive(Debug, thiserror::Error)]
pub enum DesignError {
    #[error(
        "condition {} needs the trajectory fixture towards {target} (models/fixtures/trajectory_towards_{target}.gmm); run `vfbench train-fixture`",
        condition.name()
    )]
    MissingTrajectory { condition: Condition, target: char },
    #[error(transparent)]
    Controller(#[from] ControllerError),
}

/// What a condition does with the detections.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Vision {
    /// Every detected connector becomes a tracked Gaussian (IV-A): the MoE's experts.
    Tracked,
    /// ref. [3]: the one detection nearest the programmed target, if within the radius.
    ProgrammedTarget { accept_radius_m: f64 },
}

/// How a condition arbitrates between its fixtures.
pub enum Arbitration<'f> {
    /// The paper's: MoE (7)–(10), stiffness (11), PoE (16) with the trajectory fixture if any.
    ProductOfExperts {
        controller: Box<VirtualFixtureController>,
        trajectory: Option<&'f TrajectoryFixture>,
    },
    /// ref. [3]'s hand-designed switch between the vision target and the trajectory fixture.
    HandDesigned {
        params: Box<BaselineParams>,
        trajectory: Option<&'f TrajectoryFixture>,
    },
    None,
}

/// What a condition runs.
pub struct Design<'f> {
    pub detector: DetectorParams,
    pub vision: Vision,
    pub arbitration: Arbitration<'f>,
}

/// What the fixtures see at one tick.
pub struct FixtureInput<'a> {
    pub x_ee: &'a Pose,
    /// The tracked connectors' Gaussians (insertion poses), for [`Vision::Tracked`].
    pub experts: &'a vfbench_controller::fixture::CheckedExperts,
    /// The expected target of (18): the board centre at insertion height.
    pub x_expected: &'a Pose,
    /// ref. [3]'s current vision target, for [`Vision::ProgrammedTarget`].
    pub vision_target: Option<&'a Pose>,
}

/// The fixtures' output at one tick.
#[derive(Debug, Clone, Copy)]
pub struct FixtureForces {
    /// ŵ_VF (world frame): what the remote robot gets from the fixtures.
    pub wrench_world: Vector6<f64>,
    /// ‖w_VS‖ and ‖w_PB‖ (N), each fixture alone before the product (NaN where there is none).
    pub visual_n: f64,
    pub trajectory_n: f64,
    /// ‖ŵ − w_VS‖ (N): what the trajectory fixture adds to the visual one (P = 2 only).
    pub trajectory_added_n: Option<f64>,
    /// The trajectory fixture failed to give an expert this tick (counted in the metrics).
    pub trajectory_error: bool,
}

impl Design<'_> {
    /// The trajectory fixture, if the condition has one.
    pub fn trajectory(&self) -> Option<&TrajectoryFixture> {
        match &self.arbitration {
            Arbitration::ProductOfExperts { trajectory, .. } | Arbitration::HandDesigned { trajectory, .. } => *trajectory,
            Arbitration::None => None,
        }
    }

    /// The fixture wrench. `keep` receives the controller's full output when a recording wants
    /// it (a [`FixtureOutput`] is a kilobyte: not copied otherwise).
    pub fn wrench(&self, input: &FixtureInput, keep: Option<&mut Option<FixtureOutput>>) -> Result<FixtureForces, ControllerError> {
        let mut forces = FixtureForces {
            wrench_world: Vector6::zeros(),
            visual_n: f64::NAN,
            trajectory_n: f64::NAN,
            trajectory_added_n: None,
            trajectory_error: false,
        };
        match &self.arbitration {
            Arbitration::ProductOfExperts { controller, trajectory } => {
                let out = controller.tick_checked(input.x_ee, input.experts, Some(input.x_expected), *trajectory)?;
                forces.wrench_world = out.wrench_world;
                forces.visual_n = out.wrench_vs_world.fixed_rows::<3>(0).norm();
                if trajectory.is_some() {
                    forces.trajectory_n = out.wrench_pb_world.fixed_rows::<3>(0).norm();
                    forces.trajectory_added_n = Some((out.wrench_world - out.wrench_vs_world).fixed_rows::<3>(0).norm());
                }
                if let Some(slot) = keep {
                    *slot = Some(out);
                }
            }
            Arbitration::HandDesigned { params, trajectory } => {
                let traj_target = match trajectory.map(|tf| tf.expert(input.x_ee)) {
                    Some(Ok(g)) => Some(g.mean),
                    Some(Err(_)) => {
                        forces.trajectory_error = true;
                        None
                    }
                    None => None,
                };
                let mut w = baseline_wrench(input.x_ee, input.vision_target, traj_target.as_ref(), params)?;
                bound_wrench(&mut w, MAX_FIXTURE_FORCE_N, MAX_FIXTURE_TORQUE_NM);
                forces.wrench_world = w;
            }
            Arbitration::None => {}
        }
        Ok(forces)
    }
}
