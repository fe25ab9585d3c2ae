//! Errors of the controller. Library code never panics on bad input; it returns one of these
//! or a documented safe value.

/// Why a controller computation refused its input (each variant names the input).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ControllerError {
    /// An estimate (the MLE (5)–(6)) was asked of no samples.
    #[error("no samples to estimate from")]
    NoSamples,
    /// A NaN or infinite value in the named input.
    #[error("non-finite input: {0}")]
    NonFinite(&'static str),
    /// The named covariance has no Cholesky factor.
    #[error("covariance is not positive definite ({0})")]
    NotPositiveDefinite(&'static str),
    #[error(
        "{what} is not symmetric: max |Σ − Σᵀ| = {asymmetry:e} (tolerance {} of its largest entry)",
        crate::tolerance::SYMMETRY_TOLERANCE
    )]
    /// A covariance further from symmetric than the tolerance allows.
    NotSymmetric {
        /// The covariance's name.
        what: &'static str,
        /// max |Σ − Σᵀ|.
        asymmetry: f64,
    },
    #[error("Fréchet mean did not converge in {iterations} iterations (last step {last_step:.3e})")]
    /// The iterative mean (5) or (9) stopped at its iteration cap.
    NotConverged {
        /// Iterations run.
        iterations: usize,
        /// The norm of the last step (tangent units).
        last_step: f64,
    },
    #[error("too many experts: {got} > capacity {capacity}")]
    /// More experts than the MoE's fixed arrays hold (`moe::MAX_EXPERTS`).
    TooManyExperts {
        /// Experts given.
        got: usize,
        /// Experts held.
        capacity: usize,
    },
    #[error("{what} is not a unit quaternion: ‖q‖ = {norm} (tolerance {})", crate::tolerance::UNIT_QUATERNION_TOLERANCE)]
    /// A rotation that is not a unit quaternion to the tolerance.
    NotUnitQuaternion {
        /// The input's name.
        what: &'static str,
        /// Its norm.
        norm: f64,
    },
    #[error("invalid parameter {name}: {reason}")]
    /// A parameter outside its valid range.
    InvalidParameter {
        /// The parameter's name.
        name: &'static str,
        /// What its value must be, and what it was.
        reason: String,
    },
    /// EM could not fit the trajectory fixture's GMM (the reason).
    #[error("GMM fit failed: {0}")]
    GmmFit(String),
    /// A map that has no inverse at the given point (a manifold Jacobian on the axis of M2 or
    /// at the centre of M3, where the angles are undefined).
    #[error("singular at this point: {0}")]
    Singular(&'static str),
}
