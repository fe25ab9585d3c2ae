//! Gaussian mixture models on R¹ × R³ × S³ (time × pose) fitted by EM on the manifold, and
//! Gaussian mixture regression (paper Section V-A, eqs. (13)–(14); details as in ref. [13]/[21]).
//!
//! Tangent coordinates of a time-pose point: [dt; dp; r] (7). Initialisation: the time range is
//! cut into K equal slices and each component starts from the Fréchet mean and covariance of the
//! points in its slice (the usual time-based initialisation for trajectories); priors are the
//! slice shares. EM then alternates responsibilities (E) with weighted Fréchet means and
//! covariances (M), until the log-likelihood gains less than `tolerance` (relative).

use nalgebra::{SMatrix, SVector};

use crate::error::ControllerError;
use crate::gaussian::Gaussian;
use crate::manifold::{transport_cov, Cov6, Pose, Tangent};
use crate::mixture::{moment_match, MeanSettings};

/// Default number of components M_PB (the paper does not give it): 6 Gaussians follow a
/// 30 cm approach with one bend and the final descent closely (checked in tests/poe_gmm.rs with
/// 8 on a curved path); more mainly add EM time.
pub const DEFAULT_COMPONENTS: usize = 6;

/// A covariance in the GMM's [dt; dp; r] tangent coordinates (time, position, half-angle rotation).
pub type Cov7 = SMatrix<f64, 7, 7>;
/// A tangent vector [dt; dp; r] of R¹ × R³ × S³.
pub type Tangent7 = SVector<f64, 7>;

/// One data point: normalised time and pose.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TimedPose {
    /// Normalised time in [0, 1].
    pub t: f64,
    /// The pose at that time.
    pub pose: Pose,
}

/// One component of the GMM on R¹ × R³ × S³.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GmmComponent {
    /// Its prior π_k.
    pub prior: f64,
    /// Its mean time t_k.
    pub t: f64,
    /// Its mean pose.
    pub pose: Pose,
    /// Covariance in [dt; dp; r] coordinates at (t, pose).
    pub cov: Cov7,
}

impl GmmComponent {
    fn tangent(&self, x: &TimedPose) -> Tangent7 {
        let u = self.pose.log(&x.pose);
        Tangent7::from_iterator(std::iter::once(x.t - self.t).chain(u.iter().copied()))
    }
    fn log_density(&self, x: &TimedPose) -> Option<f64> {
        let chol = self.cov.cholesky()?;
        let u = self.tangent(x);
        let maha = u.dot(&chol.solve(&u));
        let log_det = 2.0 * chol.l().diagonal().iter().map(|d| d.ln()).sum::<f64>();
        Some(-0.5 * maha - 0.5 * (7.0 * (2.0 * std::f64::consts::PI).ln() + log_det))
    }
}

/// A Gaussian mixture on R¹ × R³ × S³ (Section V-A): the trajectory fixture's model, conditioned on time by GMR (13)–(14).
#[derive(Debug, Clone, PartialEq)]
pub struct Gmm {
    /// The components, in their file's order.
    pub components: Vec<GmmComponent>,
}

/// EM settings.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EmSettings {
    /// At most this many EM iterations.
    pub max_iterations: usize,
    /// Stop when the log-likelihood gains less than tolerance · |LL|.
    pub tolerance: f64,
    /// Added to the covariance diagonal in every M-step: (time)², m², half-angle rad². Keeps
    /// components with few points invertible. Default 1e-6 (time, normalised to [0, 1]),
    /// 1e-8 m² (0.1 mm), 1e-6 rad².
    pub regularization: [f64; 7],
    /// Iterations of the weighted Fréchet mean inside each M-step.
    pub mean_iterations: usize,
}

impl Default for EmSettings {
    fn default() -> Self {
        EmSettings { max_iterations: 300, tolerance: 1e-7, regularization: [1e-6, 1e-8, 1e-8, 1e-8, 1e-6, 1e-6, 1e-6], mean_iterations: 10 }
    }
}

/// What EM did.
#[derive(Debug, Clone, PartialEq)]
pub struct EmReport {
    /// Log-likelihood after the initialisation and after every iteration.
    pub log_likelihood: Vec<f64>,
    /// Whether the gain fell below the tolerance before the iteration cap.
    pub converged: bool,
}

fn log_sum_exp(v: &[f64]) -> f64 {
    let m = v.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    if !m.is_finite() {
        return m;
    }
    m + v.iter().map(|x| (x - m).exp()).sum::<f64>().ln()
}

impl Gmm {
    /// Σ_i log Σ_k π_k N_k(x_i).
    pub fn log_likelihood(&self, data: &[TimedPose]) -> f64 {
        let mut buf = vec![0.0; self.components.len()];
        data.iter()
            .map(|x| {
                for (b, c) in buf.iter_mut().zip(&self.components) {
                    *b = c.prior.ln() + c.log_density(x).unwrap_or(f64::NEG_INFINITY);
                }
                log_sum_exp(&buf)
            })
            .sum()
    }

    /// Fits K components by EM on the manifold.
    pub fn fit(data: &[TimedPose], k: usize, settings: &EmSettings) -> Result<(Gmm, EmReport), ControllerError> {
        if k == 0 {
            return Err(ControllerError::GmmFit("the number of components must be at least 1".into()));
        }
        if data.len() < 2 * k {
            return Err(ControllerError::GmmFit(format!("need at least {} points for {k} components, got {}", 2 * k, data.len())));
        }
        if data.iter().any(|x| !(x.t.is_finite() && x.pose.is_finite())) {
            return Err(ControllerError::NonFinite("GMM data"));
        }
        for x in data {
            crate::check::check_unit(&x.pose.rotation, "a demonstration sample's rotation")?;
        }
        let (t_min, t_max) = data.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), x| (lo.min(x.t), hi.max(x.t)));
        let span = (t_max - t_min).max(1e-12);
        // Time-based initialisation: responsibilities 1 for the slice a point falls in.
        let mut resp = vec![0.0; data.len() * k];
        for (i, x) in data.iter().enumerate() {
            let slice = (((x.t - t_min) / span * k as f64).floor() as usize).min(k - 1);
            resp[i * k + slice] = 1.0;
        }
        let mut gmm = Gmm { components: Vec::with_capacity(k) };
        // Start each mean at a point of its slice.
        for c in 0..k {
            let first = (0..data.len()).find(|&i| resp[i * k + c] > 0.0).map(|i| data[i]).unwrap_or(data[0]);
            gmm.components.push(GmmComponent { prior: 1.0 / k as f64, t: first.t, pose: first.pose, cov: Cov7::identity() });
        }
        gmm.m_step(data, &resp, settings)?;
        let mut report = EmReport { log_likelihood: vec![gmm.log_likelihood(data)], converged: false };
        let mut logp = vec![0.0; k];
        for _ in 0..settings.max_iterations {
            // E-step.
            for (i, x) in data.iter().enumerate() {
                for (c, comp) in gmm.components.iter().enumerate() {
                    logp[c] = comp.prior.ln() + comp.log_density(x).unwrap_or(f64::NEG_INFINITY);
                }
                let norm = log_sum_exp(&logp);
                for c in 0..k {
                    resp[i * k + c] = if norm.is_finite() { (logp[c] - norm).exp() } else { 1.0 / k as f64 };
                }
            }
            gmm.m_step(data, &resp, settings)?;
            let ll = gmm.log_likelihood(data);
            let prev = *report.log_likelihood.last().unwrap_or(&f64::NEG_INFINITY);
            report.log_likelihood.push(ll);
            if (ll - prev).abs() <= settings.tolerance * ll.abs().max(1.0) {
                report.converged = true;
                break;
            }
        }
        Ok((gmm, report))
    }

    fn m_step(&mut self, data: &[TimedPose], resp: &[f64], settings: &EmSettings) -> Result<(), ControllerError> {
        let k = self.components.len();
        for (c, comp) in self.components.iter_mut().enumerate() {
            let total: f64 = (0..data.len()).map(|i| resp[i * k + c]).sum();
            if total < 1e-12 {
                // An empty component keeps its place with a tiny prior.
                comp.prior = 1e-12;
                continue;
            }
            comp.prior = total / data.len() as f64;
            comp.t = (0..data.len()).map(|i| resp[i * k + c] * data[i].t).sum::<f64>() / total;
            for _ in 0..settings.mean_iterations {
                let mut delta = Tangent::zeros();
                for (i, x) in data.iter().enumerate() {
                    delta += resp[i * k + c] * comp.pose.log(&x.pose);
                }
                delta /= total;
                comp.pose = comp.pose.exp(&delta);
                if delta.norm() < 1e-12 {
                    break;
                }
            }
            let mut cov = Cov7::zeros();
            for (i, x) in data.iter().enumerate() {
                let u = comp.tangent(x);
                cov += resp[i * k + c] * u * u.transpose();
            }
            cov /= total;
            for d in 0..7 {
                cov[(d, d)] += settings.regularization[d];
            }
            comp.cov = cov;
        }
        let sum: f64 = self.components.iter().map(|c| c.prior).sum();
        for c in &mut self.components {
            c.prior /= sum;
        }
        Ok(())
    }

    /// Gaussian mixture regression of the pose given time, (13), reduced to one Gaussian (14):
    /// per component μ_k|t = Exp_{μ_x,k}(Σ_xt σ_tt⁻¹ (t − t_k)), Σ_k|t = Σ_xx − Σ_xt σ_tt⁻¹ Σ_tx
    /// (moved to μ_k|t by parallel transport), weights π_k(t) ∝ π_k N(t | t_k, σ_tt); then moment
    /// matching.
    pub fn condition(&self, t: f64, settings: &MeanSettings) -> Result<Gaussian, ControllerError> {
        if !t.is_finite() {
            return Err(ControllerError::NonFinite("GMR time"));
        }
        let k = self.components.len();
        if k == 0 {
            return Err(ControllerError::GmmFit("empty GMM".into()));
        }
        let mut parts: Vec<(Pose, Cov6)> = Vec::with_capacity(k);
        let mut logw = Vec::with_capacity(k);
        for c in &self.components {
            let s_tt = c.cov[(0, 0)];
            let s_xt = c.cov.fixed_view::<6, 1>(1, 0).into_owned();
            let s_xx = c.cov.fixed_view::<6, 6>(1, 1).into_owned();
            let dt = t - c.t;
            let u: Tangent = s_xt * (dt / s_tt);
            let mean = c.pose.exp(&u);
            let cov_at_c: Cov6 = s_xx - s_xt * s_xt.transpose() / s_tt;
            parts.push((mean, transport_cov(&c.pose, &mean, &cov_at_c)));
            logw.push(c.prior.ln() - 0.5 * dt * dt / s_tt - 0.5 * (2.0 * std::f64::consts::PI * s_tt).ln());
        }
        let norm = log_sum_exp(&logw);
        let w: Vec<f64> = logw.iter().map(|l| (l - norm).exp()).collect();
        let heaviest = (0..k).max_by(|&a, &b| w[a].total_cmp(&w[b])).unwrap_or(0);
        let mm = moment_match(k, |m| parts[m], |m| w[m], parts[heaviest].0, settings);
        if !mm.gaussian.is_finite() {
            return Err(ControllerError::NonFinite("GMR result"));
        }
        Ok(mm.gaussian)
    }

    /// A plain-text form (one component per line: prior t px py pz qw qx qy qz, then the 49
    /// covariance entries row by row) for storing a trained fixture.
    pub fn to_text(&self) -> String {
        let mut s = String::from("# vfbench GMM on R1 x R3 x S3: prior t px py pz qw qx qy qz cov7x7(row-major)\n");
        for c in &self.components {
            let q = c.pose.rotation;
            let mut fields = vec![c.prior, c.t, c.pose.position.x, c.pose.position.y, c.pose.position.z, q.w, q.x, q.y, q.z];
            for r in 0..7 {
                for col in 0..7 {
                    fields.push(c.cov[(r, col)]);
                }
            }
            s.push_str(&fields.iter().map(|v| format!("{v:e}")).collect::<Vec<_>>().join(" "));
            s.push('\n');
        }
        s
    }

    /// Reads the text `to_text` writes; a malformed count, number, quaternion, prior or covariance is an error naming the line and the field.
    pub fn from_text(text: &str) -> Result<Gmm, ControllerError> {
        let mut components = Vec::new();
        for (n, line) in text.lines().enumerate() {
            let line = line.trim();
            if line.is_empty() || line.starts_with('#') {
                continue;
            }
            let v: Result<Vec<f64>, _> = line.split_whitespace().map(str::parse::<f64>).collect();
            let v = v.map_err(|e| ControllerError::GmmFit(format!("line {}: {e}", n + 1)))?;
            if v.len() != 9 + 49 {
                return Err(ControllerError::GmmFit(format!(
                    "line {}: expected 58 numbers (prior, t, 3 position, 4 quaternion, 49 covariance), found {}",
                    n + 1,
                    v.len()
                )));
            }
            if let Some(i) = v.iter().position(|x| !x.is_finite()) {
                return Err(ControllerError::GmmFit(format!("line {}: number {} is not finite ({})", n + 1, i + 1, v[i])));
            }
            let q_norm = (v[5] * v[5] + v[6] * v[6] + v[7] * v[7] + v[8] * v[8]).sqrt();
            if (q_norm - 1.0).abs() > crate::tolerance::UNIT_QUATERNION_TOLERANCE {
                return Err(ControllerError::GmmFit(format!(
                    "line {}: the quaternion (numbers 6-9) has norm {q_norm}, not 1 (tolerance {})",
                    n + 1,
                    crate::tolerance::UNIT_QUATERNION_TOLERANCE
                )));
            }
            if v[0] <= 0.0 {
                return Err(ControllerError::GmmFit(format!("line {}: the prior (number 1) must be positive, found {}", n + 1, v[0])));
            }
            let pose = Pose::new(nalgebra::Vector3::new(v[2], v[3], v[4]), crate::manifold::Quat::new(v[5], v[6], v[7], v[8]));
            let cov = Cov7::from_row_slice(&v[9..]);
            if cov.cholesky().is_none() {
                return Err(ControllerError::GmmFit(format!("line {}: covariance not positive definite", n + 1)));
            }
            components.push(GmmComponent { prior: v[0], t: v[1], pose, cov });
        }
        if components.is_empty() {
            return Err(ControllerError::GmmFit("no components".into()));
        }
        Ok(Gmm { components })
    }
}
