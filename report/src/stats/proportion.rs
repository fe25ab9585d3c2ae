//! A proportion's interval: the Wilson score interval (Wilson 1927), which stays within [0, 1]
//! and keeps its coverage near the nominal level for small n and proportions near 0 or 1, where
//! the normal (Wald) interval collapses (Brown, Cai & DasGupta 2001).
//!
//! | quantity | formula | function |
//! |---|---|---|
//! | centre | (p̂ + z²/2n) / (1 + z²/n) | [`wilson_interval`] |
//! | half-width | z √(p̂(1 − p̂)/n + z²/4n²) / (1 + z²/n) | [`wilson_interval`] |

/// z of a two-sided 95 % interval.
pub const Z_95: f64 = 1.959_963_984_540_054;

/// The Wilson score interval of `successes` out of `n` at the normal quantile `z`; None for
/// n = 0 or more successes than trials.
pub fn wilson_interval(successes: usize, n: usize, z: f64) -> Option<(f64, f64)> {
    if n == 0 || successes > n {
        return None;
    }
    let n_f = n as f64;
    let p = successes as f64 / n_f;
    let z2 = z * z;
    let denominator = 1.0 + z2 / n_f;
    let centre = (p + z2 / (2.0 * n_f)) / denominator;
    let half = z * (p * (1.0 - p) / n_f + z2 / (4.0 * n_f * n_f)).sqrt() / denominator;
    Some(((centre - half).max(0.0), (centre + half).min(1.0)))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_wilson_bounds_are_the_roots_of_the_score_equation() {
        // Analytic cases: 0 of n has the upper bound z²/(n + z²), n of n the lower n/(n + z²).
        let z2 = Z_95 * Z_95;
        let (lo, hi) = wilson_interval(0, 5, Z_95).unwrap();
        assert!(lo == 0.0 && (hi - z2 / (5.0 + z2)).abs() < 1e-12, "{hi}");
        let (lo, hi) = wilson_interval(45, 45, Z_95).unwrap();
        assert!(hi == 1.0 && (lo - 45.0 / (45.0 + z2)).abs() < 1e-12, "{lo}");
        // In general both bounds p solve (p̂ − p)² = z² p (1 − p) / n, the score test's boundary
        // (a check independent of the closed form's algebra), and enclose p̂.
        for (k, n) in [(3usize, 5usize), (40, 45), (1, 2), (17, 100), (99, 100)] {
            let (lo, hi) = wilson_interval(k, n, Z_95).unwrap();
            let p_hat = k as f64 / n as f64;
            for p in [lo, hi] {
                let residual = (p_hat - p).powi(2) - z2 * p * (1.0 - p) / n as f64;
                assert!(residual.abs() < 1e-12, "{k}/{n}: bound {p} leaves {residual}");
            }
            assert!(lo < p_hat && p_hat < hi, "{k}/{n}: [{lo}, {hi}]");
        }
        assert_eq!(wilson_interval(1, 0, Z_95), None);
        assert_eq!(wilson_interval(6, 5, Z_95), None);
    }
}
