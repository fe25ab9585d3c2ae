//! Poses of the task: the insertion pose of a socket, the plug's state against it, and the
//! conversions between nalgebra isometries and the controller's poses.

use nalgebra::{Isometry3, Vector3};
use vfbench_controller::manifold::{Pose, Quat};
use vfbench_sim::models::cubesat;

/// The plug is at a socket when its tip lies within this lateral distance of the socket's axis
/// (m): about the plug's alignment tolerance. The metrics measure the trajectory fixture's share
/// at the target inside it (`metrics::AT_TARGET_LATERAL_M`), and the false-fixture pull gives a
/// socket this close no direction (`false_pull::UNDER_TIP_M`).
pub const AT_SOCKET_LATERAL_M: f64 = 0.002;

/// The controller's pose of a nalgebra isometry.
pub fn to_pose(iso: &Isometry3<f64>) -> Pose {
    Pose::new(iso.translation.vector, Quat::from_nalgebra(&iso.rotation))
}

/// The inverse of [`to_pose`].
pub fn to_isometry(p: &Pose) -> Isometry3<f64> {
    Isometry3::from_parts(p.position.into(), p.rotation.to_nalgebra())
}

/// Socket body frame → insertion pose of the end effector (the socket site): up by the floor,
/// turned by 180° about x.
pub fn insertion_offset() -> Pose {
    Pose::new(Vector3::new(0.0, 0.0, cubesat::FLOOR_M), Quat::from_axis_angle(&Vector3::x(), std::f64::consts::PI))
}

/// The insertion pose (the `socket_X` site) of a socket from the model's constants, without
/// loading the model: backplane position, the socket's place and yaw on the board, the site's
/// offset. `tests/geometry.rs` checks it against MuJoCo's site poses.
pub fn socket_insertion_pose(socket: &cubesat::Socket) -> Pose {
    let b = cubesat::BACKPLANE_POS_M;
    let body = Pose::new(
        Vector3::new(b[0] + socket.x_m, b[1] + socket.y_m, cubesat::BOARD_TOP_Z_M),
        Quat::from_axis_angle(&Vector3::z(), socket.yaw_deg.to_radians()),
    );
    body.compose(&insertion_offset())
}

/// Where the plug tip is against a socket's insertion pose.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct InsertionState {
    /// Distance from the socket axis (m).
    pub lateral_m: f64,
    /// Angle between the plug and the socket (rad).
    pub angle_rad: f64,
    /// Fraction of the full insertion depth (1 at the cavity floor, 0 at the rim).
    pub depth_fraction: f64,
}

/// The plug tip `ee` against the insertion pose `site`.
pub fn insertion_state(ee: &Pose, site: &Pose) -> InsertionState {
    let local = site.rotation.inv().rotate(&(ee.position - site.position));
    // Site z points into the cavity; the tip is at full depth at local z = 0.
    InsertionState {
        lateral_m: (local.x * local.x + local.y * local.y).sqrt(),
        angle_rad: (site.rotation.inv() * ee.rotation).angle(),
        depth_fraction: (cubesat::CAVITY_DEPTH_M + local.z) / cubesat::CAVITY_DEPTH_M,
    }
}

/// The insertion poses of every socket from the model's constants (for figures; no model
/// loaded), in board order.
pub fn analytic_sockets() -> Vec<(char, Pose)> {
    cubesat::SOCKETS.iter().map(|s| (s.label, socket_insertion_pose(s))).collect()
}
