//! Upper tail probabilities of the F, χ² and standard normal distributions, from statrs (its
//! regularised incomplete beta and gamma functions). Degenerate arguments give the limits:
//! P = 1 at or below the support's start, 0 at infinity.

use statrs::distribution::{ChiSquared, ContinuousCDF, FisherSnedecor, Normal};

/// P(F > f) for F(d1, d2); fractional degrees of freedom allowed (Greenhouse–Geisser). NaN for
/// degrees of freedom that are not positive.
pub fn f_sf(f: f64, d1: f64, d2: f64) -> f64 {
    if f.is_nan() || f <= 0.0 {
        return 1.0;
    }
    if f == f64::INFINITY {
        return 0.0;
    }
    FisherSnedecor::new(d1, d2).map(|d| d.sf(f)).unwrap_or(f64::NAN)
}

/// P(χ² > x) with k degrees of freedom.
pub fn chi2_sf(x: f64, k: f64) -> f64 {
    if x.is_nan() || x <= 0.0 {
        return 1.0;
    }
    if x == f64::INFINITY {
        return 0.0;
    }
    ChiSquared::new(k).map(|d| d.sf(x)).unwrap_or(f64::NAN)
}

/// P(Z > z) for the standard normal.
pub fn normal_sf(z: f64) -> f64 {
    Normal::standard().sf(z)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Values from standard tables (also scipy.stats).
    #[test]
    fn tail_probabilities_match_tables() {
        // F(2, 28) upper 5% point is 3.340385558.
        assert!((f_sf(3.340385558, 2.0, 28.0) - 0.05).abs() < 1e-8);
        // χ²(2) upper 5% point 5.991464547.
        assert!((chi2_sf(5.991464547, 2.0) - 0.05).abs() < 1e-9);
        assert!((normal_sf(1.959963985) - 0.025).abs() < 1e-9);
        assert!((normal_sf(-1.0) - 0.841344746).abs() < 1e-9);
        assert_eq!(f_sf(0.0, 2.0, 28.0), 1.0);
        assert_eq!(f_sf(f64::INFINITY, 2.0, 28.0), 0.0);
        assert!(f_sf(1.0, 0.0, 28.0).is_nan());
    }
}
