//! The controller's input checks: a covariance it may use and a rotation it may use, for the
//! tick ([`crate::fixture`]) and the fixtures' constructors ([`crate::gmm`], [`crate::trajectory`]).

use crate::error::ControllerError;
use crate::manifold::{Cov6, Quat};
use crate::tolerance::{SYMMETRY_TOLERANCE, UNIT_QUATERNION_TOLERANCE};

/// A covariance the tick may use: finite, symmetric within [`SYMMETRY_TOLERANCE`] and
/// positive definite (its Cholesky factor exists). The same rule for every covariance.
pub fn check_covariance(cov: &Cov6, what: &'static str) -> Result<(), ControllerError> {
    if !cov.iter().all(|v| v.is_finite()) {
        return Err(ControllerError::NonFinite(what));
    }
    let (mut scale, mut asymmetry) = (0.0f64, 0.0f64);
    for i in 0..6 {
        for j in 0..6 {
            scale = scale.max(cov[(i, j)].abs());
            if j > i {
                asymmetry = asymmetry.max((cov[(i, j)] - cov[(j, i)]).abs());
            }
        }
    }
    if asymmetry > SYMMETRY_TOLERANCE * scale {
        return Err(ControllerError::NotSymmetric { what, asymmetry });
    }
    if !is_positive_definite(cov) {
        return Err(ControllerError::NotPositiveDefinite(what));
    }
    Ok(())
}

/// Whether the symmetric matrix given by the lower triangle of `m` is positive definite: the
/// Cholesky factorisation L Lᵀ = M exists with a positive diagonal. Written out for 6×6 on the
/// stack (the 1 kHz tick checks every expert's covariance; nalgebra's generic factorisation costs
/// several times more); tests/fusion_accuracy.rs compares it with nalgebra's on random matrices.
pub fn is_positive_definite(m: &Cov6) -> bool {
    let mut l = [[0.0f64; 6]; 6];
    for j in 0..6 {
        let d = m[(j, j)] - l[j][..j].iter().map(|v| v * v).sum::<f64>();
        if !(d > 0.0 && d.is_finite()) {
            return false;
        }
        let ljj = d.sqrt();
        l[j][j] = ljj;
        for i in j + 1..6 {
            let v = m[(i, j)] - l[i][..j].iter().zip(&l[j][..j]).map(|(a, b)| a * b).sum::<f64>();
            l[i][j] = v / ljj;
        }
    }
    true
}

/// A rotation the tick may use: ‖q‖ within [`UNIT_QUATERNION_TOLERANCE`] of 1.
pub fn check_unit(q: &Quat, what: &'static str) -> Result<(), ControllerError> {
    let norm = q.norm();
    if (norm - 1.0).abs() <= UNIT_QUATERNION_TOLERANCE {
        Ok(())
    } else {
        Err(ControllerError::NotUnitQuaternion { what, norm })
    }
}
