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
//! | the TDPN's condition at this port | E_out,here(k) ≤ E_in,there(k − D) | [`PassivityController::enforce`] |
//! | the controller (impedance causality) | F ← F − α W v, α = (E_out − E_in,there) / (vᵀ W v Δt), W = diag(1, 1, 1, ρ², ρ², ρ²) | [`PassivityController::enforce`] |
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
    /// The largest damping the controller may add (N·s/m): a bound on the force it can put on a
    /// robot at a near-zero velocity. Beyond it the excess is carried to later ticks.
    pub max_damping_n_s_per_m: f64,
}

impl Default for PassivityController {
    fn default() -> Self {
        PassivityController { max_damping_n_s_per_m: 5_000.0 }
    }
}

/// What the controller did in one tick.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Enforcement {
    /// The damping it added (N·s/m; 0 when the port was passive).
    pub damping_n_s_per_m: f64,
    /// The energy it dissipated (J).
    pub dissipated_j: f64,
}

impl PassivityController {
    /// The port's force for this tick: `force` (what the coupling computed) with the damping that
    /// keeps E_out,here ≤ `allowed_out_j` (E_in at the other port, as received), and books the
    /// tick into `energy`.
    pub fn enforce(
        &self,
        energy: &mut PortEnergy,
        allowed_out_j: f64,
        force: &Vector6<f64>,
        velocity: &Vector6<f64>,
        dt_s: f64,
    ) -> (Vector6<f64>, Enforcement) {
        let power = PortEnergy::power_out_w(force, velocity);
        let mut trial = *energy;
        trial.book(power, dt_s);
        let excess = trial.out_j - allowed_out_j;
        let weighted = weight(velocity);
        let v_w_v = velocity.dot(&weighted);
        if excess <= 0.0 || v_w_v <= 0.0 || !excess.is_finite() {
            *energy = trial;
            return (*force, Enforcement::default());
        }
        let alpha = (excess / (v_w_v * dt_s)).min(self.max_damping_n_s_per_m);
        let corrected = force - weighted * alpha;
        energy.book(PortEnergy::power_out_w(&corrected, velocity), dt_s);
        (corrected, Enforcement { damping_n_s_per_m: alpha, dissipated_j: alpha * v_w_v * dt_s })
    }
}

/// W v: the rotational entries scaled by ρ².
fn weight(v: &Vector6<f64>) -> Vector6<f64> {
    Vector6::new(v[0], v[1], v[2], v[3] * WEIGHT_ROTATION_M2, v[4] * WEIGHT_ROTATION_M2, v[5] * WEIGHT_ROTATION_M2)
}
