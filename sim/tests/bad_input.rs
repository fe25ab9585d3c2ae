//! Bad input gives typed errors carrying MuJoCo's message; MuJoCo's default handler (which
//! exits the process) never runs, so each of these tests returning at all is part of the check.

use vfbench_sim::{ElementKind, RenderError, Renderer, Sim, SimError};

fn temp_scene(name: &str, xml: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("vfbench-sim-tests-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join(name);
    std::fs::write(&path, xml).unwrap();
    path
}

#[test]
fn missing_file_is_reported() {
    let err = Sim::load("scenes/does_not_exist.xml").err().expect("must fail");
    assert!(matches!(err, SimError::FileNotFound(_)), "{err}");
}

#[test]
fn malformed_xml_carries_mujocos_message() {
    let path = temp_scene("malformed.xml", "<mujoco><worldbody><body></worldbody></mujoco>");
    match Sim::load(&path) {
        Err(SimError::Load { message, .. }) => assert!(message.to_lowercase().contains("xml") || message.contains("Error"), "{message}"),
        other => panic!("expected a load error, got {:?}", other.err()),
    }
}

#[test]
fn a_timestep_that_is_not_positive_is_refused() {
    for (name, dt) in [("zero", "0"), ("negative", "-0.001"), ("nan", "nan")] {
        let path = temp_scene(&format!("timestep_{name}.xml"), &format!(r#"<mujoco><option timestep="{dt}"/><worldbody/></mujoco>"#));
        match Sim::load(&path) {
            Err(SimError::Load { message, .. }) => assert!(message.contains("timestep"), "{name}: {message}"),
            Ok(sim) => panic!("{name}: loaded with timestep {}", sim.timestep_secs()),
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
    let mut first_error = None;
    for _ in 0..1000 {
        if let Err(e) = sim.step() {
            first_error = Some(e);
            break;
        }
    }
    match first_error {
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
