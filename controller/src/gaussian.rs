//! Gaussians on R³ × S³ (paper Section III-B): density (4) and maximum-likelihood estimation by
//! the iterative Fréchet mean (5) and the covariance (6).

use nalgebra::{Matrix3, Matrix6, Vector3};

use crate::error::ControllerError;
use crate::manifold::{transport_cov, Cov6, Pose, Tangent};

/// N(μ, Σ) with μ ∈ R³ × S³ and Σ in the tangent space at μ ([dp; r] coordinates).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Gaussian {
    /// The mean μ.
    pub mean: Pose,
    /// Σ in the tangent space at μ.
    pub cov: Cov6,
}

/// Settings of the MLE (5)–(6).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MleSettings {
    /// Stop when ‖Δ‖ of (5) falls below this (tangent units: m and half-angle rad).
    pub tolerance: f64,
    /// Give up after this many iterations of (5).
    pub max_iterations: usize,
    /// Variances added to the diagonal of (6): the regularisation that keeps Σ invertible for
    /// N = 1 (where (6) is undefined and only this remains) and for rank-deficient samples
    /// (e.g. every sample with the same orientation). Default: (0.1 mm)² for position and
    /// (1 mrad)² for the half-angle rotation coordinates, below any detector's resolution.
    pub min_variance: [f64; 6],
}

impl Default for MleSettings {
    fn default() -> Self {
        MleSettings { tolerance: 1e-12, max_iterations: 50, min_variance: [1e-8, 1e-8, 1e-8, 1e-6, 1e-6, 1e-6] }
    }
}

/// The outcome of [`Gaussian::mle`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MleEstimate {
    /// The estimate N(μ, Σ).
    pub gaussian: Gaussian,
    /// Iterations of the Fréchet mean (5).
    pub iterations: usize,
}

impl Gaussian {
    /// N(`mean`, `cov`), unchecked (the controller checks experts where they enter).
    pub fn new(mean: Pose, cov: Cov6) -> Gaussian {
        Gaussian { mean, cov }
    }

    /// log N(x | μ, Σ) = −½ Log_μ(x)ᵀ Σ⁻¹ Log_μ(x) − ½ log((2π)^6 |Σ|)   (4)
    pub fn log_density(&self, x: &Pose) -> Result<f64, ControllerError> {
        let chol = self.cov.cholesky().ok_or(ControllerError::NotPositiveDefinite("density"))?;
        let u = self.mean.log(x);
        let maha = u.dot(&chol.solve(&u));
        let log_det = 2.0 * chol.l().diagonal().iter().map(|d| d.ln()).sum::<f64>();
        Ok(-0.5 * maha - 0.5 * (6.0 * (2.0 * std::f64::consts::PI).ln() + log_det))
    }

    /// N(x | μ, Σ), equation (4).
    pub fn density(&self, x: &Pose) -> Result<f64, ControllerError> {
        self.log_density(x).map(f64::exp)
    }

    /// Maximum-likelihood estimate from samples: μ by the Fréchet iteration (5)
    /// Δ = (1/N) Σ Log_μ(x_i), μ ← Exp_μ(Δ), started at the first sample; then (6)
    /// Σ = 1/(N−1) Σ Log_μ(x_i) Log_μ(x_i)ᵀ plus the regularisation of [`MleSettings`].
    pub fn mle(samples: &[Pose], settings: &MleSettings) -> Result<MleEstimate, ControllerError> {
        let first = samples.first().ok_or(ControllerError::NoSamples)?;
        if samples.iter().any(|s| !s.is_finite()) {
            return Err(ControllerError::NonFinite("MLE sample"));
        }
        let n = samples.len();
        let mut mean = *first;
        let mut iterations = 0;
        let mut last_step = f64::INFINITY;
        while iterations < settings.max_iterations {
            iterations += 1;
            let mut delta = Tangent::zeros();
            for s in samples {
                delta += mean.log(s);
            }
            delta /= n as f64;
            mean = mean.exp(&delta);
            last_step = delta.norm();
            if last_step < settings.tolerance {
                break;
            }
        }
        if last_step >= settings.tolerance && n > 1 {
            return Err(ControllerError::NotConverged { iterations, last_step });
        }
        let mut cov = Cov6::zeros();
        if n > 1 {
            for s in samples {
                let u = mean.log(s);
                cov += u * u.transpose();
            }
            cov /= (n - 1) as f64;
        }
        for i in 0..6 {
            cov[(i, i)] += settings.min_variance[i];
        }
        Ok(MleEstimate { gaussian: Gaussian { mean, cov }, iterations })
    }

    /// The same Gaussian expressed in the tangent space of another base point (transport of Σ;
    /// the mean is unchanged). Used before combining Gaussians with different means.
    pub fn cov_at(&self, base: &Pose) -> Cov6 {
        transport_cov(&self.mean, base, &self.cov)
    }

    /// Distribution of μ ∘ T for a fixed transform T (e.g. connector pose → the end-effector pose
    /// that inserts into it). Linearised: with x = μ ∘ Exp(u),
    /// dp' = dp − 2 R(q)[t]× r and r' = R(T)ᵀ r, so Σ' = J Σ Jᵀ with
    /// J = [[I, −2 R(q)[t]×], [0, R(T)ᵀ]].
    pub fn right_compose(&self, t: &Pose) -> Gaussian {
        let mean = self.mean.compose(t);
        let r = self.mean.rotation.to_rotation_matrix();
        let tx = skew(&t.position);
        let mut j = Matrix6::identity();
        j.fixed_view_mut::<3, 3>(0, 3).copy_from(&(-2.0 * r * tx));
        let rt: Matrix3<f64> = t.rotation.to_rotation_matrix().transpose();
        j.fixed_view_mut::<3, 3>(3, 3).copy_from(&rt);
        let cov = j * self.cov * j.transpose();
        Gaussian { mean, cov: 0.5 * (cov + cov.transpose()) }
    }

    /// Whether every number of the mean and the covariance is finite.
    pub fn is_finite(&self) -> bool {
        self.mean.is_finite() && self.cov.iter().all(|v| v.is_finite())
    }
}

/// [v]×, the cross-product matrix.
pub fn skew(v: &Vector3<f64>) -> Matrix3<f64> {
    Matrix3::new(0.0, -v.z, v.y, v.z, 0.0, -v.x, -v.y, v.x, 0.0)
}
