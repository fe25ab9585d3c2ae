//! On the Euclidean pose manifold M1 (R³ × S³), the RA-L paper's gating is the follow-up's
//! geometric one (arXiv 2506.10239, Section VII and Appendix G), written separately from its
//! equations in `framework/gating.rs`:
//! - (8) with the dead zone (17) on x and y is (39) of the dead-zoned logarithm (62)–(67) with
//!   the same lengths l, l_dead = (1, 1, 0, 0, 0, 0) m (x and y only, in metres) and
//!   r_dead = the paper's 5 mm;
//! - the initialization expert's weight (18) is the additional expert's (40) with its dead zone
//!   on all three positions (l_dead,add = (1, 1, 1, 0, 0, 0) m, r_dead,add = 9 cm) and
//!   l_add = (λ^−½, λ^−½, λ^−½, 0, 0, 0): λ d² is ‖u′‖² / l_add², no weight on the rotation.
//!
//! So on the CubeSat board, whose connectors all lie on M1, the MoE of every tracked design is
//! already the follow-up's geometry-aware gating; the two differ only on M2 and M3, where the
//! follow-up's dead zone acts on angles and radii (no connector of this task is placed there).

// A test or benchmark: its failure is its panic.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use nalgebra::{Vector3, Vector6};
use proptest::prelude::*;
use vfbench_controller::framework::{additional_expert_gate, dead_zone_log, gate};
use vfbench_controller::manifold::{Pose, Quat};
use vfbench_controller::moe::{self, InitExpertParams, MoeParams};

fn pose(p: [f64; 3], axis: [f64; 3], angle: f64) -> Pose {
    Pose::new(Vector3::from(p), Quat::from_axis_angle(&Vector3::from(axis), angle))
}

/// Equal to 1e-12 relative (both are exponentials of the same quadratic form, summed in
/// different orders).
fn close(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-12 * a.abs().max(b.abs()).max(1e-300)
}

fn position_pose() -> impl Strategy<Value = Pose> {
    (
        prop::array::uniform3(-0.2f64..0.2),
        prop::array::uniform3(-1.0f64..1.0).prop_filter("an axis", |a| a.iter().map(|v| v * v).sum::<f64>() > 1e-3),
        -3.0f64..3.0,
    )
        .prop_map(|(p, axis, angle)| pose(p, axis, angle))
}

proptest! {
    #[test]
    fn the_papers_gate_is_the_follow_ups_on_the_dead_zoned_logarithm(
        x_ee in position_pose(),
        mu in position_pose(),
        xy in 0.004f64..0.1,
        dead in 0.0f64..0.02,
    ) {
        let params = MoeParams { gating_lengths: [xy, xy, 0.06, 0.2, 0.2, 0.2], dead_zone_m: dead, ..MoeParams::default() };
        let u = x_ee.log(&mu);
        let dead_lengths = Vector6::new(1.0, 1.0, 0.0, 0.0, 0.0, 0.0);
        let follow_up = gate(&dead_zone_log(&u, &dead_lengths, dead), &Vector6::from(params.gating_lengths), params.gamma);
        let paper = moe::gate(&x_ee, &mu, &params);
        prop_assert!(close(paper, follow_up), "(8) {paper} against (39) {follow_up}");
    }

    #[test]
    fn the_initialization_expert_is_the_follow_ups_additional_expert(
        x_ee in position_pose(),
        target in position_pose(),
        lambda in 1e-3f64..1e2,
        dead in 0.0f64..0.15,
    ) {
        let p = InitExpertParams { lambda, dead_zone_m: dead, ..InitExpertParams::default() };
        let u = x_ee.log(&target);
        let dead_lengths = Vector6::new(1.0, 1.0, 1.0, 0.0, 0.0, 0.0);
        let l_add = lambda.powf(-0.5);
        let follow_up = additional_expert_gate(&dead_zone_log(&u, &dead_lengths, dead), &Vector6::new(l_add, l_add, l_add, 0.0, 0.0, 0.0));
        let paper = moe::init_gate(&x_ee, &target, &p);
        prop_assert!((paper - follow_up).abs() <= 1e-12, "(18) {paper} against (40) {follow_up}");
    }
}

/// The follow-up's own M1 numbers (VIII-F, VIII-G: l = (6, 6, 200 mm, 0, 0, 0), a 5 mm dead
/// zone in the xy plane), worked by hand: 8 mm beside a connector in x and 20 mm above it the
/// dead-zoned offset is 3 mm in x, so h = exp(−½ ((3/6)² + (20/200)²)) = exp(−0.13) + γ; with
/// the rotation's lengths 0 a twist off the connector changes nothing.
#[test]
fn the_follow_ups_m1_numbers_give_the_hand_computed_gate() {
    let mu = pose([0.5, 0.0, 0.1], [0.0, 0.0, 1.0], 0.0);
    let lengths = Vector6::new(0.006, 0.006, 0.2, 0.0, 0.0, 0.0);
    let dead_lengths = Vector6::new(1.0, 1.0, 0.0, 0.0, 0.0, 0.0);
    for twist in [0.0, 0.4] {
        let x_ee = pose([0.492, 0.0, 0.12], [0.0, 0.0, 1.0], twist);
        let h = gate(&dead_zone_log(&x_ee.log(&mu), &dead_lengths, 0.005), &lengths, 1e-20);
        assert!((h - ((-0.13f64).exp() + 1e-20)).abs() < 1e-12, "twist {twist}: {h}");
    }
}
