//! Damping by double diagonalisation (the follow-up's Appendix C, (53)–(54); the method of
//! Albu-Schäffer, Ott, Frese and Hirzinger, ICRA 2003, the follow-up's ref. [66]).
//!
//! | equation | item |
//! |---|---|
//! | M = Q Qᵀ, K = Q K₀ Qᵀ, K₀ diagonal; D = 2ζ Q K₀^½ Qᵀ (53) | [`double_diagonalisation_damping`] |
//! | M_M = (J_M M_cart⁻¹ J_Mᵀ)⁻¹ (54) | [`manifold_mass`] |
//!
//! Q is found as Q = L V with M = L Lᵀ (Cholesky) and L⁻¹ K L⁻ᵀ = V K₀ Vᵀ (an orthonormal V):
//! then Q Qᵀ = L Lᵀ = M and Q K₀ Qᵀ = K. Every mode of M ẍ + D ẋ + K x = 0 then has the damping
//! ratio ζ (`controller/tests/coupled_stiffness.rs` checks the eigenvalues of the 12 × 12 state
//! matrix). K must be positive semi-definite; K's zero modes get no damping, which is why the
//! follow-up designs D on the stiffness with its scales floored at a small ε
//! ([`super::CoupledStiffness::with_scale_floor`]).

use nalgebra::{Matrix6, SymmetricEigen};

use crate::error::ControllerError;

/// The follow-up's damping ratio (Appendix C): ζ = 0.7.
pub const DAMPING_RATIO: f64 = 0.7;

/// (53): D = 2ζ Q K₀^½ Qᵀ for a mass M (symmetric positive definite) and a stiffness K
/// (symmetric; negative modal stiffnesses, which only rounding produces, are taken as zero).
pub fn double_diagonalisation_damping(mass: &Matrix6<f64>, stiffness: &Matrix6<f64>, zeta: f64) -> Result<Matrix6<f64>, ControllerError> {
    if !(mass.iter().chain(stiffness.iter()).all(|v| v.is_finite()) && zeta.is_finite()) {
        return Err(ControllerError::NonFinite("mass, stiffness or damping ratio"));
    }
    let l = mass.cholesky().ok_or(ControllerError::NotPositiveDefinite("mass matrix"))?.l();
    let l_inv = l.try_inverse().ok_or(ControllerError::NotPositiveDefinite("mass matrix"))?;
    let k_sym = 0.5 * (stiffness + stiffness.transpose());
    let normalised = l_inv * k_sym * l_inv.transpose();
    let eigen = SymmetricEigen::new(0.5 * (normalised + normalised.transpose()));
    let q = l * eigen.eigenvectors;
    let root = Matrix6::from_diagonal(&eigen.eigenvalues.map(|k0| k0.max(0.0).sqrt()));
    let d = (2.0 * zeta) * q * root * q.transpose();
    Ok(0.5 * (d + d.transpose()))
}

/// (54): the mass seen on a manifold whose velocities are ẋ_M = J_M ẋ_cart.
pub fn manifold_mass(cartesian_mass: &Matrix6<f64>, jacobian: &Matrix6<f64>) -> Result<Matrix6<f64>, ControllerError> {
    let m_inv = cartesian_mass.cholesky().ok_or(ControllerError::NotPositiveDefinite("Cartesian mass matrix"))?.inverse();
    let mobility = jacobian * m_inv * jacobian.transpose();
    mobility.cholesky().map(|c| c.inverse()).ok_or(ControllerError::NotPositiveDefinite("manifold mobility J M⁻¹ Jᵀ"))
}
