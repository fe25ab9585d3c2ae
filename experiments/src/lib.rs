//! vfbench-experiments: the study kinds built on a study and its report — each one a library
//! function the `vfbench` binary calls and the tests call directly.
//!
//! | what | paper | module |
//! |---|---|---|
//! | the operator's calibration on a held-out population | VI-C, Table I | [`calibrate`] |
//! | the conclusions across operator populations | – | [`sensitivity`] |
//! | a change of target near the board (flexibility) | VI-C, Table I | [`flexibility`] |
//! | the fixture designs compared on the default study and the switch | – | [`comparison`] |
//! | a study over a grid of configuration values | – | [`sweep`] |
//! | the design over a communication link: couplings × round trips × channels | – | [`link_sweep`] |
//! | hyperparameters searched (CMA-ES) on a training population, checked on a held-out one | (8), (11) | [`tune`] |
//! | detector evaluation on renders | IV-A | [`detector_eval`] |
//! | the automated trajectory fixture's accuracy, hands off (arXiv 2506.10239) | VIII-D | [`automation`] |
//! | the tracker's operating characteristic per confirmation rule | IV-A | [`track_oc`] |
//! | benchmarks of the simulation and the loop | – | [`bench`] |
//! | every subcommand as a library function (the binary only parses and dispatches) | – | [`commands`] |
//! | which runs made each study folder (revisions, clean or not, reused sources) | – | [`passes`] |
//! | figures quoted in hand-written pages, checked against their sources | – | [`quoted`] |
//! | … computed from trial records (a count, an extreme, an average over a filter) | – | [`quoted_records`] |
//! | what every batch command sets up: workers, fixtures, command line, clock | – | [`batch`] |
//!
//! Below: `vfbench-trial`, `vfbench-study`, `vfbench-report`. Above: the binary.

pub mod automation;
pub mod batch;
pub mod bench;
pub mod calibrate;
pub mod commands;
pub mod comparison;
pub mod detector_eval;
pub mod flexibility;
pub mod link_sweep;
pub mod passes;
pub mod quoted;
pub mod quoted_records;
pub mod replication;
pub mod sensitivity;
pub mod sweep;
pub mod track_oc;
pub mod tune;
pub mod verify;
