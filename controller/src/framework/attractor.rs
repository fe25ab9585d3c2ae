//! The trajectory fixture's attractor by covariance-aware interpolation between its two
//! closest samples (the follow-up's Appendix F, (60)–(61)), on R³ × S³.
//!
//! | equation | item |
//! |---|---|
//! | Δ_{j,j+1} = Log_{μ_j}(μ_{j+1}), Δ_{j,ee} = Log_{μ_j}(x_ee) (60) | [`interpolated_attractor`] |
//! | ν = Δ_{j,ee}ᵀ Σ_j⁻¹ Δ_{j,j+1} / Δ_{j,j+1}ᵀ Σ_j⁻¹ Δ_{j,j+1}, x_PB = Exp_{μ_j}(ν Δ_{j,j+1}) (61) | [`interpolated_attractor`] |
//!
//! ν is clamped to [0, 1] (the follow-up's 0 ≤ ν ≤ 1). Inside that range the residual
//! Δ_{j,ee} − ν Δ_{j,j+1} is Σ_j⁻¹-orthogonal to the trajectory's direction, which is why the
//! fixture's spring pulls only across the trajectory (a property test checks it).

use nalgebra::Matrix6;

use crate::manifold::Pose;

/// (60)–(61): the attractor between μ_j and μ_{j+1} for x_ee under the precision Σ_j⁻¹, and ν.
/// Coincident samples give μ_j and ν = 0.
pub fn interpolated_attractor(mu_j: &Pose, mu_next: &Pose, precision: &Matrix6<f64>, x_ee: &Pose) -> (Pose, f64) {
    let step = mu_j.log(mu_next);
    let to_ee = mu_j.log(x_ee);
    let denom = (step.transpose() * precision * step)[(0, 0)];
    if !(denom.is_finite() && denom > 0.0) {
        return (*mu_j, 0.0);
    }
    let nu = ((to_ee.transpose() * precision * step)[(0, 0)] / denom).clamp(0.0, 1.0);
    (mu_j.exp(&(step * nu)), nu)
}
