//! The probabilistic dynamical-system fixture (the follow-up's Section V, (25)–(32)) on
//! positions: learned velocity fields with epistemic uncertainty (KMPs), a stabilizing policy
//! toward the known dynamics, their product, and the velocity-controlled wrench.
//!
//! | equation | item |
//! |---|---|
//! | p(ẋ_DS | x_ee) = N(μ_DS, Σ_DS) (25), (26) | [`VelocityExpert`], [`DsFixture::experts`] |
//! | j* = argmin_j d_I(x_j, x_ee) (29) | [`closest_reference`] |
//! | μ_stab = ẋ_stab Log_x(x_j*) / √d_I(x, x_j*) (30), Σ_stab = σ_stab I (31) | [`StabilizingPolicy::expert`] |
//! | the product of the velocity experts, (15)–(16) with one damping for all | [`product_of_velocity_experts`] |
//! | w = D (ẋ_VF − ẋ_ee) (32) | [`velocity_wrench`] |
//!
//! With the same damping D for every velocity expert, the product (16) of the wrenches
//! D(μᵢ − ẋ_ee) with covariances Σᵢ is D(v̂ − ẋ_ee), v̂ the product of the velocity experts; so
//! the fixture's flow is v̂(x) and [`DsFixture::fused_velocity`] gives it. At a reference point
//! itself (d = 0) (30) is 0/0; the stabilizing velocity is then zero (there is nowhere to go).

use nalgebra::{Matrix3, Vector3};

use super::kmp::Kmp;
use crate::error::ControllerError;
use crate::poe::InformationSum;

/// One velocity expert: a mean velocity (m/s) and its covariance (the fixture's pose-space
/// uncertainty, m², Appendix E).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct VelocityExpert {
    /// μ (m/s).
    pub velocity_m_per_s: Vector3<f64>,
    /// Σ (m²).
    pub cov: Matrix3<f64>,
}

/// (29): the index and squared distance of the reference point closest to x (None if empty).
pub fn closest_reference(x: &Vector3<f64>, references: &[Vector3<f64>]) -> Option<(usize, f64)> {
    references.iter().enumerate().map(|(j, r)| (j, (r - x).norm_squared())).min_by(|a, b| a.1.total_cmp(&b.1))
}

/// The stabilizing policy (28)–(31).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StabilizingPolicy {
    /// ẋ_stab: its speed (m/s).
    pub speed_m_per_s: f64,
    /// σ_stab of (31) (m²); must exceed the learned fields' variance where there are data.
    pub variance_m2: f64,
}

impl StabilizingPolicy {
    /// (30)–(31) at x toward the closest of `references`.
    pub fn expert(&self, x: &Vector3<f64>, references: &[Vector3<f64>]) -> VelocityExpert {
        let velocity_m_per_s = match closest_reference(x, references) {
            Some((j, d)) if d > 0.0 => self.speed_m_per_s * (references[j] - x) / d.sqrt(),
            _ => Vector3::zeros(),
        };
        VelocityExpert { velocity_m_per_s, cov: Matrix3::from_diagonal_element(self.variance_m2) }
    }
}

/// (16) for velocity experts: v̂ = Σ̂ Σ Σᵢ⁻¹ μᵢ, Σ̂ = (Σ Σᵢ⁻¹)⁻¹, the wrench product's
/// [`InformationSum`] in three dimensions. Experts whose covariance is not positive definite
/// are left out; None when none is left.
pub fn product_of_velocity_experts(experts: &[VelocityExpert]) -> Option<VelocityExpert> {
    let mut sum = InformationSum::<3>::default();
    for e in experts {
        if let Some(chol) = e.cov.cholesky() {
            sum.add(&e.velocity_m_per_s, &chol.inverse(), &e.cov);
        }
    }
    let (velocity_m_per_s, cov) = sum.fuse_mean_and_cov().ok()??;
    Some(VelocityExpert { velocity_m_per_s, cov })
}

/// (32): w = D (ẋ_VF − ẋ_ee), D in N·s/m.
pub fn velocity_wrench(damping_n_s_per_m: f64, fixture_velocity: &Vector3<f64>, ee_velocity: &Vector3<f64>) -> Vector3<f64> {
    damping_n_s_per_m * (fixture_velocity - ee_velocity)
}

/// The DS fixture: N_DS − 1 learned fields and the stabilizing policy toward their references.
#[derive(Debug, Clone)]
pub struct DsFixture {
    /// The learned fields (KMPs from positions to velocities).
    pub fields: Vec<Kmp<Vector3<f64>, 3>>,
    /// The stabilizing policy.
    pub stabilizing: StabilizingPolicy,
    /// D of (32) (N·s/m).
    pub damping_n_s_per_m: f64,
    /// Every field's reference inputs, for (29).
    references: Vec<Vector3<f64>>,
}

/// The most learned fields a [`DsFixture`] holds (its experts are a fixed array).
pub const MAX_DS_FIELDS: usize = 7;

impl DsFixture {
    /// A fixture of `fields` (at most [`MAX_DS_FIELDS`]).
    pub fn new(
        fields: Vec<Kmp<Vector3<f64>, 3>>,
        stabilizing: StabilizingPolicy,
        damping_n_s_per_m: f64,
    ) -> Result<DsFixture, ControllerError> {
        if fields.len() > MAX_DS_FIELDS {
            return Err(ControllerError::TooManyExperts { got: fields.len(), capacity: MAX_DS_FIELDS });
        }
        let references = fields.iter().flat_map(|f| f.inputs().iter().copied()).collect();
        Ok(DsFixture { fields, stabilizing, damping_n_s_per_m, references })
    }

    /// (25)–(31) at x: the learned fields' experts, then the stabilizing one; returns how many
    /// of `out` were filled.
    pub fn experts(&mut self, x: &Vector3<f64>, out: &mut [VelocityExpert; MAX_DS_FIELDS + 1]) -> usize {
        let mut n = 0;
        for field in self.fields.iter_mut() {
            let (velocity_m_per_s, cov) = field.predict(x);
            out[n] = VelocityExpert { velocity_m_per_s, cov };
            n += 1;
        }
        out[n] = self.stabilizing.expert(x, &self.references);
        n + 1
    }

    /// The fixture's flow v̂(x): the product of its experts.
    pub fn fused_velocity(&mut self, x: &Vector3<f64>) -> VelocityExpert {
        let mut buf = [VelocityExpert { velocity_m_per_s: Vector3::zeros(), cov: Matrix3::identity() }; MAX_DS_FIELDS + 1];
        let n = self.experts(x, &mut buf);
        // The stabilizing expert always has a positive definite covariance when σ_stab > 0.
        product_of_velocity_experts(&buf[..n]).unwrap_or(buf[n - 1])
    }

    /// The fixture's force (32) at x for an end effector moving at `ee_velocity`, with the
    /// fused covariance for the product with other fixtures.
    pub fn wrench(&mut self, x: &Vector3<f64>, ee_velocity: &Vector3<f64>) -> (Vector3<f64>, Matrix3<f64>) {
        let fused = self.fused_velocity(x);
        (velocity_wrench(self.damping_n_s_per_m, &fused.velocity_m_per_s, ee_velocity), fused.cov)
    }
}
