//! One CAM1 frame from the study scene through what the detection thread does: grey conversion,
//! the camera model (blur and noise), Algorithm 1 with the study's seven thresholds and the
//! poses in the world (`camera_pipeline::FrameDetector::detect`, with a trial's settings). The frames are real renders, at the tool
//! heights a trial passes through over the board (25, 12 and 5 cm above the backplane's centre,
//! where most connectors are in view), each timed in turn.
//! Run: `cargo bench -p vfbench --bench frame_detection`; figures in results/bench/detector.md.

// criterion's macros define the benchmark group's public function without a doc.
#![allow(missing_docs)]
// A test or benchmark: its failure is its panic.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use criterion::{criterion_group, criterion_main, Criterion};
use rand::SeedableRng;
use vfbench_detector::DetectorParams;
use vfbench_sim::{Channels, Renderer, Sim};
use vfbench_trial::camera::{CameraModel, Sensor};
use vfbench_trial::camera_pipeline::FrameDetector;
use vfbench_trial::perception::TOOL_REJECT_MARGIN_PX;
use vfbench_trial::placement::{place, View};

fn bench(c: &mut Criterion) {
    let mut sim = Sim::load(vfbench_sim::default_scene_path()).expect("the study scene loads");
    let arm = sim.arm("remote_").expect("the remote arm");
    let mut renderer = Renderer::new(&sim, 640, 480).expect("a renderer");
    let cam = sim.camera("cam1").expect("CAM1");
    let mut frames = Vec::new();
    for h in [0.25, 0.12, 0.05] {
        place(&mut sim, &arm, &View { x_m: 0.0, y_m: 0.0, ee_height_m: h, yaw_deg: 0.0, tilt_deg: 0.0 }).expect("the tool placed");
        let frame = renderer.render(&mut sim, cam, Channels::Rgb).expect("a render");
        let ee = sim.site_pose(arm.ee_site()).expect("the ee site");
        frames.push((h, frame, ee));
    }
    let mut detector = FrameDetector {
        sensor: Sensor::new(CameraModel::default()),
        rng: rand_chacha::ChaCha8Rng::seed_from_u64(1),
        params: DetectorParams::default(),
        camera_error: None,
        board_height_error_m: 0.0,
        tool_reject_margin_px: TOOL_REJECT_MARGIN_PX,
    };
    let mut gray = Vec::new();
    for (h, frame, ee) in &frames {
        let found = detector.detect(frame, ee, &mut gray).expect("detection").len();
        c.bench_function(
            &format!("CAM1 frame, tool {:.0} cm above the board ({found} connectors): camera model + Algorithm 1", h * 100.0),
            |b| b.iter(|| detector.detect(frame, ee, &mut gray).expect("detection")),
        );
    }
}

criterion_group!(benches, bench);
criterion_main!(benches);
