//! Wave variables (Niemeyer & Slotine, "Stable adaptive teleoperation", IEEE J. Oceanic Eng.
//! 1991; "Telemanipulation with time delays", IJRR 2004): each side sends a wave, not a
//! position or a force, and a channel that delays or loses waves stores or destroys their
//! energy but never makes any, whatever the delay.
//!
//! | quantity | formula (per axis, wave impedance b) | function |
//! |---|---|---|
//! | the input side's force on the device | F_dev = √(2b) v_m − b ẋ_m | [`input_force`] |
//! | the wave it sends | u_m = √(2b) ẋ_m − v_m | [`input_wave`] |
//! | the remote side's commanded velocity (spring K, damper D to the robot; Δx = x_s ⊖ x_sd) | ẋ_sd = (√(2b) u_s + K Δx + D ẋ_s) / (b + D) | [`remote_velocity`] |
//! | the wave it sends back | v_s = u_s − √(2/b) F_c | [`remote_wave`] |
//! | power in at the input, out at the remote | ½u_m² − ½v_m², ½u_s² − ½v_s² | (the tests) |
//!
//! Here u_s(t) = u_m(t − T) and v_m(t) = v_s(t − T). A wave that does not arrive in a tick is
//! taken as zero, not held: a held wave would be energy repeated (Niemeyer & Slotine 2004).

use nalgebra::Vector6;

/// The wave impedance b per axis: N·s/m for translation, N·m·s/rad for rotation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WaveParams {
    /// b.
    pub impedance: Vector6<f64>,
}

impl Default for WaveParams {
    /// b = 40 N·s/m and 0.6 N·m·s/rad, the coupling's damping (`teleop::TeleopParams`).
    fn default() -> Self {
        WaveParams { impedance: Vector6::new(40.0, 40.0, 40.0, 0.6, 0.6, 0.6) }
    }
}

/// F_dev = √(2b) v_m − b ẋ_m: the force on the input device from the incoming wave.
pub fn input_force(b: &Vector6<f64>, v_m: &Vector6<f64>, xd_m: &Vector6<f64>) -> Vector6<f64> {
    Vector6::from_fn(|i, _| (2.0 * b[i]).sqrt() * v_m[i] - b[i] * xd_m[i])
}

/// u_m = √(2b) ẋ_m − v_m.
pub fn input_wave(b: &Vector6<f64>, v_m: &Vector6<f64>, xd_m: &Vector6<f64>) -> Vector6<f64> {
    Vector6::from_fn(|i, _| (2.0 * b[i]).sqrt() * xd_m[i] - v_m[i])
}

/// ẋ_sd = (√(2b) u_s + K Δx + D ẋ_s) / (b + D), Δx = x_s ⊖ x_sd (from the command to the
/// robot): the commanded velocity that solves u_s = (b ẋ_sd + F_c) / √(2b) with the spring's
/// force on the robot F_c = −K Δx + D (ẋ_sd − ẋ_s).
pub fn remote_velocity(
    b: &Vector6<f64>,
    stiffness: &Vector6<f64>,
    damping: &Vector6<f64>,
    u_s: &Vector6<f64>,
    dx_command_to_robot: &Vector6<f64>,
    xd_s: &Vector6<f64>,
) -> Vector6<f64> {
    Vector6::from_fn(|i, _| {
        ((2.0 * b[i]).sqrt() * u_s[i] + stiffness[i] * dx_command_to_robot[i] + damping[i] * xd_s[i]) / (b[i] + damping[i])
    })
}

/// v_s = u_s − √(2/b) F_c.
pub fn remote_wave(b: &Vector6<f64>, u_s: &Vector6<f64>, f_c: &Vector6<f64>) -> Vector6<f64> {
    Vector6::from_fn(|i, _| u_s[i] - (2.0 / b[i]).sqrt() * f_c[i])
}
