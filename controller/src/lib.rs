//! vfbench-controller: the paper's Sections III–V as a library (nalgebra only).
//!
//! Mühlbauer, Hulin, Weber, Calinon, Stulp, Albu-Schäffer, Silvério, "A Probabilistic Approach to
//! Multi-Modal Adaptive Virtual Fixtures", IEEE RA-L 2024. Equation numbers are the paper's.
//!
//! | paper | module / item |
//! |---|---|
//! | R³ × S³, Log/Exp, parallel transport (III-B, ref. [21]) | [`manifold`] |
//! | Gaussian (4), MLE (5)–(6) | [`gaussian::Gaussian`] |
//! | tracking, Kalman fusion (IV-A) | [`tracking::Tracker`] |
//! | gating (8), dead zone (17), init expert (18), MoE (7), moment matching (9)–(10) | [`moe`], [`mixture`] |
//! | variable stiffness (11), zero insertion-axis stiffness (VI-A a) | [`stiffness`] |
//! | GMM on R¹×R³×S³, GMR (13)–(14) | [`gmm`] |
//! | trajectory fixture: D samples, two nearest, interpolation (V-A) | [`trajectory`] |
//! | fixture wrench (3), PoE (15)–(16), bound | [`fixture`], [`poe`] |
//! | teleoperation (1)–(2), τ = Jᵀw | [`teleop`] |
//! | (1)–(2) over a delayed, lossy link; time-domain passivity | [`link`] |
//! | the Multi-Modal baseline of ref. [3] | [`baseline`] |
//! | input checks: covariances, rotations, their tolerances | [`check`], [`tolerance`] |
//! | the follow-up's unified framework (arXiv 2506.10239): coupled stiffness, damping | [`framework`] |
//!
//! ```
//! use approx::assert_relative_eq;
//! use vfbench_controller::manifold::{Pose, Quat};
//! use nalgebra::Vector3;
//! let g = Pose::new(Vector3::new(0.1, 0.0, 0.2), Quat::from_axis_angle(&Vector3::z(), 0.3));
//! let x = Pose::new(Vector3::new(0.2, 0.1, 0.2), Quat::from_axis_angle(&Vector3::z(), 0.5));
//! let u = g.log(&x);
//! // Half-angle tangent: a 0.2 rad turn about z is 0.1 in the tangent's z entry.
//! assert_relative_eq!(u[5], 0.1, epsilon = 1e-12);
//! let back = g.exp(&u);
//! assert_relative_eq!(back.position, x.position, epsilon = 1e-12);
//! assert_relative_eq!(back.rotation.dot(&x.rotation).abs(), 1.0, epsilon = 1e-12);
//! ```

pub mod baseline;
pub mod check;
pub mod error;
pub mod fixture;
pub mod framework;
pub mod gaussian;
pub mod gmm;
pub mod link;
pub mod manifold;
pub mod mixture;
pub mod moe;
pub mod poe;
pub mod stiffness;
pub mod teleop;
pub mod tolerance;
pub mod tracking;
pub mod trajectory;

pub use error::ControllerError;
pub use fixture::{ControllerParams, FixtureOutput, VirtualFixtureController};
pub use gaussian::{Gaussian, MleSettings};
pub use manifold::{Cov6, Pose, Quat, Tangent};
