//! Product of Experts at wrench level (paper Section V-B):
//!
//! ŵ_VF = Σ̂_VF Σ_j Σ_VF,j⁻¹ w_VF,j,   Σ̂_VF = (Σ_j Σ_VF,j⁻¹)⁻¹             (16)
//!
//! the minimiser of (15), with Σ_VF,j = Σ_j (the fixture covariances, all expressed in the
//! tangent space at the end effector).
//!
//! Accuracy. With one expert (16) is the identity: ŵ = w_1 and Σ̂ = Σ_1, returned exactly (no
//! solve). With more, the information sum Λ = Σ_j Σ_j⁻¹ is first scaled symmetrically to unit
//! diagonal (Jacobi equilibration, D = diag(Λ)^(-1/2)), then solved by Cholesky: the error is
//! then governed by the condition number of DΛD, not of Λ, so covariances that differ in units
//! (metres against radians) or in scale by many orders (a zero-stiffness axis, a variance
//! floor of 1e-8 m²) cost no accuracy. Stated bound, checked in tests/fusion_accuracy.rs
//! against the per-axis product in the experts' shared eigenbasis (relative to max_j ‖w_j‖):
//! axis-aligned covariances up to cond 1e14, ≤ 1e-12 (measured 3.5e-16); covariances in any
//! basis up to cond 1e8, the most the pipeline produces (the MLE's variance floor 1e-8 against
//! the initialization expert's 1), ≤ 1e-6 (measured 4.4e-8). Beyond that the loss grows like
//! cond · 1e-16, as for any solver of the rounded inputs.

use nalgebra::{SMatrix, SVector, Vector6};

use crate::error::ControllerError;
use crate::manifold::Cov6;

/// One fixture's contribution to the product.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WrenchExpert {
    /// w_j (tangent coordinates at x_ee).
    pub wrench: Vector6<f64>,
    /// Σ_j at x_ee.
    pub cov: Cov6,
}

/// The fused wrench and its covariance.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FusedWrench {
    /// ŵ of (16).
    pub wrench: Vector6<f64>,
    /// (Σ_j Σ_j⁻¹)⁻¹.
    pub cov: Cov6,
}

/// Default ε: the variance added to each Σ_j before inversion (see [`regularized_precision`]),
/// far below the 1e-8 variance floor of the MLE, so that it changes no regular covariance
/// beyond rounding and lets a singular one act as a very confident expert instead of failing.
pub const POE_EPSILON: f64 = 1e-14;

/// (16) for any number of experts, each Σ_j regularised by `epsilon` I. Experts with
/// non-finite values are skipped. No experts: `Ok(None)`.
pub fn product_of_experts(experts: &[WrenchExpert], epsilon: f64) -> Result<Option<FusedWrench>, ControllerError> {
    let mut acc = InformationSum::default();
    for e in experts {
        if let Some(precision) = regularized_precision(&e.cov, epsilon) {
            acc.add(&e.wrench, &precision, &e.cov);
        }
    }
    acc.fuse()
}

/// (Σ + εI)⁻¹ of the symmetric part of Σ, None if not finite or not positive definite.
pub fn regularized_precision(cov: &Cov6, epsilon: f64) -> Option<Cov6> {
    if !cov.iter().all(|v| v.is_finite()) {
        return None;
    }
    let sym = 0.5 * (cov + cov.transpose()) + Cov6::identity() * epsilon;
    sym.cholesky().map(|c| c.inverse())
}

/// Running sums Σ_j Σ_j⁻¹ and Σ_j Σ_j⁻¹ w_j of (16), for callers that already hold precisions.
/// The first expert is kept as given, so that a product of one is exact. `D` is the experts'
/// dimension: 6 for wrenches (the default), 3 for the follow-up's velocity experts
/// (`framework::product_of_velocity_experts`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct InformationSum<const D: usize = 6> {
    info: SMatrix<f64, D, D>,
    info_w: SVector<f64, D>,
    used: usize,
    first: Option<MeanAndCov<D>>,
}

/// A mean and its covariance in D dimensions.
pub type MeanAndCov<const D: usize> = (SVector<f64, D>, SMatrix<f64, D, D>);

impl<const D: usize> Default for InformationSum<D> {
    fn default() -> Self {
        InformationSum { info: SMatrix::zeros(), info_w: SVector::zeros(), used: 0, first: None }
    }
}

impl<const D: usize> InformationSum<D> {
    /// Adds one expert given its precision Σ_j⁻¹ and the covariance Σ_j it came from (returned
    /// as Σ̂ unchanged if this expert stays alone); non-finite experts are skipped.
    pub fn add(&mut self, mean: &SVector<f64, D>, precision: &SMatrix<f64, D, D>, cov: &SMatrix<f64, D, D>) {
        if mean.iter().chain(precision.iter()).all(|v| v.is_finite()) {
            self.info += precision;
            self.info_w += precision * mean;
            if self.used == 0 {
                self.first = Some((*mean, *cov));
            }
            self.used += 1;
        }
    }

    /// The product's mean Σ̂ Σ_j Σ_j⁻¹ μ_j and Σ̂ = (Σ_j Σ_j⁻¹)⁻¹; None without experts; exact for
    /// one expert.
    pub fn fuse_mean_and_cov(&self) -> Result<Option<MeanAndCov<D>>, ControllerError> {
        Ok(match self.solve()? {
            None => None,
            Some(Solved::One { mean, cov }) => Some((mean, cov)),
            Some(Solved::Many { mean, d, chol }) => {
                let inv_scaled = chol.inverse();
                Some((mean, SMatrix::from_fn(|i, j| d[i] * inv_scaled[(i, j)] * d[j])))
            }
        })
    }

    /// The product's mean without Σ̂ (the 1 kHz loop needs only the wrench; Σ̂ costs an
    /// inverse): the same value to the bit.
    pub fn fused_mean(&self) -> Result<Option<SVector<f64, D>>, ControllerError> {
        Ok(self.solve()?.map(|s| match s {
            Solved::One { mean, .. } | Solved::Many { mean, .. } => mean,
        }))
    }

    /// The fused mean, and what Σ̂ needs: the first expert alone, or the equilibration D and the
    /// Cholesky factor of DΛD.
    fn solve(&self) -> Result<Option<Solved<D>>, ControllerError> {
        let Some((first_mean, first_cov)) = self.first else { return Ok(None) };
        if self.used == 1 {
            return Ok(Some(Solved::One { mean: first_mean, cov: first_cov }));
        }
        // Jacobi equilibration: Λ = D⁻¹ (DΛD) D⁻¹ with D = diag(Λ)^(-1/2).
        let mut d = SVector::<f64, D>::zeros();
        for i in 0..D {
            let a = self.info[(i, i)];
            if !(a > 0.0 && a.is_finite()) {
                return Err(ControllerError::NotPositiveDefinite("PoE information"));
            }
            d[i] = 1.0 / a.sqrt();
        }
        let scaled = SMatrix::<f64, D, D>::from_fn(|i, j| d[i] * self.info[(i, j)] * d[j]);
        let chol = scaled.cholesky().ok_or(ControllerError::NotPositiveDefinite("PoE information"))?;
        let y = chol.solve(&self.info_w.component_mul(&d));
        Ok(Some(Solved::Many { mean: y.component_mul(&d), d, chol }))
    }
}

impl InformationSum<6> {
    /// ŵ = Σ̂ Σ_j Σ_j⁻¹ w_j, Σ̂ = (Σ_j Σ_j⁻¹)⁻¹ of (16); None without experts; exact for one expert.
    pub fn fuse(&self) -> Result<Option<FusedWrench>, ControllerError> {
        Ok(self.fuse_mean_and_cov()?.map(|(wrench, cov)| FusedWrench { wrench, cov }))
    }

    /// ŵ of [`InformationSum::fuse`] without Σ̂: the same value to the bit.
    pub fn fused_wrench(&self) -> Result<Option<Vector6<f64>>, ControllerError> {
        self.fused_mean()
    }
}

/// A solved product: one expert (returned as given) or several (D and the Cholesky factor of
/// DΛD, from which Σ̂ = D (DΛD)⁻¹ D).
enum Solved<const D: usize> {
    One { mean: SVector<f64, D>, cov: SMatrix<f64, D, D> },
    Many { mean: SVector<f64, D>, d: SVector<f64, D>, chol: nalgebra::Cholesky<f64, nalgebra::Const<D>> },
}
