//! From a rendered CAM1 frame to connector pose samples in the world frame: the glue between
//! `vfbench-sim` (images, camera pose from the robot's kinematics) and `vfbench-detector`.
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

use crate::camera::CameraModel;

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
    pub center_px: (f64, f64),
    pub detection: Detection,
}

/// The plane z = `z_world` in the optical camera frame of `world_from_camera`.
pub fn horizontal_plane_in_camera(world_from_camera: &Isometry3<f64>, z_world: f64) -> Plane {
    let normal = world_from_camera.rotation.inverse() * Vector3::z();
    Plane { normal, offset_m: z_world - world_from_camera.translation.vector.z }
}

/// Runs the camera model and Algorithm 1 on a frame and expresses the samples in the world.
pub fn detect_in_world(frame: &Frame, camera: &CameraModel, rng: &mut impl rand::Rng, params: &DetectorParams, top_z_world: f64) -> Result<Vec<WorldDetection>, DetectorError> {
    let k = frame.intrinsics.ok_or_else(|| DetectorError::InvalidParams("frame without intrinsics".into()))?;
    let mut gray = frame.gray();
    camera.apply(&mut gray, frame.width as usize, frame.height as usize, rng);
    let image = GrayImage { width: frame.width, height: frame.height, data: &gray };
    let intrinsics = Intrinsics { fx_px: k.fx_px, fy_px: k.fy_px, cx_px: k.cx_px, cy_px: k.cy_px };
    let plane = horizontal_plane_in_camera(&frame.world_from_camera, top_z_world);
    let dets = detect(&image, &intrinsics, &connector_model(), PoseMethod::Plane(plane), params)?;
    Ok(dets
        .into_iter()
        .map(|d| WorldDetection { samples: d.samples.iter().map(|s| frame.world_from_camera * s).collect(), center_px: d.center_px, detection: d })
        .collect())
}
