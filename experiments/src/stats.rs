//! The statistics of Table II, written out: a two-way repeated-measures ANOVA with the
//! Greenhouse–Geisser correction and partial η², the Friedman test, and Wilcoxon signed-rank
//! tests with a Bonferroni adjustment. Checked against pingouin and scipy on committed reference
//! values (`results/reference/`, `tests/stats_reference.rs`).
//!
//! | quantity | formula | function |
//! |---|---|---|
//! | SS of a within effect E with error E×S | sums of squared cell-mean deviations | [`rm_anova_two_way`] |
//! | F | (SS_E / df_E) / (SS_E×S / df_E×S) | [`AnovaRow::f`] |
//! | partial η² | SS_E / (SS_E + SS_E×S) | [`AnovaRow::partial_eta_sq`] |
//! | ε (Greenhouse–Geisser) | tr(S̃)² / ((k−1) tr(S̃²)), S̃ the double-centred covariance | [`gg_epsilon`] |
//! | Friedman χ² | 12/(n k (k+1)) Σ R_j² − 3 n (k+1), over 1 − Σ(t³−t)/(n(k³−k)) | [`friedman`] |
//! | Wilcoxon T | min(R⁺, R⁻), exact null distribution for n ≤ 50 without ties | [`wilcoxon`] |
//! | Bonferroni | min(1, m p) | [`bonferroni`] |

use serde::Serialize;

/// ln Γ(x) for x > 0 (Lanczos, g = 7, nine coefficients; relative error ≈ 1e-15).
pub fn ln_gamma(x: f64) -> f64 {
    const G: f64 = 7.0;
    const C: [f64; 9] = [
        0.999_999_999_999_809_9,
        676.520_368_121_885_1,
        -1_259.139_216_722_402_8,
        771.323_428_777_653_1,
        -176.615_029_162_140_6,
        12.507_343_278_686_905,
        -0.138_571_095_265_720_12,
        9.984_369_578_019_572e-6,
        1.505_632_735_149_311_6e-7,
    ];
    if x < 0.5 {
        // Reflection: Γ(x) Γ(1 − x) = π / sin(πx).
        return (std::f64::consts::PI / (std::f64::consts::PI * x).sin()).abs().ln() - ln_gamma(1.0 - x);
    }
    let x = x - 1.0;
    let mut a = C[0];
    let t = x + G + 0.5;
    for (i, c) in C.iter().enumerate().skip(1) {
        a += c / (x + i as f64);
    }
    0.5 * (2.0 * std::f64::consts::PI).ln() + (x + 0.5) * t.ln() - t + a.ln()
}

/// Continued fraction of the incomplete beta function (modified Lentz).
fn beta_cf(a: f64, b: f64, x: f64) -> f64 {
    const TINY: f64 = 1e-300;
    let (qab, qap, qam) = (a + b, a + 1.0, a - 1.0);
    let mut c = 1.0;
    let mut d = 1.0 - qab * x / qap;
    if d.abs() < TINY {
        d = TINY;
    }
    d = 1.0 / d;
    let mut h = d;
    for m in 1..=500 {
        let m = m as f64;
        let m2 = 2.0 * m;
        let aa = m * (b - m) * x / ((qam + m2) * (a + m2));
        d = 1.0 + aa * d;
        d = if d.abs() < TINY { TINY } else { d };
        c = 1.0 + aa / c;
        c = if c.abs() < TINY { TINY } else { c };
        d = 1.0 / d;
        h *= d * c;
        let aa = -(a + m) * (qab + m) * x / ((a + m2) * (qap + m2));
        d = 1.0 + aa * d;
        d = if d.abs() < TINY { TINY } else { d };
        c = 1.0 + aa / c;
        c = if c.abs() < TINY { TINY } else { c };
        d = 1.0 / d;
        let del = d * c;
        h *= del;
        if (del - 1.0).abs() < 1e-15 {
            break;
        }
    }
    h
}

/// The regularised incomplete beta function I_x(a, b).
pub fn reg_inc_beta(a: f64, b: f64, x: f64) -> f64 {
    if x <= 0.0 {
        return 0.0;
    }
    if x >= 1.0 {
        return 1.0;
    }
    let ln_front = ln_gamma(a + b) - ln_gamma(a) - ln_gamma(b) + a * x.ln() + b * (1.0 - x).ln();
    if x < (a + 1.0) / (a + b + 2.0) {
        ln_front.exp() * beta_cf(a, b, x) / a
    } else {
        1.0 - ln_front.exp() * beta_cf(b, a, 1.0 - x) / b
    }
}

/// The regularised upper incomplete gamma function Q(a, x) = Γ(a, x) / Γ(a).
pub fn reg_gamma_q(a: f64, x: f64) -> f64 {
    if x <= 0.0 {
        return 1.0;
    }
    let ln_front = -x + a * x.ln() - ln_gamma(a);
    if x < a + 1.0 {
        // Series for P(a, x).
        let (mut sum, mut term, mut ap) = (1.0 / a, 1.0 / a, a);
        for _ in 0..1000 {
            ap += 1.0;
            term *= x / ap;
            sum += term;
            if term.abs() < sum.abs() * 1e-16 {
                break;
            }
        }
        1.0 - sum * ln_front.exp()
    } else {
        // Continued fraction for Q(a, x) (modified Lentz).
        const TINY: f64 = 1e-300;
        let mut b = x + 1.0 - a;
        let mut c = 1.0 / TINY;
        let mut d = 1.0 / b;
        let mut h = d;
        for i in 1..1000 {
            let an = -(i as f64) * (i as f64 - a);
            b += 2.0;
            d = an * d + b;
            d = if d.abs() < TINY { TINY } else { d };
            c = b + an / c;
            c = if c.abs() < TINY { TINY } else { c };
            d = 1.0 / d;
            let del = d * c;
            h *= del;
            if (del - 1.0).abs() < 1e-16 {
                break;
            }
        }
        ln_front.exp() * h
    }
}

/// P(F > f) for F(d1, d2).
pub fn f_sf(f: f64, d1: f64, d2: f64) -> f64 {
    if !(f > 0.0) {
        return 1.0;
    }
    reg_inc_beta(0.5 * d2, 0.5 * d1, d2 / (d2 + d1 * f))
}

/// P(χ² > x) with k degrees of freedom.
pub fn chi2_sf(x: f64, k: f64) -> f64 {
    reg_gamma_q(0.5 * k, 0.5 * x)
}

/// P(Z > z) for the standard normal: ½ erfc(z/√2), erfc(u) = Q(½, u²) for u ≥ 0.
pub fn normal_sf(z: f64) -> f64 {
    let u = z / std::f64::consts::SQRT_2;
    if u >= 0.0 {
        0.5 * reg_gamma_q(0.5, u * u)
    } else {
        1.0 - 0.5 * reg_gamma_q(0.5, u * u)
    }
}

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

#[derive(Debug, thiserror::Error, PartialEq)]
pub enum StatsError {
    #[error("{0}")]
    Shape(String),
    #[error("not enough data: {0}")]
    TooFew(String),
}

/// One effect of the repeated-measures ANOVA.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct AnovaRow {
    pub source: String,
    pub ss: f64,
    pub ss_error: f64,
    pub df1: f64,
    pub df2: f64,
    pub f: f64,
    pub p_unc: f64,
    /// Greenhouse–Geisser ε (1 for an effect with one degree of freedom).
    pub epsilon_gg: f64,
    /// p with both degrees of freedom multiplied by ε.
    pub p_gg: f64,
    pub partial_eta_sq: f64,
}

/// The sample covariance (n − 1 in the denominator) of the rows' vectors.
fn sample_covariance(rows: &[Vec<f64>]) -> Vec<Vec<f64>> {
    let n = rows.len();
    let k = rows.first().map(|r| r.len()).unwrap_or(0);
    let mean: Vec<f64> = (0..k).map(|j| rows.iter().map(|r| r[j]).sum::<f64>() / n as f64).collect();
    let mut s = vec![vec![0.0; k]; k];
    for r in rows {
        for a in 0..k {
            for b in 0..k {
                s[a][b] += (r[a] - mean[a]) * (r[b] - mean[b]) / (n as f64 - 1.0);
            }
        }
    }
    s
}

/// Greenhouse–Geisser ε of k repeated levels: rows are subjects, columns levels.
/// ε = tr(S̃)² / ((k − 1) tr(S̃ S̃)), S̃ = H S H the double-centred sample covariance
/// (H = I − 11ᵀ/k), which equals the covariance of any orthonormal set of k − 1 contrasts. H S H
/// is the covariance of the rows centred on their own means, H y.
pub fn gg_epsilon(rows: &[Vec<f64>]) -> f64 {
    let k = rows.first().map(|r| r.len()).unwrap_or(0);
    let centred: Vec<Vec<f64>> = rows
        .iter()
        .map(|r| {
            let m = r.iter().sum::<f64>() / k as f64;
            r.iter().map(|v| v - m).collect()
        })
        .collect();
    gg_epsilon_contrasts(&centred, k.saturating_sub(1))
}

fn row(source: &str, ss: f64, ss_err: f64, df1: f64, df2: f64, eps: f64) -> AnovaRow {
    let f = if ss_err > 0.0 { (ss / df1) / (ss_err / df2) } else { f64::INFINITY };
    AnovaRow {
        source: source.into(),
        ss,
        ss_error: ss_err,
        df1,
        df2,
        f,
        p_unc: f_sf(f, df1, df2),
        epsilon_gg: eps,
        p_gg: f_sf(f, (df1 * eps).max(1.0), (df2 * eps).max(1.0)),
        partial_eta_sq: if ss + ss_err > 0.0 { ss / (ss + ss_err) } else { 0.0 },
    }
}

/// Two-way repeated-measures ANOVA: `y[s][i][j]` is subject s at level i of factor A and level
/// j of factor B (every cell present). Returns rows A, B, A × B.
///
/// ε for A uses the subjects' means over B (n × a), for B the means over A, for A × B the
/// (a−1)(b−1) interaction contrasts (Kronecker products of centred contrasts): the definitions
/// pingouin's `rm_anova` uses (checked in tests/stats_reference.rs).
pub fn rm_anova_two_way(y: &[Vec<Vec<f64>>], names: [&str; 2]) -> Result<Vec<AnovaRow>, StatsError> {
    let n = y.len();
    let a = y.first().map(|s| s.len()).unwrap_or(0);
    let b = y.first().and_then(|s| s.first()).map(|c| c.len()).unwrap_or(0);
    if n < 2 || a < 2 || b < 2 {
        return Err(StatsError::TooFew(format!("{n} subjects × {a} × {b} levels (need ≥ 2 each)")));
    }
    if y.iter().any(|s| s.len() != a || s.iter().any(|c| c.len() != b || c.iter().any(|v| !v.is_finite()))) {
        return Err(StatsError::Shape("every subject needs a finite value in every cell".into()));
    }
    let (nf, af, bf) = (n as f64, a as f64, b as f64);
    let m = y.iter().flatten().flatten().sum::<f64>() / (nf * af * bf);
    let ma: Vec<f64> = (0..a).map(|i| y.iter().map(|s| s[i].iter().sum::<f64>()).sum::<f64>() / (nf * bf)).collect();
    let mb: Vec<f64> = (0..b).map(|j| y.iter().map(|s| (0..a).map(|i| s[i][j]).sum::<f64>()).sum::<f64>() / (nf * af)).collect();
    let ms: Vec<f64> = y.iter().map(|s| s.iter().flatten().sum::<f64>() / (af * bf)).collect();
    let mab: Vec<Vec<f64>> = (0..a).map(|i| (0..b).map(|j| y.iter().map(|s| s[i][j]).sum::<f64>() / nf).collect()).collect();
    let mas: Vec<Vec<f64>> = y.iter().map(|s| (0..a).map(|i| s[i].iter().sum::<f64>() / bf).collect()).collect();
    let mbs: Vec<Vec<f64>> = y.iter().map(|s| (0..b).map(|j| (0..a).map(|i| s[i][j]).sum::<f64>() / af).collect()).collect();
    let sq = |v: f64| v * v;
    let ss_a = nf * bf * ma.iter().map(|v| sq(v - m)).sum::<f64>();
    let ss_b = nf * af * mb.iter().map(|v| sq(v - m)).sum::<f64>();
    let mut ss_ab = 0.0;
    for i in 0..a {
        for j in 0..b {
            ss_ab += nf * sq(mab[i][j] - ma[i] - mb[j] + m);
        }
    }
    let (mut ss_as, mut ss_bs, mut ss_abs) = (0.0, 0.0, 0.0);
    for s in 0..n {
        for i in 0..a {
            ss_as += bf * sq(mas[s][i] - ma[i] - ms[s] + m);
        }
        for j in 0..b {
            ss_bs += af * sq(mbs[s][j] - mb[j] - ms[s] + m);
        }
        for i in 0..a {
            for j in 0..b {
                ss_abs += sq(y[s][i][j] - mab[i][j] - mas[s][i] - mbs[s][j] + ma[i] + mb[j] + ms[s] - m);
            }
        }
    }
    // Interaction contrasts per subject: the doubly centred cell values (Kronecker product of
    // the centring of A and B), as (a·b)-vectors; their ε is that of the (a−1)(b−1) contrasts.
    let inter: Vec<Vec<f64>> = (0..n)
        .map(|s| (0..a).flat_map(|i| (0..b).map(move |j| (i, j))).map(|(i, j)| y[s][i][j] - mas[s][i] - mbs[s][j] + ms[s]).collect())
        .collect();
    let eps_ab = gg_epsilon_contrasts(&inter, (a - 1) * (b - 1));
    Ok(vec![
        row(names[0], ss_a, ss_as, af - 1.0, (af - 1.0) * (nf - 1.0), gg_epsilon(&mas)),
        row(names[1], ss_b, ss_bs, bf - 1.0, (bf - 1.0) * (nf - 1.0), gg_epsilon(&mbs)),
        row(&format!("{} * {}", names[0], names[1]), ss_ab, ss_abs, (af - 1.0) * (bf - 1.0), (af - 1.0) * (bf - 1.0) * (nf - 1.0), eps_ab),
    ])
}

/// ε of vectors that already live in a subspace of dimension `dim` (their covariance has rank ≤
/// dim): tr(S)² / (dim · tr(S²)), S the sample covariance, within [1/dim, 1].
fn gg_epsilon_contrasts(rows: &[Vec<f64>], dim: usize) -> f64 {
    if dim < 2 || rows.len() < 2 {
        return 1.0;
    }
    let s = sample_covariance(rows);
    let k = s.len();
    let tr: f64 = (0..k).map(|a| s[a][a]).sum();
    let tr2: f64 = (0..k).flat_map(|a| (0..k).map(move |b| (a, b))).map(|(a, b)| s[a][b] * s[b][a]).sum();
    if tr2 <= 0.0 {
        return 1.0;
    }
    (tr * tr / (dim as f64 * tr2)).clamp(1.0 / dim as f64, 1.0)
}

/// The mean; NaN for no values.
pub fn mean(v: &[f64]) -> f64 {
    if v.is_empty() {
        f64::NAN
    } else {
        v.iter().sum::<f64>() / v.len() as f64
    }
}

/// The sample variance (n − 1); NaN for fewer than two values.
pub fn sample_variance(v: &[f64]) -> f64 {
    if v.len() < 2 {
        return f64::NAN;
    }
    let m = mean(v);
    v.iter().map(|x| (x - m) * (x - m)).sum::<f64>() / (v.len() - 1) as f64
}

/// The median of the finite values (the mean of the middle two for an even count); NaN for none.
pub fn median(v: &[f64]) -> f64 {
    let mut s: Vec<f64> = v.iter().copied().filter(|x| x.is_finite()).collect();
    if s.is_empty() {
        return f64::NAN;
    }
    s.sort_by(f64::total_cmp);
    let n = s.len();
    if n % 2 == 1 {
        s[n / 2]
    } else {
        0.5 * (s[n / 2 - 1] + s[n / 2])
    }
}

#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct TestResult {
    pub statistic: f64,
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

    /// Values from standard tables (also scipy.special / scipy.stats).
    #[test]
    fn special_functions_match_tables() {
        assert!((ln_gamma(5.0) - 24f64.ln()).abs() < 1e-13);
        assert!((ln_gamma(0.5) - std::f64::consts::PI.sqrt().ln()).abs() < 1e-13);
        // F(2, 28) upper 5% point is 3.340385558.
        assert!((f_sf(3.340385558, 2.0, 28.0) - 0.05).abs() < 1e-8);
        // χ²(2) upper 5% point 5.991464547.
        assert!((chi2_sf(5.991464547, 2.0) - 0.05).abs() < 1e-9);
        assert!((normal_sf(1.959963985) - 0.025).abs() < 1e-9);
        assert!((normal_sf(-1.0) - 0.841344746).abs() < 1e-9);
    }

    #[test]
    fn ranks_average_ties() {
        let (r, t) = ranks(&[3.0, 1.0, 3.0, 2.0]);
        assert_eq!(r, vec![3.5, 1.0, 3.5, 2.0]);
        assert_eq!(t, 6.0);
    }
}
