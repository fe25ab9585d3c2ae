//! Every `vfbench` subcommand that runs trials or writes a result folder, as a library function:
//! `execute(&Batch, …) -> Result<…>`, which the binary calls after parsing its arguments and the
//! tests call directly. Each returns the text the command prints (its report in Markdown) and
//! writes its folder's outputs; progress goes to the log.
//!
//! | command | function | writes |
//! |---|---|---|
//! | `vfbench study` | [`study::execute`] | the study folder (`report::write_outputs`) |
//! | `vfbench merge` | [`study::merge`] | the merged study folder |
//! | `vfbench calibrate` | [`calibrate::execute`] | calibration.{md,json}, one study per b |
//! | `vfbench sensitivity` | [`sensitivity::execute`] | sensitivity.{md,json,png}, a study per population |
//! | `vfbench flexibility` | [`flexibility::execute`] | flexibility.{md,json}, a study per variant and target |
//! | `vfbench designs` | [`designs::execute`] | designs.{md,json}, the study and the flexibility experiment |
//! | `vfbench sweep` | [`sweep::execute`] | sweep.md, points.csv, trials.csv, a study per point |
//! | `vfbench link` | [`link::execute`] | link.{md,json}, points.csv, trials.csv, figures, a study per point |
//! | `vfbench tune` | [`tune::execute`] | tune.{md,json}, history.csv, every evaluation's study |
//! | `vfbench people` | [`people::execute`] | people.{md,json}: people's trials beside a simulated study (nothing run) |
//! | `vfbench track-oc` | [`track_oc::execute`] | track_oc.{md,json} (synthetic streams, no trial) |
//! | `vfbench automation` | [`automation::execute`] | automation.{md,json}: the automated trajectory fixture, hands off (VIII-D) |
//! | `vfbench trial` | [`trial::execute`] | nothing: the trial's record with its provenance |
//! | `vfbench bench`, `bench-loop`, `eval-detector` | [`measure`] | the benchmark's {md,json} |

pub mod automation;
pub mod calibrate;
pub mod designs;
pub mod flexibility;
pub mod link;
pub mod measure;
pub mod people;
pub mod replication;
pub mod sensitivity;
pub mod study;
pub mod sweep;
pub mod track_oc;
pub mod trial;
pub mod tune;
