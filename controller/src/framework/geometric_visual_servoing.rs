//! The geometric visual-servoing fixture on the cylindrical manifold M2 (the follow-up's
//! Section VII and its VIII-F test-tube holder: detections on a circle, guidance by angle and
//! radius about the holder's axis, the insertion along it left to the operator).
//!
//! | equation | item |
//! |---|---|
//! | a detection N(μ_m, Σ_m) seen on M2: Σ_M = J_h Σ_M1 J_hᵀ, the inverse of (12) and (14) | [`detection_on_cylinder`] |
//! | gates (39) on the dead-zoned logarithm (62)–(67), the additional expert (40) | [`geometric_moe`] |
//! | the mixture (38) moment-matched (the RA-L paper's (9)–(10)) | [`geometric_moe`] |
//! | zero stiffness in the insertion DoF's row and column (VII-B 1), the wrench on M2 | [`CylindricalVisualServoing::expert`] |
//!
//! **The chart is centred on the end effector's own angle at every tick** (`CylindricalChart`
//! with θ₀ = θ_ee). The end effector is then at chart angle 0 and every detection within
//! (−π, π], so each chart difference from the end effector is M2's logarithm, whatever the
//! detections' spread around the circle; the moment-matched mean is computed in the same chart.
//! A detection on the axis has no angle and is given no weight (a documented safe value).

use nalgebra::Vector6;

use super::arbitration::{covariance_to_world, half_angle_jacobian, ManifoldExpert};
use super::coordinates::cylindrical_jacobian;
use super::cylindrical_trajectory::CylindricalChart;
use super::gating::{additional_expert_gate, dead_zone_log, gate};
use crate::error::ControllerError;
use crate::fixture::fixture_wrench_tangent;
use crate::gaussian::Gaussian;
use crate::manifold::{transport_cov, Cov6, Pose};
use crate::mixture::{moment_match, MeanSettings};
use crate::moe::MAX_EXPERTS;
use crate::stiffness::{variable_stiffness, StiffnessParams};

/// The additional expert (40): at the end effector, with a large covariance.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AdditionalExpertParams {
    /// l_add (per DoF; 0 leaves a DoF out).
    pub lengths: Vector6<f64>,
    /// l_dead,add of its dead zone.
    pub dead_lengths: Vector6<f64>,
    /// r_dead,add.
    pub dead_radius: f64,
    /// Its covariance on M (tangent coordinates).
    pub cov: Cov6,
}

/// The gating of (39) with (62)–(67), and (40).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GeometricGatingParams {
    /// l of (39), per DoF of M (0 leaves a DoF out).
    pub lengths: Vector6<f64>,
    /// γ of (39).
    pub gamma: f64,
    /// l_dead of (62).
    pub dead_lengths: Vector6<f64>,
    /// r_dead of (65).
    pub dead_radius: f64,
    /// The additional expert, if any.
    pub additional: Option<AdditionalExpertParams>,
    /// The iteration of the moment-matched mean.
    pub mean: MeanSettings,
}

impl GeometricGatingParams {
    /// The follow-up's VIII-F values on M2: l = (0.1 rad, 0.05 m, 0.2 m, 0, 0, 0), a dead zone
    /// of 0.2 rad along the angle, γ = 1e-20 (the RA-L paper's), no additional expert.
    pub fn test_tube_holder() -> GeometricGatingParams {
        GeometricGatingParams {
            lengths: Vector6::new(0.1, 0.05, 0.2, 0.0, 0.0, 0.0),
            gamma: 1e-20,
            dead_lengths: Vector6::new(1.0, 0.0, 0.0, 0.0, 0.0, 0.0),
            dead_radius: 0.2,
            additional: None,
            mean: MeanSettings::default(),
        }
    }
}

/// The MoE's result: the moment-matched Gaussian, and the normalised weights of the detections
/// (in input order) and of the additional expert.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GeometricMoeOutput {
    /// N(μ_VS, Σ_VS) on M, Σ_VS at μ_VS.
    pub gaussian: Gaussian,
    weights: [f64; MAX_EXPERTS],
    n_experts: usize,
    /// ĥ_{M+1}.
    pub additional_weight: f64,
}

impl GeometricMoeOutput {
    /// The detections' normalised weights, in input order.
    pub fn weights(&self) -> &[f64] {
        &self.weights[..self.n_experts]
    }
}

/// (38)–(40) on any manifold held in a chart whose differences are its logarithm at x: gates
/// (39) on the dead-zoned Log_x(μ_m), the additional expert (40) from the dead-zoned Log_x of
/// the expected target, normalised, then moment-matched. Non-finite experts weigh 0. None when
/// nothing carries weight. No allocation.
pub fn geometric_moe(
    x: &Pose,
    experts: &[Gaussian],
    x_target: Option<&Pose>,
    params: &GeometricGatingParams,
) -> Result<Option<GeometricMoeOutput>, ControllerError> {
    if experts.len() > MAX_EXPERTS {
        return Err(ControllerError::TooManyExperts { got: experts.len(), capacity: MAX_EXPERTS });
    }
    let mut weights = [0.0; MAX_EXPERTS];
    let mut total = 0.0;
    for (m, e) in experts.iter().enumerate() {
        if e.is_finite() {
            weights[m] = gate(&dead_zone_log(&x.log(&e.mean), &params.dead_lengths, params.dead_radius), &params.lengths, params.gamma);
            total += weights[m];
        }
    }
    let mut additional_weight = 0.0;
    if let (Some(a), Some(t)) = (params.additional, x_target) {
        if t.is_finite() {
            additional_weight = additional_expert_gate(&dead_zone_log(&x.log(t), &a.dead_lengths, a.dead_radius), &a.lengths);
            total += additional_weight;
        }
    }
    if !(total.is_finite() && total > 0.0) {
        return Ok(None);
    }
    let mut heaviest = (additional_weight, *x);
    for m in 0..experts.len() {
        weights[m] /= total;
        if weights[m] > heaviest.0 {
            heaviest = (weights[m], experts[m].mean);
        }
    }
    additional_weight /= total;
    let n = experts.len();
    let additional_cov = params.additional.map_or_else(Cov6::identity, |a| a.cov);
    let component = |m: usize| if m < n { (experts[m].mean, experts[m].cov) } else { (*x, additional_cov) };
    let weight = |m: usize| if m < n { weights[m] } else { additional_weight };
    let mm = moment_match(n + 1, component, weight, heaviest.1, &params.mean);
    if !mm.gaussian.is_finite() {
        return Err(ControllerError::NonFinite("geometric MoE result"));
    }
    Ok(Some(GeometricMoeOutput { gaussian: mm.gaussian, weights, n_experts: n, additional_weight }))
}

/// A world detection N(μ, Σ) (Σ in the controller's tangent coordinates at μ) as a Gaussian in
/// `chart`: its mean put in the chart, its covariance turned into the FIXTURE frame (the
/// inverse of (14)) and carried onto M2 by J_h at μ (the inverse of (12)). None on the axis.
pub fn detection_on_cylinder(chart: &CylindricalChart, detection: &Gaussian) -> Option<Gaussian> {
    let local = chart.fixture_from_world(&detection.mean);
    if local.position.x.hypot(local.position.y) <= 0.0 || !detection.is_finite() {
        return None;
    }
    // The inverse of (14) is (14) with the inverse rotation.
    let in_fixture = covariance_to_world(&chart.world_from_fixture.rotation.inv(), &detection.cov);
    let j = half_angle_jacobian(&cylindrical_jacobian(&local));
    let cov = j * in_fixture * j.transpose();
    Some(Gaussian { mean: chart.chart_pose(&detection.mean), cov: 0.5 * (cov + cov.transpose()) })
}

/// The fixture: an MoE of detections on M2 about a FIXTURE frame's z axis, with variable
/// stiffness and no stiffness along a chosen insertion DoF of M2.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CylindricalVisualServoing {
    /// The FIXTURE frame (its z axis the circle's axis).
    pub world_from_fixture: Pose,
    /// The gating.
    pub gating: GeometricGatingParams,
    /// (11) of the RA-L paper on M2's DoFs (θ, r, z, rotation); its `zero_row` is the insertion
    /// DoF, whose row **and column** are cleared (VII-B 1).
    pub stiffness: StiffnessParams,
}

impl CylindricalVisualServoing {
    /// The fixture's output on M2 at the world pose x_ee for world detections, with the
    /// expected target for (40) if any; None without weight. On the axis: refused. No
    /// allocation.
    pub fn expert(&self, x_ee: &Pose, detections: &[Gaussian], x_target: Option<&Pose>) -> Result<Option<ManifoldExpert>, ControllerError> {
        if detections.len() > MAX_EXPERTS {
            return Err(ControllerError::TooManyExperts { got: detections.len(), capacity: MAX_EXPERTS });
        }
        let x_fixture = CylindricalChart::new(self.world_from_fixture, 0.0).checked_fixture_pose(x_ee)?;
        let chart = CylindricalChart::new(self.world_from_fixture, x_fixture.position.y.atan2(x_fixture.position.x));
        let x_chart = chart.chart_pose(x_ee);
        let unusable = Gaussian { mean: Pose::new(nalgebra::Vector3::repeat(f64::NAN), x_chart.rotation), cov: Cov6::identity() };
        let mut on_cylinder = [unusable; MAX_EXPERTS];
        for (slot, d) in on_cylinder.iter_mut().zip(detections) {
            if let Some(g) = detection_on_cylinder(&chart, d) {
                *slot = g;
            }
        }
        let target = x_target.map(|t| chart.chart_pose(t));
        let Some(moe) = geometric_moe(&x_chart, &on_cylinder[..detections.len()], target.as_ref(), &self.gating)? else {
            return Ok(None);
        };
        let g = moe.gaussian;
        let cov = transport_cov(&g.mean, &x_chart, &g.cov);
        // variable_stiffness clears the insertion DoF's row; VII-B 1 asks for its column too.
        let mut k = variable_stiffness(&cov, &self.stiffness, crate::poe::POE_EPSILON)?;
        if let Some(r) = self.stiffness.zero_row.filter(|r| *r < 6) {
            k.column_mut(r).fill(0.0);
        }
        Ok(Some(ManifoldExpert {
            wrench: fixture_wrench_tangent(&x_chart, &g.mean, &k),
            cov,
            jacobian: cylindrical_jacobian(&x_fixture),
            world_from_fixture: self.world_from_fixture.rotation,
        }))
    }
}
