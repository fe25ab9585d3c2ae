//! vfbench-study: many trials as one study — the plan (participants, counterbalanced blocks,
//! seeds), the parallel runner with its lock, resume and retry, the records, shards and their
//! merge, and the provenance written beside every result.
//!
//! | what | paper | module |
//! |---|---|---|
//! | the study: plan, counterbalancing, parallel runner, resume, records | VI-C | [`study`] (its design in `plan.rs`, its records in `record.rs`, both re-exported; the folder's lock in `lock.rs`, the progress bar in `progress.rs`) |
//! | a study split into shards (Slurm array tasks) | – | [`shard`] |
//! | shards merged into one study folder | – | [`merge`] |
//! | provenance next to every result (revision, machine, command) | – | [`provenance`] |
//! | the NASA-TLX and SUS a person answers in `vfbench play`, scored | VI-C | [`questionnaire`] |
//!
//! Below: `vfbench-trial` (one trial). Above: `vfbench-report` (what a study's records say) and
//! `vfbench-experiments` (the study kinds built on studies).

mod lock;
pub mod merge;
mod plan;
mod progress;
pub mod provenance;
pub mod questionnaire;
mod record;
pub mod shard;
pub mod study;
