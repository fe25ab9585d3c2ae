//! Poses in cylindrical (M2 = S¹ × R² × S³) and spherical (M3 = S² × R¹ × S³) coordinates of a
//! FIXTURE frame, their conversions from and to Cartesian poses (M1 = R³ × S³), and the
//! manifold Jacobians relating their velocities (the follow-up's Appendix H and I).
//!
//! | equation | item |
//! |---|---|
//! | θ = atan2(y, x), r = √(x² + y²), z; q_M2 = Exp(0, 0, −θ) q_M1 (68)–(69) | [`CylindricalPose::from_cartesian`] |
//! | x = r cos θ, y = r sin θ; q_M1 = Exp(0, 0, θ) q_M2 (70) | [`CylindricalPose::to_cartesian`] |
//! | s = p / r, r = ‖p‖; q_M3 = q_align⁻¹ q_M1 (71)–(72) | [`SphericalPose::from_cartesian`] |
//! | p = r s; q_M1 = q_align q_M3 (73) | [`SphericalPose::to_cartesian`] |
//! | J_M = [J_px 0; J_ωx I] (74), M2's J_px (75) and J_ωx (76) | [`cylindrical_jacobian`] |
//! | M3's J_px (77) | [`spherical_jacobian`] |
//! | M3's J_ωx (78), as printed | [`spherical_coupling_as_printed`] |
//!
//! Velocities: a Cartesian twist is [ṗ (world, m/s); ω (body, rad/s)], an M2 velocity
//! [θ̇; ṙ; ż; ω_M2 (body)], an M3 velocity [u̇ (2: ṡ on R_align's x and y axes, rad/s); ṙ;
//! ω_M3 (body)]. q_align is the smallest rotation taking ẑ to s (about ẑ × s); its axes x and y
//! span T_sS².
//!
//! **(78) is exact only without twist.** The align frame turns about s too as s moves: by
//! −ẑ · (s × ṡ)/(1 + s_z) for the smallest rotation. (78) leaves that term out, so it is exact
//! for motions in a meridian plane (and at the pole) and off by that twist elsewhere;
//! [`spherical_jacobian`] includes it, and `controller/tests/coordinates.rs` checks both against
//! finite differences. Both are undefined at r = 0 (the angles are): the functions return a
//! zero angular row there, a documented safe value.

use nalgebra::{Matrix3, Matrix6, Vector3};

use super::circle::Circle;
use crate::manifold::{Pose, Quat};

/// A pose on M2: the angle about the FIXTURE frame's z axis, the radius, the height, and the
/// orientation turned by −θ (its y axis then points along increasing r for the identity).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CylindricalPose {
    /// θ ∈ S¹.
    pub angle: Circle,
    /// r (m).
    pub radius_m: f64,
    /// z (m).
    pub z_m: f64,
    /// q_M2.
    pub rotation: Quat,
}

impl CylindricalPose {
    /// (68)–(69). At r = 0 the angle is 0.
    pub fn from_cartesian(x: &Pose) -> CylindricalPose {
        let p = x.position;
        let angle = Circle::new(p.x, p.y);
        let theta = angle.angle();
        CylindricalPose { angle, radius_m: p.x.hypot(p.y), z_m: p.z, rotation: Quat::from_axis_angle(&Vector3::z(), -theta) * x.rotation }
    }

    /// (70).
    pub fn to_cartesian(&self) -> Pose {
        let theta = self.angle.angle();
        Pose::new(
            Vector3::new(self.radius_m * self.angle.cos, self.radius_m * self.angle.sin, self.z_m),
            Quat::from_axis_angle(&Vector3::z(), theta) * self.rotation,
        )
    }
}

/// A pose on M3: the direction s ∈ S², the radius, and the orientation in the align frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SphericalPose {
    /// s = p / r (ẑ at r = 0).
    pub direction: Vector3<f64>,
    /// r (m).
    pub radius_m: f64,
    /// q_M3.
    pub rotation: Quat,
}

/// q_align: the smallest rotation taking ẑ to the unit `s` (about ẑ × s; at s = −ẑ, π about x).
pub fn align_rotation(s: &Vector3<f64>) -> Quat {
    let axis = Vector3::z().cross(s);
    let n = axis.norm();
    let angle = n.atan2(s.z);
    if n < 1e-12 {
        return if s.z > 0.0 { Quat::IDENTITY } else { Quat::from_axis_angle(&Vector3::x(), std::f64::consts::PI) };
    }
    Quat::from_axis_angle(&(axis / n), angle)
}

impl SphericalPose {
    /// (71)–(72). At r = 0 the direction is ẑ.
    pub fn from_cartesian(x: &Pose) -> SphericalPose {
        let r = x.position.norm();
        let direction = if r > 0.0 { x.position / r } else { Vector3::z() };
        SphericalPose { direction, radius_m: r, rotation: align_rotation(&direction).inv() * x.rotation }
    }

    /// (73).
    pub fn to_cartesian(&self) -> Pose {
        Pose::new(self.direction * self.radius_m, align_rotation(&self.direction) * self.rotation)
    }
}

/// (74)–(76): J_M2 at the Cartesian pose x, with ẋ_M2 = J ẋ_M1.
pub fn cylindrical_jacobian(x: &Pose) -> Matrix6<f64> {
    let p = x.position;
    let rho2 = p.x * p.x + p.y * p.y;
    let mut j = Matrix6::identity();
    if rho2 <= 0.0 {
        j[(0, 0)] = 0.0;
        j[(1, 1)] = 0.0;
        return j;
    }
    let rho = rho2.sqrt();
    let j_px = Matrix3::new(-p.y / rho2, p.x / rho2, 0.0, p.x / rho, p.y / rho, 0.0, 0.0, 0.0, 1.0);
    // (76): Rᵀ ẑ (y, −x, 0) / ρ², the body-frame turn of q_M2 = Exp(−θ ẑ) q_M1 as θ changes.
    let z_body = x.rotation.to_rotation_matrix().transpose() * Vector3::z();
    let j_wx = z_body * Vector3::new(p.y / rho2, -p.x / rho2, 0.0).transpose();
    j.fixed_view_mut::<3, 3>(0, 0).copy_from(&j_px);
    j.fixed_view_mut::<3, 3>(3, 0).copy_from(&j_wx);
    j
}

/// (77) with the exact coupling: J_M3 at the Cartesian pose x, ẋ_M3 = J ẋ_M1; the align
/// frame's twist about s included (the module's note).
pub fn spherical_jacobian(x: &Pose) -> Matrix6<f64> {
    let (r, s, r_align) = spherical_parts(x);
    let mut j = Matrix6::identity();
    if r <= 0.0 {
        j.fixed_view_mut::<2, 3>(0, 0).fill(0.0);
        return j;
    }
    let j_px = Matrix3::from_diagonal(&Vector3::new(1.0 / r, 1.0 / r, 1.0)) * r_align.transpose();
    // ω_align = s × ṡ + t s with ṡ = (I − s sᵀ) ṗ / r and the twist t = −ẑ·(s × ṡ)/(1 + s_z);
    // then ω_M3 = ω_M1 − R_M1ᵀ ω_align.
    let s_cross: Matrix3<f64> = s.cross_matrix() / r;
    let twist_row: nalgebra::RowVector3<f64> = -(Vector3::<f64>::z().transpose() * s_cross) / (1.0 + s.z);
    let omega_align: Matrix3<f64> = s_cross + s * twist_row;
    let j_wx = -x.rotation.to_rotation_matrix().transpose() * omega_align;
    j.fixed_view_mut::<3, 3>(0, 0).copy_from(&j_px);
    j.fixed_view_mut::<3, 3>(3, 0).copy_from(&j_wx);
    j
}

/// (78) as printed: J_ωx = R_M3ᵀ [[0, 1/r, 0], [−1/r, 0, 0], [0, 0, 0]] R_alignᵀ (no twist).
pub fn spherical_coupling_as_printed(x: &Pose) -> Matrix3<f64> {
    let (r, _, r_align) = spherical_parts(x);
    if r <= 0.0 {
        return Matrix3::zeros();
    }
    let m3 = SphericalPose::from_cartesian(x).rotation.to_rotation_matrix();
    m3.transpose() * Matrix3::new(0.0, 1.0 / r, 0.0, -1.0 / r, 0.0, 0.0, 0.0, 0.0, 0.0) * r_align.transpose()
}

/// r, s and R_align of a Cartesian pose.
fn spherical_parts(x: &Pose) -> (f64, Vector3<f64>, Matrix3<f64>) {
    let m3 = SphericalPose::from_cartesian(x);
    (m3.radius_m, m3.direction, align_rotation(&m3.direction).to_rotation_matrix())
}
