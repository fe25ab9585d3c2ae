//! The detector on CAM1 renders from the simulator, against the true socket poses from MuJoCo:
//! accuracy at 10 cm, spread growing with distance, polarity never confused, graceful degradation
//! with tilt. (The full table: `vfbench eval-detector`, detector/README.md.)

// A test or benchmark: its failure is its panic.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use vfbench_detector::DetectorParams;
use vfbench_experiments::detector_eval::{evaluate_view, upper_median as median, Lighting, Rig, View, ViewResult};
use vfbench_trial::camera::CameraModel;

fn bench() -> Rig {
    Rig::load(&vfbench_sim::default_scene_path()).unwrap()
}

fn eval(b: &mut Rig, view: View, lighting: Lighting, seed: u64) -> ViewResult {
    evaluate_view(b, &DetectorParams::default(), &CameraModel::default(), seed, &view, lighting).unwrap()
}

fn view(ee_height_m: f64, yaw_deg: f64, tilt_deg: f64) -> View {
    View { x_m: 0.0, y_m: 0.0, ee_height_m, yaw_deg, tilt_deg }
}

#[test]
fn at_ten_centimetres_every_detection_is_within_a_millimetre_and_a_degree() {
    let mut b = bench();
    let mut found = 0;
    for (i, (yaw, tilt)) in [(0.0, 0.0), (30.0, 0.0), (180.0, 0.0), (-45.0, 8.0), (0.0, 15.0)].into_iter().enumerate() {
        for lighting in Lighting::ALL {
            // ee 5 cm above the board: the camera is ≈ 10 cm above it.
            let r = eval(&mut b, view(0.05, yaw, tilt), lighting, i as u64);
            assert!((r.camera_height_m - 0.10).abs() < 0.015, "camera at {:.3} m", r.camera_height_m);
            assert_eq!(r.false_detections, 0, "{r:?}");
            for c in &r.connectors {
                assert!(c.position_error_m < 1e-3, "{yaw}/{tilt}/{lighting:?} {}: {:.3} mm", c.label, c.position_error_m * 1e3);
                // Polarity: a 180° confusion would show as ≈ 180°.
                assert!(c.angle_error_deg < 1.0, "{yaw}/{tilt}/{lighting:?} {}: {:.2} deg", c.label, c.angle_error_deg);
            }
            found += r.connectors.len();
        }
    }
    assert!(found >= 30, "only {found} detections over 15 views");
}

#[test]
fn sample_spread_grows_with_distance() {
    // The spread itself (metres), median over connectors and views.
    let mut b = bench();
    let metric = |b: &mut Rig, h: f64, lighting: Lighting| {
        let (mut s, mut a) = (Vec::new(), Vec::new());
        for (i, yaw) in [0.0, 30.0, 180.0, -45.0].into_iter().enumerate() {
            let r = eval(b, view(h, yaw, 0.0), lighting, 200 + i as u64);
            s.extend(r.connectors.iter().map(|c| c.spread_m));
            a.extend(r.connectors.iter().map(|c| c.spread_deg));
        }
        (median(&s), median(&a))
    };
    for lighting in [Lighting::Nominal, Lighting::Harsh] {
        let ((s10, a10), (s30, a30)) = (metric(&mut b, 0.05, lighting), metric(&mut b, 0.25, lighting));
        assert!(s10.is_finite() && s30.is_finite());
        assert!(s30 > s10, "{lighting:?}: median spread {:.3} mm at 10 cm vs {:.3} mm at 30 cm", s10 * 1e3, s30 * 1e3);
        assert!(a30 > a10, "{lighting:?}: median angular spread {a10:.3} deg at 10 cm vs {a30:.3} deg at 30 cm");
    }
}

#[test]
fn a_heavily_inclined_camera_loses_the_connectors_gracefully() {
    let mut b = bench();
    let mut counts = Vec::new();
    for tilt in [0.0, 20.0, 40.0, 60.0, 75.0] {
        let r = eval(&mut b, view(0.10, 0.0, tilt), Lighting::Nominal, 300);
        // Whatever it still finds is right (or absent): never a wrong pose or a 180° flip.
        for c in &r.connectors {
            assert!(c.angle_error_deg < 5.0 && c.position_error_m < 5e-3, "tilt {tilt}: {c:?}");
        }
        counts.push(r.connectors.len());
    }
    assert!(counts[0] >= 4, "{counts:?}");
    assert!(counts[4] < counts[0], "tilt does not reduce detections: {counts:?}");
}
