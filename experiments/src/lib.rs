//! vfbench experiments: the glue between `vfbench-sim`, the controller and the detector.
//! At this stage: inverse kinematics for placing the arms, and the simulation benchmarks.

pub mod bench;
pub mod camera;
pub mod demos;
pub mod detector_eval;
pub mod episode;
pub mod ik;
pub mod operator;
pub mod perception;
pub mod provenance;
