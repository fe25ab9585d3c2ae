//! The statistics of Table II against pingouin 0.7 and scipy on a committed dataset:
//! `results/reference/stats_reference.py` wrote the input CSV and the reference JSON.

// A test or benchmark: its failure is its panic.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use serde_json::Value;
use vfbench_report::stats::{friedman, rm_anova_two_way, wilcoxon};

const FIXTURES: [&str; 3] = ["prob-multi-modal", "prob-visual-servoing", "multi-modal"];

fn load() -> (Vec<Vec<Vec<f64>>>, Value) {
    let root = vfbench_sim::repo_root().join("results/reference");
    let csv = std::fs::read_to_string(root.join("stats_input.csv")).unwrap();
    let mut y = vec![vec![vec![f64::NAN; 3]; 3]; 15];
    for line in csv.lines().skip(1) {
        let f: Vec<&str> = line.split(',').collect();
        let s: usize = f[0].parse().unwrap();
        let i = FIXTURES.iter().position(|x| *x == f[1]).unwrap();
        let r: usize = f[2].parse().unwrap();
        y[s][i][r - 1] = f[3].parse().unwrap();
    }
    let reference: Value = serde_json::from_str(&std::fs::read_to_string(root.join("stats_reference.json")).unwrap()).unwrap();
    (y, reference)
}

fn close(a: f64, b: &Value, rel: f64, what: &str) {
    let b = b.as_f64().unwrap();
    assert!((a - b).abs() <= rel * b.abs().max(1e-12), "{what}: {a} vs reference {b}");
}

#[test]
fn two_way_rm_anova_matches_pingouin() {
    let (y, reference) = load();
    let rows = rm_anova_two_way(&y, ["fixture", "run"]).unwrap();
    let expected = reference["anova"].as_array().unwrap();
    // Fixture, Run and their interaction: every row of pingouin's table, none missing or extra.
    assert_eq!(rows.len(), 3);
    assert_eq!(rows.len(), expected.len(), "rows: ours {}, pingouin's {}", rows.len(), expected.len());
    for (row, r) in rows.iter().zip(expected) {
        assert_eq!(row.source, r["source"].as_str().unwrap());
        close(row.ss, &r["ss"], 1e-9, "SS");
        close(row.df1, &r["df1"], 1e-12, "df1");
        close(row.df2, &r["df2"], 1e-12, "df2");
        close(row.f, &r["f"], 1e-9, "F");
        close(row.p_unc, &r["p_unc"], 1e-7, "p");
        close(row.epsilon_gg, &r["eps"], 1e-9, "GG epsilon");
        close(row.p_gg, &r["p_gg"], 1e-7, "p (GG)");
        close(row.partial_eta_sq, &r["np2"], 1e-9, "partial eta squared");
    }
}

fn means(y: &[Vec<Vec<f64>>], round: bool) -> Vec<Vec<f64>> {
    y.iter()
        .map(|s| {
            s.iter()
                .map(|c| {
                    let m = c.iter().sum::<f64>() / c.len() as f64;
                    // pandas rounds half to even, as f64::round_ties_even.
                    if round {
                        m.round_ties_even()
                    } else {
                        m
                    }
                })
                .collect()
        })
        .collect()
}

#[test]
fn friedman_and_wilcoxon_match_scipy() {
    let (y, reference) = load();
    let m = means(&y, false);
    let fr = friedman(&m).unwrap();
    close(fr.statistic, &reference["friedman"]["chi2"], 1e-9, "Friedman chi2");
    close(fr.p, &reference["friedman"]["p"], 1e-7, "Friedman p");
    let mut k = 0;
    for i in 0..3 {
        for j in i + 1..3 {
            let r = &reference["wilcoxon"][k];
            k += 1;
            let a: Vec<f64> = m.iter().map(|s| s[i]).collect();
            let b: Vec<f64> = m.iter().map(|s| s[j]).collect();
            let w = wilcoxon(&a, &b).unwrap();
            close(w.statistic, &r["t"], 1e-12, "Wilcoxon T");
            close(w.p, &r["p"], 1e-9, "Wilcoxon exact p");
        }
    }
    // With ties: Friedman's tie correction and Wilcoxon's normal approximation.
    let m = means(&y, true);
    let fr = friedman(&m).unwrap();
    close(fr.statistic, &reference["rounded"]["friedman"]["chi2"], 1e-9, "Friedman chi2 (ties)");
    close(fr.p, &reference["rounded"]["friedman"]["p"], 1e-7, "Friedman p (ties)");
    let a: Vec<f64> = m.iter().map(|s| s[0]).collect();
    let b: Vec<f64> = m.iter().map(|s| s[1]).collect();
    let w = wilcoxon(&a, &b).unwrap();
    close(w.statistic, &reference["rounded"]["wilcoxon_0_1"]["t"], 1e-12, "Wilcoxon T (ties)");
    close(w.p, &reference["rounded"]["wilcoxon_0_1"]["p"], 1e-7, "Wilcoxon approximate p");
}

#[test]
fn degenerate_input_gives_errors_not_panics() {
    assert!(rm_anova_two_way(&[], ["a", "b"]).is_err());
    assert!(rm_anova_two_way(&vec![vec![vec![1.0, f64::NAN]; 2]; 3], ["a", "b"]).is_err());
    assert!(friedman(&[vec![1.0, 2.0]]).is_err());
    assert!(wilcoxon(&[1.0, 2.0], &[1.0, 2.0]).is_err());
    assert!(wilcoxon(&[1.0], &[1.0, 2.0]).is_err());
}
