//! Variable stiffness from the precision of a fixture (paper Section IV-D and VI-A(a)):
//!
//! K_VS,ij = K_ij · min(max(η (P_ij − κ), 0), 1),  P = Σ_VS⁻¹                 (11)
//!
//! and zero stiffness along the insertion axis: K_VS,3j = 0 ∀j.
//!
//! [`StiffnessRule::Constant`] replaces (11) by K_VS = K (the same zero row): the ablation that
//! isolates what the uncertainty-dependent stiffness buys (experiments' `constant-stiffness`).
//!
//! [`StiffnessRule::Coupled`] replaces (11) by the follow-up's coupled, geometry-aware stiffness
//! (arXiv 2506.10239, (17)–(24); [`crate::framework::coupled_stiffness`]) with the same
//! numbers: k_nom = K's diagonal, and the ramp of (11) applied to the split precision's
//! eigenvalues instead of its entries (λ⁻ = κ, λ⁺ = κ + 1/η). The precision is first expressed
//! in full-angle rotation coordinates, P_full = S P S with S = diag(1, 1, 1, ½, ½, ½), because K
//! acts on the logarithm with its rotation doubled (fixture.rs) and the coupling terms must be
//! in the coordinates K acts on; the rotational thresholds are divided by 4 to match, so they
//! mean in half-angle units what κ and η mean in (11). The insertion axis gets a zero row and a
//! zero **column** (the follow-up's VII-B 1: no force along it and no coupling into it).

use nalgebra::Matrix6;

use crate::error::ControllerError;
use crate::manifold::Cov6;

/// Parameters of (11).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StiffnessParams {
    /// K: the full stiffness the fixture reaches at high precision. Rows/columns: x, y, z
    /// (N/m, world) and rotation (N·m/rad, full angle). The paper does not give K. Default
    /// diag(1500, 1500, 1500, 20, 20, 20): stiff enough to hold the plug within 0.1 mm against
    /// the ~0.1 N of an operator's tremor, and stable on the remote LWR at 1 ms (the effective
    /// mass at the tool is several kg, so K·dt²/m ≪ 0.2).
    pub k_full: Matrix6<f64>,
    /// κ of (11): precisions below it give no stiffness. Paper: 3e3.
    pub kappa: f64,
    /// η of (11): the ramp; full stiffness at P ≥ κ + 1/η. Paper: 1e-6.
    pub eta: f64,
    /// Row set to zero (VI-A(a)): 2 = the z axis, the insertion direction. None keeps all rows.
    pub zero_row: Option<usize>,
    /// (11), or a constant K whatever the precision (the ablation).
    pub rule: StiffnessRule,
}

/// How K_VS follows the precision.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum StiffnessRule {
    /// K_VS,ij = K_ij · min(max(η (P_ij − κ), 0), 1): the paper's (11).
    #[default]
    Precision,
    /// K_VS = K: no dependence on the uncertainty.
    Constant,
    /// The follow-up's coupled stiffness (17)–(24) with (11)'s numbers (see the module's note).
    Coupled,
}

impl Default for StiffnessParams {
    fn default() -> Self {
        StiffnessParams {
            k_full: Matrix6::from_diagonal(&nalgebra::Vector6::new(1500.0, 1500.0, 1500.0, 20.0, 20.0, 20.0)),
            kappa: 3e3,
            eta: 1e-6,
            zero_row: Some(2),
            rule: StiffnessRule::Precision,
        }
    }
}

/// The elementwise ramp of (11): min(max(η (P − κ), 0), 1).
pub fn stiffness_scale(precision: f64, kappa: f64, eta: f64) -> f64 {
    (eta * (precision - kappa)).clamp(0.0, 1.0)
}

/// K_VS from a covariance: P = (Σ + εI)⁻¹ (ε: `ControllerParams::covariance_epsilon`, default
/// [`crate::poe::POE_EPSILON`]) so a singular Σ gives full stiffness in its certain directions
/// rather than a failure; then (11) and the zero row.
pub fn variable_stiffness(cov: &Cov6, params: &StiffnessParams, epsilon: f64) -> Result<Matrix6<f64>, ControllerError> {
    let precision = crate::poe::regularized_precision(cov, epsilon).ok_or(ControllerError::NotPositiveDefinite("stiffness covariance"))?;
    Ok(stiffness_from_precision(&precision, params))
}

/// (11) from a precision matrix P directly.
pub fn stiffness_from_precision(precision: &Cov6, params: &StiffnessParams) -> Matrix6<f64> {
    let mut k = Matrix6::zeros();
    match params.rule {
        StiffnessRule::Precision => {
            for i in 0..6 {
                for j in 0..6 {
                    if params.k_full[(i, j)] != 0.0 {
                        k[(i, j)] = params.k_full[(i, j)] * stiffness_scale(precision[(i, j)], params.kappa, params.eta);
                    }
                }
            }
        }
        StiffnessRule::Constant => k = params.k_full,
        StiffnessRule::Coupled => k = coupled_from_precision(precision, params),
    }
    if let Some(r) = params.zero_row {
        if r < 6 {
            for j in 0..6 {
                k[(r, j)] = 0.0;
                if params.rule == StiffnessRule::Coupled {
                    k[(j, r)] = 0.0;
                }
            }
        }
    }
    k
}

/// S = diag(1, 1, 1, ½, ½, ½): half-angle tangent coordinates from full-angle ones.
const HALF_ANGLE: [f64; 6] = [1.0, 1.0, 1.0, 0.5, 0.5, 0.5];

/// The coupled parameters that carry (11)'s numbers (the module's note).
pub fn coupled_params(params: &StiffnessParams) -> crate::framework::CoupledStiffnessParams {
    let high = if params.eta > 0.0 { params.kappa + 1.0 / params.eta } else { f64::INFINITY };
    let k = &params.k_full;
    crate::framework::CoupledStiffnessParams {
        nominal: crate::framework::NominalStiffness {
            translational_n_per_m: nalgebra::Vector3::new(k[(0, 0)], k[(1, 1)], k[(2, 2)]),
            rotational_n_m_per_rad: (k[(3, 3)] + k[(4, 4)] + k[(5, 5)]) / 3.0,
        },
        lambda_trans: (params.kappa, high),
        lambda_rot: (params.kappa / 4.0, high / 4.0),
        translational_nominal: crate::framework::TranslationalNominal::RotatedAndLimited,
    }
}

/// [`StiffnessRule::Coupled`]'s K from a (half-angle) precision; a precision whose
/// translational block is not positive definite (no regularised inverse gives one) gives no
/// stiffness.
fn coupled_from_precision(precision: &Cov6, params: &StiffnessParams) -> Matrix6<f64> {
    let full = Matrix6::from_fn(|i, j| HALF_ANGLE[i] * precision[(i, j)] * HALF_ANGLE[j]);
    crate::framework::coupled_stiffness(&full, &coupled_params(params)).map(|c| c.stiffness).unwrap_or_else(|_| Matrix6::zeros())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn constant_stiffness_does_not_change_with_the_covariance_and_eleven_does() {
        let precise = Cov6::from_diagonal_element(1e-8);
        let vague = Cov6::from_diagonal_element(1e-2);
        let paper = StiffnessParams::default();
        let constant = StiffnessParams { rule: StiffnessRule::Constant, ..paper };
        let k = |cov: &Cov6, p: &StiffnessParams| variable_stiffness(cov, p, 1e-12).expect("positive definite");
        assert_eq!(k(&precise, &constant), k(&vague, &constant));
        // … equal to K with the insertion row zeroed …
        let mut expected = paper.k_full;
        expected.row_mut(2).fill(0.0);
        assert_eq!(k(&vague, &constant), expected);
        // … while (11) gives full stiffness at high precision and none at low.
        assert_eq!(k(&precise, &paper), expected);
        assert_eq!(k(&vague, &paper), Matrix6::zeros());
    }
}
