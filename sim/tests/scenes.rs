//! Every scene in `scenes/` and every model folder's `models/NAME/scene.xml` loads and survives
//! 2 s of random controls without a MuJoCo warning (the Menagerie test); every model folder has
//! its scene and its picture. Plus the gravity-compensation and Jacobian checks on the study scene.

// A test or benchmark: its failure is its panic.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use approx::assert_relative_eq;
use nalgebra::{UnitQuaternion, Vector3, Vector6};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use vfbench_sim::{ArmVector, Sim};

fn xml_files(dir: &std::path::Path) -> Vec<std::path::PathBuf> {
    let mut files: Vec<_> = std::fs::read_dir(dir)
        .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().map(|x| x == "xml").unwrap_or(false))
        .collect();
    files.sort();
    files
}

/// The model folders: those of models/ that hold MJCF (common/ holds only shared options).
fn model_folders() -> Vec<std::path::PathBuf> {
    let dir = vfbench_sim::repo_root().join("models");
    let mut folders: Vec<_> = std::fs::read_dir(&dir)
        .expect("models/ exists")
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.is_dir() && p.file_name().is_some_and(|n| n != "common") && !xml_files(p).is_empty())
        .collect();
    folders.sort();
    folders
}

fn scene_files() -> Vec<std::path::PathBuf> {
    let mut files = xml_files(&vfbench_sim::repo_root().join("scenes"));
    files.extend(model_folders().into_iter().map(|f| f.join("scene.xml")));
    files
}

#[test]
fn there_are_scenes() {
    let names: Vec<String> = scene_files().iter().map(|p| p.file_name().unwrap().to_string_lossy().into_owned()).collect();
    assert!(names.contains(&"cubesat_insertion.xml".to_string()), "{names:?}");
    assert!(names.contains(&"plug_socket_probe.xml".to_string()), "{names:?}");
}

#[test]
fn every_model_folder_has_its_scene_readme_and_picture() {
    let folders = model_folders();
    let names: Vec<String> = folders.iter().map(|f| f.file_name().unwrap().to_string_lossy().into_owned()).collect();
    assert_eq!(names, ["cubesat", "lwr"]);
    for folder in folders {
        let name = folder.file_name().unwrap().to_string_lossy().into_owned();
        assert!(folder.join("scene.xml").is_file(), "{name}: no scene.xml");
        assert!(folder.join("README.md").is_file(), "{name}: no README.md");
        // The picture: a 640×480 PNG (`vfbench render --scene models/NAME/scene.xml --camera overview`).
        let png = std::fs::read(folder.join(format!("{name}.png"))).unwrap_or_else(|e| panic!("{name}: no {name}.png: {e}"));
        assert_eq!(&png[..8], b"\x89PNG\r\n\x1a\n", "{name}.png is not a PNG");
        let (w, h) = (u32::from_be_bytes(png[16..20].try_into().unwrap()), u32::from_be_bytes(png[20..24].try_into().unwrap()));
        assert_eq!((w, h), (640, 480), "{name}.png");
    }
}

#[test]
fn every_scene_steps_two_seconds_under_random_controls_without_warnings() {
    for path in scene_files() {
        let mut sim = Sim::load(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        let _ = sim.reset_to_keyframe("home");
        let ranges = sim.ctrl_ranges();
        let mut rng = ChaCha8Rng::seed_from_u64(7);
        let mut ctrl = vec![0.0; ranges.len()];
        let steps = (2.0 / sim.timestep_s()).round() as usize;
        for k in 0..steps {
            if k % 10 == 0 {
                for (c, &(lo, hi)) in ctrl.iter_mut().zip(&ranges) {
                    // Unlimited actuators (position servos) get a small random target.
                    *c = if hi > lo { rng.random_range(lo..hi) } else { rng.random_range(-0.01..0.01) };
                }
                sim.set_all_ctrl(&ctrl).unwrap();
            }
            sim.step().unwrap_or_else(|e| panic!("{} at step {k}: {e}", path.display()));
        }
        let warnings = sim.take_warnings();
        assert!(warnings.is_empty(), "{}: {warnings:?}", path.display());
    }
}

fn study_scene() -> Sim {
    let mut sim = Sim::load(vfbench_sim::default_scene_path()).expect("default scene");
    sim.reset_to_keyframe("home").expect("home keyframe");
    sim
}

#[test]
fn gravity_compensation_holds_each_flange_within_a_millimetre_for_two_seconds() {
    for prefix in ["remote_", "input_"] {
        let mut sim = study_scene();
        let arm = sim.arm(prefix).unwrap();
        let start = sim.site_pose(arm.flange_site()).unwrap().translation.vector;
        let steps = (2.0 / sim.timestep_s()).round() as usize;
        let mut worst = 0.0f64;
        for _ in 0..steps {
            let s = sim.arm_state(&arm).unwrap();
            sim.set_arm_torque(&arm, &s.bias_torque).unwrap();
            sim.step().unwrap();
            worst = worst.max((sim.site_pose(arm.flange_site()).unwrap().translation.vector - start).norm());
        }
        assert!(worst < 1e-3, "{prefix} flange drifted {:.3} mm", worst * 1e3);
    }
}

#[test]
fn without_compensation_the_arm_falls() {
    // The drift test above can fail: with zero torque the remote flange sags by centimetres.
    let mut sim = study_scene();
    let arm = sim.arm("remote_").unwrap();
    let start = sim.site_pose(arm.flange_site()).unwrap().translation.vector;
    for _ in 0..500 {
        sim.set_arm_torque(&arm, &ArmVector::zeros()).unwrap();
        sim.step().unwrap();
    }
    let drop = (sim.site_pose(arm.flange_site()).unwrap().translation.vector - start).norm();
    assert!(drop > 0.01, "fell only {:.3} mm", drop * 1e3);
}

/// Pose difference as [dp; rotation vector], world frame.
fn pose_delta(a: &nalgebra::Isometry3<f64>, b: &nalgebra::Isometry3<f64>) -> Vector6<f64> {
    let dp: Vector3<f64> = b.translation.vector - a.translation.vector;
    let dr: UnitQuaternion<f64> = b.rotation * a.rotation.inverse();
    let w = dr.scaled_axis();
    Vector6::new(dp.x, dp.y, dp.z, w.x, w.y, w.z)
}

#[test]
fn jacobian_matches_finite_differences_of_the_ee_pose() {
    let mut sim = study_scene();
    let mut rng = ChaCha8Rng::seed_from_u64(3);
    for prefix in ["remote_", "input_"] {
        let arm = sim.arm(prefix).unwrap();
        for _trial in 0..5 {
            let q0 = ArmVector::from_fn(|i, _| rng.random_range(-1.0..1.0) * [1.5, 1.0, 1.5, 1.0, 1.5, 1.0, 1.5][i]);
            sim.set_arm_state(&arm, &q0, &ArmVector::zeros()).unwrap();
            sim.refresh().unwrap();
            let s0 = sim.arm_state(&arm).unwrap();
            let h = 1e-6;
            for j in 0..7 {
                let mut qp = q0;
                qp[j] += h;
                let mut qm = q0;
                qm[j] -= h;
                sim.set_arm_state(&arm, &qp, &ArmVector::zeros()).unwrap();
                sim.refresh().unwrap();
                let pp = sim.site_pose(arm.ee_site()).unwrap();
                sim.set_arm_state(&arm, &qm, &ArmVector::zeros()).unwrap();
                sim.refresh().unwrap();
                let pm = sim.site_pose(arm.ee_site()).unwrap();
                let fd = pose_delta(&pm, &pp) / (2.0 * h);
                let col = s0.jacobian_ee.column(j).into_owned();
                assert_relative_eq!(col, fd, epsilon = 1e-6);
            }
        }
    }
}
