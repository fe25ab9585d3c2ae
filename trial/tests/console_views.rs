//! The console's views (what the simulated person reads from) against the simulator: their
//! poses and intrinsics are the renderer's, and what the occlusion model calls hidden by the
//! tool is what the rendered depth shows in front.

// A test or benchmark: its failure is its panic.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use nalgebra::{Point3, Vector2};
use vfbench_sim::models::cubesat;
use vfbench_sim::{Channels, Renderer, Sim};
use vfbench_trial::console::{view_geometry, HAND_CAMERA, SCENE_CAMERA};
use vfbench_trial::operator::vision::{is_visible, Viewer};
use vfbench_trial::placement::{place, View as ToolView};

const POSES: [ToolView; 3] = [
    ToolView { x_m: 0.0, y_m: 0.0, ee_height_m: 0.015, yaw_deg: 0.0, tilt_deg: 0.0 },
    ToolView { x_m: -0.01, y_m: 0.003, ee_height_m: 0.05, yaw_deg: 30.0, tilt_deg: 8.0 },
    ToolView { x_m: 0.02, y_m: -0.002, ee_height_m: 0.03, yaw_deg: -20.0, tilt_deg: 0.0 },
];

#[test]
fn the_views_are_where_the_renderer_puts_its_cameras() {
    let mut sim = Sim::load(vfbench_sim::default_scene_path()).unwrap();
    let arm = sim.arm("remote_").unwrap();
    place(&mut sim, &arm, &POSES[0]).unwrap();
    let console = view_geometry(&sim, arm.ee_site(), [640, 480], Viewer::default()).unwrap();
    let mut renderer = Renderer::new(&sim, 640, 480).unwrap();
    for pose in &POSES[1..] {
        place(&mut sim, &arm, pose).unwrap();
        let ee = sim.site_pose(arm.ee_site()).unwrap();
        let views = console.views(&ee);
        for (view, name) in views.iter().zip([HAND_CAMERA, SCENE_CAMERA]) {
            let cam = sim.camera(name).unwrap();
            let frame = renderer.render(&mut sim, cam, Channels::Rgb).unwrap();
            let moved = (view.world_from_camera.translation.vector - frame.world_from_camera.translation.vector).norm();
            let turned = view.world_from_camera.rotation.angle_to(&frame.world_from_camera.rotation);
            assert!(moved < 1e-9 && turned < 1e-9, "{name} at {pose:?}: {moved:e} m, {turned:e} rad from the renderer's");
            assert_eq!(Some(view.intrinsics), frame.intrinsics, "{name}");
        }
    }
}

#[test]
fn what_the_tool_hides_is_what_the_rendered_depth_shows_in_front() {
    // Points on the board's top around the sockets, 1 mm apart, outside the housings. For each
    // view, the occlusion model's verdict (the tool's boxes and the housings) against the
    // rendered depth at the point's pixel: hidden ⇔ something ≥ 1 mm nearer.
    let mut sim = Sim::load(vfbench_sim::default_scene_path()).unwrap();
    let arm = sim.arm("remote_").unwrap();
    let mut renderer = Renderer::new(&sim, 640, 480).unwrap();
    place(&mut sim, &arm, &POSES[0]).unwrap();
    let console = view_geometry(&sim, arm.ee_site(), [640, 480], Viewer::default()).unwrap();
    let b = cubesat::BACKPLANE_POS_M;
    let mut points = Vec::new();
    let housings = vfbench_trial::console::housing_occluders();
    for i in -44..=44 {
        for j in -46..=46 {
            let p = Point3::new(b[0] + i as f64 * 1e-3, b[1] + j as f64 * 1e-3, cubesat::BOARD_TOP_Z_M);
            let inside = housings.iter().any(|h| {
                let l = h.world_from_box.inverse_transform_point(&p);
                l.x.abs() <= h.half_m.x && l.y.abs() <= h.half_m.y
            });
            if !inside {
                points.push(p);
            }
        }
    }
    let mut hidden_total = 0;
    for pose in &POSES {
        place(&mut sim, &arm, pose).unwrap();
        let ee = sim.site_pose(arm.ee_site()).unwrap();
        let occluders = vfbench_trial::console::occluders(&ee);
        for (view, name) in console.views(&ee).iter().zip([HAND_CAMERA, SCENE_CAMERA]) {
            let cam = sim.camera(name).unwrap();
            let frame = renderer.render(&mut sim, cam, Channels::RgbDepth).unwrap();
            let (mut agree, mut judged, mut hidden) = (0, 0, 0);
            for p in &points {
                let Some(uv) = view.project(p) else { continue };
                // Away from the image's border, so that the pixel and its neighbours exist.
                if !(uv.x > 2.0 && uv.y > 2.0 && uv.x < 637.0 && uv.y < 477.0) {
                    continue;
                }
                let depth_m = view.world_from_camera.inverse_transform_point(p).z;
                let rendered = |d: Vector2<f64>| frame.depth_m[(uv.y + d.y).round() as usize * 640 + (uv.x + d.x).round() as usize] as f64;
                let in_front = rendered(Vector2::zeros()) < depth_m - 1e-3;
                let model_hidden = !is_visible(view, p, &occluders);
                // A point within a pixel of the tool's outline is left out: its pixel may show
                // either.
                let neighbours = [Vector2::new(1.0, 0.0), Vector2::new(-1.0, 0.0), Vector2::new(0.0, 1.0), Vector2::new(0.0, -1.0)];
                if neighbours.iter().any(|d| (rendered(*d) < depth_m - 1e-3) != in_front) {
                    continue;
                }
                judged += 1;
                hidden += model_hidden as usize;
                agree += (model_hidden == in_front) as usize;
            }
            hidden_total += hidden;
            let share = agree as f64 / judged.max(1) as f64;
            assert!(judged > 1000, "{name} at {pose:?}: only {judged} points judged");
            // Measured: every point but one of ~24 000 agrees; the tool moved by 3 mm agrees on 98 %.
            assert!(share > 0.998, "{name} at {pose:?}: the model agrees with the render on {agree} of {judged} points ({hidden} hidden)");
        }
    }
    assert!(hidden_total > 50, "the tool hid only {hidden_total} points: the test would not see a wrong occluder");
}
