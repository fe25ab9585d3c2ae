//! The position-based trajectory fixture (paper Section V-A, Fig. 4): D Gaussians (14) from GMR
//! at D equally spaced times of the training interval; online, the two means closest to the end
//! effector and on-manifold linear interpolation between them form the expert.

use crate::error::ControllerError;
use crate::gaussian::Gaussian;
use crate::gmm::Gmm;
use crate::manifold::{interpolate, transport_cov, Pose};
use crate::mixture::MeanSettings;

/// Default number of samples D (the paper does not give it): 100 over the normalised time, a
/// spacing of a few millimetres for a 30 cm approach.
pub const DEFAULT_SAMPLES: usize = 100;

/// The trajectory fixture of Section V-A: D Gaussians along the demonstrated path; at x_ee the two nearest, interpolated, are its expert.
#[derive(Debug, Clone, PartialEq)]
pub struct TrajectoryFixture {
    samples: Vec<Gaussian>,
    /// The GMM the samples were drawn from (None for a fixture made from samples).
    gmm: Option<Gmm>,
}

impl TrajectoryFixture {
    /// Samples the GMR at D times, equally spaced over the components' time span
    /// [min t_k, max t_k] widened to the data's [0, 1] when the GMM was trained on normalised
    /// time.
    pub fn from_gmm(gmm: &Gmm, d: usize, t_range: (f64, f64), settings: &MeanSettings) -> Result<Self, ControllerError> {
        if d < 2 {
            return Err(ControllerError::InvalidParameter { name: "D", reason: "need at least 2 samples".into() });
        }
        let (t0, t1) = t_range;
        let samples = (0..d).map(|i| gmm.condition(t0 + (t1 - t0) * i as f64 / (d - 1) as f64, settings)).collect::<Result<Vec<_>, _>>()?;
        let mut fixture = TrajectoryFixture::from_samples(samples)?;
        fixture.gmm = Some(gmm.clone());
        Ok(fixture)
    }

    /// A fixture from given Gaussians (e.g. for tests): at least 2, each finite, with a unit
    /// quaternion and a symmetric positive definite covariance.
    pub fn from_samples(samples: Vec<Gaussian>) -> Result<Self, ControllerError> {
        if samples.len() < 2 || samples.iter().any(|g| !g.is_finite()) {
            return Err(ControllerError::InvalidParameter { name: "samples", reason: "need at least 2 finite Gaussians".into() });
        }
        for g in &samples {
            crate::check::check_unit(&g.mean.rotation, "a trajectory sample's rotation")?;
            crate::check::check_covariance(&g.cov, "a trajectory sample's covariance")?;
        }
        Ok(TrajectoryFixture { samples, gmm: None })
    }

    /// The D sampled Gaussians, in time order.
    pub fn samples(&self) -> &[Gaussian] {
        &self.samples
    }

    /// The GMM on R¹ × R³ × S³ the samples were conditioned from, if the fixture was made by
    /// [`TrajectoryFixture::from_gmm`].
    pub fn gmm(&self) -> Option<&Gmm> {
        self.gmm.as_ref()
    }

    /// The two sample means nearest to x_ee (position), ordered along the trajectory (indices
    /// a < b), and s, the projection of x_ee on the segment between them clamped to [0, 1]. No
    /// allocation.
    pub fn bracketing_samples(&self, x_ee: &Pose) -> Result<(usize, usize, f64), ControllerError> {
        if !x_ee.is_finite() {
            return Err(ControllerError::NonFinite("end-effector pose"));
        }
        let (mut i1, mut d1, mut i2, mut d2) = (0usize, f64::INFINITY, 0usize, f64::INFINITY);
        for (i, g) in self.samples.iter().enumerate() {
            let d = (g.mean.position - x_ee.position).norm_squared();
            if d < d1 {
                (i2, d2) = (i1, d1);
                (i1, d1) = (i, d);
            } else if d < d2 {
                (i2, d2) = (i, d);
            }
        }
        let (ia, ib) = if i1 < i2 { (i1, i2) } else { (i2, i1) };
        let (a, b) = (&self.samples[ia], &self.samples[ib]);
        let ab = b.mean.position - a.mean.position;
        let len2 = ab.norm_squared();
        let s = if len2 > 1e-18 { ((x_ee.position - a.mean.position).dot(&ab) / len2).clamp(0.0, 1.0) } else { 0.0 };
        Ok((ia, ib, s))
    }

    /// The expert at the end effector: the two sample means nearest to x_ee
    /// ([`TrajectoryFixture::bracketing_samples`]), mean Exp_a(s Log_a(b)), covariance
    /// (1 − s) Σ_a∥ + s Σ_b∥ at that mean. No allocation.
    pub fn expert(&self, x_ee: &Pose) -> Result<Gaussian, ControllerError> {
        let (ia, ib, s) = self.bracketing_samples(x_ee)?;
        let (a, b) = (&self.samples[ia], &self.samples[ib]);
        let mean = interpolate(&a.mean, &b.mean, s);
        let cov = (1.0 - s) * transport_cov(&a.mean, &mean, &a.cov) + s * transport_cov(&b.mean, &mean, &b.cov);
        Ok(Gaussian { mean, cov })
    }
}
