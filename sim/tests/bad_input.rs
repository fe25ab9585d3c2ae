//! Bad input gives typed errors carrying MuJoCo's message; MuJoCo's default handler (which
//! exits the process) never runs, so each of these tests returning at all is part of the check.

// A test or benchmark: its failure is its panic.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use vfbench_sim::{ElementKind, RenderError, Renderer, Sim, SimError};

/// Steps until the first error, at most `steps` times.
fn first_step_error(sim: &mut Sim, steps: usize) -> Option<SimError> {
    (0..steps).find_map(|_| sim.step().err())
}

/// A model file in a folder of its own, removed with the folder when dropped (after the load
/// that reads it), so the tests leave nothing in the temporary folder.
struct TempScene {
    dir: std::path::PathBuf,
    path: std::path::PathBuf,
}

impl AsRef<std::path::Path> for TempScene {
    fn as_ref(&self) -> &std::path::Path {
        &self.path
    }
}

impl Drop for TempScene {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.dir);
    }
}

fn temp_scene(name: &str, xml: &str) -> TempScene {
    let dir = std::env::temp_dir().join(format!("vfbench-sim-tests-{}-{name}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join(name);
    std::fs::write(&path, xml).unwrap();
    TempScene { dir, path }
}

#[test]
fn missing_file_is_reported() {
    let err = Sim::load("scenes/does_not_exist.xml").err().expect("must fail");
    assert!(matches!(err, SimError::FileNotFound(_)), "{err}");
    assert!(err.to_string().contains("scenes/does_not_exist.xml"), "the file is named: {err}");
}

#[test]
fn malformed_xml_carries_mujocos_message() {
    let path = temp_scene("malformed.xml", "<mujoco><worldbody><body></worldbody></mujoco>");
    match Sim::load(&path) {
        // MuJoCo's own XML parser message, passed through: the error and the element it names.
        Err(SimError::Load { message, .. }) => {
            assert!(message.contains("XML_ERROR_MISMATCHED_ELEMENT") && message.contains("name=body"), "{message}")
        }
        other => panic!("expected a load error, got {:?}", other.err()),
    }
}

#[test]
fn a_timestep_that_is_not_positive_is_refused() {
    for (name, dt) in [("zero", "0"), ("negative", "-0.001"), ("nan", "nan")] {
        let path = temp_scene(&format!("timestep_{name}.xml"), &format!(r#"<mujoco><option timestep="{dt}"/><worldbody/></mujoco>"#));
        match Sim::load(&path) {
            Err(SimError::Load { message, .. }) => assert!(message.contains("timestep"), "{name}: {message}"),
            Ok(sim) => panic!("{name}: loaded with timestep {}", sim.timestep_s()),
            Err(other) => assert!(other.to_string().contains("timestep"), "{name}: {other}"),
        }
    }
}

#[test]
fn attribute_rejected_by_mujoco_2_2_is_an_error() {
    // `implicitfast` is MuJoCo 3; 2.2.2 rejects it (DESIGN.md).
    let path = temp_scene("implicitfast.xml", r#"<mujoco><option integrator="implicitfast"/><worldbody/></mujoco>"#);
    let err = Sim::load(&path).err().expect("must fail");
    match err {
        SimError::Load { message, .. } => assert!(message.contains("implicitfast") || message.contains("integrator"), "{message}"),
        other => panic!("{other}"),
    }
}

#[test]
fn unknown_names_are_typed_errors() {
    let sim = Sim::load(vfbench_sim::default_scene_path()).unwrap();
    let cases: Vec<(ElementKind, Result<(), SimError>)> = vec![
        (ElementKind::Body, sim.body("no_such_body").map(|_| ())),
        (ElementKind::Site, sim.site("no_such_site").map(|_| ())),
        (ElementKind::Camera, sim.camera("cam9").map(|_| ())),
        (ElementKind::Actuator, sim.actuator("no_motor").map(|_| ())),
        (ElementKind::Joint, sim.arm("left_").map(|_| ())),
    ];
    for (kind, result) in cases {
        match result {
            Err(SimError::UnknownName { kind: k, .. }) => assert_eq!(k, kind),
            other => panic!("{kind}: expected UnknownName, got {other:?}"),
        }
    }
    let mut sim = sim;
    assert!(matches!(sim.reset_to_keyframe("nope"), Err(SimError::UnknownName { kind: ElementKind::Keyframe, .. })));
}

#[test]
fn a_mujoco_error_during_a_step_is_returned_not_fatal() {
    // A stack big enough to load but too small once the falling boxes touch: mj_step raises
    // mju_error("Stack overflow") in 2.2.2, which the guard turns into an error.
    let xml = r#"<mujoco><size nstack="500"/><worldbody>
        <body><freejoint/><geom type="box" size=".1 .1 .1"/></body>
        <body pos="0 0 .5"><freejoint/><geom type="box" size=".1 .1 .1"/></body>
        <body pos="0.05 0 .9"><freejoint/><geom type="box" size=".1 .1 .1"/></body>
        <geom type="plane" size="1 1 .1" pos="0 0 -0.2"/></worldbody></mujoco>"#;
    let path = temp_scene("small_stack.xml", xml);
    let mut sim = Sim::load(&path).expect("loads: the stack suffices at rest");
    match first_step_error(&mut sim, 1000) {
        Some(SimError::MuJoCo(msg)) => assert!(msg.to_lowercase().contains("stack"), "{msg}"),
        other => panic!("expected a MuJoCo stack error, got {other:?}"),
    }
    // The state is poisoned until reset, then usable again.
    assert!(matches!(sim.step(), Err(SimError::Poisoned)));
    sim.reset().expect("reset clears the error");
    sim.step().expect("steps again after reset");
}

#[test]
fn non_finite_torques_are_refused() {
    let mut sim = Sim::load(vfbench_sim::default_scene_path()).unwrap();
    let arm = sim.arm("remote_").unwrap();
    let mut tau = vfbench_sim::ArmVector::zeros();
    tau[2] = f64::NAN;
    assert!(matches!(sim.set_arm_torque(&arm, &tau), Err(SimError::NonFinite { .. })));
}

#[test]
fn renderer_sizes_are_checked() {
    let sim = Sim::load(vfbench_sim::default_scene_path()).unwrap();
    assert!(matches!(Renderer::new(&sim, 4096, 480), Err(RenderError::TooLarge { .. })));
    assert!(matches!(Renderer::new(&sim, 0, 10), Err(RenderError::ZeroSize { .. })));
}

#[test]
fn mujoco_warnings_are_surfaced() {
    // Room for one contact only, with boxes resting on a plane: MuJoCo warns "too many contacts"
    // and the warning comes back through take_warnings instead of only being printed.
    let xml = r#"<mujoco><size nconmax="1"/><worldbody>
        <geom type="plane" size="1 1 .1"/>
        <body pos="0 0 .1"><freejoint/><geom type="box" size=".1 .1 .1"/></body>
        <body pos=".3 0 .1"><freejoint/><geom type="box" size=".1 .1 .1"/></body>
        </worldbody></mujoco>"#;
    let path = temp_scene("contact_full.xml", xml);
    let mut sim = Sim::load(&path).unwrap();
    for _ in 0..20 {
        sim.step().unwrap();
    }
    let warnings = sim.take_warnings();
    assert!(warnings.iter().any(|w| w.message.contains("contacts")), "{warnings:?}");
    assert!(sim.take_warnings().is_empty(), "taken once");
}

/// Ids carry their model: one resolved from another model is refused by every call that takes
/// it (before, a site id of the default scene indexed past the small model's arrays), while a
/// second load of the same scene accepts the first load's ids.
#[test]
fn ids_of_another_model_are_refused() {
    let mut big = Sim::load(vfbench_sim::default_scene_path()).unwrap();
    let xml = r#"<mujoco><worldbody><body name="b"><freejoint/><geom type="box" size=".1 .1 .1"/>
        <site name="s"/><camera name="c"/></body><light name="l"/></worldbody></mujoco>"#;
    let mut small = Sim::load(temp_scene("small_model.xml", xml)).unwrap();
    let arm = big.arm("remote_").unwrap();
    let site = big.site("socket_F").unwrap();
    let body = big.body("backplane").unwrap();
    let cam = big.camera("cam1").unwrap();
    let light = big.light("key").unwrap();
    let pair = big.watch_contacts(big.body("remote_plug").unwrap(), body).unwrap();
    let foreign = |r: Result<(), SimError>| matches!(r, Err(SimError::ForeignId { .. }));
    assert!(foreign(small.site_pose(site).map(|_| ())));
    assert!(foreign(small.body_pose(body).map(|_| ())));
    assert!(foreign(small.camera_pose_mujoco(cam).map(|_| ())));
    assert!(foreign(small.camera_fovy_deg(cam).map(|_| ())));
    assert!(foreign(small.light_color(light).map(|_| ())));
    assert!(foreign(small.arm_state(&arm).map(|_| ())));
    assert!(foreign(small.set_arm_torque(&arm, &vfbench_sim::ArmVector::zeros())));
    assert!(foreign(small.apply_body_wrench(body, Default::default(), Default::default())));
    assert!(foreign(small.contact(pair).map(|_| ())));
    let small_body = small.body("b").unwrap();
    assert!(foreign(big.watch_contacts(small_body, body).map(|_| ())));
    // The renderer is tied to its model too.
    let mut renderer = Renderer::new(&big, 64, 48).unwrap();
    let small_cam = small.camera("c").unwrap();
    assert!(matches!(renderer.render(&mut small, small_cam, vfbench_sim::Channels::Rgb), Err(RenderError::ForeignModel)));
    assert!(matches!(renderer.render(&mut big, small_cam, vfbench_sim::Channels::Rgb), Err(RenderError::Sim(SimError::ForeignId { .. }))));
    // Another load of the same scene shares the key.
    let again = Sim::load(vfbench_sim::default_scene_path()).unwrap();
    assert_eq!(again.model_key(), big.model_key());
    assert_ne!(small.model_key(), big.model_key());
    assert!(again.site_pose(site).is_ok());
}

/// An instability poisons the simulation: MuJoCo resets the state and clears its warning
/// counters, so without this a second blow-up went by as an ordinary step.
#[test]
fn every_instability_is_an_error_until_reset() {
    // A hinge with an absurd spring and a coarse step: the explicit integrator diverges within
    // a few steps, MuJoCo warns "bad qacc" and resets.
    let xml = r#"<mujoco><option timestep="0.01" integrator="Euler"/><worldbody>
        <body><joint name="j" type="hinge" stiffness="1e14" ref="1"/><geom type="capsule" size=".01" fromto="0 0 0 .1 0 0" mass=".001"/></body>
        </worldbody></mujoco>"#;
    let mut sim = Sim::load(temp_scene("unstable.xml", xml)).unwrap();
    let mut unstable = 0;
    for round in 0..2 {
        match first_step_error(&mut sim, 10_000) {
            Some(SimError::Unstable { .. }) => unstable += 1,
            other => panic!("round {round}: expected an instability, got {other:?}"),
        }
        assert!(matches!(sim.step(), Err(SimError::Poisoned)), "round {round}: stepping on after the reset is refused");
        sim.reset().unwrap();
    }
    assert_eq!(unstable, 2);
}
