//! Algorithm 1 on synthetic images with known rectangles: a camera looking straight at a plane
//! 10 cm away, connectors drawn with 4×4 supersampling (soft, anti-aliased borders), clutter that
//! must not be detected. Ground truth: the drawn poses.

// A test or benchmark: its failure is its panic.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use nalgebra::{Isometry3, Matrix3, Rotation3, Translation3, UnitQuaternion, Vector3};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use vfbench_detector::{detect, ConnectorModel, DetectorError, DetectorParams, GrayImage, Intrinsics, Plane, PoseMethod};

const W: u32 = 640;
const H: u32 = 480;
const Z: f64 = 0.10;

fn intrinsics() -> Intrinsics {
    let f = 240.0 / 29f64.to_radians().tan();
    Intrinsics { fx_px: f, fy_px: f, cx_px: 319.5, cy_px: 239.5 }
}

/// The housing of the simulated sockets: outline −14.3…17.3 mm × ±4.1 mm, slot ±12.8 × ±2.6 mm.
fn model() -> ConnectorModel {
    let (x0, x1, y) = (-0.0143, 0.0173, 0.0041);
    ConnectorModel { outline_m: [Vector3::new(x0, -y, 0.0), Vector3::new(x1, -y, 0.0), Vector3::new(x1, y, 0.0), Vector3::new(x0, y, 0.0)] }
}

#[derive(Clone, Copy)]
struct Placed {
    x: f64,
    y: f64,
    yaw: f64,
}

impl Placed {
    fn axes(&self) -> (Vector3<f64>, Vector3<f64>) {
        let (s, c) = self.yaw.sin_cos();
        (Vector3::new(c, s, 0.0), Vector3::new(s, -c, 0.0))
    }
    fn truth(&self) -> Isometry3<f64> {
        let (x, y) = self.axes();
        let z = x.cross(&y);
        let r = Matrix3::from_columns(&[x, y, z]);
        Isometry3::from_parts(
            Translation3::new(self.x, self.y, Z),
            UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(r)),
        )
    }
}

enum Clutter {
    Disc { u: f64, v: f64, r: f64 },
    Square { u: f64, v: f64, half: f64 },
    Line { v: f64, half_width: f64 },
}

fn render(connectors: &[Placed], clutter: &[Clutter]) -> Vec<u8> {
    let k = intrinsics();
    let mut img = vec![0u8; (W * H) as usize];
    for v in 0..H {
        for u in 0..W {
            let mut acc = 0.0f64;
            for su in 0..4 {
                for sv in 0..4 {
                    let (pu, pv) = (u as f64 - 0.375 + 0.25 * su as f64, v as f64 - 0.375 + 0.25 * sv as f64);
                    let p = Vector3::new((pu - k.cx_px) * Z / k.fx_px, (pv - k.cy_px) * Z / k.fy_px, Z);
                    let mut val: f64 = 35.0; // board
                    for c in connectors {
                        let (ex, ey) = c.axes();
                        let d = p - Vector3::new(c.x, c.y, Z);
                        let (a, b) = (d.dot(&ex), d.dot(&ey));
                        if (-0.0143..=0.0173).contains(&a) && b.abs() <= 0.0041 {
                            val = if a.abs() <= 0.0128 && b.abs() <= 0.0026 { 28.0 } else { 210.0 };
                        }
                    }
                    for cl in clutter {
                        let hit = match *cl {
                            Clutter::Disc { u, v, r } => (pu - u).hypot(pv - v) <= r,
                            Clutter::Square { u, v, half } => (pu - u).abs() <= half && (pv - v).abs() <= half,
                            Clutter::Line { v, half_width } => (pv - v).abs() <= half_width,
                        };
                        if hit {
                            val = 200.0;
                        }
                    }
                    acc += val;
                }
            }
            img[(v * W + u) as usize] = (acc / 16.0).round() as u8;
        }
    }
    img
}

fn plane() -> PoseMethod {
    PoseMethod::Plane(Plane { normal: Vector3::z(), offset_m: Z })
}

fn layout() -> Vec<Placed> {
    let half_pi = std::f64::consts::FRAC_PI_2;
    vec![
        Placed { x: -0.030, y: -0.020, yaw: half_pi },
        Placed { x: 0.000, y: -0.020, yaw: -half_pi },
        Placed { x: 0.030, y: -0.020, yaw: half_pi + 0.2 },
        Placed { x: -0.025, y: 0.022, yaw: 0.0 },
        Placed { x: 0.025, y: 0.022, yaw: std::f64::consts::PI - 0.1 },
    ]
}

fn clutter() -> Vec<Clutter> {
    vec![
        Clutter::Disc { u: 60.0, v: 60.0, r: 20.0 },
        Clutter::Square { u: 580.0, v: 60.0, half: 25.0 },
        Clutter::Disc { u: 600.0, v: 420.0, r: 3.0 },
        Clutter::Line { v: 465.0, half_width: 1.5 },
        // A connector-like bar cut by the border.
        Clutter::Square { u: 2.0, v: 240.0, half: 12.0 },
    ]
}

fn match_detection<'a>(dets: &'a [vfbench_detector::Detection], truth: &Isometry3<f64>) -> Option<&'a vfbench_detector::Detection> {
    let k = intrinsics();
    let t = truth.translation.vector;
    let (u, v) = (k.fx_px * t.x / t.z + k.cx_px, k.fy_px * t.y / t.z + k.cy_px);
    dets.iter().find(|d| (d.center_px.0 - u).hypot(d.center_px.1 - v) < 20.0)
}

#[test]
fn every_connector_is_found_grouped_exactly_and_nothing_else() {
    let placed = layout();
    let img = render(&placed, &clutter());
    let image = GrayImage { width: W, height: H, data: &img };
    let params = DetectorParams::default();
    let n_thresholds = params.thresholds().len();
    let dets = detect(&image, &intrinsics(), &model(), plane(), &params).unwrap();
    assert_eq!(dets.len(), placed.len(), "{} detections for {} connectors", dets.len(), placed.len());
    for p in &placed {
        let truth = p.truth();
        let d = match_detection(&dets, &truth).expect("connector not detected");
        // groupByXy: exactly one rectangle per threshold.
        let mut ts: Vec<u8> = d.rects.iter().map(|r| r.threshold).collect();
        ts.dedup();
        assert_eq!(ts, params.thresholds(), "grouping");
        assert_eq!(d.samples.len(), n_thresholds);
        for s in &d.samples {
            let dp = (s.translation.vector - truth.translation.vector).norm();
            let da = (s.rotation.inverse() * truth.rotation).angle();
            assert!(dp < 0.3e-3, "yaw {:.2}: position error {:.3} mm", p.yaw, dp * 1e3);
            // Polarity is never confused (180° would give π).
            assert!(da < 0.5f64.to_radians(), "yaw {:.2}: angle error {:.3} deg", p.yaw, da.to_degrees());
        }
    }
}

#[test]
fn pnp_without_the_plane_also_recovers_the_poses() {
    let placed = layout();
    let img = render(&placed, &[]);
    let image = GrayImage { width: W, height: H, data: &img };
    let dets = detect(&image, &intrinsics(), &model(), PoseMethod::Pnp, &DetectorParams::default()).unwrap();
    assert_eq!(dets.len(), placed.len());
    for p in &placed {
        let truth = p.truth();
        let d = match_detection(&dets, &truth).unwrap();
        for s in &d.samples {
            let dp = (s.translation.vector - truth.translation.vector).norm();
            // In-plane direction of the long axis (yaw) and the tilt of the normal, separately:
            // PnP on four corners of a small, nearly fronto-parallel rectangle is weak in tilt
            // (DESIGN.md), which is why the plane method is the default.
            let (xs, xt) = (s.rotation * Vector3::x(), truth.rotation * Vector3::x());
            let yaw_err =
                (xs.y.atan2(xs.x) - xt.y.atan2(xt.x) + std::f64::consts::PI).rem_euclid(2.0 * std::f64::consts::PI) - std::f64::consts::PI;
            let tilt = (s.rotation * Vector3::z()).dot(&(truth.rotation * Vector3::z())).clamp(-1.0, 1.0).acos();
            assert!(dp < 2e-3, "PnP position error {:.3} mm", dp * 1e3);
            assert!(yaw_err.abs() < 1f64.to_radians(), "PnP yaw error {:.2} deg", yaw_err.to_degrees());
            assert!(tilt < 10f64.to_radians(), "PnP tilt error {:.2} deg", tilt.to_degrees());
        }
    }
}

#[test]
fn the_single_threshold_baseline_uses_the_same_code() {
    let placed = layout();
    let img = render(&placed, &clutter());
    let image = GrayImage { width: W, height: H, data: &img };
    let dets = detect(&image, &intrinsics(), &model(), plane(), &DetectorParams::single_threshold(100)).unwrap();
    assert_eq!(dets.len(), placed.len());
    assert!(dets.iter().all(|d| d.samples.len() == 1 && d.rects[0].threshold == 100));
}

#[test]
fn unusable_images_give_empty_results_or_errors() {
    let k = intrinsics();
    let p = DetectorParams::default();
    let m = model();
    let black = vec![0u8; (W * H) as usize];
    let white = vec![255u8; (W * H) as usize];
    let mut rng = ChaCha8Rng::seed_from_u64(9);
    let noise: Vec<u8> = (0..W * H).map(|_| rng.random::<u8>()).collect();
    for (name, img) in [("black", &black), ("white", &white), ("noise", &noise)] {
        let dets = detect(&GrayImage { width: W, height: H, data: img }, &k, &m, plane(), &p).unwrap();
        assert!(dets.is_empty(), "{name}: {} detections", dets.len());
    }
    assert!(matches!(detect(&GrayImage { width: 0, height: 0, data: &[] }, &k, &m, plane(), &p), Err(DetectorError::EmptyImage { .. })));
    assert!(matches!(
        detect(&GrayImage { width: W, height: H, data: &black[..100] }, &k, &m, plane(), &p),
        Err(DetectorError::WrongSize { .. })
    ));
    // Huge images: a side past the bound is refused before OpenCV sees it (a 20 000 × 1 buffer,
    // small in bytes, whose side OpenCV's 32-bit offsets could still take, to show the bound is
    // the side's); a 4096 × 4096 black image at the bound's scale is searched and holds nothing.
    let wide = vec![0u8; 20_000];
    let r = detect(&GrayImage { width: 20_000, height: 1, data: &wide }, &k, &m, plane(), &p);
    assert!(matches!(r, Err(DetectorError::TooLarge { width: 20_000, height: 1, max: 16_384 })), "{r:?}");
    let message = r.err().map(|e| e.to_string()).unwrap_or_default();
    assert_eq!(message, "image is 20000x1 px; each side must be at most 16384 px");
    let big = vec![0u8; 4096 * 4096];
    assert!(detect(&GrayImage { width: 4096, height: 4096, data: &big }, &k, &m, plane(), &p).unwrap().is_empty());
    let mut blur_scratch = Vec::new();
    let mut wide_mut = wide.clone();
    let r = vfbench_detector::optics::gaussian_blur(&mut wide_mut, 20_000, 1, 1.0, &mut blur_scratch);
    assert!(matches!(r, Err(DetectorError::TooLarge { .. })), "{r:?}");
    let bad = DetectorParams { min_samples: 99, ..Default::default() };
    assert!(matches!(
        detect(&GrayImage { width: W, height: H, data: &black }, &k, &m, plane(), &bad),
        Err(DetectorError::InvalidParams(_))
    ));
    // Intrinsics no camera has: an error, not nonsense poses.
    for (fx, fy, cx) in
        [(f64::INFINITY, k.fy_px, k.cx_px), (-k.fx_px, k.fy_px, k.cx_px), (k.fx_px, 0.0, k.cx_px), (k.fx_px, k.fy_px, f64::NAN)]
    {
        let bad_k = Intrinsics { fx_px: fx, fy_px: fy, cx_px: cx, cy_px: k.cy_px };
        let r = detect(&GrayImage { width: W, height: H, data: &black }, &bad_k, &m, plane(), &p);
        assert!(matches!(r, Err(DetectorError::InvalidParams(ref s)) if s.contains("intrinsics")), "{fx} {fy} {cx}: {r:?}");
    }
}
