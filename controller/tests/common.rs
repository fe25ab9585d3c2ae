//! Shared test helpers (included with `mod common;`).

// A test or benchmark: its failure is its panic.
#![allow(clippy::unwrap_used, clippy::expect_used)]
#![allow(dead_code)]

use nalgebra::Vector3;
use proptest::prelude::*;
use vfbench_controller::manifold::{Pose, Quat};

/// Rotations over both hemispheres of S³.
pub fn quat_strategy() -> impl Strategy<Value = Quat> {
    // Uniform-ish on S³ from four normal-like components; both hemispheres appear.
    (-1.0f64..1.0, -1.0f64..1.0, -1.0f64..1.0, -1.0f64..1.0)
        .prop_filter("not too small", |(w, x, y, z)| w * w + x * x + y * y + z * z > 1e-3)
        .prop_map(|(w, x, y, z)| Quat::new(w, x, y, z))
}

/// Poses within 1 m of the origin, any rotation.
pub fn pose_strategy() -> impl Strategy<Value = Pose> {
    ((-1.0f64..1.0, -1.0f64..1.0, -1.0f64..1.0), quat_strategy()).prop_map(|((x, y, z), q)| Pose::new(Vector3::new(x, y, z), q))
}

/// Same rotation (q or −q).
pub fn same_rotation(a: &Quat, b: &Quat, tol: f64) -> bool {
    (a.dot(b).abs() - 1.0).abs() < tol
}

/// A pose pointing down (insertion along world −z), yaw in radians: the attractor convention of
/// the sockets (z into the cavity, x towards the polarity end).
pub fn down_pose(x: f64, y: f64, z: f64, yaw: f64) -> Pose {
    let q = Quat::from_axis_angle(&Vector3::z(), yaw) * Quat::from_axis_angle(&Vector3::x(), std::f64::consts::PI);
    Pose::new(Vector3::new(x, y, z), q)
}
