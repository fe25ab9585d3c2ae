//! The controller tick does not touch the heap (counting global allocator, this test binary only).
//! Allocations are counted per thread: the test harness's other threads (output capture, timers)
//! allocate too, and must not be charged to the tick.

// A test or benchmark: its failure is its panic.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

use nalgebra::Vector3;
use vfbench_controller::fixture::{ControllerParams, VirtualFixtureController};
use vfbench_controller::gaussian::Gaussian;
use vfbench_controller::manifold::{Cov6, Pose, Quat};
use vfbench_controller::trajectory::TrajectoryFixture;

struct Counting;
thread_local! {
    static ALLOCATIONS: Cell<usize> = const { Cell::new(0) };
}

fn allocations() -> usize {
    ALLOCATIONS.with(|c| c.get())
}

// SAFETY: every allocation is the system allocator's; the counter allocates nothing.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        // try_with: the thread-local may already be gone while a thread shuts down.
        let _ = ALLOCATIONS.try_with(|c| c.set(c.get() + 1));
        // SAFETY: the caller's contract for `alloc` is passed on to the system allocator.
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: ptr came from System.alloc above with this layout.
        unsafe { System.dealloc(ptr, layout) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

#[test]
fn tick_allocates_nothing() {
    let down = Quat::from_axis_angle(&Vector3::x(), std::f64::consts::PI);
    let experts: Vec<Gaussian> = (0..6)
        .map(|i| Gaussian::new(Pose::new(Vector3::new(0.03 * (i % 3) as f64, 0.024 * (i / 3) as f64, 0.0), down), Cov6::identity() * 1e-7))
        .collect();
    let traj = TrajectoryFixture::from_samples(
        (0..100).map(|i| Gaussian::new(Pose::new(Vector3::new(0.0, 0.0, 0.3 - 0.003 * i as f64), down), Cov6::identity() * 1e-4)).collect(),
    )
    .unwrap();
    let target = Pose::new(Vector3::zeros(), down);
    let ctl = VirtualFixtureController::new(ControllerParams::default()).unwrap();
    let x_ee = Pose::new(Vector3::new(0.01, 0.01, 0.05), down);
    let _ = ctl.tick(&x_ee, &experts, Some(&target), Some(&traj)).unwrap();
    // The counter works on this thread (so a zero below means something).
    let probe = allocations();
    drop(std::hint::black_box(Box::new(1u64)));
    assert!(allocations() > probe);
    let before = allocations();
    let mut sum = 0.0;
    for k in 0..1000 {
        let x = Pose::new(x_ee.position + Vector3::new(0.0, 0.0, 1e-4 * k as f64), down);
        sum += ctl.tick(&x, &experts, Some(&target), Some(&traj)).unwrap().wrench_world[0];
    }
    let after = allocations();
    assert!(sum.is_finite());
    assert_eq!(after - before, 0, "the tick allocated {} times in 1000 calls", after - before);
}

/// The link's tick (both channels, the coupling, the passivity controllers) allocates nothing
/// once built, over a delay, jitter and bursty loss that keep its ring of packets busy, with the
/// passivity controllers and with wave variables.
#[test]
fn the_link_allocates_nothing_after_construction() {
    use vfbench_controller::link::{BilateralLink, ChannelParams, GilbertElliott, LinkCoupling, PassivityController, WaveParams};
    use vfbench_controller::teleop::{FrameMap, TeleopParams};
    let channel = ChannelParams { delay_s: 0.3, jitter_s: 0.05, loss: GilbertElliott::bursts(0.05, 10.0), ..ChannelParams::IDEAL };
    for coupling in [LinkCoupling::Tdpa(PassivityController::default()), LinkCoupling::Wave(WaveParams::default())] {
        let mut link = BilateralLink::new(channel, channel, coupling, 3).unwrap();
        let (params, frames) = (TeleopParams::default(), FrameMap { remote_from_input: Pose::IDENTITY });
        let before = allocations();
        let mut sum = 0.0;
        for k in 0..3000 {
            let t = k as f64 * 1e-3;
            let x_in = Pose::new(Vector3::new(0.05 * t.sin(), 0.0, 0.2), Quat::IDENTITY);
            let v = nalgebra::Vector6::new(0.05 * t.cos(), 0.0, 0.0, 0.0, 0.0, 0.0);
            link.send_up(t, 1e-3, &frames, &x_in, &v);
            let x_ee = Pose::new(Vector3::new(0.0, 0.0, 0.2), Quat::IDENTITY);
            let (remote, _) =
                link.remote_side(t, 1e-3, &params, &frames, &x_ee, &nalgebra::Vector6::zeros(), &nalgebra::Vector6::zeros()).unwrap();
            let (input, _) = link.input_side(t, 1e-3, &params, &frames, &v);
            sum += remote[0] + input[0];
        }
        let after = allocations();
        assert!(sum.is_finite());
        assert_eq!(after - before, 0, "{coupling:?}: the link allocated {} times in 3000 ticks", after - before);
    }
}

#[test]
fn the_frameworks_tick_pieces_allocate_nothing_after_learning() {
    use nalgebra::{Matrix3, Matrix6};
    use vfbench_controller::framework::{
        coupled_stiffness, double_diagonalisation_damping, CoupledStiffnessParams, DsFixture, Kmp, KmpParams, KmpReference,
        NominalStiffness, StabilizingPolicy, TranslationalNominal,
    };
    let reference = KmpReference {
        inputs: (0..20).map(|i| Vector3::new(0.01 * i as f64, 0.0, 0.1)).collect(),
        means: (0..20).map(|_| Vector3::new(-0.05, 0.0, 0.0)).collect(),
        covariances: (0..20).map(|_| Matrix3::from_diagonal_element(1e-3)).collect(),
    };
    let kmp = Kmp::fit(&reference, KmpParams { length_scale: 0.1, lambda: 0.05, lambda_c: 10.0, alpha: 0.1 }).unwrap();
    let mut ds = DsFixture::new(vec![kmp], StabilizingPolicy { speed_m_per_s: 0.1, variance_m2: 0.05 }, 150.0).unwrap();
    let params = CoupledStiffnessParams {
        nominal: NominalStiffness::uniform(1000.0, 40.0),
        lambda_trans: (1e3, 2.5e3),
        lambda_rot: (1e3, 2.5e3),
        translational_nominal: TranslationalNominal::RotatedAndLimited,
    };
    let precision = Matrix6::from_diagonal_element(2e5);
    let x = Vector3::new(0.05, 0.02, 0.12);
    let path = TrajectoryFixture::from_samples(
        (0..20)
            .map(|i| {
                let p = Pose::new(Vector3::new(0.01 * i as f64, 0.0, 0.1), Quat::IDENTITY);
                Gaussian::new(p, Matrix6::from_diagonal_element(1e-4))
            })
            .collect(),
    )
    .unwrap();
    let x_pose = Pose::new(x, Quat::IDENTITY);
    let before = allocations();
    let (w, _) = ds.wrench(&x, &Vector3::zeros());
    let k = coupled_stiffness(&precision, &params).unwrap();
    let d = double_diagonalisation_damping(&Matrix6::from_diagonal_element(3.0), &k.with_scale_floor(1e-3), 0.7).unwrap();
    let automation = vfbench_controller::framework::automation_wrench(&path, &x_pose, &Vector3::zeros(), 0.05, 150.0).unwrap();
    assert_eq!(allocations(), before, "the DS wrench, the coupled stiffness, its damping and the automation wrench allocated");
    assert!(w.iter().chain(d.iter()).chain(automation.iter()).all(|v| v.is_finite()));
}

#[test]
fn the_cylindrical_fixtures_and_the_arbitration_allocate_nothing_after_learning() {
    use vfbench_controller::framework::{arbitrate, CylindricalChart, CylindricalTrajectory};
    use vfbench_controller::stiffness::StiffnessParams;
    let chart = CylindricalChart::new(Pose::new(Vector3::new(0.5, 0.0, 0.0), Quat::IDENTITY), 0.0);
    // A radial approach in the chart: angle 0, r from 0.3 to 0.1 m, 10 cm up.
    let samples = (0..20)
        .map(|i| Gaussian::new(Pose::new(Vector3::new(0.0, 0.3 - 0.01 * f64::from(i), 0.1), Quat::IDENTITY), Cov6::identity() * 1e-4))
        .collect();
    let m2 = CylindricalTrajectory::new(chart, TrajectoryFixture::from_samples(samples).unwrap()).unwrap();
    let x = Pose::new(Vector3::new(0.7, 0.05, 0.11), Quat::from_axis_angle(&Vector3::z(), 0.2));
    let stiffness = StiffnessParams::default();
    let vs = vfbench_controller::framework::CylindricalVisualServoing {
        world_from_fixture: chart.world_from_fixture,
        gating: vfbench_controller::framework::GeometricGatingParams::test_tube_holder(),
        stiffness,
    };
    let slots: Vec<Gaussian> = (0..8)
        .map(|k| {
            let a = f64::from(k) * 0.785;
            Gaussian::new(Pose::new(Vector3::new(0.5 + 0.08 * a.cos(), 0.08 * a.sin(), 0.0), Quat::IDENTITY), Cov6::identity() * 1e-8)
        })
        .collect();
    let before = allocations();
    let expert = m2.expert(&x, &stiffness, 1e-14).unwrap();
    let visual = vs.expert(&x, &slots, None).unwrap().unwrap();
    let fused = arbitrate(&[expert, visual], 1e-14).unwrap();
    assert_eq!(allocations(), before, "the cylindrical fixtures' experts or the arbitration allocated");
    assert!(fused.is_some_and(|f| f.wrench.iter().all(|v| v.is_finite())));
}
