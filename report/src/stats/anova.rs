//! Two-way repeated-measures ANOVA with the Greenhouse–Geisser correction and partial η².

use serde::Serialize;

use super::distributions::f_sf;
use super::StatsError;

/// One effect of the repeated-measures ANOVA.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct AnovaRow {
    /// The effect (Fixture, Run, Fixture × Run).
    pub source: String,
    /// Its sum of squares.
    pub ss: f64,
    /// Its error term's sum of squares.
    pub ss_error: f64,
    /// Numerator degrees of freedom.
    pub df1: f64,
    /// Denominator degrees of freedom.
    pub df2: f64,
    /// F.
    pub f: f64,
    /// p without correction.
    pub p_unc: f64,
    /// Greenhouse–Geisser ε (1 for an effect with one degree of freedom).
    pub epsilon_gg: f64,
    /// p with both degrees of freedom multiplied by ε.
    pub p_gg: f64,
    /// Partial η² = SS / (SS + SS_error).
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
