//! Distance-based covariance adaptation of a trajectory fixture (the follow-up's Section VI-C,
//! (34)): the precision is scaled down linearly with the Mahalanobis distance between the end
//! effector and the attractor, so a fixture far from the hand stops pulling.
//!
//! | equation | item |
//! |---|---|
//! | P̂ = s P, s = 1 below d_min, 1 − (d − d_min)/(d_max − d_min) between, 0 above (34) | [`adapted_precision_scale`] |
//! | d = √((x_ee − x_PB)ᵀ P (x_ee − x_PB)), on the tangent at the attractor | [`mahalanobis_distance`] |

use nalgebra::{Matrix6, Vector6};

/// The Mahalanobis distance √(uᵀ P u) of a tangent vector u under a precision P (0 for a
/// non-finite or negative quadratic form, which only a non-precision gives).
pub fn mahalanobis_distance(u: &Vector6<f64>, precision: &Matrix6<f64>) -> f64 {
    let q = (u.transpose() * precision * u)[(0, 0)];
    if q.is_finite() && q > 0.0 {
        q.sqrt()
    } else {
        0.0
    }
}

/// s of (34) at distance d (d_max ≤ d_min: a step at d_min).
pub fn adapted_precision_scale(distance: f64, d_min: f64, d_max: f64) -> f64 {
    if distance < d_min {
        1.0
    } else if distance > d_max || d_max <= d_min {
        0.0
    } else {
        1.0 - (distance - d_min) / (d_max - d_min)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_scale_is_one_then_linear_then_zero() {
        assert_eq!(adapted_precision_scale(1.0, 2.0, 6.0), 1.0);
        assert_eq!(adapted_precision_scale(3.0, 2.0, 6.0), 0.75);
        assert_eq!(adapted_precision_scale(6.5, 2.0, 6.0), 0.0);
        // u = (0.02, 0, …) m under σ = 1 cm on x: two standard deviations.
        let p = Matrix6::from_diagonal(&Vector6::new(1e4, 1e4, 1e4, 1.0, 1.0, 1.0));
        assert!((mahalanobis_distance(&Vector6::new(0.02, 0.0, 0.0, 0.0, 0.0, 0.0), &p) - 2.0).abs() < 1e-12);
    }
}
