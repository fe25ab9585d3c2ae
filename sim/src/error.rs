//! Typed errors of the simulation layer. Every MuJoCo message is carried verbatim.

use std::path::PathBuf;

/// What kind of named element a look-up was for.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ElementKind {
    /// A `<body>`.
    Body,
    /// A `<joint>`.
    Joint,
    /// A `<site>`.
    Site,
    /// A `<camera>`.
    Camera,
    /// An actuator (`<motor>`, …).
    Actuator,
    /// A `<key>`.
    Keyframe,
    /// A `<light>`.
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

/// Why the simulation refused or failed (MuJoCo's own messages carried verbatim).
#[derive(Debug, thiserror::Error)]
pub enum SimError {
    /// No file at the scene's path.
    #[error("scene file not found: {0}")]
    FileNotFound(PathBuf),
    /// A path MuJoCo's C API cannot take.
    #[error("scene path is not valid UTF-8 or contains a NUL byte: {0}")]
    BadPath(PathBuf),
    /// MuJoCo refused the scene.
    #[error("MuJoCo could not load {path}: {message}")]
    Load {
        /// The scene.
        path: PathBuf,
        /// MuJoCo's message.
        message: String,
    },
    /// An error MuJoCo reported during a call.
    #[error("MuJoCo error: {0}")]
    MuJoCo(String),
    /// A look-up by a name the model does not have.
    #[error("no {kind} named '{name}' in the model")]
    UnknownName {
        /// What was looked up.
        kind: ElementKind,
        /// The name.
        name: String,
    },
    /// A joint that is not a hinge or a slide.
    #[error("joint '{name}' is not a hinge or slide joint with one degree of freedom")]
    NotAOneDofJoint {
        /// The joint.
        name: String,
    },
    /// An actuator that does not drive the joint it was paired with.
    #[error("actuator '{name}' does not drive joint '{joint}' directly")]
    ActuatorMismatch {
        /// The actuator.
        name: String,
        /// The joint.
        joint: String,
    },
    /// A step that blew up: MuJoCo reset the state.
    #[error("simulation became unstable at t = {time_s} s ({warning}); MuJoCo reset the state, call reset() to go on")]
    Unstable {
        /// Simulated time (s).
        time_s: f64,
        /// MuJoCo's warning.
        warning: String,
    },
    /// Every call after an unstable step, until `reset()`.
    #[error("a previous MuJoCo error left the simulation unusable; call reset() first")]
    Poisoned,
    /// A NaN or infinity given as an input.
    #[error("non-finite value given for {what}")]
    NonFinite {
        /// The input.
        what: &'static str,
    },
    /// An id resolved from another model.
    #[error("this {kind} id was resolved from another model; resolve it from this Sim")]
    ForeignId {
        /// The id's kind.
        kind: &'static str,
    },
}

/// Why a render failed.
#[derive(Debug, thiserror::Error)]
pub enum RenderError {
    /// No OSMesa context (the library missing).
    #[error("could not create an OSMesa context (is libosmesa6 installed?)")]
    NoContext,
    /// An image larger than the model's offscreen buffer.
    #[error("requested {width}x{height} exceeds the model's offscreen buffer {max_width}x{max_height}: raise <visual><global offwidth offheight> in the scene")]
    TooLarge {
        /// Asked width (px).
        width: u32,
        /// Asked height (px).
        height: u32,
        /// The buffer's width (px).
        max_width: u32,
        /// The buffer's height (px).
        max_height: u32,
    },
    /// A zero width or height.
    #[error("image size must be positive, got {width}x{height}")]
    ZeroSize {
        /// Asked width (px).
        width: u32,
        /// Asked height (px).
        height: u32,
    },
    /// An error MuJoCo's renderer reported.
    #[error("MuJoCo rendering error: {0}")]
    MuJoCo(String),
    /// A renderer used with another model's `Sim`.
    #[error("this renderer was made for another model; make one from this Sim")]
    ForeignModel,
    /// A snapshot drawn before one was taken.
    #[error("this snapshot holds no scene yet: take one before drawing it")]
    EmptySnapshot,
    /// The simulation's own error.
    #[error(transparent)]
    Sim(#[from] SimError),
}

/// Why an image could not be written.
#[derive(Debug, thiserror::Error)]
pub enum ImageError {
    /// The file could not be written.
    #[error("cannot write {}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// The I/O error.
        source: std::io::Error,
    },
    /// The PNG encoder failed.
    #[error("PNG encoding of {path} failed: {message}")]
    Encode {
        /// The file.
        path: PathBuf,
        /// The encoder's message.
        message: String,
    },
    /// A buffer whose length does not match the size.
    #[error("buffer has {got} values, expected {expected} for {width}x{height}")]
    Size {
        /// The buffer's length.
        got: usize,
        /// What the size needs.
        expected: usize,
        /// Width (px).
        width: u32,
        /// Height (px).
        height: u32,
    },
}
