//! Variable stiffness from the precision of a fixture (paper Section IV-D and VI-A(a)):
//!
//! K_VS,ij = K_ij · min(max(η (P_ij − κ), 0), 1),  P = Σ_VS⁻¹                 (11)
//!
//! and zero stiffness along the insertion axis: K_VS,3j = 0 ∀j.
//!
//! [`StiffnessRule::Constant`] replaces (11) by K_VS = K (the same zero row): the ablation that
//! isolates what the uncertainty-dependent stiffness buys (experiments' `constant-stiffness`).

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
    }
    if let Some(r) = params.zero_row {
        if r < 6 {
            for j in 0..6 {
                k[(r, j)] = 0.0;
            }
        }
    }
    k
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
