//! Rank tests: ranks with ties, Friedman's test, Wilcoxon's signed-rank test, Bonferroni.

use serde::Serialize;

use super::distributions::{chi2_sf, normal_sf};
use super::StatsError;

/// Average ranks (1-based) of `v`, ties sharing the mean of their ranks; also Σ(t³ − t) over
/// tie groups.
pub fn ranks(v: &[f64]) -> (Vec<f64>, f64) {
    let mut idx: Vec<usize> = (0..v.len()).collect();
    idx.sort_by(|&a, &b| v[a].total_cmp(&v[b]));
    let mut r = vec![0.0; v.len()];
    let mut ties = 0.0;
    let mut i = 0;
    while i < idx.len() {
        let mut j = i;
        while j + 1 < idx.len() && v[idx[j + 1]] == v[idx[i]] {
            j += 1;
        }
        let avg = 0.5 * ((i + 1) + (j + 1)) as f64;
        for &k in &idx[i..=j] {
            r[k] = avg;
        }
        let t = (j - i + 1) as f64;
        ties += t * t * t - t;
        i = j + 1;
    }
    (r, ties)
}

/// A test's statistic and p value.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct TestResult {
    /// The statistic (χ² for Friedman, T for Wilcoxon).
    pub statistic: f64,
    /// Its p value.
    pub p: f64,
}

/// Friedman's test over k related samples: `rows[s][j]`, subject s under condition j. χ² with
/// the tie correction (as scipy.stats.friedmanchisquare), k − 1 degrees of freedom.
pub fn friedman(rows: &[Vec<f64>]) -> Result<TestResult, StatsError> {
    let n = rows.len();
    let k = rows.first().map(|r| r.len()).unwrap_or(0);
    if n < 2 || k < 3 {
        return Err(StatsError::TooFew(format!("{n} subjects × {k} conditions (need ≥ 2 × 3)")));
    }
    if rows.iter().any(|r| r.len() != k || r.iter().any(|v| !v.is_finite())) {
        return Err(StatsError::Shape("every subject needs a finite value under every condition".into()));
    }
    let mut rank_sum = vec![0.0; k];
    let mut ties = 0.0;
    for r in rows {
        let (rk, t) = ranks(r);
        ties += t;
        for j in 0..k {
            rank_sum[j] += rk[j];
        }
    }
    let (nf, kf) = (n as f64, k as f64);
    let chi = 12.0 / (nf * kf * (kf + 1.0)) * rank_sum.iter().map(|r| r * r).sum::<f64>() - 3.0 * nf * (kf + 1.0);
    let c = 1.0 - ties / (nf * (kf * kf * kf - kf));
    let chi = if c > 0.0 { chi / c } else { 0.0 };
    Ok(TestResult { statistic: chi, p: chi2_sf(chi, kf - 1.0) })
}

/// Wilcoxon's signed-rank test of paired samples, two-sided, zero differences dropped (as
/// scipy.stats.wilcoxon's defaults). T = min(R⁺, R⁻). Exact null distribution when n ≤ 50 and
/// no ranks are tied; otherwise the normal approximation with the tie correction of the
/// variance and no continuity correction.
pub fn wilcoxon(x: &[f64], y: &[f64]) -> Result<TestResult, StatsError> {
    if x.len() != y.len() {
        return Err(StatsError::Shape(format!("{} vs {} paired values", x.len(), y.len())));
    }
    let d: Vec<f64> = x.iter().zip(y).map(|(a, b)| a - b).filter(|v| *v != 0.0).collect();
    let n = d.len();
    if n == 0 {
        return Err(StatsError::TooFew("every difference is zero".into()));
    }
    if d.iter().any(|v| !v.is_finite()) {
        return Err(StatsError::Shape("non-finite value".into()));
    }
    let abs: Vec<f64> = d.iter().map(|v| v.abs()).collect();
    let (r, ties) = ranks(&abs);
    let r_plus: f64 = d.iter().zip(&r).filter(|(v, _)| **v > 0.0).map(|(_, r)| r).sum();
    let total = (n * (n + 1)) as f64 / 2.0;
    let r_minus = total - r_plus;
    let t = r_plus.min(r_minus);
    let p = if n <= 50 && ties == 0.0 {
        // Number of subsets of {1..n} with each rank sum: P(R⁺ ≤ t) by counting.
        let max = n * (n + 1) / 2;
        let mut count = vec![0.0f64; max + 1];
        count[0] = 1.0;
        for k in 1..=n {
            for s in (k..=max).rev() {
                count[s] += count[s - k];
            }
        }
        let all: f64 = count.iter().sum();
        let cdf: f64 = count[..=(t.round() as usize).min(max)].iter().sum::<f64>() / all;
        (2.0 * cdf).min(1.0)
    } else {
        let nf = n as f64;
        let var = nf * (nf + 1.0) * (2.0 * nf + 1.0) / 24.0 - ties / 48.0;
        let z = (t - total / 2.0) / var.sqrt();
        (2.0 * normal_sf(z.abs())).min(1.0)
    };
    Ok(TestResult { statistic: t, p })
}

/// Bonferroni: min(1, m · p).
pub fn bonferroni(p: f64, m: usize) -> f64 {
    (p * m as f64).min(1.0)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ranks_average_ties() {
        let (r, t) = ranks(&[3.0, 1.0, 3.0, 2.0]);
        assert_eq!(r, vec![3.5, 1.0, 3.5, 2.0]);
        assert_eq!(t, 6.0);
    }
}
