//! Accuracy of the detector on CAM1 renders against the simulator's ground truth, over camera
//! heights, yaw, tilt and lighting (`vfbench eval-detector`, tests in
//! experiments/tests/detector_on_renders.rs).

use anyhow::Result;
use nalgebra::Isometry3;
use serde::Serialize;
use vfbench_controller::gaussian::{Gaussian, MleSettings};
use vfbench_controller::manifold::{Pose, Quat};
use vfbench_detector::DetectorParams;
use vfbench_sim::models::cubesat;
use vfbench_sim::{ArmId, Channels, Renderer, Sim};

use vfbench_report::stats::mean;
use vfbench_trial::camera::CameraModel;
use vfbench_trial::detection::{detect_in_world, housing_top_z_m, DetectorSetup, ToolMask};
pub use vfbench_trial::lighting::{Lighting, Lights};
pub use vfbench_trial::placement::{place, tool_pose, View};

/// One detected connector compared with the truth.
#[derive(Debug, Clone, Serialize)]
pub struct ConnectorResult {
    /// The socket.
    pub label: char,
    /// Samples (thresholds) in its detection.
    pub samples: usize,
    /// Distance from the camera to the connector (m).
    pub camera_distance_m: f64,
    /// Error of the samples' mean (Fréchet mean, (5)): position (m) and full angle (deg).
    pub position_error_m: f64,
    /// The sample mean's angle error (deg).
    pub angle_error_deg: f64,
    /// RMS distance of the samples from their mean: position (m) and angle (deg).
    pub spread_m: f64,
    /// The samples' angular spread (deg).
    pub spread_deg: f64,
}

/// One view of the evaluation: where the tool was, the lighting, what was found.
#[derive(Debug, Clone, Serialize)]
pub struct ViewResult {
    /// The tool's placement.
    pub view: View,
    /// The lighting.
    pub lighting: Lighting,
    /// CAM1's height above the board (m).
    pub camera_height_m: f64,
    /// Each connector found, against its socket.
    pub connectors: Vec<ConnectorResult>,
    /// Detections farther than 5 mm from every socket.
    pub false_detections: usize,
    /// Algorithm 1's time on the frame (ms).
    pub detect_ms: f64,
}

fn to_pose(iso: &Isometry3<f64>) -> Pose {
    Pose::new(iso.translation.vector, Quat::from_nalgebra(&iso.rotation))
}

/// What the evaluation renders with: the scene, a 640×480 renderer, the remote arm that holds the
/// camera and the scene's lights as written.
pub struct Rig {
    /// The scene.
    pub sim: Sim,
    /// CAM1's renderer.
    pub renderer: Renderer,
    /// The remote arm.
    pub arm: ArmId,
    /// The scene's lights.
    pub lights: Lights,
}

impl Rig {
    /// Loads `scene` with its renderer, arm and lights.
    pub fn load(scene: &std::path::Path) -> Result<Rig> {
        let sim = Sim::load(scene)?;
        let arm = sim.arm("remote_")?;
        let lights = Lights::of(&sim)?;
        let renderer = Renderer::new(&sim, 640, 480)?;
        Ok(Rig { sim, renderer, arm, lights })
    }
}

/// Renders CAM1 for a view under a lighting and compares every detection with the sockets.
pub fn evaluate_view(
    rig: &mut Rig,
    params: &DetectorParams,
    camera: &CameraModel,
    seed: u64,
    view: &View,
    lighting: Lighting,
) -> Result<ViewResult> {
    let Rig { sim, renderer, arm, lights } = rig;
    let (sim, arm, lights) = (&mut *sim, &*arm, &*lights);
    place(sim, arm, view)?;
    lights.apply(sim, lighting)?;
    let cam = sim.camera("cam1")?;
    let frame = renderer.render(sim, cam, Channels::Rgb)?;
    lights.apply(sim, Lighting::Nominal)?;
    let t = std::time::Instant::now();
    let mut rng = vfbench_trial::seeds::rng(seed, vfbench_trial::seeds::Stream::DetectorEval);
    let ee = sim.site_pose(arm.ee_site())?;
    let mask = ToolMask::new(&frame, &ee, 2.0);
    let mut sensor = vfbench_trial::camera::Sensor::new(*camera);
    let setup = DetectorSetup { params, top_z_world: housing_top_z_m(), mask: Some(&mask) };
    let dets = detect_in_world(&frame, &mut sensor, &mut Vec::new(), &mut rng, setup)?;
    let detect_ms = t.elapsed().as_secs_f64() * 1e3;
    let truths: Vec<(char, Isometry3<f64>)> =
        cubesat::SOCKETS.iter().map(|s| Ok((s.label, sim.body_pose(sim.body(&format!("socket_{}", s.label))?)?))).collect::<Result<_>>()?;
    let cam_pos = frame.world_from_camera.translation.vector;
    let mut connectors = Vec::new();
    let mut false_detections = 0;
    for d in &dets {
        let poses: Vec<Pose> = d.samples.iter().map(to_pose).collect();
        let settings = MleSettings { min_variance: [0.0; 6], ..Default::default() };
        let mean = Gaussian::mle(&poses, &settings).map(|e| e.gaussian.mean).unwrap_or(poses[0]);
        let nearest =
            truths.iter().map(|(l, t)| (*l, *t, (t.translation.vector - mean.position).norm())).min_by(|a, b| a.2.total_cmp(&b.2));
        let Some((label, truth, dist)) = nearest else { continue };
        if dist > 0.005 {
            false_detections += 1;
            continue;
        }
        let truth_pose = to_pose(&truth);
        let n = poses.len() as f64;
        let spread_m = (poses.iter().map(|p| (p.position - mean.position).norm_squared()).sum::<f64>() / n).sqrt();
        let spread_deg = (poses.iter().map(|p| (mean.rotation.inv() * p.rotation).angle().powi(2)).sum::<f64>() / n).sqrt().to_degrees();
        connectors.push(ConnectorResult {
            label,
            samples: poses.len(),
            camera_distance_m: (truth.translation.vector - cam_pos).norm(),
            position_error_m: dist,
            angle_error_deg: (truth_pose.rotation.inv() * mean.rotation).angle().to_degrees(),
            spread_m,
            spread_deg,
        });
    }
    connectors.sort_by_key(|c| c.label);
    Ok(ViewResult { view: *view, lighting, camera_height_m: cam_pos.z - cubesat::BOARD_TOP_Z_M, connectors, false_detections, detect_ms })
}

/// The evaluation grid: heights × yaw × tilt × lighting, plus a tilt sweep.
pub fn grid(quick: bool) -> Vec<(View, Lighting)> {
    let heights: &[f64] = if quick { &[0.05, 0.25] } else { &[0.01, 0.05, 0.10, 0.15, 0.25] };
    let yaws: &[f64] = if quick { &[0.0, 180.0] } else { &[0.0, 30.0, -45.0, 180.0] };
    let tilts: &[f64] = if quick { &[0.0, 15.0] } else { &[0.0, 8.0, 15.0] };
    let lights: &[Lighting] = if quick { &[Lighting::Nominal, Lighting::Dim] } else { &Lighting::ALL };
    let mut out = Vec::new();
    for &h in heights {
        for &yaw in yaws {
            for &tilt in tilts {
                for &l in lights {
                    out.push((View { x_m: 0.0, y_m: 0.0, ee_height_m: h, yaw_deg: yaw, tilt_deg: tilt }, l));
                }
            }
        }
    }
    out
}

/// The evaluation's report.
#[derive(Debug, Serialize)]
pub struct EvalReport {
    /// Where and by what it was made.
    pub provenance: vfbench_study::provenance::Provenance,
    /// The grid of views, every lighting.
    pub views: Vec<ViewResult>,
    /// The tilt sweep (nominal light, 10 cm).
    pub tilt_sweep: Vec<ViewResult>,
}

/// Runs the evaluation (`quick`: a coarser grid).
pub fn run(scene: &std::path::Path, quick: bool) -> Result<EvalReport> {
    let mut rig = Rig::load(scene)?;
    let params = DetectorParams::default();
    let camera = CameraModel::default();
    let mut views = Vec::new();
    for (i, (view, lighting)) in grid(quick).into_iter().enumerate() {
        views.push(evaluate_view(&mut rig, &params, &camera, i as u64, &view, lighting)?);
    }
    let mut tilt_sweep = Vec::new();
    let step = if quick { 20 } else { 5 };
    for tilt in (0..=60).step_by(step) {
        let view = View { x_m: 0.0, y_m: 0.0, ee_height_m: 0.10, yaw_deg: 0.0, tilt_deg: tilt as f64 };
        tilt_sweep.push(evaluate_view(&mut rig, &params, &camera, 1000 + tilt as u64, &view, Lighting::Nominal)?);
    }
    Ok(EvalReport { provenance: vfbench_study::provenance::Provenance::collect(), views, tilt_sweep })
}

/// The upper median: for an even count the upper of the middle two (NaN for an empty list). The
/// committed evaluation tables use it; `stats::median` averages the middle two.
pub fn upper_median(v: &[f64]) -> f64 {
    if v.is_empty() {
        return f64::NAN;
    }
    let mut s = v.to_vec();
    s.sort_by(|a, b| a.total_cmp(b));
    s[s.len() / 2]
}

/// eval.md.
pub fn markdown(r: &EvalReport) -> String {
    let mut s = String::from("# Detector accuracy on CAM1 renders\n\n");
    s.push_str(&format!("Command: `{}`, revision `{}`, {}.\n\n", r.provenance.command, r.provenance.git_revision, r.provenance.date_utc));
    s.push_str("Per end-effector height (camera ≈ 5 cm higher), over yaw, tilt and lighting; errors of each connector's sample mean against the socket pose in MuJoCo.\n\n");
    s.push_str("| ee height (cm) | camera height (cm) | lighting | views | connectors found | median pos. error (mm) | max pos. error (mm) | median angle error (°) | max angle error (°) | median spread (mm) | median spread (°) | false det. | camera model + detection (ms) |\n|---|---|---|---|---|---|---|---|---|---|---|---|---|\n");
    let mut keys: Vec<(i64, String)> =
        r.views.iter().map(|v| ((v.view.ee_height_m * 1000.0).round() as i64, format!("{:?}", v.lighting))).collect();
    keys.sort();
    keys.dedup();
    for (h, l) in keys {
        let vs: Vec<&ViewResult> =
            r.views.iter().filter(|v| (v.view.ee_height_m * 1000.0).round() as i64 == h && format!("{:?}", v.lighting) == l).collect();
        let cs: Vec<&ConnectorResult> = vs.iter().flat_map(|v| v.connectors.iter()).collect();
        let pe: Vec<f64> = cs.iter().map(|c| c.position_error_m * 1e3).collect();
        let ae: Vec<f64> = cs.iter().map(|c| c.angle_error_deg).collect();
        s.push_str(&format!(
            "| {:.0} | {:.1} | {} | {} | {} | {:.3} | {:.3} | {:.2} | {:.2} | {:.3} | {:.2} | {} | {:.1} |\n",
            h as f64 / 10.0,
            mean(&vs.iter().map(|v| v.camera_height_m * 100.0).collect::<Vec<_>>()),
            l,
            vs.len(),
            cs.len(),
            upper_median(&pe),
            pe.iter().copied().fold(0.0, f64::max),
            upper_median(&ae),
            ae.iter().copied().fold(0.0, f64::max),
            upper_median(&cs.iter().map(|c| c.spread_m * 1e3).collect::<Vec<_>>()),
            upper_median(&cs.iter().map(|c| c.spread_deg).collect::<Vec<_>>()),
            vs.iter().map(|v| v.false_detections).sum::<usize>(),
            mean(&vs.iter().map(|v| v.detect_ms).collect::<Vec<_>>()),
        ));
    }
    s.push_str("\nTilt sweep (ee 10 cm above the board centre, nominal lighting): connectors found and worst errors.\n\n| tilt (°) | found | max pos. error (mm) | max angle error (°) |\n|---|---|---|---|\n");
    for v in &r.tilt_sweep {
        s.push_str(&format!(
            "| {:.0} | {} | {:.3} | {:.2} |\n",
            v.view.tilt_deg,
            v.connectors.len(),
            v.connectors.iter().map(|c| c.position_error_m * 1e3).fold(0.0, f64::max),
            v.connectors.iter().map(|c| c.angle_error_deg).fold(0.0, f64::max)
        ));
    }
    s
}

/// The figure of the evaluation (`detector_accuracy.png`): position and angle error of every
/// detected connector against the camera's height per lighting (dots; line: the upper median per
/// height), connectors found per view, and the tilt sweep's errors. Returns its caption.
pub fn figures(r: &EvalReport, out: &std::path::Path) -> Result<&'static str> {
    use vfbench_report::figures::{scatter_panels, ScatterPanel};
    let cm = |v: &ViewResult| v.camera_height_m * 100.0;
    let top_cm = r.views.iter().map(cm).fold(0.0, f64::max) + 3.0;
    let x_desc = "camera height above the board (cm)".to_string();
    let panels = vec![
        ScatterPanel {
            title: "Position error of each detected connector".into(),
            x_desc: x_desc.clone(),
            y_desc: "error of the sample mean (mm; open: > 1 mm)".into(),
            x_range: (0.0, top_cm),
            y_range: (0.0, 1.0),
            series: per_lighting(r, &|v| v.connectors.iter().map(|c| c.position_error_m * 1e3).collect()),
        },
        ScatterPanel {
            title: "Angle error of each detected connector".into(),
            x_desc: x_desc.clone(),
            y_desc: "error of the sample mean (°; open: > 2°)".into(),
            x_range: (0.0, top_cm),
            y_range: (0.0, 2.0),
            series: per_lighting(r, &|v| v.connectors.iter().map(|c| c.angle_error_deg).collect()),
        },
        ScatterPanel {
            title: "Connectors found per view (of those in the image)".into(),
            x_desc,
            y_desc: "connectors detected".into(),
            x_range: (0.0, top_cm),
            y_range: (0.0, 6.5),
            series: per_lighting(r, &|v| vec![v.connectors.len() as f64]),
        },
        tilt_panel(r),
    ];
    scatter_panels(&out.join("detector_accuracy.png"), 2, &panels)?;
    Ok("Detector accuracy on CAM1 renders (640×480, the camera model applied) against the sockets' poses in MuJoCo. \
        Top: the error of each detected connector's sample mean (dots; line: the upper median per height) against the camera's height, per lighting. \
        Bottom left: connectors found per view (lines: the upper median). \
        Bottom right: the tilt sweep, the worst position error of each view and the number of connectors found.")
}

/// One series per lighting: every value of `value` at its view's camera height (cm), and the
/// upper median of each grid height (the end effector's; the tilt moves the camera a little) at
/// the group's mean camera height.
fn per_lighting(r: &EvalReport, value: &dyn Fn(&ViewResult) -> Vec<f64>) -> Vec<vfbench_report::figures::ScatterSeries> {
    use plotters::style::RGBColor;
    let colour = |l: Lighting| match l {
        Lighting::Nominal => RGBColor(31, 119, 180),
        Lighting::Dim => RGBColor(127, 127, 127),
        Lighting::Harsh => RGBColor(255, 127, 14),
    };
    let cm = |v: &ViewResult| v.camera_height_m * 100.0;
    let ee_mm = |v: &ViewResult| (v.view.ee_height_m * 1000.0).round() as i64;
    Lighting::ALL
        .iter()
        .map(|&l| {
            let vs: Vec<&ViewResult> = r.views.iter().filter(|v| v.lighting == l).collect();
            let points: Vec<(f64, f64)> = vs.iter().flat_map(|v| value(v).into_iter().map(move |y| (cm(v), y))).collect();
            let mut heights: Vec<i64> = vs.iter().map(|v| ee_mm(v)).collect();
            heights.sort();
            heights.dedup();
            let line = heights
                .iter()
                .filter_map(|&h| {
                    let group: Vec<&&ViewResult> = vs.iter().filter(|v| ee_mm(v) == h).collect();
                    let ys: Vec<f64> = group.iter().flat_map(|v| value(v)).collect();
                    let x = mean(&group.iter().map(|v| cm(v)).collect::<Vec<_>>());
                    (!ys.is_empty()).then(|| (x, upper_median(&ys)))
                })
                .collect();
            vfbench_report::figures::ScatterSeries { name: format!("{l:?} lighting"), colour: colour(l), points, line }
        })
        .collect()
}

/// The tilt sweep's panel: each view's worst position error and the connectors found.
fn tilt_panel(r: &EvalReport) -> vfbench_report::figures::ScatterPanel {
    use plotters::style::RGBColor;
    use vfbench_report::figures::{ScatterPanel, ScatterSeries};
    let tilt: Vec<(f64, f64)> =
        r.tilt_sweep.iter().flat_map(|v| v.connectors.iter().map(move |c| (v.view.tilt_deg, c.position_error_m * 1e3))).collect();
    let tilt_max: Vec<(f64, f64)> = r
        .tilt_sweep
        .iter()
        .filter(|v| !v.connectors.is_empty())
        .map(|v| (v.view.tilt_deg, v.connectors.iter().map(|c| c.position_error_m * 1e3).fold(0.0, f64::max)))
        .collect();
    let found: Vec<(f64, f64)> = r.tilt_sweep.iter().map(|v| (v.view.tilt_deg, v.connectors.len() as f64)).collect();
    ScatterPanel {
        title: "Tilt of the camera (ee 10 cm above the board, nominal)".into(),
        x_desc: "tilt (°)".into(),
        y_desc: "position error (mm); found connectors".into(),
        x_range: (-2.0, 62.0),
        y_range: (0.0, 6.5),
        series: vec![
            ScatterSeries {
                name: "position error, worst of the view (mm)".into(),
                colour: RGBColor(214, 39, 40),
                points: tilt,
                line: tilt_max,
            },
            ScatterSeries { name: "connectors found".into(), colour: RGBColor(44, 160, 44), points: Vec::new(), line: found },
        ],
    }
}
