//! The follow-up's arbitration across manifolds (11)–(16), against computations outside the code
//! under test:
//! - (11) with (13): a fixture's wrench on M2 is minus the gradient of a potential written in M2's
//!   coordinates, and the carried wrench must be minus the gradient of the same potential as a
//!   function of the world pose, taken by central finite differences of the chart conversion;
//! - (12) with (14): M2 tangent samples of a small Gaussian, mapped to the world through the
//!   chart and read in the end effector's tangent space, have the carried covariance (Monte
//!   Carlo, 40 000 samples);
//! - (16): the fused wrench is the minimiser of (15), its gradient zero and every step away
//!   costlier (property test).

// A test or benchmark: its failure is its panic.
#![allow(clippy::unwrap_used, clippy::expect_used)]

mod common;

use common::quat_strategy;
use nalgebra::{Matrix3, Matrix6, Vector3, Vector6};
use proptest::prelude::*;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, StandardNormal};
use vfbench_controller::framework::{arbitrate, cylindrical_jacobian, Circle, CylindricalChart, ManifoldExpert};
use vfbench_controller::manifold::{Cov6, Pose, Quat};

/// The pose after moving for `h` seconds at twist [ṗ (world); ω (body)].
fn moved(x: &Pose, twist: &Vector6<f64>, h: f64) -> Pose {
    let w = Vector3::new(twist[3], twist[4], twist[5]);
    Pose::new(x.position + h * Vector3::new(twist[0], twist[1], twist[2]), x.rotation * Quat::exp(&(w * (0.5 * h))))
}

/// −∇V at x with respect to [ṗ (world); ω (body)], by central differences.
fn minus_gradient(v: &dyn Fn(&Pose) -> f64, x: &Pose) -> Vector6<f64> {
    let h = 1e-6;
    Vector6::from_fn(|i, _| {
        let e = Vector6::from_fn(|j, _| if i == j { 1.0 } else { 0.0 });
        -(v(&moved(x, &e, h)) - v(&moved(x, &e, -h))) / (2.0 * h)
    })
}

/// A world pose at FIXTURE-frame radius 0.05–0.5 m.
fn chart_and_pose() -> impl Strategy<Value = (CylindricalChart, Pose)> {
    ((-1.0f64..1.0, -1.0f64..1.0, -1.0f64..1.0), quat_strategy(), -3.0f64..3.0, (0.05f64..0.5, -3.1f64..3.1, -0.3f64..0.3), quat_strategy())
        .prop_map(|(o, qf, origin, (r, theta, z), q)| {
            let fixture = Pose::new(Vector3::new(o.0, o.1, o.2), qf);
            let local = Pose::new(Vector3::new(r * theta.cos(), r * theta.sin(), z), q);
            (CylindricalChart::new(fixture, origin), fixture.compose(&local))
        })
}

fn expert_at(chart: &CylindricalChart, x: &Pose, wrench: Vector6<f64>) -> ManifoldExpert {
    ManifoldExpert {
        wrench,
        cov: Cov6::identity(),
        jacobian: cylindrical_jacobian(&chart.fixture_from_world(x)),
        world_from_fixture: chart.world_from_fixture.rotation,
    }
}

proptest! {
    /// (11), (13): a quadratic potential in (θ, r, z) about a point a, with a full stiffness.
    #[test]
    fn the_carried_wrench_of_a_cylindrical_spring_is_the_gradient_of_its_potential(
        (chart, x) in chart_and_pose(), k in proptest::collection::vec(-1.0f64..1.0, 9), a in (-0.5f64..0.5, 0.0f64..0.5, -0.3f64..0.3),
    ) {
        let m = Matrix3::from_column_slice(&k);
        let k = m * m.transpose() + Matrix3::identity();
        let a = Vector3::new(a.0, a.1, a.2);
        // The chart's angle read from a, so that V is smooth at x: (θ − θ_a, r − r_a, z − z_a).
        let offset = |p: &Pose| {
            let c = chart.chart_pose(p).position;
            Vector3::new(Circle::from_angle(a.x).log(&Circle::from_angle(c.x)), c.y - a.y, c.z - a.z)
        };
        let v = |p: &Pose| 0.5 * offset(p).dot(&(k * offset(p)));
        let f = -k * offset(&x);
        let carried = expert_at(&chart, &x, Vector6::new(f.x, f.y, f.z, 0.0, 0.0, 0.0)).to_world().unwrap().wrench;
        let fd = minus_gradient(&v, &x);
        prop_assert!((carried - fd).norm() < 1e-5 * (1.0 + fd.norm()), "carried {carried}, finite difference {fd}");
    }

    /// (11), (13) through the coupling block J_ωx: V = k (R(q_M2) x̂) · ŷ, whose body-frame
    /// gradient is k x̂ × (R(q_M2)ᵀ ŷ), so the M2 wrench is its negative.
    #[test]
    fn the_carried_wrench_of_an_orientation_potential_on_m2_is_its_gradient((chart, x) in chart_and_pose(), k in 0.1f64..10.0) {
        let v = |p: &Pose| k * chart.chart_pose(p).rotation.rotate(&Vector3::x()).dot(&Vector3::y());
        let r_m2 = chart.chart_pose(&x).rotation.to_rotation_matrix();
        let tau = -k * Vector3::x().cross(&(r_m2.transpose() * Vector3::y()));
        let carried = expert_at(&chart, &x, Vector6::new(0.0, 0.0, 0.0, tau.x, tau.y, tau.z)).to_world().unwrap().wrench;
        let fd = minus_gradient(&v, &x);
        prop_assert!((carried - fd).norm() < 1e-5 * (1.0 + fd.norm()), "carried {carried}, finite difference {fd}");
    }

    /// (16) minimises (15): Σ_i Σ_i⁻¹ (ŵ − μ_i) = 0, and any step away raises the cost.
    #[test]
    fn the_arbitrated_wrench_minimises_the_weighted_sum_of_squares(
        (chart, x) in chart_and_pose(),
        entries in proptest::collection::vec(-1.0f64..1.0, 3 * 36 + 3 * 6),
        steps in proptest::collection::vec(-1.0f64..1.0, 6 * 5),
    ) {
        let j = cylindrical_jacobian(&chart.fixture_from_world(&x));
        let experts: Vec<ManifoldExpert> = (0..3)
            .map(|i| {
                let a = Matrix6::from_column_slice(&entries[36 * i..36 * (i + 1)]);
                let w = Vector6::from_column_slice(&entries[108 + 6 * i..108 + 6 * (i + 1)]);
                // The first two on M2, the third already Cartesian (J = I, world frame).
                let (jacobian, world_from_fixture) = if i < 2 { (j, chart.world_from_fixture.rotation) } else { (Matrix6::identity(), Quat::IDENTITY) };
                ManifoldExpert { wrench: 10.0 * w, cov: a * a.transpose() + 0.1 * Matrix6::identity(), jacobian, world_from_fixture }
            })
            .collect();
        let fused = arbitrate(&experts, 0.0).unwrap().unwrap().wrench;
        let carried: Vec<_> = experts.iter().map(|e| e.to_world().unwrap()).collect();
        let precisions: Vec<Matrix6<f64>> = carried.iter().map(|c| c.cov.try_inverse().unwrap()).collect();
        let cost = |w: &Vector6<f64>| carried.iter().zip(&precisions).map(|(c, p)| (w - c.wrench).dot(&(p * (w - c.wrench)))).sum::<f64>();
        let gradient: Vector6<f64> = carried.iter().zip(&precisions).map(|(c, p)| p * (fused - c.wrench)).sum();
        let scale: f64 = carried.iter().zip(&precisions).map(|(c, p)| (p * c.wrench).norm()).sum();
        prop_assert!(gradient.norm() < 1e-9 * (1.0 + scale), "gradient {gradient}");
        for s in steps.chunks(6) {
            prop_assert!(cost(&(fused + 1e-3 * Vector6::from_column_slice(s))) >= cost(&fused));
        }
    }
}

/// (12), (14): a Gaussian on M2 at x, sampled, each sample taken to the world by the chart and
/// read as Log_x; the samples' covariance is the carried one (within the sampling error and the
/// linearisation's, a few per cent at these sizes).
#[test]
fn the_carried_covariance_is_that_of_m2_samples_seen_from_the_end_effector() {
    let fixture = Pose::new(Vector3::new(0.5, -0.1, 0.2), Quat::from_axis_angle(&Vector3::new(0.2, -0.4, 1.0), 0.7));
    let chart = CylindricalChart::new(fixture, 0.3);
    let local =
        Pose::new(Vector3::new(0.2 * 0.5f64.cos(), 0.2 * 0.5f64.sin(), 0.05), Quat::from_axis_angle(&Vector3::new(1.0, 0.3, -0.2), 1.1));
    let x = fixture.compose(&local);
    let c = chart.chart_pose(&x);
    // Angle sd 10 mrad (2 mm at 0.2 m), r and z 1–2 mm, rotations (half angle) 2–4 mrad,
    // correlated: θ with the rotation about z, r with z.
    let mut cov = Cov6::from_diagonal(&Vector6::new(1e-4, 1e-6, 4e-6, 4e-6, 9e-6, 1.6e-5));
    cov[(0, 5)] = 0.5 * (1e-4f64 * 1.6e-5).sqrt();
    cov[(5, 0)] = cov[(0, 5)];
    cov[(1, 2)] = -0.3 * (1e-6f64 * 4e-6).sqrt();
    cov[(2, 1)] = cov[(1, 2)];
    let expert = ManifoldExpert {
        wrench: Vector6::zeros(),
        cov,
        jacobian: cylindrical_jacobian(&chart.fixture_from_world(&x)),
        world_from_fixture: fixture.rotation,
    };
    let carried = expert.to_world().unwrap().cov;
    let l = cov.cholesky().unwrap().l();
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    let n = 40_000;
    let mut sum = Cov6::zeros();
    for _ in 0..n {
        let z = Vector6::from_fn(|_, _| StandardNormal.sample(&mut rng));
        let u = x.log(&chart.world_pose(&c.exp(&(l * z))));
        sum += u * u.transpose();
    }
    let sampled = sum / n as f64;
    // Compared in the carried covariance's own metric: ‖Σ_c^(−½) Σ_s Σ_c^(−½) − I‖.
    let w = carried.cholesky().unwrap().l().try_inverse().unwrap();
    let whitened = w * sampled * w.transpose() - Matrix6::identity();
    assert!(whitened.norm() < 0.05, "whitened difference {whitened}\ncarried {carried}\nsampled {sampled}");
}
