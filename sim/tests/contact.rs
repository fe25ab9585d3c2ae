//! Plug-in-socket contact physics on `scenes/plug_socket_probe.xml`: a plug held laterally by
//! stiff servos (2000 N/m, like a fixture's stiffness) and pushed down with 5 N either slides to
//! full depth or stops on the socket rim, depending on its misalignment. Ground truth: the plug's
//! slide joint (z = 0 is full depth) and the socket geometry in `vfbench_sim::models::cubesat`.

// A test or benchmark: its failure is its panic.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use vfbench_sim::models::cubesat::{CAVITY_DEPTH_M, CHAMFER_M, CLEARANCE_M};
use vfbench_sim::Sim;

struct Outcome {
    final_depth_m: f64,
    max_penetration_z_m: f64,
}

/// Starts the plug 2 mm above the socket top at the given lateral offset (m, across the slot)
/// and yaw (deg), pushes it down for `secs`, and reports how deep it went.
fn push_plug(offset_y_m: f64, yaw_deg: f64, push_n: f64, secs: f64) -> Outcome {
    let mut sim = Sim::load(vfbench_sim::repo_root().join("scenes/plug_socket_probe.xml")).expect("probe scene loads");
    let jx = sim.joint("probe_x").unwrap();
    let jy = sim.joint("probe_y").unwrap();
    let jz = sim.joint("probe_z").unwrap();
    let jyaw = sim.joint("probe_yaw").unwrap();
    let (sx, sy, syaw, push) = (
        sim.actuator("probe_x_servo").unwrap(),
        sim.actuator("probe_y_servo").unwrap(),
        sim.actuator("probe_yaw_servo").unwrap(),
        sim.actuator("probe_push").unwrap(),
    );
    let yaw = yaw_deg.to_radians();
    sim.set_joint_position(jx, 0.0).unwrap();
    sim.set_joint_position(jy, offset_y_m).unwrap();
    sim.set_joint_position(jyaw, yaw).unwrap();
    sim.set_joint_position(jz, CAVITY_DEPTH_M + 0.002).unwrap();
    sim.set_ctrl(sx, 0.0).unwrap();
    sim.set_ctrl(sy, offset_y_m).unwrap();
    sim.set_ctrl(syaw, yaw).unwrap();
    sim.set_ctrl(push, -push_n).unwrap();
    sim.refresh().unwrap();
    let steps = (secs / sim.timestep_s()).round() as usize;
    let mut min_z = f64::INFINITY;
    for _ in 0..steps {
        sim.step().expect("step");
        min_z = min_z.min(sim.joint_position(jz).unwrap());
    }
    let warnings = sim.take_warnings();
    assert!(warnings.is_empty(), "MuJoCo warnings: {warnings:?}");
    let z = sim.joint_position(jz).unwrap();
    Outcome { final_depth_m: CAVITY_DEPTH_M - z, max_penetration_z_m: -min_z }
}

const FULL: f64 = 0.95 * CAVITY_DEPTH_M;

#[test]
fn aligned_plug_reaches_full_depth() {
    let o = push_plug(0.0, 0.0, 5.0, 0.6);
    assert!(o.final_depth_m >= FULL, "depth {:.4} mm", o.final_depth_m * 1e3);
    // It rests on the floor without sinking into it by more than 0.1 mm.
    assert!(o.max_penetration_z_m < 1e-4, "sank {:.4} mm into the floor", o.max_penetration_z_m * 1e3);
}

#[test]
fn plug_within_the_lead_in_is_guided_in() {
    // Half of the lateral capture range (clearance + chamfer = 0.7 mm).
    let o = push_plug(0.5 * (CLEARANCE_M + CHAMFER_M), 0.0, 5.0, 0.8);
    assert!(o.final_depth_m >= FULL, "depth {:.4} mm", o.final_depth_m * 1e3);
}

#[test]
fn plug_offset_by_one_millimetre_stops_on_the_rim() {
    for sign in [1.0, -1.0] {
        let o = push_plug(sign * 0.001, 0.0, 5.0, 0.8);
        assert!(o.final_depth_m < 0.0005, "offset {sign} mm went {:.4} mm deep", o.final_depth_m * 1e3);
    }
}

#[test]
fn plug_rotated_by_five_degrees_stops_on_the_rim() {
    for sign in [1.0, -1.0] {
        let o = push_plug(0.0, sign * 5.0, 5.0, 0.8);
        assert!(o.final_depth_m < 0.0005, "yaw {sign}x5 deg went {:.4} mm deep", o.final_depth_m * 1e3);
    }
}

#[test]
fn plug_rotated_by_one_degree_slides_in() {
    let o = push_plug(0.0, 1.0, 5.0, 0.8);
    assert!(o.final_depth_m >= FULL, "depth {:.4} mm", o.final_depth_m * 1e3);
}

#[test]
fn lateral_capture_range_matches_the_paper_tolerance() {
    // Capture range = clearance + chamfer = 0.7 mm (paper, Section VI-C).
    let inside = push_plug(0.6e-3, 0.0, 5.0, 0.8);
    let outside = push_plug(0.8e-3, 0.0, 5.0, 0.8);
    assert!(inside.final_depth_m >= FULL, "0.6 mm offset: {:.3} mm deep", inside.final_depth_m * 1e3);
    assert!(outside.final_depth_m < 0.0005, "0.8 mm offset: {:.3} mm deep", outside.final_depth_m * 1e3);
}

/// The tolerance map of models/cubesat/README.md, probe by probe: for each yaw (rows) how many of
/// the offsets 0, 0.2, 0.4, 0.6, 0.7, 0.75, 0.8, 1.0 mm, from the first, reach full depth; every
/// other probe stops on the rim. The README's table is this test's measurement; a model change
/// that moves a cell fails here, with the whole measured map in the message.
#[test]
fn the_tolerance_map_is_the_models_readme_table() {
    const OFFSETS_MM: [f64; 8] = [0.0, 0.2, 0.4, 0.6, 0.7, 0.75, 0.8, 1.0];
    const ROWS: [(f64, usize); 8] = [(0.0, 6), (1.0, 3), (2.0, 2), (2.5, 2), (3.0, 1), (3.5, 0), (4.0, 0), (5.0, 0)];
    let mut map = String::from("yaw_deg: depth_mm per offset\n");
    let mut wrong = Vec::new();
    for (yaw, inserted) in ROWS {
        map.push_str(&format!("{yaw:.1}:"));
        for (i, off) in OFFSETS_MM.iter().enumerate() {
            let depth_m = push_plug(off * 1e-3, yaw, 5.0, 0.8).final_depth_m;
            map.push_str(&format!(" {:.3}", depth_m * 1e3));
            let (full, rim) = (depth_m >= FULL, depth_m < 0.0005);
            if (i < inserted && !full) || (i >= inserted && !rim) {
                wrong.push(format!("yaw {yaw}°, offset {off} mm: {:.3} mm deep", depth_m * 1e3));
            }
        }
        map.push('\n');
    }
    assert!(wrong.is_empty(), "cells unlike the README's table: {wrong:?}\n{map}");
}

#[test]
fn contact_force_between_plug_and_backplane_balances_the_push() {
    let mut sim = Sim::load(vfbench_sim::repo_root().join("scenes/plug_socket_probe.xml")).unwrap();
    let plug = sim.body("probe_plug").unwrap();
    let board = sim.body("backplane").unwrap();
    let pair = sim.watch_contacts(plug, board).unwrap();
    let jz = sim.joint("probe_z").unwrap();
    sim.set_joint_position(jz, 0.001).unwrap();
    let push = sim.actuator("probe_push").unwrap();
    sim.set_ctrl(push, -5.0).unwrap();
    sim.refresh().unwrap();
    for _ in 0..500 {
        sim.step().unwrap();
    }
    let reading = sim.contact(pair).unwrap();
    // At rest on the floor: the contacts carry the 5 N push plus the plug's weight (0.05 kg).
    let expected = 5.0 + 0.05 * 9.81;
    assert!(reading.count > 0);
    assert!((reading.net_force_n - expected).abs() < 0.05, "net contact force {:.3} N, expected {expected:.3}", reading.net_force_n);
    // The plug sits in socket F: a pair with socket A reads nothing, one with F all of it.
    let socket_a = sim.body("socket_A").unwrap();
    let socket_f = sim.body("socket_F").unwrap();
    let pair_a = sim.watch_contacts(plug, socket_a).unwrap();
    let pair_f = sim.watch_contacts(plug, socket_f).unwrap();
    sim.step().unwrap();
    assert_eq!(sim.contact(pair_a).unwrap().count, 0);
    assert!((sim.contact(pair_f).unwrap().net_force_n - sim.contact(pair).unwrap().net_force_n).abs() < 1e-9);
}
