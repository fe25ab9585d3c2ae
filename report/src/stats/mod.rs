//! The statistics of Table II: a two-way repeated-measures ANOVA with the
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
//!
//! | file | what |
//! |---|---|
//! | [`distributions`] | upper tail probabilities of F, χ² and the normal (statrs) |
//! | [`descriptive`] | mean, sample variance, median |
//! | [`anova`] | the two-way repeated-measures ANOVA, Greenhouse–Geisser ε |
//! | [`rank_tests`] | ranks, Friedman, Wilcoxon signed-rank, Bonferroni |
//! | [`bootstrap`] | percentile intervals over participant (cluster) resamples |
//! | [`proportion`] | the Wilson score interval of a proportion |

pub mod anova;
pub mod bootstrap;
pub mod descriptive;
pub mod distributions;
pub mod proportion;
pub mod rank_tests;

pub use anova::{gg_epsilon, rm_anova_two_way, AnovaRow};
pub use bootstrap::{cluster_draws, cluster_interval, cluster_interval_with_mc_error, interval_mc_error, percentile_interval};
pub use descriptive::{mean, median, sample_variance};
pub use distributions::{chi2_sf, f_sf, normal_sf};
pub use rank_tests::{bonferroni, friedman, ranks, wilcoxon, TestResult};

/// Why a statistic could not be computed.
#[derive(Debug, thiserror::Error, PartialEq)]
pub enum StatsError {
    /// Data of the wrong shape (what and why).
    #[error("{0}")]
    Shape(String),
    /// Fewer values than the test needs.
    #[error("not enough data: {0}")]
    TooFew(String),
}
