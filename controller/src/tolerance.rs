//! The numerical tolerances of the input checks ([`crate::check`]), which the errors name in their
//! messages ([`crate::error`]): a leaf below both.

/// How far a covariance may be from symmetric, relative to its largest entry: far above the
/// rounding of the transports and sums that make one (≈ 1e-15), far below a real asymmetry.
pub const SYMMETRY_TOLERANCE: f64 = 1e-9;

/// How far ‖q‖ may be from 1 before a quaternion is refused as a rotation: far above the
/// rounding of normalised quaternions (≈ 1e-15), far below a meaningful error.
pub const UNIT_QUATERNION_TOLERANCE: f64 = 1e-6;
