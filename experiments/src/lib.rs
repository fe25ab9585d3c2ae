//! vfbench experiments: the glue between `vfbench-sim`, the controller and the detector: the
//! closed-loop episode, the simulated operator, the study runner and its statistics.

pub mod bench;
pub mod camera;
pub mod demos;
pub mod detector_eval;
pub mod episode;
pub mod figures;
pub mod ik;
pub mod operator;
pub mod perception;
pub mod provenance;
pub mod recording;
pub mod report;
pub mod stats;
pub mod study;
