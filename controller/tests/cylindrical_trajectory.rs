//! A trajectory fixture learnt on the cylindrical manifold M2 against the same demonstrations
//! learnt on M1: the follow-up's VIII-G claim that a fixture on M2 centred on an object lets the
//! operator approach it from any demonstrated angle while keeping the gripper pointed at it.
//!
//! The demonstrations are constructed, so what the fixture must do is known outside the code
//! under test: three straight radial approaches towards a vertical axis, from −0.6, 0 and
//! +0.6 rad, each with the gripper pointing at the axis, with 0.3 mm and 1 mrad of noise. The
//! stiffness rule is the RA-L paper's (11) with its κ = 3e3 and η = 1e-6 on both manifolds, so
//! a DoF gets stiffness only if the demonstrations agree on it to about a millimetre or a
//! milliradian.

// A test or benchmark: its failure is its panic.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use nalgebra::{Matrix6, Vector3, Vector6};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, Normal};
use vfbench_controller::error::ControllerError;
use vfbench_controller::fixture::fixture_wrench_tangent;
use vfbench_controller::framework::{CylindricalChart, CylindricalTrajectory};
use vfbench_controller::gmm::{EmSettings, Gmm, TimedPose};
use vfbench_controller::manifold::{transport_cov, Pose, Quat};
use vfbench_controller::mixture::MeanSettings;
use vfbench_controller::stiffness::{variable_stiffness, StiffnessParams, StiffnessRule};
use vfbench_controller::trajectory::TrajectoryFixture;

/// The FIXTURE frame: the object's axis at (0.6, 0.1, 0) in the world, turned 0.5 rad in yaw.
fn object() -> Pose {
    Pose::new(Vector3::new(0.6, 0.1, 0.0), Quat::from_axis_angle(&Vector3::z(), 0.5))
}

/// The gripper's orientation at angle θ about the axis, pointing at it (its z axis along −r̂).
fn pointing(theta: f64) -> Quat {
    let at_zero = Quat::from_axis_angle(&Vector3::y(), -std::f64::consts::FRAC_PI_2);
    object().rotation * Quat::from_axis_angle(&Vector3::z(), theta) * at_zero
}

/// The world pose at FIXTURE angle θ, radius r, height z, pointing at the axis.
fn at(theta: f64, r: f64, z: f64) -> Pose {
    Pose::new(object().compose(&Pose::new(Vector3::new(r * theta.cos(), r * theta.sin(), z), Quat::IDENTITY)).position, pointing(theta))
}

fn demonstrations() -> Vec<TimedPose> {
    let mut rng = ChaCha8Rng::seed_from_u64(11);
    let (mm, mrad) = (Normal::new(0.0, 3e-4).unwrap(), Normal::new(0.0, 1e-3).unwrap());
    let mut data = Vec::new();
    for theta in [-0.6, 0.0, 0.6] {
        for i in 0..60 {
            let t = f64::from(i) / 59.0;
            let x = at(theta, 0.30 - 0.18 * t + mm.sample(&mut rng), 0.10 + mm.sample(&mut rng));
            let noise = Vector3::new(mrad.sample(&mut rng), mrad.sample(&mut rng), mrad.sample(&mut rng));
            data.push(TimedPose { t, pose: Pose::new(x.position, x.rotation * Quat::exp(&(0.5 * noise))) });
        }
    }
    data
}

/// The RA-L paper's (11) with its κ and η, no zero row; on M2 the angle's stiffness is
/// 1500 N/m at the 0.2 m radius, (0.2 m)² · 1500 N/m = 60 N·m/rad.
fn stiffness(angle_n_m_per_rad: Option<f64>) -> StiffnessParams {
    let first = angle_n_m_per_rad.unwrap_or(1500.0);
    StiffnessParams {
        k_full: Matrix6::from_diagonal(&Vector6::new(first, 1500.0, 1500.0, 20.0, 20.0, 20.0)),
        zero_row: None,
        ..Default::default()
    }
}

fn learnt() -> (CylindricalTrajectory, TrajectoryFixture) {
    let data = demonstrations();
    let chart = CylindricalChart::new(object(), 0.0);
    let (m2, _) = CylindricalTrajectory::fit(chart, &data, 2, &EmSettings::default(), 100).unwrap();
    let (gmm, _) = Gmm::fit(&data, 2, &EmSettings::default()).unwrap();
    (m2, TrajectoryFixture::from_gmm(&gmm, 100, (0.0, 1.0), &MeanSettings::default()).unwrap())
}

/// The M1 fixture's wrench at x (the controller's tangent coordinates at x).
fn cartesian_wrench(fixture: &TrajectoryFixture, x: &Pose) -> Vector6<f64> {
    let g = fixture.expert(x).unwrap();
    let k = variable_stiffness(&transport_cov(&g.mean, x, &g.cov), &stiffness(None), 1e-14).unwrap();
    fixture_wrench_tangent(x, &g.mean, &k)
}

fn cylindrical_wrench(fixture: &CylindricalTrajectory, x: &Pose) -> Vector6<f64> {
    fixture.expert(x, &stiffness(Some(60.0)), 1e-14).unwrap().to_world().unwrap().wrench
}

#[test]
fn between_the_demonstrated_angles_the_m2_fixture_is_at_rest_on_its_path() {
    let (m2, _) = learnt();
    // Half-way between two demonstrations, on their radius and height, pointing at the axis:
    // the angle's covariance is large (no stiffness), the rest is where the demonstrations agree.
    for theta in [-0.45, 0.3, 0.5] {
        let w = cylindrical_wrench(&m2, &at(theta, 0.2, 0.10));
        assert!(w.fixed_rows::<3>(0).norm() < 0.5 && w.fixed_rows::<3>(3).norm() < 0.05, "θ = {theta}: M2 wrench {w}");
    }
}

#[test]
fn past_the_demonstrated_end_the_m2_fixture_pushes_back_along_the_radius_and_m1_does_not() {
    let (m2, m1) = learnt();
    // The approaches end at r = 0.12 m; 5 mm closer, at a new angle: 1500 N/m × 5 mm = 7.5 N
    // outwards along r̂ for M2. M1's end is the three end points' Cartesian mean, whose
    // covariance across the approaches is centimetres wide: no stiffness along r̂.
    for theta in [-0.45, 0.3] {
        let x = at(theta, 0.115, 0.10);
        let outward = object().rotation.rotate(&Vector3::new(theta.cos(), theta.sin(), 0.0));
        let (f2, f1) =
            (cylindrical_wrench(&m2, &x).fixed_rows::<3>(0).into_owned(), cartesian_wrench(&m1, &x).fixed_rows::<3>(0).into_owned());
        assert!((f2.dot(&outward) - 7.5).abs() < 0.75 && (f2 - outward * f2.dot(&outward)).norm() < 0.5, "θ = {theta}: M2 force {f2}");
        // M1 pulls a newton or two sideways, towards its mean approach (inwards here), and does
        // not push back out.
        assert!(f1.dot(&outward) < 0.1 * f2.dot(&outward), "θ = {theta}: M1 force {f1} against M2's {f2}");
    }
}

#[test]
fn turned_away_from_the_object_the_m2_fixture_turns_the_gripper_back_and_m1_does_not() {
    let (m2, m1) = learnt();
    for theta in [-0.45, 0.3, 0.5] {
        let on = at(theta, 0.2, 0.10);
        // Turned 0.1 rad about the axis's direction (world z turned by the FIXTURE frame: the same).
        let turned = Pose::new(on.position, Quat::from_axis_angle(&Vector3::z(), 0.1) * on.rotation);
        // The torque about world z: the body torque rotated to the world.
        let about_z = |w: &Vector6<f64>| turned.rotation.rotate(&Vector3::new(w[3], w[4], w[5])).z;
        let (t2, t1) = (about_z(&cylindrical_wrench(&m2, &turned)), about_z(&cartesian_wrench(&m1, &turned)));
        // M2 restores it: at most the full 20 N·m/rad × 0.1 rad, at least 60 % of it (the
        // ramp of (11) gives about 0.8 of the full stiffness at the demonstrations' spread).
        assert!((-2.0..-1.2).contains(&t2), "θ = {theta}: M2's torque about z {t2} N·m");
        // M1's demonstrations disagree on the yaw by ±0.6 rad: no stiffness about z.
        assert!(t1.abs() < 0.1 * t2.abs(), "θ = {theta}: M1's torque about z {t1} N·m against M2's {t2}");
    }
}

#[test]
fn five_millimetres_above_its_path_the_m2_fixture_pulls_down_with_its_full_stiffness() {
    let (m2, _) = learnt();
    // 5 mm high at θ = 0.3: 1500 N/m × 5 mm = 7.5 N down.
    let w = cylindrical_wrench(&m2, &at(0.3, 0.2, 0.105));
    let f = w.fixed_rows::<3>(0);
    assert!((f.z + 7.5).abs() < 0.5 && f.xy().norm() < 0.5, "{w}");
}

#[test]
fn demonstrations_beyond_the_charts_half_circle_and_poses_on_the_axis_are_refused() {
    let chart = CylindricalChart::new(object(), 0.0);
    let mut data = demonstrations();
    data.push(TimedPose { t: 0.5, pose: at(1.7, 0.2, 0.1) });
    let err = CylindricalTrajectory::fit(chart, &data, 2, &EmSettings::default(), 100).unwrap_err();
    assert!(matches!(err, ControllerError::InvalidParameter { name: "demonstration angle", .. }), "{err}");
    // The message names the parameter, the bound and the angle found.
    let message = err.to_string();
    assert!(message.contains("demonstration angle") && message.contains("±π/2") && message.contains("1.700 rad"), "{message}");
    let (m2, _) = learnt();
    let on_axis = Pose::new(object().position + Vector3::new(0.0, 0.0, 0.1), pointing(0.0));
    assert_eq!(
        m2.expert(&on_axis, &stiffness(Some(60.0)), 1e-14).unwrap_err(),
        ControllerError::Singular("the cylindrical chart on its axis")
    );
}

#[test]
fn the_end_effectors_angle_is_read_on_the_branch_nearest_the_attractor() {
    // Centred at 0.5, the chart reads a query at θ = −2.9 as 2.88 (−3.4 wrapped), 3.4 rad from
    // the attractor at chart angle −0.5; centred at 0 it reads −2.9, 2.9 rad from it. The
    // wrench must be the same, the short way round (S¹'s Log), in both. A constant stiffness,
    // so that the angle has one (with (11) the angle's spread leaves it none).
    let data = demonstrations();
    let fit =
        |origin: f64| CylindricalTrajectory::fit(CylindricalChart::new(object(), origin), &data, 2, &EmSettings::default(), 100).unwrap().0;
    let constant = StiffnessParams { rule: StiffnessRule::Constant, ..stiffness(Some(60.0)) };
    let wrench = |m2: &CylindricalTrajectory, x: &Pose| m2.expert(x, &constant, 1e-14).unwrap().to_world().unwrap().wrench;
    let x = at(-2.9, 0.2, 0.1);
    let (a, b) = (wrench(&fit(0.5), &x), wrench(&fit(0.0), &x));
    assert!((a - b).norm() < 1e-6 * (1.0 + b.norm()), "chart at 0.5: {a}\nchart at 0: {b}");
    // And the short way: 60 N·m/rad × 2.9 rad at 0.2 m is 870 N along +θ̂ (towards θ = 0).
    let tangent = object().rotation.rotate(&Vector3::new(-(-2.9f64).sin(), (-2.9f64).cos(), 0.0));
    assert!((b.fixed_rows::<3>(0).dot(&tangent) - 870.0).abs() < 20.0, "{b}");
}

/// Integrates a 10 kg point (a few times an arm's effective mass at the tool) under the
/// fixture's forces for `seconds` (semi-implicit Euler at 1 ms), its orientation held; returns
/// the final pose. On M2 the damping along the angle is D per rad/s, D/r² N·s/m tangentially
/// (3750 at 0.2 m): a lighter point would need a shorter step.
fn hands_off(start: &Pose, seconds: f64, force: &dyn Fn(&Pose, &Vector3<f64>) -> Vector3<f64>) -> Pose {
    let (mut x, mut v, dt) = (*start, Vector3::zeros(), 1e-3);
    for _ in 0..(seconds / dt) as usize {
        v += force(&x, &v) * (dt / 10.0);
        x.position += v * dt;
    }
    x
}

#[test]
fn automated_on_m2_the_fixture_completes_the_approach_from_a_new_angle_and_keeps_it() {
    let (m2, m1) = learnt();
    let (speed, damping) = (0.05, 150.0);
    let start = at(0.3, 0.29, 0.10);
    let on_m2 = |x: &Pose, v: &Vector3<f64>| {
        let twist = Vector6::new(v.x, v.y, v.z, 0.0, 0.0, 0.0);
        let w = cylindrical_wrench(&m2, x) + m2.automation_wrench(x, &twist, speed, damping).unwrap();
        w.fixed_rows::<3>(0).into_owned()
    };
    let on_m1 = |x: &Pose, v: &Vector3<f64>| {
        let w = cartesian_wrench(&m1, x);
        w.fixed_rows::<3>(0) + vfbench_controller::framework::automation_wrench(&m1, x, v, speed, damping).unwrap()
    };
    let polar = |x: &Pose| {
        let c = CylindricalChart::new(object(), 0.0).chart_pose(x).position;
        (c.x, c.y)
    };
    // 0.17 m at 0.05 m/s: 3.4 s, then at rest at the end.
    let (theta, r) = polar(&hands_off(&start, 5.0, &on_m2));
    assert!((r - 0.12).abs() < 2e-3 && (theta - 0.3).abs() < 0.02, "M2 ends at θ = {theta}, r = {r}");
    // M1 pushes along its mean approach, the θ = 0 line's direction: the angle is not kept.
    let (theta, r) = polar(&hands_off(&start, 5.0, &on_m1));
    assert!((theta - 0.3).abs() > 0.1, "M1 ends at θ = {theta}, r = {r}");
}

#[test]
fn the_adapted_expert_is_the_expert_near_the_path_and_nothing_far_from_it() {
    let (m2, _) = learnt();
    let params = stiffness(Some(60.0));
    let near = at(0.3, 0.2, 0.10);
    let adapted = m2.adapted_expert(&near, &params, 1e-14, 3.0, 30.0).unwrap().unwrap();
    assert_eq!(adapted, m2.expert(&near, &params, 1e-14).unwrap());
    // 10 cm above the path: thousands of standard deviations, beyond d_max.
    assert!(m2.adapted_expert(&at(0.3, 0.2, 0.20), &params, 1e-14, 3.0, 30.0).unwrap().is_none());
}

/// [`learnt`]'s M2 fixture, fitted once for the property test's cases.
fn learnt_once() -> &'static CylindricalTrajectory {
    static M2: std::sync::OnceLock<CylindricalTrajectory> = std::sync::OnceLock::new();
    M2.get_or_init(|| learnt().0)
}

proptest::proptest! {
    /// Fig. 3's TASK frame: the same fixture below a TASK frame moved by any rigid motion g gives,
    /// at g x, the wrench it gave at x turned by g (forces by g's rotation; body torques the same).
    #[test]
    fn moving_the_task_frame_moves_the_fixture_with_it(
        t in (-1.0f64..1.0, -1.0f64..1.0, -1.0f64..1.0), axis in (-1.0f64..1.0, -1.0f64..1.0, 0.1f64..1.0), angle in -3.0f64..3.0,
        theta in -0.5f64..0.5, r in 0.13f64..0.28, z in 0.08f64..0.12,
    ) {
        let m2 = learnt_once();
        let g = Pose::new(Vector3::new(t.0, t.1, t.2), Quat::from_axis_angle(&Vector3::new(axis.0, axis.1, axis.2).normalize(), angle));
        let task = Pose::new(Vector3::new(0.1, -0.2, 0.0), Quat::from_axis_angle(&Vector3::z(), -0.4));
        let task_from_fixture = task.inverse().compose(&object());
        let placed = |world_from_task: &Pose| {
            let chart = CylindricalChart::below_task(world_from_task, &task_from_fixture, 0.0);
            CylindricalTrajectory::new(chart, m2.fixture().clone()).unwrap()
        };
        let x = at(theta, r, z);
        let here = placed(&task).expert(&x, &stiffness(Some(60.0)), 1e-14).unwrap().to_world().unwrap().wrench;
        let moved = placed(&g.compose(&task)).expert(&g.compose(&x), &stiffness(Some(60.0)), 1e-14).unwrap().to_world().unwrap().wrench;
        let force = g.rotation.rotate(&Vector3::new(here[0], here[1], here[2]));
        let expected = Vector6::new(force.x, force.y, force.z, here[3], here[4], here[5]);
        proptest::prop_assert!((moved - expected).norm() < 1e-6 * (1.0 + here.norm()), "{moved}\nagainst {expected}");
    }
}
