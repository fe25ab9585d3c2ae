//! vfbench-sim: the only crate that touches MuJoCo (2.2.2, system library) and OpenGL (OSMesa).
//!
//! - [`Sim`]: load an MJCF scene, resolve names once, step at the model's timestep, read arm
//!   states (joint positions/velocities, end-effector pose, 6×7 Jacobian, bias torques), command
//!   joint torques, read contact forces between watched bodies.
//! - [`Renderer`]: off-screen RGB and linear depth of a named camera with its pinhole intrinsics
//!   and pose.
//! - [`models`]: the generator of the MJCF files in `models/` and the dimensions other crates
//!   need (socket poses, plug size, tolerances).
//!
//! MuJoCo's own error handler never runs: errors come back as [`SimError`]/[`RenderError`].
//!
//! Every `unsafe` block says why it is sound (`// SAFETY:`); clippy enforces it.
#![deny(clippy::undocumented_unsafe_blocks)]

pub mod error;
pub mod image;
pub mod models;
pub mod render;
pub mod sim;

pub use error::{ElementKind, ImageError, RenderError, SimError};
pub use render::{Channels, Frame, PinholeIntrinsics, Renderer, Snapshot};
pub use sim::{
    ActuatorId, ArmId, ArmState, ArmVector, BodyId, CameraId, ContactPairId, ContactReading, GeomId, GeomInfo, GeomShape, JointId,
    LightColor, LightId, ModelKey, Sim, SimWarning, SiteId, ARM_DOF,
};

/// Path of the repository root (where `models/` and `scenes/` are): the folder above this
/// crate's manifest, as it was when the binary was built.
pub fn repo_root() -> std::path::PathBuf {
    let manifest_dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    manifest_dir.parent().unwrap_or(manifest_dir).to_path_buf()
}

/// The default scene, `scenes/cubesat_insertion.xml`.
pub fn default_scene_path() -> std::path::PathBuf {
    repo_root().join("scenes").join("cubesat_insertion.xml")
}
