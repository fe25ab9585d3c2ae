//! convertTo6D of Algorithm 1: a rectangle's corners → cam_from_connector.
//!
//! With the plane of the outline known (the board's height from the expected target and the
//! camera pose from the robot, as in the paper where the PCB location is supplied externally),
//! each corner ray meets the plane; the model outline is then fitted rigidly to the four 3-D points
//! (Kabsch). Otherwise OpenCV's IPPE solves the planar PnP problem on the four corners.

use nalgebra::{Isometry3, Matrix3, Rotation3, Translation3, UnitQuaternion, Vector3};
use opencv::core::{Mat, Point2f, Point3f, Vector};
use opencv::prelude::*;

use crate::{ConnectorModel, DetectorError, Intrinsics, PoseMethod, Rect};

/// The pose of the connector whose outline `rect` is (cam_from_connector), by the method asked; None where the rectangle gives none (a ray parallel to the plane, a degenerate PnP).
pub fn convert_to_6d(
    rect: &Rect,
    k: &Intrinsics,
    model: &ConnectorModel,
    method: PoseMethod,
) -> Result<Option<Isometry3<f64>>, DetectorError> {
    match method {
        PoseMethod::Plane(plane) => {
            let mut pts = [Vector3::zeros(); 4];
            for (i, &(u, v)) in rect.corners_px.iter().enumerate() {
                let ray = Vector3::new((u - k.cx_px) / k.fx_px, (v - k.cy_px) / k.fy_px, 1.0);
                let denom = plane.normal.dot(&ray);
                if denom.abs() < 1e-9 {
                    return Ok(None);
                }
                let t = plane.offset_m / denom;
                if !(t.is_finite() && t > 0.0) {
                    return Ok(None);
                }
                pts[i] = ray * t;
            }
            Ok(kabsch(&model.outline_m, &pts))
        }
        PoseMethod::Pnp => pnp(rect, k, model),
    }
}

/// Rigid transform T minimising Σ ‖T m_i − x_i‖² (Kabsch).
pub fn kabsch(model: &[Vector3<f64>; 4], measured: &[Vector3<f64>; 4]) -> Option<Isometry3<f64>> {
    let mc = model.iter().sum::<Vector3<f64>>() / 4.0;
    let xc = measured.iter().sum::<Vector3<f64>>() / 4.0;
    let mut h = Matrix3::zeros();
    for i in 0..4 {
        h += (model[i] - mc) * (measured[i] - xc).transpose();
    }
    let svd = h.svd(true, true);
    let (u, vt) = (svd.u?, svd.v_t?);
    let v = vt.transpose();
    let d = (v * u.transpose()).determinant().signum();
    let r = v * Matrix3::from_diagonal(&Vector3::new(1.0, 1.0, d)) * u.transpose();
    let rot = UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(r));
    let t = xc - rot * mc;
    Some(Isometry3::from_parts(Translation3::from(t), rot))
}

fn pnp(rect: &Rect, k: &Intrinsics, model: &ConnectorModel) -> Result<Option<Isometry3<f64>>, DetectorError> {
    let object: Vector<Point3f> = model.outline_m.iter().map(|p| Point3f::new(p.x as f32, p.y as f32, p.z as f32)).collect();
    let image: Vector<Point2f> = rect.corners_px.iter().map(|&(u, v)| Point2f::new(u as f32, v as f32)).collect();
    let cam = Mat::from_slice_2d(&[[k.fx_px, 0.0, k.cx_px], [0.0, k.fy_px, k.cy_px], [0.0, 0.0, 1.0]])?;
    let dist = Mat::default();
    let mut rvec = Mat::default();
    let mut tvec = Mat::default();
    let ok = opencv::calib3d::solve_pnp(&object, &image, &cam, &dist, &mut rvec, &mut tvec, false, opencv::calib3d::SOLVEPNP_IPPE)?;
    if !ok {
        return Ok(None);
    }
    let r = Vector3::new(*rvec.at::<f64>(0)?, *rvec.at::<f64>(1)?, *rvec.at::<f64>(2)?);
    let t = Vector3::new(*tvec.at::<f64>(0)?, *tvec.at::<f64>(1)?, *tvec.at::<f64>(2)?);
    if !(r.iter().chain(t.iter()).all(|v| v.is_finite())) {
        return Ok(None);
    }
    Ok(Some(Isometry3::from_parts(Translation3::from(t), UnitQuaternion::from_scaled_axis(r))))
}
