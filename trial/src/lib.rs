//! vfbench-trial: one closed-loop trial of the CubeSat insertion — the scene's settings, the
//! camera and the detections, the fixture designs, the simulated operator and the console it
//! looks at, the metrics and what is kept of a trial (trace, rerun recording).
//!
//! Mühlbauer et al., "A Probabilistic Approach to Multi-Modal Adaptive Virtual Fixtures", IEEE
//! RA-L 2024. Section and equation numbers are the paper's. The crates above this one
//! (`vfbench-study`, `vfbench-report`, `vfbench-experiments`, the `vfbench` binary) run many
//! trials; nothing here knows of them.
//!
//! One tick of a trial, top to bottom ([`episode::Episode::tick`]):
//!
//! | stage | paper | module |
//! |---|---|---|
//! | observe both arms (q, q̇, x_ee, J, bias torques) | III-A | [`episode`] |
//! | CAM1 at the camera rate, delivered after the latency | VI-A | [`perception`] |
//! | camera model, Algorithm 1, tool mask, world frame | IV-A, Alg. 1 | [`camera`], [`camera_pipeline`], [`detection`] |
//! | MLE (5)–(6), insertion pose, tracking; or ref. [3]'s one target | IV-A | [`perception`] |
//! | the condition's fixture design: MoE/PoE (7)–(16), ref. [3], ref. [2], an ablation | IV, V | [`condition`], [`designs`] |
//! | teleoperation coupling (1)–(2) | III-A | `vfbench_controller::teleop`, called in [`episode`] |
//! | the operator's hand on the input device | VI-C (simulated) | [`operator`] |
//! | what the operator reads from the console's views (operator v3) | VI-C (simulated) | [`console`], `operator::vision` |
//! | τ = Jᵀw + gravity compensation, MuJoCo step | III-A | [`episode`] |
//! | metrics, end of the trial; the fixture force towards another socket | VI-C, Table I | [`metrics`], [`judge`], [`false_pull`] |
//! | what is kept: trace, rerun recording | – | [`trace`], [`recording`] |
//!
//! Around the tick:
//!
//! | what | paper | module |
//! |---|---|---|
//! | a trial's configuration; what is observed of it | – | [`config`] |
//! | the valid range of every numeric setting, the one configuration error | – | [`ranges`] |
//! | the scene's lighting as a setting | – | [`lighting`] |
//! | every random stream and its seed | – | [`seeds`] |
//! | poses of the task (insertion pose, plug against socket) | VI-C | [`geometry`] |
//! | inverse kinematics for start poses; the tool placed for a view | – | [`ik`], [`placement`] |
//! | demonstrations, DTW, the trajectory fixtures' GMMs | V-A | [`demos`] |
//! | the trajectory fixtures trained on different demonstrations, by set | V-A | [`fixture_sets`] |
//! | CSV with columns from serde | – | [`table`] |
//! | results written whole, every I/O error naming its path | – | [`files`] |
//! | which thread rasterises the renders | – | [`rasteriser`] |
//! | a trial's wall time estimated from its settings | – | [`cost`] |
//! | a trial steered tick by tick from outside (the arbitration's share, the state seen) | – | [`steering`] |
//! | a person's device (keyboard, gamepad) moving the hand's set-point instead of the operator | – | [`person`] |

pub mod camera;
pub mod camera_pipeline;
pub mod condition;
pub mod config;
pub mod console;
pub mod cost;
pub mod demos;
pub mod designs;
pub mod detection;
pub mod episode;
pub mod false_pull;
pub mod files;
pub mod fixture_sets;
pub mod geometry;
pub mod ik;
pub mod judge;
pub mod lighting;
pub mod link;
pub mod metrics;
pub mod operator;
pub mod perception;
pub mod person;
pub mod placement;
pub mod predictor;
pub mod ranges;
pub mod rasteriser;
pub mod recording;
pub mod seeds;
pub mod start;
pub mod steering;
pub mod table;
mod task;
pub mod trace;
pub mod velocity_fields;

pub use condition::{Condition, Fixtures};
pub use config::{Outputs, TrialConfig, TrialSettings};
pub use episode::{run_trial, Episode, TrialResult};
pub use metrics::Metrics;

/// The `log` target of a trial's trace lines (`vfbench trial --trace`, [`trace`]).
pub const TRACE_TARGET: &str = "vfbench::trace";
