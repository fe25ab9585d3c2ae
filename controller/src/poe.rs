//! Product of Experts at wrench level (paper Section V-B):
//!
//! ŵ_VF = Σ̂_VF Σ_j Σ_VF,j⁻¹ w_VF,j,   Σ̂_VF = (Σ_j Σ_VF,j⁻¹)⁻¹             (16)
//!
//! the minimiser of (15), with Σ_VF,j = Σ_j (the fixture covariances, all expressed in the
//! tangent space at the end effector).

use nalgebra::Vector6;

use crate::error::ControllerError;
use crate::manifold::Cov6;

/// One fixture's contribution to the product.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WrenchExpert {
    pub wrench: Vector6<f64>,
    pub cov: Cov6,
}

/// The fused wrench and its covariance.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FusedWrench {
    pub wrench: Vector6<f64>,
    pub cov: Cov6,
}

/// Regularisation added to each Σ_j before inversion (see [`product_of_experts`]).
pub const POE_EPSILON: f64 = 1e-14;

/// (16) for any number of experts. Each Σ_j gets εI (ε = [`POE_EPSILON`] = 1e-14, far below the 1e-8 variance floor of the MLE) so that a singular
/// covariance acts as a very confident expert instead of failing. Experts with non-finite values
/// are skipped. No experts: `Ok(None)`.
pub fn product_of_experts(experts: &[WrenchExpert]) -> Result<Option<FusedWrench>, ControllerError> {
    let mut info = Cov6::zeros();
    let mut info_w = Vector6::zeros();
    let mut used = 0;
    for e in experts {
        if !(e.wrench.iter().all(|v| v.is_finite()) && e.cov.iter().all(|v| v.is_finite())) {
            continue;
        }
        let sym = 0.5 * (e.cov + e.cov.transpose()) + Cov6::identity() * POE_EPSILON;
        let Some(chol) = sym.cholesky() else { continue };
        let inv = chol.inverse();
        info += inv;
        info_w += inv * e.wrench;
        used += 1;
    }
    if used == 0 {
        return Ok(None);
    }
    let cov = info.cholesky().ok_or(ControllerError::NotPositiveDefinite("PoE information"))?.inverse();
    Ok(Some(FusedWrench { wrench: cov * info_w, cov }))
}
