//! The paper's qualitative results (Fig. 5 and Fig. 6) as tests of the visual-servoing MoE and the
//! variable stiffness, on the backplane layout of the simulated study (sockets A–F, B and D turned
//! by 180°).

// A test or benchmark: its failure is its panic.
#![allow(clippy::unwrap_used, clippy::expect_used)]

mod common;

use common::down_pose;
use nalgebra::Vector6;
use vfbench_controller::fixture::{ControllerParams, VirtualFixtureController};
use vfbench_controller::gaussian::Gaussian;
use vfbench_controller::manifold::Cov6;
use vfbench_controller::moe::{gate, MoeParams, VisualServoingMoe};
use vfbench_controller::poe::POE_EPSILON;
use vfbench_controller::stiffness::{variable_stiffness, StiffnessParams};

const HALF_PI: f64 = std::f64::consts::FRAC_PI_2;

/// (label, x, y, yaw) of the sockets, board frame, z = 0.
const SOCKETS: [(char, f64, f64, f64); 6] = [
    ('A', -0.03, 0.024, HALF_PI),
    ('B', 0.0, 0.024, -HALF_PI),
    ('C', 0.03, 0.024, HALF_PI),
    ('D', 0.03, -0.024, -HALF_PI),
    ('E', 0.0, -0.024, HALF_PI),
    ('F', -0.03, -0.024, HALF_PI),
];

/// A detector-like expert: 0.3 mm and 0.005 (half-angle rad, ≈ 0.6°) standard deviations.
fn expert_cov() -> Cov6 {
    Cov6::from_diagonal(&Vector6::new(9e-8, 9e-8, 9e-8, 2.5e-5, 2.5e-5, 2.5e-5))
}

fn experts() -> Vec<Gaussian> {
    SOCKETS.iter().map(|&(_, x, y, yaw)| Gaussian::new(down_pose(x, y, 0.0, yaw), expert_cov())).collect()
}

fn idx(label: char) -> usize {
    SOCKETS.iter().position(|s| s.0 == label).unwrap()
}

fn moe_without_init() -> VisualServoingMoe {
    VisualServoingMoe::new(MoeParams { init_expert: None, ..Default::default() }).unwrap()
}

#[test]
fn close_to_one_connector_the_moe_is_that_connector_and_stiff() {
    // Fig. 6a: 2 mm from A (inside the 5 mm dead zone), same orientation. Near the board the
    // in-hand camera sees only the connector below it (its neighbours are 24-30 mm away, out of
    // a 5 cm wide view), so A is the only tracked expert; the initialization expert is inside
    // its 9 cm dead zone.
    let a = experts()[idx('A')];
    let x_ee = down_pose(-0.03 + 0.002, 0.024, 0.01, HALF_PI);
    let moe = VisualServoingMoe::new(MoeParams::default()).unwrap();
    let target = down_pose(-0.03, 0.024, 0.0, HALF_PI);
    let out = moe.evaluate(&x_ee, &[a], Some(&target)).unwrap().unwrap();
    assert_eq!(out.init_weight, 0.0);
    let rel = (out.gaussian.cov - a.cov).norm() / a.cov.norm();
    assert!(rel < 1e-9, "Σ_VS differs from Σ_A by {rel:.3}");
    assert!((out.gaussian.mean.position - a.mean.position).norm() < 1e-12);
    let sharp = Gaussian::new(a.mean, Cov6::identity() * 1e-8);
    let out = moe.evaluate(&x_ee, &[sharp], Some(&target)).unwrap().unwrap();
    let k = variable_stiffness(&out.gaussian.cov, &StiffnessParams::default(), POE_EPSILON).unwrap();
    let full = StiffnessParams::default().k_full;
    for i in [0, 1, 3, 4, 5] {
        assert!((k[(i, i)] - full[(i, i)]).abs() < 1e-9, "axis {i}: {} of {}", k[(i, i)], full[(i, i)]);
    }
    assert_eq!(k.row(2).norm(), 0.0, "no stiffness along the insertion axis");
}

#[test]
fn with_the_papers_gating_lengths_neighbours_in_view_soften_the_fixture() {
    // A finding, not a claim of the paper: l = 6 cm is wider than the 24-48 mm spacing of a
    // PC/104 backplane, so with every connector in view the gating does not single A out, and
    // the moment-matched covariance (10) holds the spread between connectors: no stiffness in xy.
    let ex = experts();
    let x_ee = down_pose(-0.03 + 0.002, 0.024, 0.01, HALF_PI);
    let out = moe_without_init().evaluate(&x_ee, &ex, None).unwrap().unwrap();
    assert!(out.weights()[idx('A')] < 0.5, "weights {:?}", out.weights());
    let k = variable_stiffness(&out.gaussian.cov, &StiffnessParams::default(), POE_EPSILON).unwrap();
    assert!(k[(0, 0)] < 1.0 && k[(1, 1)] < 1.0, "{k}");
    // Gating lengths scaled to the spacing (l = 5 mm) separate them again, all six in view.
    let scaled =
        VisualServoingMoe::new(MoeParams { init_expert: None, gating_lengths: [0.005, 0.005, 0.005, 0.2, 0.2, 0.2], ..Default::default() })
            .unwrap();
    let out = scaled.evaluate(&x_ee, &ex, None).unwrap().unwrap();
    assert!(out.weights()[idx('A')] > 1.0 - 1e-9, "weights {:?}", out.weights());
    let rel = (out.gaussian.cov - ex[idx('A')].cov).norm() / ex[idx('A')].cov.norm();
    assert!(rel < 0.01, "Σ_VS differs from Σ_A by {rel:.3}");
}

#[test]
fn between_two_connectors_the_attractor_is_between_and_soft_along_their_line() {
    // Fig. 6b: half-way between A and B's column neighbour with the same orientation: A and F
    // (same column, 48 mm apart, both at 0°).
    let ex = vec![experts()[idx('A')], experts()[idx('F')]];
    let x_ee = down_pose(-0.03, 0.0, 0.01, HALF_PI);
    let out = moe_without_init().evaluate(&x_ee, &ex, None).unwrap().unwrap();
    let p = out.gaussian.mean.position;
    assert!((p.y).abs() < 1e-3 && (p.x + 0.03).abs() < 1e-3, "attractor at {p:?}");
    let k = variable_stiffness(&out.gaussian.cov, &StiffnessParams::default(), POE_EPSILON).unwrap();
    // Along y (the joining line) the variance is ≈ (24 mm)², precision ≈ 1.7e3 < κ: no stiffness.
    assert!(k[(1, 1)] < 1e-6 * 1500.0, "k_yy = {}", k[(1, 1)]);
    // Across (x) the experts agree: full stiffness.
    assert!(k[(0, 0)] > 0.99 * 1500.0, "k_xx = {}", k[(0, 0)]);
}

#[test]
fn far_from_the_board_rotation_about_z_is_free() {
    // Fig. 6c: with the paper's configuration (initialization expert on), 30 cm above the board
    // the initialization expert dominates and leaves rotation about z (and xy) free.
    let x_ee = down_pose(0.0, 0.0, 0.3, HALF_PI);
    let target = down_pose(0.0, 0.0, 0.0, HALF_PI);
    let out = VisualServoingMoe::new(MoeParams::default()).unwrap().evaluate(&x_ee, &experts(), Some(&target)).unwrap().unwrap();
    let k = variable_stiffness(&out.gaussian.cov, &StiffnessParams::default(), POE_EPSILON).unwrap();
    assert!(k[(5, 5)] < 1e-3 * 20.0, "k about z = {}", k[(5, 5)]);
    // Without it, the detected experts alone level out only where γ dominates (8): beyond about
    // 0.6 m every weight is γ and the 0°/180° experts mix, so rotation about z is free.
    let out = moe_without_init().evaluate(&down_pose(0.0, 0.0, 1.0, HALF_PI), &experts(), None).unwrap().unwrap();
    for w in out.weights() {
        assert!((w - 1.0 / 6.0).abs() < 1e-6, "weights {:?}", out.weights());
    }
    let k = variable_stiffness(&out.gaussian.cov, &StiffnessParams::default(), POE_EPSILON).unwrap();
    assert!(k[(5, 5)] < 1e-6, "k about z = {}", k[(5, 5)]);
}

#[test]
fn orientation_beats_proximity_for_a_connector_turned_by_180_degrees() {
    // Fig. 6d: the end effector is nearer to D (12 mm) than to C (36 mm) but oriented like C;
    // D is turned by 180°, so C is the likely target. (The two connectors in view.)
    let ex = vec![experts()[idx('C')], experts()[idx('D')]];
    let x_ee = down_pose(0.03, -0.012, 0.01, HALF_PI);
    let out = moe_without_init().evaluate(&x_ee, &ex, None).unwrap().unwrap();
    let (wc, wd) = (out.weights()[0], out.weights()[1]);
    assert!(wc > 100.0 * wd, "C {wc:.3e} vs D {wd:.3e}");
    let p = out.gaussian.mean.position;
    assert!((p - ex[0].mean.position).norm() < 1e-6, "attractor {p:?}");
    // Without the orientation term (huge l_w), D would win by proximity.
    let pos_only =
        VisualServoingMoe::new(MoeParams { init_expert: None, gating_lengths: [0.06, 0.06, 0.06, 1e6, 1e6, 1e6], ..Default::default() })
            .unwrap();
    let out = pos_only.evaluate(&x_ee, &ex, None).unwrap().unwrap();
    assert!(out.weights()[1] > out.weights()[0]);
}

#[test]
fn gating_map_peaks_at_the_connectors() {
    // Fig. 5: h_m over an xy grid at the connectors' height, other DoFs equal. Each map's maximum
    // lies on connector m (the dead zone makes a 5 mm plateau of value 1 + γ).
    let params = MoeParams::default();
    let step = 0.001;
    for &(label, cx, cy, yaw) in &SOCKETS {
        let mu = down_pose(cx, cy, 0.0, yaw);
        let mut best = (f64::NEG_INFINITY, 0.0, 0.0);
        let mut grid = Vec::new();
        for i in -60..=60 {
            for j in -60..=60 {
                let (x, y) = (i as f64 * step, j as f64 * step);
                let h = gate(&down_pose(x, y, 0.0, yaw), &mu, &params);
                grid.push(((x - cx).hypot(y - cy), h));
                if h > best.0 {
                    best = (h, x, y);
                }
            }
        }
        assert!((best.1 - cx).hypot(best.2 - cy) <= params.dead_zone_m + 1e-9, "{label}: peak at ({}, {})", best.1, best.2);
        assert!((best.0 - 1.0).abs() < 1e-12);
        // Monotone in distance beyond the dead zone.
        grid.sort_by(|a, b| a.0.total_cmp(&b.0));
        for w in grid.windows(2) {
            if w[0].0 > params.dead_zone_m && w[1].0 > w[0].0 + 1e-12 {
                assert!(w[1].1 <= w[0].1 + 1e-15, "{label}: not decreasing at {:.4} m", w[0].0);
            }
        }
    }
}

#[test]
fn the_initialization_expert_fades_near_the_board_and_softens_far_away() {
    let moe = VisualServoingMoe::new(MoeParams::default()).unwrap();
    let target = down_pose(0.0, 0.0, 0.0, HALF_PI);
    let one = vec![experts()[idx('F')]];
    // Near (inside its 9 cm dead zone): no weight, the single detection rules.
    let near = moe.evaluate(&down_pose(-0.03, -0.024, 0.05, HALF_PI), &one, Some(&target)).unwrap().unwrap();
    assert_eq!(near.init_weight, 0.0);
    // Far (40 cm): it dominates and the result is uncertain (no stiffness).
    let far = moe.evaluate(&down_pose(0.0, 0.0, 0.4, HALF_PI), &one, Some(&target)).unwrap().unwrap();
    assert!(far.init_weight > 0.5, "init weight {}", far.init_weight);
    let k = variable_stiffness(&far.gaussian.cov, &StiffnessParams::default(), POE_EPSILON).unwrap();
    assert!(k.norm() < 1e-6, "{k}");
    // No detections and inside the dead zone: nothing to follow.
    assert!(moe.evaluate(&down_pose(0.0, 0.0, 0.05, HALF_PI), &[], Some(&target)).unwrap().is_none());
}

#[test]
fn stiffness_ramp_matches_equation_11() {
    // Σ = diag(σ²): P = 1/σ². κ = 3e3, η = 1e-6: full at P ≥ κ + 1e6.
    for (var, expected) in [(1.0 / 2e3, 0.0), (1.0 / (3e3 + 5e5), 0.5), (1.0 / (3e3 + 1e6), 1.0), (1e-9, 1.0)] {
        let k = variable_stiffness(&(Cov6::identity() * var), &StiffnessParams::default(), POE_EPSILON).unwrap();
        assert!((k[(0, 0)] / 1500.0 - expected).abs() < 1e-5, "var {var}: {}", k[(0, 0)] / 1500.0);
    }
}

#[test]
fn the_fixture_pulls_towards_the_connector_and_not_along_the_insertion_axis() {
    let ctl = VirtualFixtureController::new(ControllerParams::default()).unwrap();
    // A sharp expert (0.1 mm, 1 mrad): full stiffness in every direction but z.
    let f = Gaussian::new(experts()[idx('F')].mean, Cov6::identity() * 1e-8);
    // 1 mm off in +x, 3 mm above, a 1° yaw error.
    let x_ee = down_pose(-0.03 + 0.001, -0.024, 0.003, HALF_PI + 1f64.to_radians());
    let out = ctl.tick(&x_ee, &[f], None, None).unwrap();
    let w = out.wrench_world;
    assert!((w[0] + 1.5).abs() < 1e-6, "force x = {} (1500 N/m × 1 mm)", w[0]);
    assert!(w[1].abs() < 1e-9 && w[2] == 0.0, "{w}");
    // Torque about world z undoes the yaw error: 20 N·m/rad × 1°, sign: back to the expert.
    assert!((w[5].abs() - 20.0 * 1f64.to_radians()).abs() < 1e-6, "torque z = {}", w[5]);
    assert!(w[5] < 0.0);
    // With the detector-like expert the rotational precision 1/2.5e-5 = 4e4 sits on the ramp
    // of (11): K = 20 × 1e-6 × (4e4 − 3e3) = 0.74 N·m/rad.
    let out = ctl.tick(&x_ee, &[experts()[idx('F')]], None, None).unwrap();
    assert!((out.stiffness_vs[(5, 5)] - 0.74).abs() < 1e-3, "{}", out.stiffness_vs[(5, 5)]);
}
