//! The unseen-target hypothesis (`moe::UnseenTargetParams`, a variant beside the paper's MoE):
//! the stiffness a lone tracked connector gets, against the closed form the hypothesis gives,
//! and what it changes when the operator's target has no track and a neighbour does.
//!
//! Closed form (one connector with covariance σ²I₃ ⊕ σ_r²I₃ at lateral distance d from the tip,
//! same orientation and height; the hypothesis at the tip with covariance I): the gate (8) with
//! the dead zone (17) g = exp(−½ (max(d − l_dead, 0) / l)²) + γ; the weights w₁ = g / (g + h_∅),
//! w₀ = h_∅ / (g + h_∅); moment matching (9)–(10) puts μ_VS at the tip + w₁ d along x with
//! Σ_xx = w₁ σ² + w₀ + w₀ w₁ d²; (11) gives K_xx = K clamp(η (1/Σ_xx − κ), 0, 1), and the
//! force along x is K_xx w₁ d. Computed here from those formulas, not by the controller.

// A test or benchmark: its failure is its panic.
#![allow(clippy::unwrap_used, clippy::expect_used)]

mod common;

use common::down_pose;
use nalgebra::Vector6;
use vfbench_controller::fixture::{ControllerParams, VirtualFixtureController};
use vfbench_controller::gaussian::Gaussian;
use vfbench_controller::manifold::Cov6;
use vfbench_controller::moe::{MoeParams, UnseenTargetParams};
use vfbench_controller::tracking::{Tracker, TrackerParams};

const HALF_PI: f64 = std::f64::consts::FRAC_PI_2;
/// The study's gating length in x and y (trial.gating_length_xy_m) and the paper's dead zone.
const L_XY_M: f64 = 0.01;
const DEAD_ZONE_M: f64 = 5e-3;
const GAMMA: f64 = 1e-20;
/// The value studied.
const H_UNSEEN: f64 = 1e-6;
const SIGMA_M: f64 = 3e-4;
const K_N_PER_M: f64 = 1500.0;
const KAPPA: f64 = 3e3;
const ETA: f64 = 1e-6;

fn controller(unseen: Option<f64>) -> VirtualFixtureController {
    let moe = MoeParams {
        gating_lengths: [L_XY_M, L_XY_M, 0.06, 0.2, 0.2, 0.2],
        init_expert: None,
        unseen_target: unseen.map(UnseenTargetParams::with_prior_weight),
        ..MoeParams::default()
    };
    let params = ControllerParams { moe, max_force_n: 1e3, ..ControllerParams::default() };
    VirtualFixtureController::new(params).unwrap()
}

fn connector(x: f64, y: f64) -> Gaussian {
    Gaussian::new(down_pose(x, y, 0.0, HALF_PI), Cov6::from_diagonal(&Vector6::new(9e-8, 9e-8, 9e-8, 2.5e-5, 2.5e-5, 2.5e-5)))
}

/// (K_xx / K, force along x in N) of the closed form at lateral distance `d_m`.
fn closed_form(d_m: f64) -> (f64, f64) {
    let g = (-0.5 * ((d_m - DEAD_ZONE_M).max(0.0) / L_XY_M).powi(2)).exp() + GAMMA;
    let (w1, w0) = (g / (g + H_UNSEEN), H_UNSEEN / (g + H_UNSEEN));
    let sigma_xx = w1 * SIGMA_M * SIGMA_M + w0 + w0 * w1 * d_m * d_m;
    let fraction = (ETA * (1.0 / sigma_xx - KAPPA)).clamp(0.0, 1.0);
    (fraction, K_N_PER_M * fraction * w1 * d_m)
}

#[test]
fn a_lone_connectors_stiffness_falls_with_its_distance_as_the_closed_form_says() {
    let with = controller(Some(H_UNSEEN));
    let paper = controller(None);
    let c = connector(0.0, 0.0);
    let mut fractions = Vec::new();
    for d_mm in [0.5, 2.0, 5.0, 8.0, 10.0, 15.0, 20.0, 25.0, 30.0, 35.0, 45.0] {
        let d = d_mm * 1e-3;
        let x_ee = down_pose(-d, 0.0, 0.0, HALF_PI);
        let out = with.tick(&x_ee, &[c], None, None).unwrap();
        let (fraction, force_n) = closed_form(d);
        let got = out.stiffness_vs[(0, 0)] / K_N_PER_M;
        assert!((got - fraction).abs() < 1e-6, "{d_mm} mm: stiffness fraction {got}, closed form {fraction}");
        assert!(
            (out.wrench_world[0] - force_n).abs() < 1e-6 * force_n.max(1.0),
            "{d_mm} mm: {} N against {force_n} N",
            out.wrench_world[0]
        );
        fractions.push(got);
        // The paper's MoE: a lone connector has its whole stiffness at any distance.
        let paper_k = paper.tick(&x_ee, &[c], None, None).unwrap().stiffness_vs[(0, 0)];
        assert!((paper_k - K_N_PER_M).abs() < 1e-6, "{d_mm} mm: the paper's stiffness {paper_k}");
    }
    // The figures controller/README.md states: about 90 % under the tip, under 1 % beyond 35 mm.
    assert!(fractions[0] > 0.85 && fractions[0] < 0.95, "{fractions:?}");
    assert!(fractions[9] < 0.01 && fractions[10] < 0.01, "{fractions:?}");
    assert!(fractions.windows(2).all(|w| w[1] <= w[0]), "not falling with the distance: {fractions:?}");
}

#[test]
fn with_the_target_untracked_its_tracked_neighbour_does_not_take_over() {
    // F (the target) lost, E 30 mm away tracked; the tip over F. The paper's MoE gives E its
    // whole stiffness: 1500 N/m × 30 mm = 45 N towards E (before the wrench bound). With the
    // hypothesis E keeps a few per cent of it.
    let (f_x, e_x) = (-0.03, 0.0);
    let e = connector(e_x, 0.0);
    let x_ee = down_pose(f_x, 0.0, 0.0, HALF_PI);
    let paper = controller(None).tick(&x_ee, &[e], None, None).unwrap();
    assert!((paper.wrench_world[0] - 45.0).abs() < 1e-3, "{}", paper.wrench_world[0]);
    let with = controller(Some(H_UNSEEN)).tick(&x_ee, &[e], None, None).unwrap();
    let (fraction, force_n) = closed_form(0.03);
    assert!((with.wrench_world[0] - force_n).abs() < 1e-6, "{} against {force_n}", with.wrench_world[0]);
    assert!(fraction < 0.05 && force_n < 2.0, "{fraction} {force_n}");
    // When F is tracked again, the tip over it gets the paper's fixture: the hypothesis weighs
    // 1e-6 against F's gate of 1 and E's of 0.044.
    let tracked = [connector(f_x, 0.0), e];
    let both = controller(Some(H_UNSEEN)).tick(&x_ee, &tracked, None, None).unwrap();
    let paper_both = controller(None).tick(&x_ee, &tracked, None, None).unwrap();
    let (moe, paper_moe) = (both.moe.unwrap(), paper_both.moe.unwrap());
    assert!(moe.unseen_weight < 1e-6, "{}", moe.unseen_weight);
    for (a, b) in moe.weights().iter().zip(paper_moe.weights()) {
        assert!((a - b).abs() < 1e-6, "{:?} against the paper's {:?}", moe.weights(), paper_moe.weights());
    }
    // Σ_xx is E's spread, w_F w_E (30 mm)² ≈ 3.6e-5 m², plus the hypothesis' w₀ · 1 m² ≈ 1e-6 m²:
    // the stiffness within 5 % of the paper's.
    let (k, k_paper) = (both.stiffness_vs[(0, 0)], paper_both.stiffness_vs[(0, 0)]);
    assert!((k - k_paper).abs() < 0.05 * k_paper, "{k} against the paper's {k_paper}");
}

/// The target goes stale through the tracker: F and E are tracked, then F is missed while in view
/// (a connector no longer detected) until the tracker removes it; the tip over F then gets, from
/// E alone, the stiffness the closed form gives at 30 mm, where the paper's MoE gives E all of K.
#[test]
fn a_stale_target_removed_by_the_tracker_leaves_its_neighbour_the_closed_forms_stiffness() {
    let (f_x, e_x) = (-0.03, 0.0);
    let mut tracker = Tracker::new(TrackerParams::default());
    for _ in 0..5 {
        tracker.update(&[connector(f_x, 0.0), connector(e_x, 0.0)]);
    }
    assert_eq!(tracker.confirmed().count(), 2);
    let max_missed = tracker.params().max_missed;
    for _ in 0..max_missed {
        tracker.update(&[connector(e_x, 0.0)]);
    }
    let experts: Vec<Gaussian> = tracker.confirmed().map(|t| t.gaussian).collect();
    assert_eq!(experts.len(), 1, "F's track outlived {max_missed} misses in view");
    assert!((experts[0].mean.position.x - e_x).abs() < 1e-6);
    let x_ee = down_pose(f_x, 0.0, 0.0, HALF_PI);
    let with = controller(Some(H_UNSEEN)).tick(&x_ee, &experts, None, None).unwrap();
    // E's covariance after the Kalman updates differs from the detections': its closed form
    // with the fused σ.
    let fused_sigma_m = experts[0].cov[(0, 0)].sqrt();
    let g = (-0.5 * ((0.03 - DEAD_ZONE_M) / L_XY_M).powi(2)).exp() + GAMMA;
    let (w1, w0) = (g / (g + H_UNSEEN), H_UNSEEN / (g + H_UNSEEN));
    let sigma_xx = w1 * fused_sigma_m * fused_sigma_m + w0 + w0 * w1 * 0.03 * 0.03;
    let fraction = (ETA * (1.0 / sigma_xx - KAPPA)).clamp(0.0, 1.0);
    assert!((with.stiffness_vs[(0, 0)] / K_N_PER_M - fraction).abs() < 1e-6, "{} against {fraction}", with.stiffness_vs[(0, 0)]);
    assert!(fraction < 0.05, "{fraction}");
    let paper = controller(None).tick(&x_ee, &experts, None, None).unwrap();
    assert!((paper.stiffness_vs[(0, 0)] - K_N_PER_M).abs() < 1e-6, "{}", paper.stiffness_vs[(0, 0)]);
}

#[test]
fn without_a_tracked_connector_the_hypothesis_adds_nothing() {
    let x_ee = down_pose(0.0, 0.0, 0.0, HALF_PI);
    let out = controller(Some(H_UNSEEN)).tick(&x_ee, &[], None, None).unwrap();
    assert!(out.moe.is_none(), "an MoE of the hypothesis alone");
    assert_eq!(out.wrench_world, Vector6::zeros());
}

#[test]
fn a_weight_outside_zero_to_one_is_refused() {
    for h in [0.0, -1e-6, 1.5, f64::NAN, f64::INFINITY] {
        let moe = MoeParams { unseen_target: Some(UnseenTargetParams::with_prior_weight(h)), ..MoeParams::default() };
        let params = ControllerParams { moe, ..ControllerParams::default() };
        let err = VirtualFixtureController::new(params).err().unwrap_or_else(|| panic!("{h} accepted"));
        assert!(err.to_string().contains("unseen_target") && err.to_string().contains("(0, 1]"), "{err}");
    }
}
