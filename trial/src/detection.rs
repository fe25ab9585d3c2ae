//! From a rendered CAM1 frame to connector pose samples in the world frame, and the tool mask:
//! the glue between `vfbench-sim` (images, camera pose from kinematics) and `vfbench-detector`.
//!
//! The detector's connector frame is the socket body frame of `models/cubesat` (origin at the
//! cavity centre on the board surface, z up, x towards the polarity end); its visible outline is
//! the top face of the housing. The plane of that face is known from the expected board height
//! (the paper supplies the PCB location externally) and the camera pose (the robot's forward
//! kinematics): `PoseMethod::Plane`.

use nalgebra::{Isometry3, Vector3};
use vfbench_detector::{detect, ConnectorModel, Detection, DetectorError, DetectorParams, GrayImage, Intrinsics, Plane, PoseMethod};
use vfbench_sim::models::cubesat;
use vfbench_sim::Frame;

use crate::camera::Sensor;

/// The housing outline in the socket frame, from the model's dimensions.
pub fn connector_model() -> ConnectorModel {
    let (x0, x1) = cubesat::housing_extent_x_m();
    let y = cubesat::housing_half_width_m();
    let z = cubesat::housing_height_m();
    ConnectorModel { outline_m: [Vector3::new(x0, -y, z), Vector3::new(x1, -y, z), Vector3::new(x1, y, z), Vector3::new(x0, y, z)] }
}

/// Height of the housings' top faces in the world (m).
pub fn housing_top_z_m() -> f64 {
    cubesat::BOARD_TOP_Z_M + cubesat::housing_height_m()
}

/// One detected connector in the world frame.
#[derive(Debug, Clone)]
pub struct WorldDetection {
    /// world_from_connector for each threshold's rectangle.
    pub samples: Vec<Isometry3<f64>>,
    /// The detection's centre in the image (px).
    pub center_px: (f64, f64),
    /// Algorithm 1's detection (camera frame).
    pub detection: Detection,
}

/// The plane z = `z_world` in the optical camera frame of `world_from_camera`.
pub fn horizontal_plane_in_camera(world_from_camera: &Isometry3<f64>, z_world: f64) -> Plane {
    let normal = world_from_camera.rotation.inverse() * Vector3::z();
    Plane { normal, offset_m: z_world - world_from_camera.translation.vector.z }
}

/// Pixels of CAM1's image covered by the robot's own tool (plug, subsystem board, gripper),
/// dilated by `margin_px`: the in-hand camera is rigidly attached to the tool, so this is known
/// from the tool's geometry (models::tool) and the end-effector pose, without looking.
pub struct ToolMask {
    /// Image width (px).
    pub width: u32,
    /// Image height (px).
    pub height: u32,
    /// Convex hulls of the projected tool boxes (counter-clockwise), tested on demand: a frame
    /// needs a few dozen queries, not a raster.
    hulls: Vec<Vec<(f64, f64)>>,
    margin_px: f64,
}

/// The tool's boxes relative to the end-effector site (the plug's tip, at tool z = EE_Z_M), as
/// (centre, half extents) in the end-effector frame: the plug, the subsystem board, the gripper.
pub fn tool_boxes_ee() -> [([f64; 3], [f64; 3]); 3] {
    use vfbench_sim::models::tool;
    let ee_z = tool::EE_Z_M;
    let plug = cubesat::PLUG_HALF_M;
    [
        ([0.0, 0.0, -plug[2]], plug),
        ([0.0, 0.0, 2.0 * tool::GRIPPER_HALF_M[2] + tool::SUBSYSTEM_HALF_M[2] - ee_z], tool::SUBSYSTEM_HALF_M),
        ([0.0, 0.0, tool::GRIPPER_HALF_M[2] - ee_z], tool::GRIPPER_HALF_M),
    ]
}

impl ToolMask {
    /// The tool's silhouette in `frame` seen from CAM1 with the end effector at `world_from_ee`, dilated by `margin_px`.
    pub fn new(frame: &Frame, world_from_ee: &Isometry3<f64>, margin_px: f64) -> ToolMask {
        let (w, h) = (frame.width, frame.height);
        let mut hulls = Vec::new();
        let Some(k) = frame.intrinsics else { return ToolMask { width: w, height: h, hulls, margin_px } };
        let cam_from_world = frame.world_from_camera.inverse();
        for (c, half) in tool_boxes_ee() {
            let mut pts: Vec<(f64, f64)> = Vec::new();
            for i in 0..8 {
                let s = |b: usize| if i & (1 << b) != 0 { 1.0 } else { -1.0 };
                let local = nalgebra::Point3::new(c[0] + s(0) * half[0], c[1] + s(1) * half[1], c[2] + s(2) * half[2]);
                let p = cam_from_world * (world_from_ee * local);
                // Points behind or at the camera: project them onto a near plane.
                let z = p.z.max(1e-3);
                pts.push((k.fx_px * p.x / z + k.cx_px, k.fy_px * p.y / z + k.cy_px));
            }
            hulls.push(convex_hull(pts));
        }
        ToolMask { width: w, height: h, hulls, margin_px }
    }

    /// True if the pixel lies inside a tool hull or within the margin of it.
    pub fn covers(&self, u: f64, v: f64) -> bool {
        if u < 0.0 || v < 0.0 || u >= self.width as f64 || v >= self.height as f64 {
            return false;
        }
        self.hulls.iter().any(|hull| hull.len() >= 3 && signed_inside_distance(hull, (u, v)) >= -self.margin_px)
    }

    /// True if any point of the detection's outline (9 per side) or its centre lies on the tool:
    /// a connector the tool partly hides has a distorted outline and a biased pose.
    pub fn touches(&self, d: &vfbench_detector::Detection) -> bool {
        d.rects.iter().any(|r| {
            let c = &r.corners_px;
            (0..4).any(|i| {
                let (a, b) = (c[i], c[(i + 1) % 4]);
                (0..9).any(|k| {
                    let s = k as f64 / 9.0;
                    self.covers(a.0 + s * (b.0 - a.0), a.1 + s * (b.1 - a.1))
                })
            }) || self.covers(r.center_px.0, r.center_px.1)
        })
    }
}

fn convex_hull(mut p: Vec<(f64, f64)>) -> Vec<(f64, f64)> {
    p.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.total_cmp(&b.1)));
    let cross = |o: (f64, f64), a: (f64, f64), b: (f64, f64)| (a.0 - o.0) * (b.1 - o.1) - (a.1 - o.1) * (b.0 - o.0);
    let mut hull: Vec<(f64, f64)> = Vec::new();
    for pass in 0..2 {
        let start = hull.len();
        let iter: Box<dyn Iterator<Item = &(f64, f64)>> = if pass == 0 { Box::new(p.iter()) } else { Box::new(p.iter().rev()) };
        for &q in iter {
            while hull.len() >= start + 2 && cross(hull[hull.len() - 2], hull[hull.len() - 1], q) <= 0.0 {
                hull.pop();
            }
            hull.push(q);
        }
        hull.pop();
    }
    hull
}

/// Distance of p inside a counter-clockwise convex polygon (negative outside: minus the distance
/// to the nearest edge line, which is a lower bound of the true outside distance near edges).
fn signed_inside_distance(hull: &[(f64, f64)], p: (f64, f64)) -> f64 {
    let n = hull.len();
    let mut inside = f64::INFINITY;
    for i in 0..n {
        let (a, b) = (hull[i], hull[(i + 1) % n]);
        let (ex, ey) = (b.0 - a.0, b.1 - a.1);
        let len = (ex * ex + ey * ey).sqrt().max(1e-9);
        inside = inside.min((ex * (p.1 - a.1) - ey * (p.0 - a.0)) / len);
    }
    inside
}

/// What the detector is told for a frame: its parameters, the housings' top height in the world
/// (the plane of Algorithm 1's pose method) and the tool mask, if any.
#[derive(Clone, Copy)]
pub struct DetectorSetup<'a> {
    /// Algorithm 1's parameters.
    pub params: &'a DetectorParams,
    /// The housings' top in the world (m): the plane the outline lies on.
    pub top_z_world: f64,
    /// The tool's mask, whose detections are dropped.
    pub mask: Option<&'a ToolMask>,
}

/// Runs the camera model and Algorithm 1 on a frame and expresses the samples in the world.
/// Detections that touch the tool mask (partly hidden by the tool) are dropped.
pub fn detect_in_world(
    frame: &Frame,
    sensor: &mut Sensor,
    gray: &mut Vec<u8>,
    rng: &mut impl rand::Rng,
    setup: DetectorSetup,
) -> Result<Vec<WorldDetection>, DetectorError> {
    detect_in_world_from(frame, &frame.world_from_camera, sensor, gray, rng, setup)
}

/// [`detect_in_world`] with the camera pose the detector believes (`world_from_camera`), which a
/// calibration error makes differ from the frame's true one.
pub fn detect_in_world_from(
    frame: &Frame,
    world_from_camera: &Isometry3<f64>,
    sensor: &mut Sensor,
    gray: &mut Vec<u8>,
    rng: &mut impl rand::Rng,
    setup: DetectorSetup,
) -> Result<Vec<WorldDetection>, DetectorError> {
    let DetectorSetup { params, top_z_world, mask } = setup;
    let k = frame.intrinsics.ok_or_else(|| DetectorError::InvalidParams("frame without intrinsics".into()))?;
    frame.gray_into(gray);
    sensor.apply(gray, frame.width as usize, frame.height as usize, rng)?;
    let image = GrayImage { width: frame.width, height: frame.height, data: gray };
    let intrinsics = Intrinsics { fx_px: k.fx_px, fy_px: k.fy_px, cx_px: k.cx_px, cy_px: k.cy_px };
    let plane = horizontal_plane_in_camera(world_from_camera, top_z_world);
    let dets = detect(&image, &intrinsics, &connector_model(), PoseMethod::Plane(plane), params)?;
    Ok(dets
        .into_iter()
        .filter(|d| mask.map(|m| !m.touches(d)).unwrap_or(true))
        .map(|d| WorldDetection {
            samples: d.samples.iter().map(|s| world_from_camera * s).collect(),
            center_px: d.center_px,
            detection: d,
        })
        .collect())
}
