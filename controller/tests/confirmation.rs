//! Track confirmation (`tracking::Confirmation`): the M-of-N rule's measured probability of
//! confirming a connector matches the binomial formula, a lone phantom never confirms, the score
//! rule adds its log-likelihood ratios, and the paper's rule confirms every track at once.

// A test or benchmark: its failure is its panic.
#![allow(clippy::unwrap_used, clippy::expect_used)]

mod common;

use common::down_pose;
use rand::{Rng, SeedableRng};
use vfbench_controller::gaussian::Gaussian;
use vfbench_controller::manifold::Cov6;
use vfbench_controller::tracking::{m_of_n_confirmation_probability, Confirmation, Tracker, TrackerParams};

fn meas(x: f64, y: f64) -> Gaussian {
    let mut cov = Cov6::zeros();
    for i in 0..6 {
        cov[(i, i)] = if i < 3 { 1e-6 } else { 1e-4 };
    }
    Gaussian::new(down_pose(x, y, 0.0, 0.0), cov)
}

fn tracker(confirmation: Confirmation) -> Tracker {
    Tracker::new(TrackerParams { confirmation, ..Default::default() })
}

/// The fraction of `streams` in which a connector detected with probability `p` per update is
/// confirmed within its first `n` updates, and the mean update of confirmation (from 1).
fn measured(m: u32, n: u32, p: f64, streams: usize, seed: u64) -> (f64, f64) {
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    let (mut confirmed, mut delay_sum) = (0usize, 0.0);
    for _ in 0..streams {
        let mut tr = tracker(Confirmation::MOfN { m, n });
        for update in 1..=n {
            let detected = rng.random::<f64>() < p;
            let seen = [meas(0.5, 0.0)];
            tr.update(if detected { &seen } else { &[] });
            if tr.confirmed().next().is_some() {
                confirmed += 1;
                delay_sum += f64::from(update);
                break;
            }
        }
    }
    (confirmed as f64 / streams as f64, delay_sum / confirmed.max(1) as f64)
}

#[test]
fn m_of_n_confirms_a_connector_as_the_binomial_formula_says() {
    // 20 000 streams: the binomial standard error is at most 0.35 percentage points.
    for (m, n, p) in [(3, 5, 0.9), (3, 5, 0.6), (2, 3, 0.5), (1, 1, 0.7), (5, 8, 0.75)] {
        let expected = m_of_n_confirmation_probability(m, n, p);
        let (got, delay) = measured(m, n, p, 20_000, u64::from(m * 100 + n));
        assert!((got - expected).abs() < 0.02, "{m} of {n} at P_d {p}: measured {got:.4}, formula {expected:.4}");
        assert!(delay >= f64::from(m) && delay <= f64::from(n), "{m} of {n}: mean delay {delay} updates");
    }
    // The formula itself against values computed by hand: 3 of 5 at 0.9 is
    // 10·0.9³·0.1² + 5·0.9⁴·0.1 + 0.9⁵ = 0.07290 + 0.32805 + 0.59049.
    assert!((m_of_n_confirmation_probability(3, 5, 0.9) - 0.99144).abs() < 1e-12);
    assert!((m_of_n_confirmation_probability(1, 1, 0.3) - 0.3).abs() < 1e-15);
}

#[test]
fn a_lone_phantom_never_confirms_under_3_of_5_and_is_deleted() {
    let mut tr = tracker(Confirmation::MOfN { m: 3, n: 5 });
    tr.update(&[meas(0.5, 0.0)]);
    assert_eq!((tr.tracks().len(), tr.confirmed().count()), (1, 0), "tentative at its detection");
    for _ in 0..3 {
        tr.update(&[]);
        assert_eq!(tr.confirmed().count(), 0);
    }
    tr.update(&[]);
    assert!(tr.tracks().is_empty(), "deleted after 5 updates unconfirmed: {:?}", tr.tracks());
    // Two hits in five are not enough, the third is.
    let mut tr = tracker(Confirmation::MOfN { m: 3, n: 5 });
    for detected in [true, false, true, false] {
        let seen = [meas(0.5, 0.0)];
        tr.update(if detected { &seen } else { &[] });
        assert_eq!(tr.confirmed().count(), 0);
    }
    tr.update(&[meas(0.5, 0.0)]);
    assert_eq!(tr.confirmed().count(), 1);
    // Once confirmed it stays so through misses, until the usual deletion.
    for _ in 0..5 {
        tr.update(&[]);
    }
    assert_eq!(tr.confirmed().count(), 1);
}

#[test]
fn the_papers_rule_confirms_every_track_at_its_first_detection() {
    let mut tr = tracker(Confirmation::default());
    tr.update(&[meas(0.5, 0.0), meas(0.6, 0.0)]);
    assert_eq!(tr.confirmed().count(), 2);
    assert_eq!(Confirmation::default(), Confirmation::FirstDetection);
}

#[test]
fn the_score_adds_its_log_likelihood_ratios() {
    // P_d 0.9, P_fa 0.01: a hit adds ln 90 = 4.50, a miss in view ln(0.1 / 0.99) = −2.29.
    let rule = Confirmation::Score { p_detect: 0.9, p_false_alarm: 0.01, confirm_llr: 8.0, delete_llr: -1.0 };
    assert!(rule.is_valid());
    let mut tr = tracker(rule);
    tr.update(&[meas(0.5, 0.0)]);
    let hit = 90f64.ln();
    assert!((tr.tracks()[0].score - hit).abs() < 1e-12);
    assert_eq!(tr.confirmed().count(), 0, "one hit, 4.50 < 8");
    tr.update(&[]);
    let miss = (0.1f64 / 0.99).ln();
    assert!((tr.tracks()[0].score - hit - miss).abs() < 1e-12);
    tr.update(&[meas(0.5, 0.0)]);
    tr.update(&[meas(0.5, 0.0)]);
    assert!((tr.tracks()[0].score - 3.0 * hit - miss).abs() < 1e-12);
    assert_eq!(tr.confirmed().count(), 1, "11.2 ≥ 8");
    // A tentative track whose score falls below the deletion threshold goes.
    let mut tr = tracker(rule);
    tr.update(&[meas(0.5, 0.0)]);
    tr.update(&[]);
    tr.update(&[]);
    assert_eq!(tr.tracks().len(), 1, "4.50 − 4.58 = −0.08 ≥ −1");
    tr.update(&[]);
    assert!(tr.tracks().is_empty(), "−2.37 < −1");
    for bad in [
        Confirmation::MOfN { m: 0, n: 3 },
        Confirmation::MOfN { m: 4, n: 3 },
        Confirmation::MOfN { m: 3, n: 33 },
        Confirmation::Score { p_detect: 0.01, p_false_alarm: 0.1, confirm_llr: 8.0, delete_llr: -1.0 },
        Confirmation::Score { p_detect: 0.9, p_false_alarm: 0.01, confirm_llr: 1.0, delete_llr: 2.0 },
    ] {
        assert!(!bad.is_valid(), "{bad:?}");
    }
}

#[test]
fn a_mahalanobis_gate_keeps_a_nearby_outlier_off_a_well_known_track() {
    // A track at x = 0.5 m known to 1 mm (its covariance after a few updates); a measurement 5 mm
    // away with 1 mm spread is inside the 10 mm distance gate but 3.5 σ of the joint spread in one
    // axis away: χ² = 12.5 > 10 keeps it off the track, without the gate it is fused.
    for (gate, tracks_after) in [(None, 1), (Some(10.0), 2)] {
        let mut tr = Tracker::new(TrackerParams { gate_chi2: gate, process_noise: Cov6::zeros(), ..Default::default() });
        tr.update(&[meas(0.5, 0.0)]);
        tr.update(&[meas(0.505, 0.0)]);
        assert_eq!(tr.tracks().len(), tracks_after, "gate {gate:?}: {:?}", tr.tracks());
    }
    // A measurement within the joint spread is fused under the gate too.
    let mut tr = Tracker::new(TrackerParams { gate_chi2: Some(10.0), process_noise: Cov6::zeros(), ..Default::default() });
    tr.update(&[meas(0.5, 0.0)]);
    tr.update(&[meas(0.5015, 0.0)]);
    assert_eq!(tr.tracks().len(), 1);
    assert_eq!(tr.tracks()[0].hits, 2);
}
