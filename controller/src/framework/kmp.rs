//! Kernelized movement primitives with epistemic uncertainty (the follow-up's Section III-C,
//! (8)–(9), with the on-manifold RBF kernel (27); Huang, Rozo, Silvério, Caldwell, IJRR 2019, the
//! follow-up's ref. [53]).
//!
//! | equation | item |
//! |---|---|
//! | k(x, x′) = exp(−d_I(x, x′) / 2l²), d_I of (2) with A = I (27) | [`rbf_kernel`], [`KernelInput`] |
//! | μ* = K(x*, x) (K(x, x) + λΣ)⁻¹ μ (8) | [`Kmp::predict`] (mean) |
//! | Σ* = α (K(x*, x*) − K(x*, x) (K(x, x) + λ_c Σ)⁻¹ K(x, x*)) (9) | [`Kmp::predict`] (covariance) |
//!
//! K(xᵢ, xⱼ) = k(xᵢ, xⱼ) I_D (a block per pair of reference points), μ = [μ₁ᵀ … μ_Nᵀ]ᵀ and
//! Σ = blockdiag(Σ₁ … Σ_N) from a probabilistic reference ([`KmpReference`]). Learning
//! ([`Kmp::fit`]) solves the two Nd × Nd systems once and keeps (K + λΣ)⁻¹μ and
//! (K + λ_c Σ)⁻¹; a prediction is then O(N² D²) with no allocation (the kernel row is kept in
//! the struct), so it runs in the 1 kHz tick. Far from the reference the mean goes to 0 (the
//! zero-mean prior) and the covariance to α I (the prior's variance).

use nalgebra::{DMatrix, DVector, SMatrix, SVector, Vector3};

use crate::error::ControllerError;
use crate::manifold::Pose;

/// An input space with the squared on-manifold distance d_I of (2) (A = I).
pub trait KernelInput: Copy {
    /// d_I(self, other) = ‖Log_self(other)‖².
    fn squared_distance(&self, other: &Self) -> f64;
}

impl KernelInput for Vector3<f64> {
    fn squared_distance(&self, other: &Self) -> f64 {
        (other - self).norm_squared()
    }
}

impl KernelInput for Pose {
    fn squared_distance(&self, other: &Self) -> f64 {
        self.log(other).norm_squared()
    }
}

/// (27): exp(−d_I(a, b) / 2l²).
pub fn rbf_kernel<I: KernelInput>(a: &I, b: &I, length_scale: f64) -> f64 {
    (-a.squared_distance(b) / (2.0 * length_scale * length_scale)).exp()
}

/// A probabilistic reference {xₙ, μₙ, Σₙ}: where, what output, how certain.
#[derive(Debug, Clone, PartialEq)]
pub struct KmpReference<I, const D: usize> {
    /// The reference inputs xₙ.
    pub inputs: Vec<I>,
    /// The reference outputs μₙ.
    pub means: Vec<SVector<f64, D>>,
    /// Their covariances Σₙ (symmetric positive semi-definite).
    pub covariances: Vec<SMatrix<f64, D, D>>,
}

/// The hyperparameters of (8), (9), (27).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct KmpParams {
    /// l of (27), in the input's distance units.
    pub length_scale: f64,
    /// λ of (8).
    pub lambda: f64,
    /// λ_c of (9).
    pub lambda_c: f64,
    /// α of (9).
    pub alpha: f64,
}

/// A learned KMP: its reference inputs and the two solved systems.
#[derive(Debug, Clone)]
pub struct Kmp<I, const D: usize> {
    inputs: Vec<I>,
    /// (K + λΣ)⁻¹ μ, N·D entries.
    mean_weights: DVector<f64>,
    /// (K + λ_c Σ)⁻¹, N·D × N·D.
    covariance_gain: DMatrix<f64>,
    params: KmpParams,
    /// k(x*, xₙ) for the last prediction (kept so a prediction allocates nothing).
    kernel_row: Vec<f64>,
}

/// The Gram matrix K(x, x) + λ blockdiag(Σₙ).
fn regularised_gram<I: KernelInput, const D: usize>(reference: &KmpReference<I, D>, length_scale: f64, lambda: f64) -> DMatrix<f64> {
    let n = reference.inputs.len();
    let mut gram = DMatrix::zeros(n * D, n * D);
    for a in 0..n {
        for b in 0..n {
            let k = rbf_kernel(&reference.inputs[a], &reference.inputs[b], length_scale);
            for d in 0..D {
                gram[(a * D + d, b * D + d)] = k;
            }
        }
        for r in 0..D {
            for c in 0..D {
                gram[(a * D + r, a * D + c)] += lambda * reference.covariances[a][(r, c)];
            }
        }
    }
    gram
}

impl<I: KernelInput, const D: usize> Kmp<I, D> {
    /// Learns from a reference: refused when it is empty, its lengths differ, a value is not
    /// finite, a hyperparameter is not positive, or a system is singular.
    pub fn fit(reference: &KmpReference<I, D>, params: KmpParams) -> Result<Kmp<I, D>, ControllerError> {
        let n = reference.inputs.len();
        if n == 0 || reference.means.len() != n || reference.covariances.len() != n {
            return Err(ControllerError::NoSamples);
        }
        let finite = reference.means.iter().all(|m| m.iter().all(|v| v.is_finite()))
            && reference.covariances.iter().all(|c| c.iter().all(|v| v.is_finite()));
        let positive = [params.length_scale, params.lambda, params.lambda_c, params.alpha].iter().all(|v| v.is_finite() && *v > 0.0);
        if !(finite && positive) {
            return Err(ControllerError::NonFinite("KMP reference or hyperparameters"));
        }
        let mut mu = DVector::zeros(n * D);
        for (a, m) in reference.means.iter().enumerate() {
            mu.rows_mut(a * D, D).copy_from(m);
        }
        let mean_system = regularised_gram(reference, params.length_scale, params.lambda);
        let mean_weights = mean_system.lu().solve(&mu).ok_or(ControllerError::NotPositiveDefinite("KMP K + λΣ"))?;
        let covariance_gain = regularised_gram(reference, params.length_scale, params.lambda_c)
            .try_inverse()
            .ok_or(ControllerError::NotPositiveDefinite("KMP K + λ_c Σ"))?;
        Ok(Kmp { inputs: reference.inputs.clone(), mean_weights, covariance_gain, params, kernel_row: vec![0.0; n] })
    }

    /// The number of reference points.
    pub fn len(&self) -> usize {
        self.inputs.len()
    }

    /// Whether the reference is empty (never, once fitted).
    pub fn is_empty(&self) -> bool {
        self.inputs.is_empty()
    }

    /// The reference inputs.
    pub fn inputs(&self) -> &[I] {
        &self.inputs
    }

    /// (8) and (9) at x*: the mean and covariance of the output.
    pub fn predict(&mut self, x: &I) -> (SVector<f64, D>, SMatrix<f64, D, D>) {
        let l = self.params.length_scale;
        for (k, xn) in self.kernel_row.iter_mut().zip(&self.inputs) {
            *k = rbf_kernel(x, xn, l);
        }
        let mut mean = SVector::<f64, D>::zeros();
        for (a, k) in self.kernel_row.iter().enumerate() {
            mean += *k * self.mean_weights.fixed_rows::<D>(a * D);
        }
        // K(x*, x*) = k(x*, x*) I = I for the RBF kernel.
        let mut explained = SMatrix::<f64, D, D>::zeros();
        for (a, ka) in self.kernel_row.iter().enumerate() {
            if *ka == 0.0 {
                continue;
            }
            for (b, kb) in self.kernel_row.iter().enumerate() {
                explained += (ka * kb) * self.covariance_gain.fixed_view::<D, D>(a * D, b * D);
            }
        }
        let cov = self.params.alpha * (SMatrix::<f64, D, D>::identity() - explained);
        (mean, 0.5 * (cov + cov.transpose()))
    }
}
