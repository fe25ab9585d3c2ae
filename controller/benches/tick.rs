//! Criterion benchmarks of one controller tick and its stages, plus a worst-case scan.
//! Run: `cargo bench -p vfbench-controller --bench tick`. Figures are recorded in
//! results/bench/controller.md.

// criterion's macros define the benchmark group's public function without a doc.
#![allow(missing_docs)]
// A test or benchmark: its failure is its panic.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use std::hint::black_box;
use std::time::Instant;

use criterion::{criterion_group, Criterion};
use nalgebra::Vector3;
use vfbench_controller::fixture::{ControllerParams, VirtualFixtureController};
use vfbench_controller::gaussian::Gaussian;
use vfbench_controller::manifold::{Cov6, Pose, Quat};
use vfbench_controller::moe::{MoeParams, VisualServoingMoe};
use vfbench_controller::poe::{product_of_experts, WrenchExpert, POE_EPSILON};
use vfbench_controller::stiffness::{variable_stiffness, StiffnessParams};
use vfbench_controller::trajectory::TrajectoryFixture;

fn down() -> Quat {
    Quat::from_axis_angle(&Vector3::x(), std::f64::consts::PI)
}

fn experts(n: usize) -> Vec<Gaussian> {
    (0..n)
        .map(|i| {
            let yaw = if i % 3 == 1 { std::f64::consts::PI } else { 0.0 };
            let q = Quat::from_axis_angle(&Vector3::z(), yaw) * down();
            Gaussian::new(Pose::new(Vector3::new(0.03 * (i % 4) as f64, 0.024 * (i / 4) as f64, 0.0), q), Cov6::identity() * 1e-7)
        })
        .collect()
}

fn trajectory() -> TrajectoryFixture {
    TrajectoryFixture::from_samples(
        (0..100)
            .map(|i| Gaussian::new(Pose::new(Vector3::new(0.0, 0.0, 0.3 - 0.003 * i as f64), down()), Cov6::identity() * 1e-4))
            .collect(),
    )
    .unwrap()
}

fn x_ee() -> Pose {
    Pose::new(Vector3::new(0.012, 0.01, 0.05), down())
}

fn benches(c: &mut Criterion) {
    let ctl = VirtualFixtureController::new(ControllerParams::default()).unwrap();
    let target = Pose::new(Vector3::zeros(), down());
    let traj = trajectory();
    let x = x_ee();
    for n in [1usize, 6, 16] {
        let ex = experts(n);
        c.bench_function(&format!("tick: MoE {n} experts + stiffness (P=1)"), |b| {
            b.iter(|| ctl.tick(black_box(&x), black_box(&ex), Some(&target), None).unwrap())
        });
        c.bench_function(&format!("tick: MoE {n} experts + trajectory + PoE (P=2)"), |b| {
            b.iter(|| ctl.tick(black_box(&x), black_box(&ex), Some(&target), Some(&traj)).unwrap())
        });
        // The trial's path: the experts checked once per camera frame, not per tick.
        let mut checked = vfbench_controller::fixture::CheckedExperts::new();
        checked.replace(ex.iter().copied());
        c.bench_function(&format!("tick_checked: MoE {n} experts + trajectory + PoE (P=2)"), |b| {
            b.iter(|| ctl.tick_checked(black_box(&x), black_box(&checked), Some(&target), Some(&traj)).unwrap())
        });
    }
    let mut checked6 = vfbench_controller::fixture::CheckedExperts::new();
    c.bench_function("check 6 experts (CheckedExperts::replace, once per camera frame)", |b| {
        b.iter(|| checked6.replace(black_box(experts(6))))
    });
    let moe = VisualServoingMoe::new(MoeParams::default()).unwrap();
    let ex6 = experts(6);
    c.bench_function("stage: MoE (7)-(10), 6 experts", |b| b.iter(|| moe.evaluate(black_box(&x), black_box(&ex6), Some(&target)).unwrap()));
    c.bench_function("stage: trajectory expert, D = 100", |b| b.iter(|| traj.expert(black_box(&x)).unwrap()));
    let cov = Cov6::identity() * 1e-6;
    c.bench_function("stage: variable stiffness (11)", |b| {
        b.iter(|| variable_stiffness(black_box(&cov), &StiffnessParams::default(), POE_EPSILON).unwrap())
    });
    let we = [
        WrenchExpert { wrench: nalgebra::Vector6::repeat(1.0), cov },
        WrenchExpert { wrench: nalgebra::Vector6::repeat(-1.0), cov: cov * 1e4 },
    ];
    c.bench_function("stage: PoE (16), 2 experts", |b| b.iter(|| product_of_experts(black_box(&we), POE_EPSILON).unwrap()));
}

/// Median, 99th percentile and maximum of single ticks (Instant overhead ≈ 20–30 ns included).
fn worst_case() {
    let ctl = VirtualFixtureController::new(ControllerParams::default()).unwrap();
    let target = Pose::new(Vector3::zeros(), down());
    let traj = trajectory();
    for n in [1usize, 6, 16] {
        let ex = experts(n);
        let mut times = Vec::with_capacity(200_000);
        for k in 0..200_000 {
            let x = Pose::new(x_ee().position + Vector3::new(0.0, 0.0, 1e-6 * (k % 1000) as f64), down());
            let t = Instant::now();
            black_box(ctl.tick(black_box(&x), black_box(&ex), Some(&target), Some(&traj)).unwrap());
            times.push(t.elapsed().as_nanos() as u64);
        }
        times.sort_unstable();
        println!(
            "worst-case scan, P=2 tick with {n:>2} experts, 200000 ticks: median {:.2} µs, p99 {:.2} µs, p99.99 {:.2} µs, max {:.2} µs",
            times[times.len() / 2] as f64 / 1e3,
            times[times.len() * 99 / 100] as f64 / 1e3,
            times[times.len() * 9999 / 10000] as f64 / 1e3,
            times[times.len() - 1] as f64 / 1e3
        );
    }
}

criterion_group!(group, benches);

fn main() {
    group();
    worst_case();
    Criterion::default().configure_from_args().final_summary();
}
