//! Automating a trajectory fixture (the follow-up's Section VI-D): the direction the
//! demonstrations went at the end effector's place on the trajectory, and the velocity
//! controller of the DS fixture (32) pushing along it, added to the fixture's spring.
//!
//! | equation | item |
//! |---|---|
//! | δ = μ_{j+1,pos} − μ_{j,pos}, δ̃ = δ / ‖δ‖ (35) | [`automation_direction`] |
//! | w̃_VF = w_VF + w_VF,aut, w_VF,aut = D (ẋ_aut δ̃ − ẋ_ee) (36) with (32) | [`automation_wrench`] |
//!
//! μ_j and μ_{j+1} are the two interpolation points the trajectory expert is made of
//! ([`TrajectoryFixture::bracketing_samples`]), in the order of the trajectory. At its end (the
//! last segment, the end effector projected onto its last point or beyond) there is no
//! direction left and the automation adds nothing: the fixture's spring holds the last pose.
//! The speed ẋ_aut is the caller's (the follow-up gives none).

use nalgebra::Vector3;

use super::dynamical_system::velocity_wrench;
use crate::error::ControllerError;
use crate::manifold::Pose;
use crate::trajectory::TrajectoryFixture;

/// (35): δ̃ at x_ee, None at the trajectory's end or on a segment of zero length.
pub fn automation_direction(trajectory: &TrajectoryFixture, x_ee: &Pose) -> Result<Option<Vector3<f64>>, ControllerError> {
    let (a, b, s) = trajectory.bracketing_samples(x_ee)?;
    let samples = trajectory.samples();
    // At the last sample itself s is 1 up to rounding.
    if b + 1 == samples.len() && s >= 1.0 - 1e-9 {
        return Ok(None);
    }
    let delta = samples[b].mean.position - samples[a].mean.position;
    let norm = delta.norm();
    Ok((norm > 1e-12).then(|| delta / norm))
}

/// (36)'s automation term w_VF,aut = D (ẋ_aut δ̃ − ẋ_ee) (a force, N), zero where (35) gives
/// no direction; D in N·s/m, ẋ_aut in m/s, ẋ_ee the end effector's linear velocity (m/s).
pub fn automation_wrench(
    trajectory: &TrajectoryFixture,
    x_ee: &Pose,
    ee_velocity_m_per_s: &Vector3<f64>,
    speed_m_per_s: f64,
    damping_n_s_per_m: f64,
) -> Result<Vector3<f64>, ControllerError> {
    Ok(match automation_direction(trajectory, x_ee)? {
        Some(direction) => velocity_wrench(damping_n_s_per_m, &(speed_m_per_s * direction), ee_velocity_m_per_s),
        None => Vector3::zeros(),
    })
}
