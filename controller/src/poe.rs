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
    let mut acc = InformationSum::default();
    for e in experts {
        if let Some(precision) = regularized_precision(&e.cov) {
            acc.add(&e.wrench, &precision);
        }
    }
    acc.fuse()
}

/// (Σ + εI)⁻¹ of a symmetric part, None if not finite or not positive definite.
pub fn regularized_precision(cov: &Cov6) -> Option<Cov6> {
    if !cov.iter().all(|v| v.is_finite()) {
        return None;
    }
    let sym = 0.5 * (cov + cov.transpose()) + Cov6::identity() * POE_EPSILON;
    sym.cholesky().map(|c| c.inverse())
}

/// Running sums Σ_j Σ_j⁻¹ and Σ_j Σ_j⁻¹ w_j of (16), for callers that already hold precisions.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct InformationSum {
    info: Cov6,
    info_w: Vector6<f64>,
    used: usize,
}

impl Default for InformationSum {
    fn default() -> Self {
        InformationSum { info: Cov6::zeros(), info_w: Vector6::zeros(), used: 0 }
    }
}

impl InformationSum {
    /// Adds one expert given its precision Σ_j⁻¹; non-finite experts are skipped.
    pub fn add(&mut self, wrench: &Vector6<f64>, precision: &Cov6) {
        if wrench.iter().chain(precision.iter()).all(|v| v.is_finite()) {
            self.info += precision;
            self.info_w += precision * wrench;
            self.used += 1;
        }
    }
    /// ŵ = Σ̂ Σ_j Σ_j⁻¹ w_j, Σ̂ = (Σ_j Σ_j⁻¹)⁻¹; None without experts.
    pub fn fuse(&self) -> Result<Option<FusedWrench>, ControllerError> {
        if self.used == 0 {
            return Ok(None);
        }
        let chol = self.info.cholesky().ok_or(ControllerError::NotPositiveDefinite("PoE information"))?;
        let wrench = chol.solve(&self.info_w);
        Ok(Some(FusedWrench { wrench, cov: chol.inverse() }))
    }
}
