//! Time-domain passivity over a delayed link: a passivity observer at each port of the
//! communication two-port and a passivity controller that keeps the energy leaving the network
//! at one port below the energy that entered it at the other, as that energy is known there after
//! the link's delay. This is the time delay power network (TDPN) of Artigas, Ryu, Preusche and
//! Hirzinger ("Network representation and passivity of delayed teleoperation systems", IROS 2011),
//! built on the observer and controller of Hannaford & Ryu ("Time-domain passivity control of
//! haptic interfaces", IEEE T-RA 2002) and Ryu, Kwon & Hannaford (IEEE T-RO 2004).
//!
//! | quantity | formula | item |
//! |---|---|---|
//! | power out of the network at a port | P(k) = F(k) · v(k) | [`PortEnergy::power_out_w`] |
//! | energy in / out, split by sign | E_in(k) = Σ max(−P, 0) Δt, E_out(k) = Σ max(P, 0) Δt | [`PortEnergy`] |
//! | the TDPN's condition at this port | E_out,here(k) ≤ E_in,there(k − D) | both controllers |
//! | the controller, impedance causality (velocity in, force out) | F ← F − α W v, α = (E_out − E_in,there) / (vᵀ W v Δt), W = diag(1, 1, 1, ρ², ρ², ρ²) | [`PassivityController::enforce_impedance`] |
//! | the controller, admittance causality (force in, velocity out) | v ← v − β W⁻¹ F, β = (E_out − E_in,there) / (Fᵀ W⁻¹ F Δt) | [`PassivityController::enforce_admittance`] |
//!
//! The two-port is the communication channel alone (Artigas et al.): at the input device it
//! takes the device's velocity and gives the force that came down; at the remote side it gives
//! the commanded motion (the input's, delayed) to the coupling spring and takes the spring's
//! force. The spring, the damper and the robots are passive on their own. With no delay the
//! channel is lossless (what leaves one port entered the other in the same tick) and the
//! controllers do nothing.
//!
//! The port's force and velocity are 6-vectors [force; torque] and [v; ω]. Their product mixes
//! N·m/s with N·m·rad/s, which are both watts. The controller's damping does too: it damps
//! rotation by α · ρ², where ρ = [`ROTATION_LENGTH_M`], so that a rotation of 1 rad/s counts
//! like a tool point ρ from the axis moving at ρ m/s.

use nalgebra::Vector6;

/// ρ (m): the length that turns the controller's translational damping into rotational damping
/// (module docs). About the plug's size.
pub const ROTATION_LENGTH_M: f64 = 0.05;

/// ρ², the weight of the rotational entries in vᵀ W v.
pub const WEIGHT_ROTATION_M2: f64 = ROTATION_LENGTH_M * ROTATION_LENGTH_M;

/// The energy bookkeeping of one port (module docs).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct PortEnergy {
    /// Energy that entered the network through this port (J).
    pub in_j: f64,
    /// Energy that left the network through this port (J).
    pub out_j: f64,
}

impl PortEnergy {
    /// F · v: the power leaving the network at the port (W), for F the force the network applies
    /// and v the velocity of what it applies it to.
    pub fn power_out_w(force: &Vector6<f64>, velocity: &Vector6<f64>) -> f64 {
        force.dot(velocity)
    }

    /// Books one tick of power `power_out_w` over `dt_s`.
    pub fn book(&mut self, power_out_w: f64, dt_s: f64) {
        if power_out_w >= 0.0 {
            self.out_j += power_out_w * dt_s;
        } else {
            self.in_j -= power_out_w * dt_s;
        }
    }

    /// E_in − E_out: the port's own observer (a lone port's passivity).
    pub fn net_in_j(&self) -> f64 {
        self.in_j - self.out_j
    }
}

/// The passivity controller of one port (module docs).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PassivityController {
    /// The largest damping the impedance-side controller may add (N·s/m): a bound on the force
    /// it can put on the input device at a near-zero velocity. Beyond it the excess is carried to
    /// later ticks.
    pub max_damping_n_s_per_m: f64,
    /// The largest velocity the admittance-side controller may take from the commanded motion
    /// in one tick (m/s, or its weighted equivalent): a bound on the drift one tick can add.
    /// Default unbounded: with a bound of 0.05 m/s the excess it leaves waiting let the
    /// channel's energy fall to −100 to −800 J in trials over 0.1–1 s (measured 2026-12-24), so
    /// passivity is kept exact and the drift is what the controller costs.
    pub max_correction_m_per_s: f64,
    /// The time constant with which the remote side gives back the position drift its
    /// controller took, from energy the channel has to spare (s; Artigas et al., "Position
    /// drift compensation in time domain passivity based teleoperation", IROS 2010). Infinite:
    /// no compensation.
    pub drift_time_constant_s: f64,
}

impl Default for PassivityController {
    fn default() -> Self {
        PassivityController { max_damping_n_s_per_m: 5_000.0, max_correction_m_per_s: f64::INFINITY, drift_time_constant_s: 0.5 }
    }
}

/// What the controller did in one tick.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Enforcement {
    /// Its gain: the damping α it added (N·s/m) at an impedance port, the admittance β
    /// (m/(N·s)) at an admittance port; 0 when the port was passive.
    pub gain: f64,
    /// The energy it dissipated (J).
    pub dissipated_j: f64,
}

impl PassivityController {
    /// A port of impedance causality (the network takes a velocity, gives a force: the input
    /// device's). The port's force for this tick: `force` with the damping that keeps E_out,here
    /// ≤ `allowed_out_j` (E_in at the other port, as received), F ← F − α W v; books the tick
    /// into `energy`.
    pub fn enforce_impedance(
        &self,
        energy: &mut PortEnergy,
        allowed_out_j: f64,
        force: &Vector6<f64>,
        velocity: &Vector6<f64>,
        dt_s: f64,
    ) -> (Vector6<f64>, Enforcement) {
        let cap = |_: &Vector6<f64>| self.max_damping_n_s_per_m;
        let Some((weighted, alpha, v_w_v)) = correction(energy, allowed_out_j, (force, velocity), dt_s, velocity, WEIGHT_ROTATION_M2, cap)
        else {
            return (*force, Enforcement::default());
        };
        let corrected = force - weighted * alpha;
        energy.book(PortEnergy::power_out_w(&corrected, velocity), dt_s);
        (corrected, Enforcement { gain: alpha, dissipated_j: alpha * v_w_v * dt_s })
    }

    /// A port of admittance causality (the network gives a velocity, takes a force: the remote
    /// side's, where the link delivers the commanded motion to the coupling spring). The port's
    /// velocity for this tick: `velocity` moved against the force, v ← v − β W⁻¹ F (W⁻¹ =
    /// diag(1, 1, 1, ρ⁻², ρ⁻², ρ⁻²)), so that E_out,here ≤ `allowed_out_j`; books the tick.
    /// The velocity taken away is the position drift the caller integrates.
    pub fn enforce_admittance(
        &self,
        energy: &mut PortEnergy,
        allowed_out_j: f64,
        force: &Vector6<f64>,
        velocity: &Vector6<f64>,
        dt_s: f64,
    ) -> (Vector6<f64>, Enforcement) {
        // The correction's size bounded (the remote's commanded motion can be slowed or
        // reversed by at most this much in one tick); beyond it the excess waits.
        let cap = |weighted: &Vector6<f64>| self.max_correction_m_per_s / weighted.norm();
        let Some((weighted, beta, f_w_f)) =
            correction(energy, allowed_out_j, (force, velocity), dt_s, force, 1.0 / WEIGHT_ROTATION_M2, cap)
        else {
            return (*velocity, Enforcement::default());
        };
        let corrected = velocity - weighted * beta;
        energy.book(PortEnergy::power_out_w(force, &corrected), dt_s);
        (corrected, Enforcement { gain: beta, dissipated_j: beta * f_w_f * dt_s })
    }
}

/// What both controllers share: the excess this tick would leave, the weighted vector `of`
/// (W v or W⁻¹ F, rotation scaled by `w`) the correction runs along, its quadratic form, and the
/// gain that dissipates the excess, at most `cap(W of)`. None when the port stays passive or
/// there is nothing to correct along; the tick is then booked as it is.
fn correction(
    energy: &mut PortEnergy,
    allowed_out_j: f64,
    (force, velocity): (&Vector6<f64>, &Vector6<f64>),
    dt_s: f64,
    of: &Vector6<f64>,
    w: f64,
    cap: impl Fn(&Vector6<f64>) -> f64,
) -> Option<(Vector6<f64>, f64, f64)> {
    let excess = excess_j(energy, allowed_out_j, force, velocity, dt_s)?;
    let weighted = weight(of, w);
    let quadratic = of.dot(&weighted);
    if quadratic <= 0.0 {
        energy.book(PortEnergy::power_out_w(force, velocity), dt_s);
        return None;
    }
    Some((weighted, (excess / (quadratic * dt_s)).min(cap(&weighted)), quadratic))
}

/// The energy by which this tick would take E_out past `allowed_out_j`, if it would (J); if it
/// would not, the tick is booked and None returned.
fn excess_j(energy: &mut PortEnergy, allowed_out_j: f64, force: &Vector6<f64>, velocity: &Vector6<f64>, dt_s: f64) -> Option<f64> {
    let power = PortEnergy::power_out_w(force, velocity);
    let mut trial = *energy;
    trial.book(power, dt_s);
    let excess = trial.out_j - allowed_out_j;
    if excess > 0.0 && excess.is_finite() {
        Some(excess)
    } else {
        *energy = trial;
        None
    }
}

/// The rotational entries of `v` scaled by `w`.
fn weight(v: &Vector6<f64>, w: f64) -> Vector6<f64> {
    Vector6::new(v[0], v[1], v[2], v[3] * w, v[4] * w, v[5] * w)
}
