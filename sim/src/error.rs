//! Typed errors of the simulation layer. Every MuJoCo message is carried verbatim.

use std::path::PathBuf;

/// What kind of named element a look-up was for.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ElementKind {
    Body,
    Joint,
    Site,
    Camera,
    Actuator,
    Keyframe,
    Light,
}

impl std::fmt::Display for ElementKind {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let s = match self {
            ElementKind::Body => "body",
            ElementKind::Joint => "joint",
            ElementKind::Site => "site",
            ElementKind::Camera => "camera",
            ElementKind::Actuator => "actuator",
            ElementKind::Keyframe => "keyframe",
            ElementKind::Light => "light",
        };
        f.write_str(s)
    }
}

#[derive(Debug, thiserror::Error)]
pub enum SimError {
    #[error("scene file not found: {0}")]
    FileNotFound(PathBuf),
    #[error("scene path is not valid UTF-8 or contains a NUL byte: {0}")]
    BadPath(PathBuf),
    #[error("MuJoCo could not load {path}: {message}")]
    Load { path: PathBuf, message: String },
    #[error("MuJoCo error: {0}")]
    MuJoCo(String),
    #[error("no {kind} named '{name}' in the model")]
    UnknownName { kind: ElementKind, name: String },
    #[error("joint '{name}' is not a hinge or slide joint with one degree of freedom")]
    NotAOneDofJoint { name: String },
    #[error("actuator '{name}' does not drive joint '{joint}' directly")]
    ActuatorMismatch { name: String, joint: String },
    #[error("simulation became unstable at t = {time_s} s ({warning}); MuJoCo reset the state, call reset() to go on")]
    Unstable { time_s: f64, warning: String },
    #[error("a previous MuJoCo error left the simulation unusable; call reset() first")]
    Poisoned,
    #[error("non-finite value given for {what}")]
    NonFinite { what: &'static str },
    #[error("this {kind} id was resolved from another model; resolve it from this Sim")]
    ForeignId { kind: &'static str },
}

#[derive(Debug, thiserror::Error)]
pub enum RenderError {
    #[error("could not create an OSMesa context (is libosmesa6 installed?)")]
    NoContext,
    #[error("requested {width}x{height} exceeds the model's offscreen buffer {max_width}x{max_height}: raise <visual><global offwidth offheight> in the scene")]
    TooLarge { width: u32, height: u32, max_width: u32, max_height: u32 },
    #[error("image size must be positive, got {width}x{height}")]
    ZeroSize { width: u32, height: u32 },
    #[error("MuJoCo rendering error: {0}")]
    MuJoCo(String),
    #[error("this renderer was made for another model; make one from this Sim")]
    ForeignModel,
    #[error("this snapshot holds no scene yet: take one before drawing it")]
    EmptySnapshot,
    #[error(transparent)]
    Sim(#[from] SimError),
}

#[derive(Debug, thiserror::Error)]
pub enum ImageError {
    #[error("cannot write {}", path.display())]
    Io { path: PathBuf, source: std::io::Error },
    #[error("PNG encoding of {path} failed: {message}")]
    Encode { path: PathBuf, message: String },
    #[error("buffer has {got} values, expected {expected} for {width}x{height}")]
    Size { got: usize, expected: usize, width: u32, height: u32 },
}
