//! Moment matching of a Gaussian mixture on R³ × S³ into one Gaussian, shared by the visual
//! servoing MoE (9)–(10) and Gaussian mixture regression (14):
//!
//! Δ = Σ_m ĥ_m Log_μ(μ_m), μ ← Exp_μ(Δ)                                   (9)
//! Σ = Σ_m ĥ_m (Σ_m∥ + Log_μ(μ_m) Log_μ(μ_m)ᵀ), Σ_m∥ = Σ_m transported μ_m → μ   (10)
//!
//! The components are given by index through closures so that the 1 kHz tick allocates nothing.

use crate::gaussian::Gaussian;
use crate::manifold::{transport_cov, Cov6, Pose, Tangent};

/// Iteration settings of (9).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MeanSettings {
    /// Stop when the step of (9) is shorter than this (tangent units).
    pub tolerance: f64,
    /// … or after this many iterations.
    pub max_iterations: usize,
}

impl Default for MeanSettings {
    fn default() -> Self {
        MeanSettings { tolerance: 1e-10, max_iterations: 20 }
    }
}

/// Result of [`moment_match`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MomentMatch {
    /// N(μ_VS, Σ_VS), Σ_VS in the tangent space at μ_VS.
    pub gaussian: Gaussian,
    /// Iterations of (9).
    pub iterations: usize,
    /// False if (9) hit the iteration cap; the last iterate is still returned.
    pub converged: bool,
}

/// Moment matching of `n` weighted components; `weight(m)` must be normalised (Σ = 1).
/// The iteration starts at `start` (usually the heaviest component).
pub fn moment_match(
    n: usize,
    component: impl Fn(usize) -> (Pose, Cov6),
    weight: impl Fn(usize) -> f64,
    start: Pose,
    settings: &MeanSettings,
) -> MomentMatch {
    let mut mean = start;
    let mut iterations = 0;
    let mut converged = false;
    while iterations < settings.max_iterations {
        iterations += 1;
        let mut delta = Tangent::zeros();
        for m in 0..n {
            let w = weight(m);
            if w > 0.0 {
                delta += w * mean.log(&component(m).0);
            }
        }
        mean = mean.exp(&delta);
        if delta.norm() < settings.tolerance {
            converged = true;
            break;
        }
    }
    let mut cov = Cov6::zeros();
    for m in 0..n {
        let w = weight(m);
        if w <= 0.0 {
            continue;
        }
        let (mu, sigma) = component(m);
        let l = mean.log(&mu);
        cov += w * (transport_cov(&mu, &mean, &sigma) + l * l.transpose());
    }
    let cov = 0.5 * (cov + cov.transpose());
    MomentMatch { gaussian: Gaussian { mean, cov }, iterations, converged }
}
