//! The camera model on one 640 × 480 frame (blur σ = 1.2 px and noise σ = 2 grey levels, the
//! defaults): `cargo bench -p vfbench --bench camera`.

// criterion's macros define the benchmark group's public function without a doc.
#![allow(missing_docs)]
// A test or benchmark: its failure is its panic.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use criterion::{criterion_group, criterion_main, Criterion};
use rand::SeedableRng;
use vfbench_trial::camera::{CameraModel, Sensor};

fn frame() -> Vec<u8> {
    // Rectangles on a gradient: edges for the blur to spread.
    (0..640 * 480)
        .map(|i| {
            let (x, y) = (i % 640, i / 640);
            if (x / 40 + y / 30) % 3 == 0 {
                200
            } else {
                (40 + (x + y) / 8) as u8
            }
        })
        .collect()
}

fn bench(c: &mut Criterion) {
    let img = frame();
    let mut sensor = Sensor::new(CameraModel::default());
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(1);
    let mut buf = img.clone();
    c.bench_function("camera model 640x480 (blur + noise)", |b| {
        b.iter(|| {
            buf.copy_from_slice(&img);
            sensor.apply(&mut buf, 640, 480, &mut rng).unwrap();
        })
    });
    let mut ahead = Sensor::new(CameraModel::default());
    c.bench_function("noise drawn ahead 640x480 (Sensor::prepare_noise)", |b| {
        b.iter(|| {
            ahead.prepare_noise(640 * 480, &mut rng);
            buf.copy_from_slice(&img);
            ahead.apply(&mut buf, 640, 480, &mut rng).unwrap();
        })
    });
    let mut blur_only = Sensor::new(CameraModel { noise_sigma: 0.0, ..CameraModel::default() });
    c.bench_function("blur 640x480, sigma 1.2 px", |b| {
        b.iter(|| {
            buf.copy_from_slice(&img);
            blur_only.apply(&mut buf, 640, 480, &mut rng).unwrap();
        })
    });
}

/// The renderer's RGB → grey conversion (`Frame::gray_into`), before the camera model.
fn grey(c: &mut Criterion) {
    let mut frame = vfbench_sim::Frame { width: 640, height: 480, ..Default::default() };
    frame.rgb = (0..640 * 480 * 3).map(|i| ((i * 7) % 256) as u8).collect();
    let mut out = Vec::new();
    c.bench_function("grey conversion 640x480 (Frame::gray_into)", |b| b.iter(|| frame.gray_into(&mut out)));
}

criterion_group!(benches, bench, grey);
criterion_main!(benches);
