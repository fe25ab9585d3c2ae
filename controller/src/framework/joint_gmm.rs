//! A GMM of the joint (x, ẋ) and the reference it gives a KMP (the follow-up's (5)–(7) in
//! Euclidean coordinates, and Appendix E, (57)–(59)).
//!
//! | equation | item |
//! |---|---|
//! | [x; ẋ] ~ Σ_m π_m N(μ_m, Σ_m) (5), by EM | [`JointGmm::fit`] |
//! | ξ = [x; ẋ], μ_m = [μᴵ; μᴼ], Σ_m = [Σᴵ Σᴵᴼ; Σᴼᴵ Σᴼ] (57) | [`JointComponent`] |
//! | GMR: μ_GMR(x) = Σ_m h_m(x) (μᴼ_m + Σᴼᴵ_m Σᴵ_m⁻¹ (x − μᴵ_m)) (6)–(7) | [`JointGmm::reference_at`] (mean) |
//! | e_m = π_m N(x | μᴵ_m, Σᴵ_m) / Σ π N (58)–(59); Σ̂ the moment-matched (7) marginal | [`JointGmm::reference_at`] (covariance) |
//!
//! The velocity field's covariance comes from the marginal over x, not from the GMR's own
//! covariance (a covariance of velocities), so the DS fixture's uncertainty is in pose space
//! like the other fixtures' (Appendix E). Inputs and outputs here are R³ (positions, m, and
//! linear velocities, m/s): the follow-up's positional DS.

use nalgebra::{Matrix3, Matrix6, Vector3, Vector6};

use crate::error::ControllerError;

/// One component of (5).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct JointComponent {
    /// π_m.
    pub weight: f64,
    /// μ_m = [μᴵ (position); μᴼ (velocity)].
    pub mean: Vector6<f64>,
    /// Σ_m.
    pub cov: Matrix6<f64>,
}

impl JointComponent {
    fn input_mean(&self) -> Vector3<f64> {
        self.mean.fixed_rows::<3>(0).into_owned()
    }
    fn input_cov(&self) -> Matrix3<f64> {
        self.cov.fixed_view::<3, 3>(0, 0).into_owned()
    }
}

/// A fitted GMM of (x, ẋ).
#[derive(Debug, Clone, PartialEq)]
pub struct JointGmm {
    /// The components (weights sum to 1).
    pub components: Vec<JointComponent>,
}

/// log N(v | μ, Σ) for a 3- or 6-dimensional Gaussian through its Cholesky factor.
fn log_normal<const N: usize>(v: &nalgebra::SVector<f64, N>, cov: &nalgebra::SMatrix<f64, N, N>) -> Option<f64> {
    let chol = cov.cholesky()?;
    let z = chol.l().solve_lower_triangular(v)?;
    let log_det: f64 = chol.l().diagonal().iter().map(|d| d.ln()).sum::<f64>() * 2.0;
    Some(-0.5 * (z.norm_squared() + log_det + N as f64 * (2.0 * std::f64::consts::PI).ln()))
}

impl JointGmm {
    /// EM for `components` Gaussians on ξ = [x; ẋ], from the farthest-point initialisation
    /// (the first sample, then repeatedly the sample farthest from the chosen means: no
    /// randomness), `iterations` steps, `regularisation` added to each covariance's diagonal.
    pub fn fit(data: &[Vector6<f64>], components: usize, iterations: usize, regularisation: f64) -> Result<JointGmm, ControllerError> {
        if data.len() < components || components == 0 {
            return Err(ControllerError::NoSamples);
        }
        if !data.iter().all(|v| v.iter().all(|x| x.is_finite())) {
            return Err(ControllerError::NonFinite("joint GMM data"));
        }
        let mut means = vec![data[0]];
        while means.len() < components {
            let far = data.iter().max_by(|a, b| {
                let da = means.iter().map(|m| (*a - m).norm_squared()).fold(f64::INFINITY, f64::min);
                let db = means.iter().map(|m| (*b - m).norm_squared()).fold(f64::INFINITY, f64::min);
                da.total_cmp(&db)
            });
            means.push(*far.ok_or(ControllerError::NoSamples)?);
        }
        let spread = data.iter().map(|v| v - data[0]).fold(Matrix6::zeros(), |acc, d| acc + d * d.transpose()) / data.len() as f64;
        let reg = Matrix6::from_diagonal_element(regularisation);
        let mut gmm = JointGmm {
            components: means
                .iter()
                .map(|m| JointComponent { weight: 1.0 / components as f64, mean: *m, cov: spread / components as f64 + reg })
                .collect(),
        };
        let mut resp = vec![0.0; data.len() * components];
        for _ in 0..iterations {
            for (i, x) in data.iter().enumerate() {
                let logs: Vec<f64> =
                    gmm.components.iter().map(|c| c.weight.ln() + log_normal(&(x - c.mean), &c.cov).unwrap_or(f64::NEG_INFINITY)).collect();
                let top = logs.iter().copied().fold(f64::NEG_INFINITY, f64::max);
                let total: f64 = logs.iter().map(|l| (l - top).exp()).sum();
                for (m, l) in logs.iter().enumerate() {
                    resp[i * components + m] = (l - top).exp() / total;
                }
            }
            for (m, c) in gmm.components.iter_mut().enumerate() {
                let nm: f64 = (0..data.len()).map(|i| resp[i * components + m]).sum();
                if nm.is_nan() || nm <= 1e-12 {
                    continue;
                }
                let mean = data.iter().enumerate().fold(Vector6::zeros(), |acc, (i, x)| acc + resp[i * components + m] * x) / nm;
                let cov = data
                    .iter()
                    .enumerate()
                    .fold(Matrix6::zeros(), |acc, (i, x)| acc + resp[i * components + m] * (x - mean) * (x - mean).transpose())
                    / nm;
                *c = JointComponent { weight: nm / data.len() as f64, mean, cov: cov + reg };
            }
        }
        Ok(gmm)
    }

    /// Appendix E at x: the GMR velocity (6)–(7) and the moment-matched marginal covariance
    /// Σ̂ = Σ e_m (Σᴵ_m + μᴵ_m μᴵ_mᵀ) − μ̂ μ̂ᵀ, μ̂ = Σ e_m μᴵ_m, with the weights (59).
    pub fn reference_at(&self, x: &Vector3<f64>) -> Result<(Vector3<f64>, Matrix3<f64>), ControllerError> {
        let mut logs = Vec::with_capacity(self.components.len());
        for c in &self.components {
            let l = log_normal(&(x - c.input_mean()), &c.input_cov())
                .ok_or(ControllerError::NotPositiveDefinite("joint GMM input covariance"))?;
            logs.push(c.weight.ln() + l);
        }
        let top = logs.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        let total: f64 = logs.iter().map(|l| (l - top).exp()).sum();
        let mut velocity = Vector3::zeros();
        let mut mean_in = Vector3::zeros();
        let mut second = Matrix3::zeros();
        for (c, l) in self.components.iter().zip(&logs) {
            let e = (l - top).exp() / total;
            let s_ii_inv = c.input_cov().cholesky().ok_or(ControllerError::NotPositiveDefinite("joint GMM input covariance"))?.inverse();
            let s_oi = c.cov.fixed_view::<3, 3>(3, 0).into_owned();
            let out_mean: Vector3<f64> = c.mean.fixed_rows::<3>(3).into_owned();
            velocity += e * (out_mean + s_oi * s_ii_inv * (x - c.input_mean()));
            mean_in += e * c.input_mean();
            second += e * (c.input_cov() + c.input_mean() * c.input_mean().transpose());
        }
        let cov = second - mean_in * mean_in.transpose();
        Ok((velocity, 0.5 * (cov + cov.transpose())))
    }
}
