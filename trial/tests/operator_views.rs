//! The operator v3's perception ([`PerceptionMode::ConsoleViews`]) on the plant of
//! `tests/operator.rs` (a 1 kg handle, the tool following it exactly), placed in the study's
//! scene so that the console's views are the real ones: the person perceives only through the
//! readings of the perception stage (`console::ConsoleStage`), the hand and the felt force.
//!
//! - it aligns and inserts on its readings alone;
//! - its decisions do not change when the simulator poses outside its senses (the socket's
//!   true pose, the remote tool's pose) are perturbed, and do change when a reading does.

// A test or benchmark: its failure is its panic.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use nalgebra::{Vector3, Vector6};
use vfbench_controller::manifold::Pose;
use vfbench_sim::models::cubesat;
use vfbench_sim::Sim;
use vfbench_trial::console::{view_geometry, ConsoleStage};
use vfbench_trial::geometry::{socket_insertion_pose, to_isometry};
use vfbench_trial::operator::vision::{ViewGeometry, Viewer};
use vfbench_trial::operator::{Calibration, MotorModel, Operator, Participant, PerceptionMode, Phase, Population, Senses};
use vfbench_trial::seeds::{self, Stream};

const DT_S: f64 = 1e-3;

fn geometry() -> ViewGeometry {
    let mut sim = Sim::load(vfbench_sim::default_scene_path()).unwrap();
    sim.reset_to_keyframe("home").unwrap();
    sim.refresh().unwrap();
    let arm = sim.arm("remote_").unwrap();
    view_geometry(&sim, arm.ee_site(), [640, 480], Viewer::default()).unwrap()
}

/// What a run is given: the true socket (what the stage renders), and what the senses are
/// handed besides the readings (which the person must not use).
struct Setup {
    socket_truth: Pose,
    senses_truth: Pose,
    remote_ee_offset_m: Vector3<f64>,
    /// The calibrated look dwell (s; 0 in the uncalibrated operator).
    look_dwell_s: f64,
}

struct Run {
    wrenches: Vec<Vector6<f64>>,
    operator: Operator,
    final_tool: Pose,
    /// When each look's image arrived (`Operator::last_look_s` as it changed).
    look_times_s: Vec<f64>,
}

fn run(seed: u64, geometry: &ViewGeometry, setup: &Setup) -> Run {
    let layout = socket_insertion_pose(&cubesat::socket('F').unwrap());
    let participant = Participant {
        look_dwell_s: setup.look_dwell_s,
        ..Participant::sample(
            &mut seeds::rng(seed, Stream::Participant),
            &MotorModel::FittedFitts.law(Calibration::default().fitts_b_s_per_bit, 0.0),
            &Population::default(),
        )
    };
    let mut stage = ConsoleStage::new(*geometry, to_isometry(&setup.socket_truth), seeds::rng(seed, Stream::Eyes));
    let mut operator = Operator::new(participant, Pose::IDENTITY, seeds::stream_seed(seed, Stream::Operator))
        .with_console_views(stage.believed_geometry(), 0.0);
    assert_eq!(operator.perception_mode(), PerceptionMode::ConsoleViews);
    // The plant starts from the same place whatever the stage shows.
    let s0 = truth();
    let mut x = Vector3::new(s0.position.x + 0.02, s0.position.y - 0.01, cubesat::BOARD_TOP_Z_M + 0.08);
    let mut v = Vector3::zeros();
    let mut wrenches = Vec::new();
    let mut look_times_s = Vec::new();
    for step in 0..60_000 {
        let t = step as f64 * DT_S;
        let tool = Pose::new(x, s0.rotation);
        stage.observe(t, to_isometry(&tool));
        let decoy_tool = Pose::new(x + setup.remote_ee_offset_m, s0.rotation);
        let twist = Vector6::new(v.x, v.y, v.z, 0.0, 0.0, 0.0);
        let w = operator.act(&mut Senses {
            time_s: t,
            dt_s: DT_S,
            target_truth: &setup.senses_truth,
            target_layout: &layout,
            eyes: Some(&mut stage),
            board_z_m: cubesat::BOARD_TOP_Z_M,
            remote_ee: &decoy_tool,
            input_ee: &tool,
            input_twist: &twist,
            felt_wrench: &Vector6::zeros(),
        });
        wrenches.push(w);
        if let Some(t_look) = operator.last_look_s() {
            if look_times_s.last() != Some(&t_look) {
                look_times_s.push(t_look);
            }
        }
        if operator.phase == Phase::Holding {
            break;
        }
        let force = Vector3::new(w[0], w[1], w[2]) - v * 20.0;
        v += force * DT_S;
        x += v * DT_S;
    }
    Run { wrenches, operator, final_tool: Pose::new(x, s0.rotation), look_times_s }
}

fn truth() -> Pose {
    socket_insertion_pose(&cubesat::socket('F').unwrap())
}

#[test]
fn the_operator_inserts_on_the_readings_of_the_views() {
    let geometry = geometry();
    for seed in 1..=4 {
        let setup = Setup { socket_truth: truth(), senses_truth: truth(), remote_ee_offset_m: Vector3::zeros(), look_dwell_s: 0.0 };
        let r = run(seed, &geometry, &setup);
        assert_eq!(r.operator.phase, Phase::Holding, "seed {seed}: {:?} after {} ms", r.operator.phase, r.wrenches.len());
        let lateral = (r.final_tool.position - truth().position).xy().norm();
        // The plant has no socket to guide the plug: what is left is the person's own error,
        // mostly the misjudged perspective (15 mm × tan 3° = 0.8 mm at one SD).
        assert!(lateral < 3e-3, "seed {seed}: {:.2} mm from the socket's axis", lateral * 1e3);
        assert!(r.operator.work().looks >= 2, "seed {seed}: {:?}", r.operator.work());
    }
}

#[test]
fn only_the_readings_reach_the_decisions() {
    let geometry = geometry();
    for seed in [3, 8] {
        let plain = run(
            seed,
            &geometry,
            &Setup { socket_truth: truth(), senses_truth: truth(), remote_ee_offset_m: Vector3::zeros(), look_dwell_s: 0.0 },
        );
        // The socket's true pose handed to the senses and the remote tool's pose, both wrong by
        // millimetres: the error model would act on them; the console-views operator must not.
        let mut moved = truth();
        moved.position += Vector3::new(0.004, -0.003, 0.002);
        let decoys = run(
            seed,
            &geometry,
            &Setup { socket_truth: truth(), senses_truth: moved, remote_ee_offset_m: Vector3::new(0.007, 0.002, -0.01), look_dwell_s: 0.0 },
        );
        assert_eq!(plain.wrenches, decoys.wrenches, "seed {seed}: a pose outside the senses changed what the hand did");
        // The socket the views show moved by 0.5 mm: the readings change, and so do the acts.
        let mut shifted = truth();
        shifted.position.x += 0.0005;
        let seen_elsewhere = run(
            seed,
            &geometry,
            &Setup { socket_truth: shifted, senses_truth: truth(), remote_ee_offset_m: Vector3::zeros(), look_dwell_s: 0.0 },
        );
        assert_ne!(plain.wrenches, seen_elsewhere.wrenches, "seed {seed}: the readings did not reach the decisions");
    }
}

#[test]
fn the_calibrated_dwell_spaces_every_look_by_a_fixation_plus_the_dwell() {
    let geometry = geometry();
    let seed = 2;
    let setup =
        |dwell: f64| Setup { socket_truth: truth(), senses_truth: truth(), remote_ee_offset_m: Vector3::zeros(), look_dwell_s: dwell };
    let (plain, dwelling) = (run(seed, &geometry, &setup(0.0)), run(seed, &geometry, &setup(0.6)));
    let fixation_s = plain.operator.participant.fixation_s;
    let min_gap = |r: &Run| r.look_times_s.windows(2).map(|w| w[1] - w[0]).fold(f64::INFINITY, f64::min);
    assert!(plain.look_times_s.len() >= 3 && dwelling.look_times_s.len() >= 3);
    // Without the dwell the closest looks are a fixation apart; with it, a fixation plus 0.6 s
    // (the ticks are 1 ms: a gap may be a tick longer).
    assert!((min_gap(&plain) - fixation_s).abs() < 2e-3, "{} against {fixation_s}", min_gap(&plain));
    assert!((min_gap(&dwelling) - (fixation_s + 0.6)).abs() < 2e-3, "{} against {}", min_gap(&dwelling), fixation_s + 0.6);
    assert_eq!(dwelling.operator.phase, Phase::Holding);
}
