//! The tool placed for a view of the board: the end effector at a stated height above a board
//! point, turned and tilted (detector evaluation, camera benchmarks, the console's tests).

use anyhow::{Context, Result};
use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};
use serde::Serialize;
use vfbench_sim::models::cubesat;
use vfbench_sim::{ArmId, Sim};

/// Where the tool is put for a view: the end effector (plug tip) `ee_height_m` above the board
/// point (x, y) (board frame), turned by `yaw_deg` about the vertical from the home orientation
/// (0: polarity end along +y, the sockets' 0°) and tilted by `tilt_deg` about the tool's x axis.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct View {
    /// The board point's x (m, board frame).
    pub x_m: f64,
    /// … and y (m).
    pub y_m: f64,
    /// The plug tip's height above that point (m).
    pub ee_height_m: f64,
    /// Yaw about the vertical from the home orientation (deg).
    pub yaw_deg: f64,
    /// Tilt about the tool's x axis (deg).
    pub tilt_deg: f64,
}

/// The tool's pose for `view`.
pub fn tool_pose(view: &View) -> Isometry3<f64> {
    let b = cubesat::BACKPLANE_POS_M;
    let p = Vector3::new(b[0] + view.x_m, b[1] + view.y_m, cubesat::BOARD_TOP_Z_M + view.ee_height_m);
    let down = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), (90.0 + view.yaw_deg).to_radians())
        * UnitQuaternion::from_axis_angle(&Vector3::x_axis(), std::f64::consts::PI);
    let rot = down * UnitQuaternion::from_axis_angle(&Vector3::x_axis(), view.tilt_deg.to_radians());
    Isometry3::from_parts(Translation3::from(p), rot)
}

/// Moves the remote arm so that its end effector is at the view's pose (IK from home).
pub fn place(sim: &mut Sim, arm: &ArmId, view: &View) -> Result<()> {
    sim.reset_to_keyframe("home")?;
    crate::ik::solve(sim, arm, &tool_pose(view)).with_context(|| format!("placing the tool for {view:?}"))?;
    Ok(())
}
