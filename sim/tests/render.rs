//! Off-screen rendering against ground truth from the simulator: projected socket positions,
//! ray–plane distances, and an unchanged physics state.

// A test or benchmark: its failure is its panic.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use nalgebra::{Point3, Vector3};
use vfbench_sim::models::cubesat;
use vfbench_sim::{ArmVector, Channels, Frame, Renderer, Sim};

struct Component {
    area: usize,
    min: (usize, usize),
    max: (usize, usize),
    /// Σx, Σy, Σx², Σxy, Σy² of the pixels, for the elongation.
    moments: [f64; 5],
}

impl Component {
    /// √(λmax/λmin) of the pixel covariance: L/W for a rectangle, whatever its rotation.
    fn elongation(&self) -> f64 {
        let n = self.area as f64;
        let [sx, sy, sxx, sxy, syy] = self.moments;
        let (mx, my) = (sx / n, sy / n);
        let (a, b, c) = (sxx / n - mx * mx, sxy / n - mx * my, syy / n - my * my);
        let tr = a + c;
        let det = a * c - b * b;
        let disc = (0.25 * tr * tr - det).max(0.0).sqrt();
        ((0.5 * tr + disc) / (0.5 * tr - disc).max(1e-9)).sqrt()
    }
}

/// 4-connected components of `gray > threshold`.
fn light_components(gray: &[u8], w: usize, h: usize, threshold: u8) -> Vec<Component> {
    let mut seen = vec![false; w * h];
    let mut out = Vec::new();
    let mut stack = Vec::new();
    for start in 0..w * h {
        if seen[start] || gray[start] <= threshold {
            continue;
        }
        seen[start] = true;
        stack.push(start);
        let mut c = Component { area: 0, min: (usize::MAX, usize::MAX), max: (0, 0), moments: [0.0; 5] };
        while let Some(i) = stack.pop() {
            let (x, y) = (i % w, i / w);
            c.area += 1;
            let (fx, fy) = (x as f64, y as f64);
            c.moments[0] += fx;
            c.moments[1] += fy;
            c.moments[2] += fx * fx;
            c.moments[3] += fx * fy;
            c.moments[4] += fy * fy;
            c.min = (c.min.0.min(x), c.min.1.min(y));
            c.max = (c.max.0.max(x), c.max.1.max(y));
            let mut push = |j: usize| {
                if !seen[j] && gray[j] > threshold {
                    seen[j] = true;
                    stack.push(j);
                }
            };
            if x > 0 {
                push(i - 1);
            }
            if x + 1 < w {
                push(i + 1);
            }
            if y > 0 {
                push(i - w);
            }
            if y + 1 < h {
                push(i + w);
            }
        }
        out.push(c);
    }
    out
}

fn project(frame: &Frame, world: Vector3<f64>) -> (f64, f64) {
    let cam = frame.world_from_camera.inverse() * Point3::from(world);
    frame.intrinsics.expect("intrinsics").project(&cam.coords).expect("in front of the camera")
}

fn home() -> Sim {
    let mut sim = Sim::load(vfbench_sim::default_scene_path()).expect("scene");
    sim.reset_to_keyframe("home").expect("home");
    sim
}

/// Pixel bounding box of the plug (from its known geometry at the `remote_ee` site).
fn plug_box_px(sim: &Sim, frame: &Frame) -> ((f64, f64), (f64, f64)) {
    let ee = sim.site_pose(sim.site("remote_ee").unwrap()).unwrap();
    let [hx, hy, hz] = cubesat::PLUG_HALF_M;
    let mut lo = (f64::INFINITY, f64::INFINITY);
    let mut hi = (f64::NEG_INFINITY, f64::NEG_INFINITY);
    for sx in [-1.0, 1.0] {
        for sy in [-1.0, 1.0] {
            for z in [0.0, -2.0 * hz] {
                let p = ee * Point3::new(sx * hx, sy * hy, z);
                let (u, v) = project(frame, p.coords);
                lo = (lo.0.min(u), lo.1.min(v));
                hi = (hi.0.max(u), hi.1.max(v));
            }
        }
    }
    (lo, hi)
}

#[test]
fn cam1_above_the_board_shows_every_connector_as_a_light_rectangle() {
    let mut sim = home();
    let mut renderer = Renderer::new(&sim, 640, 480).unwrap();
    let cam = sim.camera("cam1").unwrap();
    let frame = renderer.render(&mut sim, cam, Channels::Rgb).unwrap();
    let gray = frame.gray();
    let (w, h) = (frame.width as usize, frame.height as usize);
    let (plug_lo, plug_hi) = plug_box_px(&sim, &frame);
    let off_plug = |c: &Component| {
        let (cx, cy) = (0.5 * (c.min.0 + c.max.0) as f64, 0.5 * (c.min.1 + c.max.1) as f64);
        !(cx >= plug_lo.0 - 5.0 && cx <= plug_hi.0 + 5.0 && cy >= plug_lo.1 - 5.0 && cy <= plug_hi.1 + 5.0)
    };
    // A plain threshold finds the five intact housings; the scorched E is darker. A lower one
    // finds all six. Nothing else in view (board, table, subsystem board) is that light.
    for (threshold, expected) in [(150u8, 5usize), (75, 6)] {
        let comps: Vec<Component> =
            light_components(&gray, w, h, threshold).into_iter().filter(|c| c.area >= 30).filter(off_plug).collect();
        assert_eq!(comps.len(), expected, "threshold {threshold}: {} components", comps.len());
        let mut used = vec![false; comps.len()];
        for s in cubesat::SOCKETS.iter().filter(|s| threshold < 100 || !s.damaged) {
            let site = sim.site(&format!("socket_{}", s.label)).unwrap();
            let (u, v) = project(&frame, sim.site_pose(site).unwrap().translation.vector);
            let hit = comps.iter().position(|c| u >= c.min.0 as f64 && u <= c.max.0 as f64 && v >= c.min.1 as f64 && v <= c.max.1 as f64);
            let k = hit.unwrap_or_else(|| panic!("socket {} at ({u:.0}, {v:.0}) not inside a light component", s.label));
            assert!(!used[k], "two sockets in one component");
            used[k] = true;
            let e = comps[k].elongation();
            assert!(e > 2.5, "socket {} not elongated: {e:.2}", s.label);
        }
    }
}

#[test]
fn depth_at_the_image_centre_is_the_true_distance_to_the_board() {
    let mut sim = home();
    let arm = sim.arm("remote_").unwrap();
    let home_q = sim.arm_state(&arm).unwrap().q;
    let mut renderer = Renderer::new(&sim, 640, 480).unwrap();
    let cam = sim.camera("cam1").unwrap();
    let mut checked = 0;
    // Several camera poses: swing about A1 and lift/lower with A2/A4.
    // Swing about A1 and pitch the wrist with A6 (the camera looks back past the plug, so the
    // tool must pitch for the image centre to land on the board).
    let swings: Vec<f64> = (-4..=4).map(|i| 0.015 * i as f64).collect();
    let pitches = [-0.4, -0.3, -0.2, -0.1, 0.0, 0.1, 0.2];
    for (dq1, dq6) in swings.iter().flat_map(|&a| pitches.iter().map(move |&b| (a, b))) {
        let mut q = home_q;
        q[0] += dq1;
        q[5] += dq6;
        sim.set_arm_state(&arm, &q, &ArmVector::zeros()).unwrap();
        sim.refresh().unwrap();
        let frame = renderer.render(&mut sim, cam, Channels::RgbDepth).unwrap();
        let k = frame.intrinsics.unwrap();
        let (u, v) = (320u32, 240u32);
        // Ray through the pixel centre, intersected with the board's top plane.
        let dir_cam = Vector3::new((u as f64 - k.cx_px) / k.fx_px, (v as f64 - k.cy_px) / k.fy_px, 1.0);
        let origin = frame.world_from_camera.translation.vector;
        let dir = frame.world_from_camera.rotation * dir_cam;
        let t = (cubesat::BOARD_TOP_Z_M - origin.z) / dir.z;
        let hit = origin + t * dir;
        let board = Vector3::from(cubesat::BACKPLANE_POS_M);
        let local = hit - board;
        let on_board = local.x.abs() < cubesat::BOARD_HALF_M[0] - 0.002 && local.y.abs() < cubesat::BOARD_HALF_M[1] - 0.002;
        let clear_of_housings = cubesat::SOCKETS.iter().all(|s| (local.x - s.x_m).abs() > 0.007 || (local.y - s.y_m).abs() > 0.02);
        if !(on_board && clear_of_housings) {
            continue;
        }
        // t is the depth along the optical axis because dir_cam has unit z.
        let depth = frame.depth_at(u, v).unwrap() as f64;
        assert!((depth - t).abs() < 1e-3, "depth {depth:.4} m vs true {t:.4} m");
        checked += 1;
    }
    assert!(checked >= 5, "only {checked} of 63 poses hit bare board");
}

#[test]
fn rendering_does_not_disturb_the_physics() {
    let run = |render: bool| {
        let mut sim = home();
        let arm = sim.arm("remote_").unwrap();
        let cam = sim.camera("cam1").unwrap();
        let mut renderer = Renderer::new(&sim, 320, 240).unwrap();
        let mut frame = Frame::default();
        for k in 0..300 {
            let s = sim.arm_state(&arm).unwrap();
            let mut tau = s.bias_torque;
            tau[0] += 2.0;
            sim.set_arm_torque(&arm, &tau).unwrap();
            if render && k % 33 == 0 {
                renderer.render_into(&mut sim, cam, Channels::RgbDepth, &mut frame).unwrap();
            }
            sim.step().unwrap();
        }
        let s = sim.arm_state(&arm).unwrap();
        (s.q, s.qd)
    };
    assert_eq!(run(false), run(true), "rendering changed the trajectory");
}

#[test]
fn intrinsics_scale_with_resolution() {
    let mut sim = home();
    let cam = sim.camera("cam1").unwrap();
    let small = Renderer::new(&sim, 320, 240).unwrap().render(&mut sim, cam, Channels::Rgb).unwrap();
    let large = Renderer::new(&sim, 640, 480).unwrap().render(&mut sim, cam, Channels::Rgb).unwrap();
    let (ks, kl) = (small.intrinsics.unwrap(), large.intrinsics.unwrap());
    assert!((kl.fy_px - 2.0 * ks.fy_px).abs() < 1e-9);
    // fovy 58 deg at 480 rows: fy = 240 / tan(29 deg).
    assert!((kl.fy_px - 240.0 / 29f64.to_radians().tan()).abs() < 1e-9);
    assert_eq!(small.rgb.len(), 320 * 240 * 3);
}

/// Renderers on two threads draw at the same time and give the frames one thread gives alone,
/// bit for bit: the arm moves under a constant torque and CAM1 is rendered every 25 steps.
#[test]
fn renderers_on_two_threads_give_the_frames_of_one() {
    fn frames(torque_nm: f64) -> Vec<Vec<u8>> {
        let mut sim = home();
        let arm = sim.arm("remote_").unwrap();
        let cam = sim.camera("cam1").unwrap();
        let mut renderer = Renderer::new(&sim, 320, 240).unwrap();
        let mut out = Vec::new();
        for k in 0..500 {
            let s = sim.arm_state(&arm).unwrap();
            let mut tau = s.bias_torque;
            tau[0] += torque_nm;
            sim.set_arm_torque(&arm, &tau).unwrap();
            if k % 25 == 0 {
                out.push(renderer.render(&mut sim, cam, Channels::Rgb).unwrap().rgb);
            }
            sim.step().unwrap();
        }
        out
    }
    let torques = [1.5, -2.0];
    let alone: Vec<Vec<Vec<u8>>> = torques.iter().map(|&t| frames(t)).collect();
    let together: Vec<Vec<Vec<u8>>> = std::thread::scope(|scope| {
        let handles: Vec<_> = torques.iter().map(|&t| scope.spawn(move || frames(t))).collect();
        handles.into_iter().map(|h| h.join().unwrap()).collect()
    });
    assert_ne!(alone[0], alone[1], "the two runs should see different scenes");
    assert!(alone == together, "frames rendered concurrently differ from those rendered alone");
}

/// The renderer's faster paths (planes drawn only where the camera may see them, geoms out of view
/// left out, colour read back as RGBA) give the image of MuJoCo's own calls, bit for bit, colour
/// and depth: CAM1 and CAM2 at 640×480 and 320×240, the remote arm at 40 random joint
/// configurations around home (some look at the board, some along the table to its edge, some
/// up). The culled frames of CAM1 draw a small part of the table's 30 400 quads, and frames leave
/// out different numbers of geoms.
#[test]
fn the_fast_paths_give_mujocos_own_frames() {
    use rand::{Rng, SeedableRng};
    let mut sim = home();
    let arm = sim.arm("remote_").unwrap();
    let home_q = sim.arm_state(&arm).unwrap().q;
    let cams = [sim.camera("cam1").unwrap(), sim.camera("cam2").unwrap()];
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(17);
    let (mut most_cam1_quads, mut frames, mut fewest_left_out, mut most_left_out) = (0u32, 0, u32::MAX, 0u32);
    for (w, h) in [(640, 480), (320, 240)] {
        let mut culled = Renderer::new(&sim, w, h).unwrap();
        let mut full = Renderer::new(&sim, w, h).unwrap();
        full.set_mujoco_reference(true);
        for k in 0..40 {
            let spread = if k < 20 { 0.3 } else { 1.5 };
            let q = home_q.map(|v| v + spread * rng.random_range(-1.0..1.0));
            sim.set_arm_state(&arm, &q, &ArmVector::zeros()).unwrap();
            for (c, &cam) in cams.iter().enumerate() {
                let a = culled.render(&mut sim, cam, Channels::RgbDepth).unwrap();
                let b = full.render(&mut sim, cam, Channels::RgbDepth).unwrap();
                assert!(a.rgb == b.rgb, "colour differs: {w}x{h}, configuration {k}, camera {c}");
                assert!(a.depth_m == b.depth_m, "depth differs: {w}x{h}, configuration {k}, camera {c}");
                if c == 0 && k < 20 {
                    most_cam1_quads = most_cam1_quads.max(culled.plane_quads_drawn());
                }
                fewest_left_out = fewest_left_out.min(culled.geoms_left_out());
                most_left_out = most_left_out.max(culled.geoms_left_out());
                frames += 1;
            }
        }
    }
    assert_eq!(frames, 160);
    assert!(most_cam1_quads > 0 && most_cam1_quads < 3000, "CAM1 near home drew up to {most_cam1_quads} table quads");
    // The input-device arm's nine geoms are out of CAM1's view near home; CAM2 overlooks the
    // board from 1 m and sees some of both arms' links.
    assert!(most_left_out >= 9, "at most {most_left_out} geoms left out of a frame");
    assert!(fewest_left_out < most_left_out, "every frame left out {fewest_left_out} geoms");
}

/// A snapshot keeps its instant: drawn by a renderer on another thread while the simulation
/// steps on (the arm moving under a torque), it gives the frame rendered at the instant it was
/// taken, colour and depth to the bit, with that instant's time and camera pose. Drawing an
/// empty snapshot or one of another model is an error.
#[test]
fn a_snapshot_drawn_on_another_thread_is_the_frame_of_its_instant() {
    let mut sim = home();
    let arm = sim.arm("remote_").unwrap();
    let cam = sim.camera("cam1").unwrap();
    let mut reference = Renderer::new(&sim, 320, 240).unwrap();
    let (tx, rx) = std::sync::mpsc::channel::<vfbench_sim::Snapshot>();
    let (done_tx, done) = std::sync::mpsc::channel::<Frame>();
    let mut drawer = Renderer::new(&sim, 320, 240).unwrap();
    let thread = std::thread::spawn(move || {
        for mut snapshot in rx {
            let mut frame = Frame::default();
            drawer.draw_into(&mut snapshot, Channels::RgbDepth, &mut frame).unwrap();
            done_tx.send(frame).unwrap();
        }
    });
    let mut expected = Vec::new();
    for k in 0..240 {
        let s = sim.arm_state(&arm).unwrap();
        let mut tau = s.bias_torque;
        tau[0] += 3.0;
        tau[3] -= 2.0;
        sim.set_arm_torque(&arm, &tau).unwrap();
        if k % 40 == 0 {
            let mut snapshot = vfbench_sim::Snapshot::new(&sim);
            snapshot.take(&mut sim, cam).unwrap();
            tx.send(snapshot).unwrap();
            expected.push(reference.render(&mut sim, cam, Channels::RgbDepth).unwrap());
        }
        sim.step().unwrap();
    }
    drop(tx);
    thread.join().unwrap();
    let drawn: Vec<Frame> = done.iter().collect();
    assert_eq!(drawn.len(), expected.len());
    for (i, (a, b)) in drawn.iter().zip(&expected).enumerate() {
        assert_eq!(a.time_s, b.time_s, "frame {i}");
        assert_eq!(a.world_from_camera, b.world_from_camera, "frame {i}");
        assert!(a.rgb == b.rgb && a.depth_m == b.depth_m, "frame {i} differs");
    }
    // The arm moved between the snapshots: the frames are of different instants.
    assert!(expected.windows(2).all(|w| w[0].rgb != w[1].rgb), "the views did not change");

    let mut renderer = Renderer::new(&sim, 320, 240).unwrap();
    let mut frame = Frame::default();
    let mut empty = vfbench_sim::Snapshot::new(&sim);
    assert!(matches!(renderer.draw_into(&mut empty, Channels::Rgb, &mut frame), Err(vfbench_sim::RenderError::EmptySnapshot)));
    let other = Sim::load(vfbench_sim::repo_root().join("scenes/plug_socket_probe.xml")).unwrap();
    let mut foreign = vfbench_sim::Snapshot::new(&other);
    assert!(matches!(renderer.draw_into(&mut foreign, Channels::Rgb, &mut frame), Err(vfbench_sim::RenderError::ForeignModel)));
}

/// A renderer made on one thread may draw and be dropped on another: the thread that made it
/// holds no context afterwards (it crashed in its next `OSMesaMakeCurrent` when the context was
/// left current there).
#[test]
fn a_renderer_made_here_may_draw_and_die_on_another_thread() {
    let mut sim = home();
    let cam = sim.camera("cam1").unwrap();
    let mut snapshot = vfbench_sim::Snapshot::new(&sim);
    snapshot.take(&mut sim, cam).unwrap();
    let mut drawer = Renderer::new(&sim, 320, 240).unwrap();
    let drawn = std::thread::spawn(move || {
        let mut frame = Frame::default();
        drawer.draw_into(&mut snapshot, Channels::Rgb, &mut frame).unwrap();
        frame
    })
    .join()
    .unwrap();
    let again = Renderer::new(&sim, 320, 240).unwrap().render(&mut sim, cam, Channels::Rgb).unwrap();
    assert_eq!(drawn.rgb, again.rgb);
}
