//! The percentile bootstrap over clusters (Efron & Tibshirani 1993, ch. 13): the participants of
//! a study are drawn with replacement, n of n, each drawn participant bringing all their trials,
//! and a statistic of the pooled trials is recomputed per resample. Resampling participants
//! rather than trials keeps a person's trials together, as the study's design does.
//!
//! | quantity | formula | function |
//! |---|---|---|
//! | resample b | the trials of participants i₁ … i_n, i_k ~ U{1 … n} | [`cluster_draws`] |
//! | 95 % interval | the 2.5 % and 97.5 % quantiles of θ*₁ … θ*_B | [`percentile_interval`] |
//! | Monte-Carlo error of the bounds | max over the two bounds of their SD over R other seeds | [`interval_mc_error`] |
//! | both at once | the interval and that error | [`cluster_interval_with_mc_error`] |
//! | two independent groups: θ(a*) − θ(b*), each group's clusters drawn on their own | the 95 % interval and its error | [`difference_interval_with_mc_error`] |

use rand::{Rng, SeedableRng};

/// The statistic over `resamples` cluster resamples (seeded: the same seed gives the same
/// draws). Non-finite values (a statistic undefined on a resample, e.g. a mean time without
/// an insertion) are dropped. No clusters: no draws.
pub fn cluster_draws<T>(clusters: &[Vec<T>], statistic: impl Fn(&[&T]) -> f64, resamples: usize, seed: u64) -> Vec<f64> {
    if clusters.is_empty() {
        return Vec::new();
    }
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    let mut pick: Vec<&T> = Vec::new();
    let mut draws = Vec::with_capacity(resamples);
    for _ in 0..resamples {
        pick.clear();
        for _ in 0..clusters.len() {
            pick.extend(clusters[rng.random_range(0..clusters.len())].iter());
        }
        let v = statistic(&pick);
        if v.is_finite() {
            draws.push(v);
        }
    }
    draws
}

/// The (q, 1 − q) quantiles of the draws (nearest rank); (NaN, NaN) without draws.
pub fn percentile_interval(draws: &[f64], q: f64) -> (f64, f64) {
    let mut v: Vec<f64> = draws.iter().copied().filter(|x| x.is_finite()).collect();
    if v.is_empty() {
        return (f64::NAN, f64::NAN);
    }
    v.sort_by(f64::total_cmp);
    let at = |q: f64| v[((q * (v.len() - 1) as f64).round() as usize).min(v.len() - 1)];
    (at(q), at(1.0 - q))
}

/// The 95 % percentile interval of a statistic over cluster resamples.
pub fn cluster_interval<T>(clusters: &[Vec<T>], statistic: impl Fn(&[&T]) -> f64, resamples: usize, seed: u64) -> (f64, f64) {
    percentile_interval(&cluster_draws(clusters, statistic, resamples, seed), 0.025)
}

/// The Monte-Carlo error of [`cluster_interval`]'s bounds at `resamples`: the interval is
/// recomputed under `repeats` other resampling seeds (`seed + 1` …) and the larger of the two
/// bounds' sample SDs is returned. A bound lies within a few of these of where infinitely many
/// resamples would put it; a conclusion that rests on the side of 0 a bound falls needs the bound
/// farther from 0 than that. NaN with fewer than 2 repeats or without draws.
pub fn interval_mc_error<T>(clusters: &[Vec<T>], statistic: impl Fn(&[&T]) -> f64, resamples: usize, seed: u64, repeats: usize) -> f64 {
    let bounds: Vec<(f64, f64)> =
        (1..=repeats as u64).map(|k| cluster_interval(clusters, &statistic, resamples, seed.wrapping_add(k))).collect();
    let sd =
        |v: Vec<f64>| if v.len() < 2 || v.iter().any(|x| !x.is_finite()) { f64::NAN } else { crate::stats::sample_variance(&v).sqrt() };
    let (low, high): (Vec<f64>, Vec<f64>) = bounds.into_iter().unzip();
    sd(low).max(sd(high))
}

/// [`cluster_interval`] and its [`interval_mc_error`] over `repeats` other seeds:
/// (low, high, Monte-Carlo error of the bounds).
pub fn cluster_interval_with_mc_error<T>(
    clusters: &[Vec<T>],
    statistic: impl Fn(&[&T]) -> f64,
    resamples: usize,
    seed: u64,
    repeats: usize,
) -> (f64, f64, f64) {
    let (low, high) = cluster_interval(clusters, &statistic, resamples, seed);
    (low, high, interval_mc_error(clusters, &statistic, resamples, seed, repeats))
}

/// Draws of θ(a*) − θ(b*): each resample draws `a`'s clusters and `b`'s clusters with
/// replacement, each group from its own (two independent samples, e.g. people and the simulated
/// population). Non-finite draws are dropped; no draws when a group is empty.
pub fn difference_draws<T>(a: &[Vec<T>], b: &[Vec<T>], statistic: impl Fn(&[&T]) -> f64, resamples: usize, seed: u64) -> Vec<f64> {
    if a.is_empty() || b.is_empty() {
        return Vec::new();
    }
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    let draw = |clusters: &[Vec<T>], rng: &mut rand_chacha::ChaCha8Rng| {
        let mut pick: Vec<&T> = Vec::new();
        for _ in 0..clusters.len() {
            pick.extend(clusters[rng.random_range(0..clusters.len())].iter());
        }
        statistic(&pick)
    };
    (0..resamples)
        .filter_map(|_| {
            let d = draw(a, &mut rng) - draw(b, &mut rng);
            d.is_finite().then_some(d)
        })
        .collect()
}

/// The 95 % percentile interval of θ(a) − θ(b) over [`difference_draws`], and the Monte-Carlo
/// error of its bounds over `repeats` other seeds (as [`interval_mc_error`]):
/// (low, high, error).
pub fn difference_interval_with_mc_error<T>(
    a: &[Vec<T>],
    b: &[Vec<T>],
    statistic: impl Fn(&[&T]) -> f64,
    resamples: usize,
    seed: u64,
    repeats: usize,
) -> (f64, f64, f64) {
    let interval = |seed: u64| percentile_interval(&difference_draws(a, b, &statistic, resamples, seed), 0.025);
    let (low, high) = interval(seed);
    let others: Vec<(f64, f64)> = (1..=repeats as u64).map(|k| interval(seed.wrapping_add(k))).collect();
    let sd =
        |v: Vec<f64>| if v.len() < 2 || v.iter().any(|x| !x.is_finite()) { f64::NAN } else { crate::stats::sample_variance(&v).sqrt() };
    let (lows, highs): (Vec<f64>, Vec<f64>) = others.into_iter().unzip();
    (low, high, sd(lows).max(sd(highs)))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::stats::{mean, sample_variance};
    use rand_distr::{Distribution, Normal};

    fn pooled_mean(v: &[&f64]) -> f64 {
        v.iter().copied().sum::<f64>() / v.len() as f64
    }

    #[test]
    fn the_mean_of_normal_clusters_gets_the_normal_theory_interval() {
        // 200 one-trial clusters of N(10, 2²): the bootstrap interval of the mean is close to
        // x̄ ± 1.96 s/√n (the reference computed here from the same data by the formula).
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
        let normal = Normal::new(10.0, 2.0).expect("valid");
        let x: Vec<f64> = (0..200).map(|_| normal.sample(&mut rng)).collect();
        let clusters: Vec<Vec<f64>> = x.iter().map(|&v| vec![v]).collect();
        let (lo, hi) = cluster_interval(&clusters, pooled_mean, 4000, 1);
        let half = 1.96 * (sample_variance(&x) / x.len() as f64).sqrt();
        let m = mean(&x);
        assert!((lo - (m - half)).abs() < 0.1 * half, "lo {lo} vs {}", m - half);
        assert!((hi - (m + half)).abs() < 0.1 * half, "hi {hi} vs {}", m + half);
    }

    /// The bounds' Monte-Carlo error falls as 1/√B: 16 times the resamples, about a quarter of
    /// the error (asserted within a factor of 2 of 4); a statistic that is the same on every
    /// resample has none.
    #[test]
    fn the_bounds_monte_carlo_error_falls_as_one_over_root_resamples() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(3);
        let normal = Normal::new(0.0, 1.0).expect("valid");
        let clusters: Vec<Vec<f64>> = (0..40).map(|_| vec![normal.sample(&mut rng)]).collect();
        let few = interval_mc_error(&clusters, pooled_mean, 250, 1, 12);
        let many = interval_mc_error(&clusters, pooled_mean, 4000, 1, 12);
        assert!(few > 0.0 && many > 0.0, "{few} {many}");
        let ratio = few / many;
        assert!((2.0..8.0).contains(&ratio), "250 → 4000 resamples: error {few} → {many}, ratio {ratio}");
        let constant: Vec<Vec<f64>> = vec![vec![1.0]; 10];
        assert_eq!(interval_mc_error(&constant, pooled_mean, 100, 1, 5), 0.0);
        assert!(interval_mc_error(&constant, pooled_mean, 100, 1, 1).is_nan());
    }

    #[test]
    fn the_difference_of_two_normal_means_gets_the_welch_interval() {
        // 150 draws of N(10, 2²) against 100 of N(7, 1²), one trial per cluster: the interval of
        // the difference of means is close to (x̄ − ȳ) ± 1.96 √(s²ₓ/n + s²ᵧ/m), computed here from
        // the same data by the formula.
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(11);
        let (nx, ny) = (Normal::new(10.0, 2.0).expect("valid"), Normal::new(7.0, 1.0).expect("valid"));
        let x: Vec<f64> = (0..150).map(|_| nx.sample(&mut rng)).collect();
        let y: Vec<f64> = (0..100).map(|_| ny.sample(&mut rng)).collect();
        let (cx, cy): (Vec<Vec<f64>>, Vec<Vec<f64>>) = (x.iter().map(|&v| vec![v]).collect(), y.iter().map(|&v| vec![v]).collect());
        let (lo, hi, err) = difference_interval_with_mc_error(&cx, &cy, pooled_mean, 4000, 1, 5);
        let d = mean(&x) - mean(&y);
        let half = 1.96 * (sample_variance(&x) / 150.0 + sample_variance(&y) / 100.0).sqrt();
        assert!((lo - (d - half)).abs() < 0.1 * half && (hi - (d + half)).abs() < 0.1 * half, "[{lo}, {hi}] vs {d} ± {half}");
        assert!(err > 0.0 && err < 0.05 * half, "{err}");
        assert!(difference_draws(&cx, &[], pooled_mean, 10, 1).is_empty());
    }

    #[test]
    fn clusters_move_together() {
        // Two clusters: one all 0, one all 1. A resample is {0,0}, {0,1} or {1,1} clusters,
        // so the pooled mean is 0, 0.5 or 1; never anything else (trials were not split).
        let clusters = vec![vec![0.0; 5], vec![1.0; 5]];
        let draws = cluster_draws(&clusters, pooled_mean, 500, 3);
        assert_eq!(draws.len(), 500);
        assert!(draws.iter().all(|&d| d == 0.0 || d == 0.5 || d == 1.0));
        assert!(draws.contains(&0.0) && draws.contains(&0.5) && draws.contains(&1.0));
    }

    #[test]
    fn constant_data_give_a_point_and_the_seed_fixes_the_draws() {
        let clusters = vec![vec![3.0, 3.0], vec![3.0]];
        assert_eq!(cluster_interval(&clusters, pooled_mean, 100, 5), (3.0, 3.0));
        let data = vec![vec![1.0], vec![2.0], vec![4.0]];
        assert_eq!(cluster_draws(&data, pooled_mean, 50, 9), cluster_draws(&data, pooled_mean, 50, 9));
        let none: Vec<Vec<f64>> = Vec::new();
        assert!(cluster_draws(&none, pooled_mean, 50, 9).is_empty());
        assert!(percentile_interval(&[], 0.025).0.is_nan());
    }
}
