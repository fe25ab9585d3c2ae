//! vfbench experiments: the glue between `vfbench-sim`, the controller and the detector — the
//! closed-loop trial, the simulated operator, the study, its statistics and its figures.
//!
//! Mühlbauer et al., "A Probabilistic Approach to Multi-Modal Adaptive Virtual Fixtures", IEEE
//! RA-L 2024. Section and equation numbers are the paper's.
//!
//! One tick of a trial, top to bottom ([`episode::Episode::tick`]):
//!
//! | stage | paper | module |
//! |---|---|---|
//! | observe both arms (q, q̇, x_ee, J, bias torques) | III-A | [`episode`] |
//! | CAM1 at the camera rate, delivered after the latency | VI-A | [`perception`] |
//! | camera model, Algorithm 1, tool mask, world frame | IV-A, Alg. 1 | [`camera`], [`detection`] |
//! | MLE (5)–(6), insertion pose, tracking; or ref. [3]'s one target | IV-A | [`perception`] |
//! | the condition's fixture design: MoE/PoE (7)–(16), ref. [3], ref. [2], an ablation | IV, V | [`condition`], [`designs`] |
//! | teleoperation coupling (1)–(2) | III-A | `vfbench_controller::teleop`, called in [`episode`] |
//! | the operator's hand on the input device | VI-C (simulated) | [`operator`] |
//! | what the operator reads from the console's views (operator v3) | VI-C (simulated) | [`console`], `operator::vision` |
//! | τ = Jᵀw + gravity compensation, MuJoCo step | III-A | [`episode`] |
//! | metrics, end of the trial | VI-C, Table I | [`metrics`], [`judge`] |
//! | what is kept: trace, rerun recording | – | [`trace`], [`recording`] |
//!
//! Around the trial:
//!
//! | what | paper | module |
//! |---|---|---|
//! | a trial's configuration; what is observed of it | – | [`config`] |
//! | every random stream and its seed | – | [`seeds`] |
//! | poses of the task (insertion pose, plug against socket) | VI-C | [`geometry`] |
//! | the study: plan, counterbalancing, parallel runner, resume | VI-C | [`study`] |
//! | the operator's calibration on a held-out population | VI-C, Table I | [`calibrate`] |
//! | the conclusions across operator populations | – | [`sensitivity`], `operator::population` |
//! | a change of target near the board (flexibility) | VI-C, Table I | [`flexibility`] |
//! | a study over a grid of configuration values | – | [`sweep`] |
//! | hyperparameters searched (CMA-ES) on a training population, checked on a held-out one | (8), (11) | [`tune`] |
//! | two studies compared trial by trial, and Table I with its bootstrap spread | – | [`compare`] |
//! | a study split into shards (Slurm array tasks) and merged | – | [`shard`] |
//! | Table I and Table II, the report | Tables I, II | [`report`], [`stats`] |
//! | figures from recorded data | Figs. 5, 7 | [`figures`] |
//! | CSV with columns from serde | – | [`table`] |
//! | demonstrations, DTW, the trajectory fixtures' GMMs | V-A | [`demos`] |
//! | detector evaluation on renders | IV-A | [`detector_eval`] |
//! | benchmarks of the simulation and the loop | – | [`bench`] |
//! | provenance next to every result | – | [`provenance`] |
//! | inverse kinematics for start poses | – | [`ik`] |

pub mod bench;
pub mod calibrate;
pub mod camera;
pub mod camera_pipeline;
pub mod compare;
pub mod comparison;
pub mod condition;
pub mod config;
pub mod console;
pub mod demos;
pub mod designs;
pub mod detection;
pub mod detector_eval;
pub mod episode;
pub mod figures;
pub mod flexibility;
pub mod geometry;
pub mod ik;
pub mod judge;
pub mod lighting;
pub mod merge;
pub mod metrics;
pub mod operator;
pub mod perception;
pub mod provenance;
pub mod rasteriser;
pub mod recording;
pub mod report;
pub mod seeds;
pub mod sensitivity;
pub mod shard;
pub mod stats;
pub mod study;
pub mod sweep;
pub mod table;
pub mod trace;
pub mod tune;

pub use condition::{Condition, Fixtures};
pub use config::{Outputs, TrialConfig, TrialSettings};
pub use episode::{run_trial, Episode, TrialResult};
pub use metrics::Metrics;

/// The `log` target of a trial's trace lines (`vfbench trial --trace`, [`trace`]).
pub const TRACE_TARGET: &str = "vfbench::trace";
