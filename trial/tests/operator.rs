//! The simulated operator on a plant simple enough to reason about: the handle is a 1 kg mass
//! with 20 N·s/m of damping and the tool follows it exactly (a perfect 1:1 coupling); a
//! "fixture" is a lateral spring towards an attractor, felt by the hand. No MuJoCo: these tests
//! isolate what the person does from what the robot does.
//!
//! - the operator reads the socket's true pose only inside its looks: swapping the truth after
//!   the last look changes nothing it does, swapping it before does;
//! - a fixture that holds the tool on the socket shortens the alignment; one that pulls it 3 mm
//!   away lengthens it;
//! - every look and sub-movement is counted, and the same seed gives the same person and acts.

// A test or benchmark: its failure is its panic.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use nalgebra::{Vector2, Vector3, Vector6};
use vfbench_controller::manifold::{Pose, Quat};
use vfbench_trial::operator::{Calibration, MotorModel, Operator, Participant, Phase, Senses};
use vfbench_trial::seeds::{self, Stream};

const DT_S: f64 = 1e-3;
const BOARD_Z_M: f64 = 0.0;

fn socket() -> Pose {
    Pose::new(Vector3::new(0.01, -0.02, BOARD_Z_M - 0.005), Quat::IDENTITY)
}

/// A lateral spring on the tool towards `attractor` (N/m), saturated at 3 N.
#[derive(Clone, Copy)]
struct Fixture {
    attractor_xy_m: Vector2<f64>,
    stiffness_n_per_m: f64,
}

impl Fixture {
    fn force(&self, tool: &Vector3<f64>) -> Vector3<f64> {
        let f = (self.attractor_xy_m - tool.xy()) * self.stiffness_n_per_m;
        let f = if f.norm() > 3.0 { f * (3.0 / f.norm()) } else { f };
        Vector3::new(f.x, f.y, 0.0)
    }
}

struct Run {
    wrenches: Vec<Vector6<f64>>,
    /// (phase, seconds spent in it) in order.
    phases: Vec<(Phase, f64)>,
    operator: Operator,
}

impl Run {
    fn time_in(&self, phase: Phase) -> f64 {
        self.phases.iter().filter(|(p, _)| *p == phase).map(|(_, t)| t).sum()
    }
}

/// Runs the operator from 8 cm above the board (offset 2 cm) until it holds the plug in the
/// socket or 40 s pass. `truth_at(t)` is the socket's true pose at time t.
fn run(seed: u64, fixture: Option<Fixture>, truth_at: impl Fn(f64) -> Pose) -> Run {
    let participant = Participant::sample(
        &mut seeds::rng(seed, Stream::Participant),
        &MotorModel::FittedFitts.law(Calibration::default().fitts_b_s_per_bit, 0.0),
        &vfbench_trial::operator::Population::default(),
    );
    let mut operator = Operator::new(participant, Pose::IDENTITY, seeds::stream_seed(seed, Stream::Operator));
    let s0 = socket();
    let mut x = Vector3::new(s0.position.x + 0.02, s0.position.y - 0.01, BOARD_Z_M + 0.08);
    let mut v = Vector3::zeros();
    let mut wrenches = Vec::new();
    let mut phases: Vec<(Phase, f64)> = Vec::new();
    for step in 0..40_000 {
        let t = step as f64 * DT_S;
        let truth = truth_at(t);
        let tool = Pose::new(x, s0.rotation);
        let twist = Vector6::new(v.x, v.y, v.z, 0.0, 0.0, 0.0);
        let f_fix = fixture.map(|f| f.force(&x)).unwrap_or_else(Vector3::zeros);
        let felt = Vector6::new(f_fix.x, f_fix.y, f_fix.z, 0.0, 0.0, 0.0);
        let w = operator.act(&mut Senses {
            time_s: t,
            dt_s: DT_S,
            target_truth: &truth,
            target_layout: &s0,
            eyes: None,
            board_z_m: BOARD_Z_M,
            remote_ee: &tool,
            input_ee: &tool,
            input_twist: &twist,
            felt_wrench: &felt,
        });
        wrenches.push(w);
        match phases.last_mut() {
            Some((p, d)) if *p == operator.phase => *d += DT_S,
            _ => phases.push((operator.phase, DT_S)),
        }
        if operator.phase == Phase::Holding {
            break;
        }
        // The handle: 1 kg, 20 N·s/m, pushed by the hand and the fixture (semi-implicit Euler).
        let force = Vector3::new(w[0], w[1], w[2]) + f_fix - v * 20.0;
        v += force * DT_S;
        x += v * DT_S;
    }
    Run { wrenches, phases, operator }
}

#[test]
fn the_operator_follows_its_perception_not_the_truth() {
    for seed in 1..=4 {
        let truth = |_t: f64| socket();
        let a = run(seed, None, truth);
        assert_eq!(a.operator.phase, Phase::Holding, "seed {seed}: {:?}", a.phases);
        let last_look = a.operator.last_look_s().expect("the operator looked");
        let work = a.operator.work();
        assert!(work.looks >= 2 && work.alignments == 1, "{work:?}");
        // The socket jumps 5 mm and turns 20° just after the last look: nothing changes.
        let moved = Pose::new(socket().position + Vector3::new(0.005, 0.0, 0.002), Quat::from_axis_angle(&Vector3::z(), 0.35));
        let b = run(seed, None, |t| if t > last_look + 1e-4 { moved } else { socket() });
        assert_eq!(a.wrenches, b.wrenches, "seed {seed}: the operator read the truth after its last look at {last_look} s");
        // The same jump before the last look is seen (the test can fail).
        let c = run(seed, None, |t| if t > last_look - 0.5 { moved } else { socket() });
        assert_ne!(a.wrenches, c.wrenches, "seed {seed}");
    }
}

#[test]
fn an_aligning_fixture_shortens_the_alignment_and_a_wrong_one_lengthens_it() {
    let s = socket().position.xy();
    let aligning = Fixture { attractor_xy_m: s, stiffness_n_per_m: 2000.0 };
    let wrong = Fixture { attractor_xy_m: s + Vector2::new(0.003, 0.0), stiffness_n_per_m: 2000.0 };
    let seeds: Vec<u64> = (1..=16).collect();
    let mean = |xs: &[f64]| xs.iter().sum::<f64>() / xs.len() as f64;
    let mut align = [Vec::new(), Vec::new(), Vec::new()];
    let mut submovements = [0u32; 3];
    for &seed in &seeds {
        for (k, fixture) in [None, Some(aligning), Some(wrong)].into_iter().enumerate() {
            let r = run(seed, fixture, |_| socket());
            align[k].push(r.time_in(Phase::Align));
            submovements[k] += r.operator.work().submovements;
        }
    }
    let (none, with, against) = (mean(&align[0]), mean(&align[1]), mean(&align[2]));
    eprintln!("alignment mean s: none {none:.2}, aligning {with:.2}, wrong {against:.2}; sub-movements {submovements:?}");
    assert!(with < 0.8 * none, "aligning {with:.2} s vs none {none:.2} s");
    assert!(against > none, "wrong {against:.2} s vs none {none:.2} s");
    assert!(submovements[1] < submovements[0] && submovements[2] > submovements[0], "{submovements:?}");
}

#[test]
fn the_same_seed_is_the_same_person_doing_the_same_thing() {
    let a = run(7, None, |_| socket());
    let b = run(7, None, |_| socket());
    assert_eq!(a.wrenches, b.wrenches);
    assert_eq!(a.operator.participant, b.operator.participant);
    let c = run(8, None, |_| socket());
    assert_ne!(a.operator.participant, c.operator.participant);
}
