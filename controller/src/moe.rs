//! The visual-servoing Mixture of Experts (paper Section IV-B/C and VI-A).
//!
//! Gating (8): h_m = exp(−½ lᵀ L l) + γ with l = Log_{x_ee}(μ_m), L = diag(l_x⁻², …, l_wz⁻²),
//! after the dead zone (17) on l's x and y entries; normalised ĥ_m = h_m / Σ_j h_j. The optional
//! initialization expert (18) sits at the end effector with a large covariance and weight
//! h = 1 − exp(−½ λ d²), d the distance to the expected target after a dead zone that includes z.
//! The mixture (7) is reduced to one Gaussian by moment matching (9)–(10).
//!
//! A variant beside the paper's (off by default): the **unseen-target hypothesis**
//! ([`UnseenTargetParams`]), one more expert at the end effector whose unnormalised weight is a
//! constant h_∅. (8) normalises over the tracked connectors only, so a lone connector 5 cm away
//! weighs 1 and (11) gives it full stiffness even when the operator's target is a connector the
//! tracker does not have (not detected in dim light, hidden under the plug and lost). With h_∅ in
//! the normalisation, ĥ_m = h_m / (Σ_j h_j + h_∅): near a connector its gate (≈ 1) outweighs
//! h_∅ and the fixture is the paper's; far from every tracked one the hypothesis takes the
//! weight, its large covariance enters (10) and (11) lets the stiffness fall.
//!
//! Capacity: at most [`MAX_EXPERTS`] detected experts (plus the initialization expert); weights
//! live in fixed arrays, so [`VisualServoingMoe::evaluate`] does not allocate.

use crate::error::ControllerError;
use crate::gaussian::Gaussian;
use crate::manifold::{Cov6, Pose, Tangent};
use crate::mixture::{moment_match, MeanSettings};

/// Most detected experts the MoE takes at once.
pub const MAX_EXPERTS: usize = 32;

/// The dead zone (17): shrinks the xy part of l by up to `dead_zone_m`:
/// x' = x − l_crop x / l_tot, y' likewise, l_tot = ‖(x, y)‖, l_crop = min(l_tot, l_dead).
pub fn dead_zone_xy(l: &mut Tangent, dead_zone_m: f64) {
    let l_tot = (l[0] * l[0] + l[1] * l[1]).sqrt();
    if l_tot > 0.0 {
        let l_crop = l_tot.min(dead_zone_m);
        l[0] -= l_crop * l[0] / l_tot;
        l[1] -= l_crop * l[1] / l_tot;
    }
}

/// Parameters of the initialization expert (18).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct InitExpertParams {
    /// λ of (18) (paper: 1e-2, distance in metres).
    pub lambda: f64,
    /// Dead zone on the distance to the expected target, all three axes (paper: 9e-2 m).
    pub dead_zone_m: f64,
    /// Covariance of the expert (tangent coordinates). The paper only says "high covariance";
    /// default: (1 m)² in position, (1 rad)² in the half-angle rotation coordinates, which gives
    /// a precision far below κ, i.e. no stiffness of its own.
    pub cov: Cov6,
}

impl Default for InitExpertParams {
    fn default() -> Self {
        InitExpertParams { lambda: 1e-2, dead_zone_m: 9e-2, cov: Cov6::identity() }
    }
}

/// The unseen-target hypothesis (a variant, not in the paper): "the operator's target is a
/// connector no track holds". An expert at the end effector (it pulls nowhere) with covariance
/// `cov` and the constant unnormalised weight `prior_weight`, counted only while some connector
/// is tracked (without one there is nothing to weigh it against).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct UnseenTargetParams {
    /// h_∅: the hypothesis' weight against a tracked connector's gate (8), which is 1 within the
    /// dead zone. With the study's l = 1 cm and h_∅ = 1e-6 a lone connector keeps about 90 % of
    /// its stiffness under the tip and under 1 % beyond 35 mm (controller/README.md).
    pub prior_weight: f64,
    /// Its covariance (tangent coordinates): by default the initialization expert's, (1 m)² and
    /// (1 rad)², a precision far below κ.
    pub cov: Cov6,
}

impl UnseenTargetParams {
    /// The hypothesis with weight `prior_weight` and the initialization expert's covariance.
    pub fn with_prior_weight(prior_weight: f64) -> UnseenTargetParams {
        UnseenTargetParams { prior_weight, cov: InitExpertParams::default().cov }
    }
}

/// Parameters of the MoE (paper Section VI values by default).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MoeParams {
    /// l_x, l_y, l_z (m), l_wx, l_wy, l_wz (half-angle rad): L = diag(l⁻²). Paper: 0.06 and 0.2.
    pub gating_lengths: [f64; 6],
    /// γ of (8). Paper: 1e-20.
    pub gamma: f64,
    /// l_dead of (17). Paper: 5e-3 m.
    pub dead_zone_m: f64,
    /// The initialization expert (18); None disables it.
    pub init_expert: Option<InitExpertParams>,
    /// The unseen-target hypothesis; None (the default) is the paper's MoE.
    pub unseen_target: Option<UnseenTargetParams>,
    /// The iteration of the mean (9).
    pub mean: MeanSettings,
}

impl Default for MoeParams {
    fn default() -> Self {
        MoeParams {
            gating_lengths: [0.06, 0.06, 0.06, 0.2, 0.2, 0.2],
            gamma: 1e-20,
            dead_zone_m: 5e-3,
            init_expert: Some(InitExpertParams::default()),
            unseen_target: None,
            mean: MeanSettings::default(),
        }
    }
}

impl MoeParams {
    /// Whether every parameter is in range (lengths positive, γ and the dead zone non-negative, the hypothesis' weight in (0, 1]).
    pub fn validate(&self) -> Result<(), ControllerError> {
        if self.gating_lengths.iter().any(|l| !(l.is_finite() && *l > 0.0)) {
            return Err(ControllerError::InvalidParameter { name: "gating_lengths", reason: "must be positive and finite".into() });
        }
        if !(self.gamma.is_finite() && self.gamma >= 0.0 && self.dead_zone_m.is_finite() && self.dead_zone_m >= 0.0) {
            return Err(ControllerError::InvalidParameter { name: "gamma/dead_zone_m", reason: "must be non-negative and finite".into() });
        }
        if let Some(u) = self.unseen_target {
            let h = u.prior_weight;
            if !(h.is_finite() && h > 0.0 && h <= 1.0) || u.cov.iter().any(|v| !v.is_finite()) || u.cov.cholesky().is_none() {
                return Err(ControllerError::InvalidParameter {
                    name: "unseen_target",
                    reason: format!("prior_weight must be in (0, 1] (got {h}) and cov positive definite"),
                });
            }
        }
        Ok(())
    }
}

/// The MoE's unimodal output and its gating.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MoeOutput {
    /// N(μ_VS, Σ_VS), Σ_VS in the tangent space at μ_VS.
    pub gaussian: Gaussian,
    /// Normalised weights ĥ_m of the detected experts, in input order (first `n_experts`).
    pub weights: [f64; MAX_EXPERTS],
    /// How many of `weights` are the detected experts'.
    pub n_experts: usize,
    /// Normalised weight of the initialization expert (0 if disabled).
    pub init_weight: f64,
    /// Normalised weight of the unseen-target hypothesis (0 if disabled).
    pub unseen_weight: f64,
    /// False if (9) hit its iteration cap (the last iterate is returned).
    pub converged: bool,
}

impl MoeOutput {
    /// The detected experts' normalised weights, in input order.
    pub fn weights(&self) -> &[f64] {
        &self.weights[..self.n_experts]
    }
}

/// The gating function (8) with the dead zone (17), unnormalised.
pub fn gate(x_ee: &Pose, mu: &Pose, params: &MoeParams) -> f64 {
    let mut l = x_ee.log(mu);
    dead_zone_xy(&mut l, params.dead_zone_m);
    let mut q = 0.0;
    for i in 0..6 {
        let s = l[i] / params.gating_lengths[i];
        q += s * s;
    }
    (-0.5 * q).exp() + params.gamma
}

/// The initialization expert's weight (18) with its dead zone.
pub fn init_gate(x_ee: &Pose, x_target: &Pose, p: &InitExpertParams) -> f64 {
    let d = (x_ee.position - x_target.position).norm();
    let d = d - d.min(p.dead_zone_m);
    1.0 - (-0.5 * p.lambda * d * d).exp()
}

/// The visual-servoing MoE.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct VisualServoingMoe {
    /// Its parameters (checked when it was made).
    pub params: MoeParams,
}

impl VisualServoingMoe {
    /// A MoE with `params`, refused if any is out of range.
    pub fn new(params: MoeParams) -> Result<Self, ControllerError> {
        params.validate()?;
        Ok(VisualServoingMoe { params })
    }

    /// Evaluates (7)–(10) at the end-effector pose for the given experts (attractor Gaussians).
    /// `x_target` is the externally supplied expected target for (18). Experts with non-finite
    /// values are ignored (weight 0). Returns `Ok(None)` when no expert carries weight (none
    /// detected and the initialization expert inactive): no visual guidance.
    pub fn evaluate(&self, x_ee: &Pose, experts: &[Gaussian], x_target: Option<&Pose>) -> Result<Option<MoeOutput>, ControllerError> {
        if !x_ee.is_finite() {
            return Err(ControllerError::NonFinite("end-effector pose"));
        }
        if experts.len() > MAX_EXPERTS {
            return Err(ControllerError::TooManyExperts { got: experts.len(), capacity: MAX_EXPERTS });
        }
        let p = &self.params;
        let mut weights = [0.0; MAX_EXPERTS];
        let mut total = 0.0;
        for (m, e) in experts.iter().enumerate() {
            if e.is_finite() {
                weights[m] = gate(x_ee, &e.mean, p);
                total += weights[m];
            }
        }
        let mut init_weight = 0.0;
        let init = match (p.init_expert, x_target) {
            (Some(ip), Some(t)) if t.is_finite() => {
                init_weight = init_gate(x_ee, t, &ip);
                total += init_weight;
                Some(ip)
            }
            _ => None,
        };
        // The unseen-target hypothesis, while some connector is tracked.
        let mut unseen_weight = 0.0;
        let unseen = p.unseen_target.filter(|_| total > init_weight);
        if let Some(u) = unseen {
            unseen_weight = u.prior_weight;
            total += unseen_weight;
        }
        if !(total.is_finite() && total > 0.0) {
            return Ok(None);
        }
        let mut heaviest = (init_weight, *x_ee);
        for m in 0..experts.len() {
            weights[m] /= total;
            if weights[m] > heaviest.0 {
                heaviest = (weights[m], experts[m].mean);
            }
        }
        init_weight /= total;
        unseen_weight /= total;
        let n = experts.len();
        let init_cov = init.map(|ip| ip.cov).unwrap_or_else(Cov6::identity);
        let unseen_cov = unseen.map(|u| u.cov).unwrap_or_else(Cov6::identity);
        // Components 0..n the connectors, n the initialization expert, n + 1 the hypothesis.
        let component = |m: usize| match m {
            _ if m < n => (experts[m].mean, experts[m].cov),
            _ if m == n => (*x_ee, init_cov),
            _ => (*x_ee, unseen_cov),
        };
        let weight = |m: usize| match m {
            _ if m < n => weights[m],
            _ if m == n => init_weight,
            _ => unseen_weight,
        };
        let mm = moment_match(n + 2, component, weight, heaviest.1, &p.mean);
        if !mm.gaussian.is_finite() {
            return Err(ControllerError::NonFinite("MoE result"));
        }
        Ok(Some(MoeOutput { gaussian: mm.gaussian, weights, n_experts: n, init_weight, unseen_weight, converged: mm.converged }))
    }
}
