//! One 640×480 frame through Algorithm 1 with 7 thresholds (and with 1, the baseline), on a
//! synthetic view of five connectors 10 cm away with 4×4-supersampled edges.
//! Run: `cargo bench -p vfbench-detector --bench frame`; figures in results/bench/detector.md.

// criterion's macros define the benchmark group's public function without a doc.
#![allow(missing_docs)]
// A test or benchmark: its failure is its panic.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use criterion::{criterion_group, criterion_main, Criterion};
use nalgebra::Vector3;
use std::hint::black_box;
use vfbench_detector::{detect, ConnectorModel, DetectorParams, GrayImage, Intrinsics, Plane, PoseMethod};

const W: u32 = 640;
const H: u32 = 480;

fn scene() -> (Vec<u8>, Intrinsics, ConnectorModel) {
    let f = 240.0 / 29f64.to_radians().tan();
    let k = Intrinsics { fx_px: f, fy_px: f, cx_px: 319.5, cy_px: 239.5 };
    let model = ConnectorModel {
        outline_m: [
            Vector3::new(-0.0143, -0.0041, 0.0),
            Vector3::new(0.0173, -0.0041, 0.0),
            Vector3::new(0.0173, 0.0041, 0.0),
            Vector3::new(-0.0143, 0.0041, 0.0),
        ],
    };
    let placed = [(-0.03, -0.02, 1.57), (0.0, -0.02, -1.57), (0.03, -0.02, 1.77), (-0.025, 0.022, 0.0), (0.025, 0.022, 3.04)];
    let mut img = vec![0u8; (W * H) as usize];
    for v in 0..H {
        for u in 0..W {
            let mut acc = 0.0f64;
            for s in 0..16 {
                let (pu, pv) = (u as f64 - 0.375 + 0.25 * (s % 4) as f64, v as f64 - 0.375 + 0.25 * (s / 4) as f64);
                let (x, y) = ((pu - k.cx_px) * 0.1 / f, (pv - k.cy_px) * 0.1 / f);
                let mut val: f64 = 35.0;
                for &(cx, cy, yaw) in &placed {
                    let (sn, cs) = f64::sin_cos(yaw);
                    let (dx, dy) = (x - cx, y - cy);
                    let (a, b) = (dx * cs + dy * sn, dx * sn - dy * cs);
                    if (-0.0143..=0.0173).contains(&a) && b.abs() <= 0.0041 {
                        val = if a.abs() <= 0.0128 && b.abs() <= 0.0026 { 28.0 } else { 210.0 };
                    }
                }
                acc += val;
            }
            img[(v * W + u) as usize] = (acc / 16.0).round() as u8;
        }
    }
    (img, k, model)
}

fn bench(c: &mut Criterion) {
    let (img, k, model) = scene();
    let image = GrayImage { width: W, height: H, data: &img };
    let plane = PoseMethod::Plane(Plane { normal: Vector3::z(), offset_m: 0.1 });
    let seven = DetectorParams::default();
    assert_eq!(seven.thresholds().len(), 7);
    assert_eq!(detect(&image, &k, &model, plane, &seven).unwrap().len(), 5);
    c.bench_function("detect 640x480, 7 thresholds, 5 connectors (plane)", |b| {
        b.iter(|| detect(black_box(&image), &k, &model, plane, &seven).unwrap())
    });
    c.bench_function("detect 640x480, 7 thresholds, 5 connectors (IPPE PnP)", |b| {
        b.iter(|| detect(black_box(&image), &k, &model, PoseMethod::Pnp, &seven).unwrap())
    });
    let one = DetectorParams::single_threshold(100);
    c.bench_function("detect 640x480, 1 threshold (ref. [3] baseline)", |b| {
        b.iter(|| detect(black_box(&image), &k, &model, plane, &one).unwrap())
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
