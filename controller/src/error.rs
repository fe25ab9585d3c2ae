//! Errors of the controller. Library code never panics on bad input; it returns one of these
//! or a documented safe value.

#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ControllerError {
    #[error("no samples to estimate from")]
    NoSamples,
    #[error("non-finite input: {0}")]
    NonFinite(&'static str),
    #[error("covariance is not positive definite ({0})")]
    NotPositiveDefinite(&'static str),
    #[error(
        "{what} is not symmetric: max |Σ − Σᵀ| = {asymmetry:e} (tolerance {} of its largest entry)",
        crate::tolerance::SYMMETRY_TOLERANCE
    )]
    NotSymmetric { what: &'static str, asymmetry: f64 },
    #[error("Fréchet mean did not converge in {iterations} iterations (last step {last_step:.3e})")]
    NotConverged { iterations: usize, last_step: f64 },
    #[error("too many experts: {got} > capacity {capacity}")]
    TooManyExperts { got: usize, capacity: usize },
    #[error("{what} is not a unit quaternion: ‖q‖ = {norm} (tolerance {})", crate::tolerance::UNIT_QUATERNION_TOLERANCE)]
    NotUnitQuaternion { what: &'static str, norm: f64 },
    #[error("invalid parameter {name}: {reason}")]
    InvalidParameter { name: &'static str, reason: String },
    #[error("GMM fit failed: {0}")]
    GmmFit(String),
}
