//! ref. [7] (Selvaggio, Notomista, Chen, Gao, Trapani & Caldwell, "Enhancing bilateral
//! teleoperation using camera-based online virtual fixtures generation", IROS 2016): fixtures
//! generated from camera detections, one active at a time by hard assignment, the switch between
//! them made passive by an energy tank. Here:
//!
//! m* = argmin_m ‖(μ_m − x_ee)_xy‖                   the active fixture: the nearest tracked connector
//!                                                   (kept unless another is nearer by the hysteresis)
//! w̃ = K (μ_m* ⊟ x_ee)                               a constant-stiffness spring, no insertion-axis row
//! P = w̃ · ẋ_ee                                      the power the fixture would put into the robot
//! α = 1 if P ≤ 0 or E − P Δt ≥ 0, else E / (P Δt)   what the tank can pay for
//! w = α w̃,   E ← min(E − α P Δt, E_max)             the tank pays what the fixture injects and
//!                                                   stores what it absorbs, so E ≥ 0 always
//!
//! A switch moves the spring's rest point: the potential ½ Δxᵀ K Δx jumps, and without the tank
//! the energy the new spring releases would be injected into the loop. With it, the fixture can
//! inject no more than the tank holds (E₀ plus what it absorbed), which bounds the energy any
//! sequence of switches adds. The tank's size and initial level are ours (the reference gives
//! none we could use): E₀ = E_max = 0.1 J, about the potential of a 1500 N/m spring stretched by
//! 1 cm.

use nalgebra::Matrix6;
use serde::{Deserialize, Serialize};
use vfbench_controller::fixture::{bound_wrench, fixture_wrench_tangent, tangent_wrench_to_world, FixtureOutput};
use vfbench_controller::ControllerError;

use super::{FixtureDesign, FixtureForces, FixtureInput, MAX_FIXTURE_FORCE_N, MAX_FIXTURE_TORQUE_NM};
use crate::ranges::{self, ConfigError};

/// ref. [7]'s parameters (`trial.designs.hard_switch`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct HardSwitchParams {
    /// K of the active fixture (translation x, y; rotation), the insertion axis free.
    pub k_translation_n_per_m: f64,
    /// … and its rotational stiffness (N·m/rad).
    pub k_rotation_nm_per_rad: f64,
    /// Initial and maximum tank energy (J).
    pub tank_initial_j: f64,
    /// The energy tank's capacity (J).
    pub tank_max_j: f64,
    /// Another connector takes over only when it is nearer by this much (m). Assumption: 2 mm,
    /// so that detection noise at the midpoint between two connectors does not chatter.
    pub hysteresis_m: f64,
}

impl Default for HardSwitchParams {
    fn default() -> Self {
        HardSwitchParams {
            k_translation_n_per_m: 1500.0,
            k_rotation_nm_per_rad: 20.0,
            tank_initial_j: 0.1,
            tank_max_j: 0.1,
            hysteresis_m: 0.002,
        }
    }
}

impl HardSwitchParams {
    /// Whether every parameter is in its range (`ranges.rs`).
    pub fn validate(&self) -> Result<(), ConfigError> {
        super::validate_stiffness("hard_switch", self.k_translation_n_per_m, self.k_rotation_nm_per_rad)?;
        ranges::TANK_J.check(self.tank_max_j)?;
        ranges::TANK_J.check_at("trial.designs.hard_switch.tank_initial_j", self.tank_initial_j)?;
        if self.tank_initial_j > self.tank_max_j {
            return Err(ConfigError::invalid(
                "trial.designs.hard_switch.tank_initial_j",
                format!("must not exceed tank_max_j ({} J), got {} J", self.tank_max_j, self.tank_initial_j),
            ));
        }
        ranges::HYSTERESIS_M.check(self.hysteresis_m)
    }
}

/// ref. [7]: the nearest tracked connector's spring alone, switched through an energy tank.
pub struct HardSwitch {
    k: Matrix6<f64>,
    tank_j: f64,
    tank_max_j: f64,
    hysteresis_m: f64,
    /// The active fixture's attractor (the connector's insertion pose when it was chosen,
    /// refreshed while it stays the nearest).
    active: Option<vfbench_controller::manifold::Pose>,
    switches: u32,
    last_alpha: f64,
}

impl HardSwitch {
    /// The design with `p`, refused if out of range.
    pub fn new(p: &HardSwitchParams) -> Result<Self, ControllerError> {
        p.validate().map_err(|e| ControllerError::InvalidParameter { name: "hard_switch", reason: e.to_string() })?;
        let (t, r) = (p.k_translation_n_per_m, p.k_rotation_nm_per_rad);
        Ok(HardSwitch {
            k: Matrix6::from_diagonal(&nalgebra::Vector6::new(t, t, 0.0, r, r, r)),
            tank_j: p.tank_initial_j,
            tank_max_j: p.tank_max_j,
            hysteresis_m: p.hysteresis_m,
            active: None,
            switches: 0,
            last_alpha: 1.0,
        })
    }

    /// The tank's energy (J).
    pub fn tank_j(&self) -> f64 {
        self.tank_j
    }

    /// How often the active fixture changed connector.
    pub fn switches(&self) -> u32 {
        self.switches
    }

    /// The active attractor, if any.
    pub fn active(&self) -> Option<&vfbench_controller::manifold::Pose> {
        self.active.as_ref()
    }

    /// The tank's scaling of the last tick's wrench.
    pub fn last_alpha(&self) -> f64 {
        self.last_alpha
    }
}

fn lateral_m(a: &vfbench_controller::manifold::Pose, b: &vfbench_controller::manifold::Pose) -> f64 {
    (a.position - b.position).xy().norm()
}

impl FixtureDesign for HardSwitch {
    fn tick(&mut self, input: &FixtureInput, _: Option<&mut Option<FixtureOutput>>) -> Result<FixtureForces, ControllerError> {
        let x = input.x_ee;
        // Hard assignment: the nearest tracked connector; the active one is refreshed from its
        // track (the nearest within the hysteresis of where it was) unless another is nearer by
        // more than the hysteresis.
        let nearest = input
            .experts
            .as_slice()
            .iter()
            .filter(|g| g.is_finite())
            .min_by(|a, b| lateral_m(&a.mean, x).total_cmp(&lateral_m(&b.mean, x)));
        match (nearest, self.active) {
            (None, _) => {}
            (Some(n), None) => {
                self.active = Some(n.mean);
                self.switches += 1;
            }
            (Some(n), Some(active)) => {
                let same_track = input
                    .experts
                    .as_slice()
                    .iter()
                    .filter(|g| g.is_finite())
                    .min_by(|a, b| lateral_m(&a.mean, &active).total_cmp(&lateral_m(&b.mean, &active)));
                let current =
                    same_track.filter(|g| lateral_m(&g.mean, &active) < self.hysteresis_m.max(1e-3)).map(|g| g.mean).unwrap_or(active);
                if lateral_m(&n.mean, x) + self.hysteresis_m < lateral_m(&current, x) {
                    self.active = Some(n.mean);
                    self.switches += 1;
                } else {
                    self.active = Some(current);
                }
            }
        }
        let mut forces = super::no_forces();
        let Some(target) = self.active else {
            self.last_alpha = 1.0;
            return Ok(forces);
        };
        let mut w = tangent_wrench_to_world(x, &fixture_wrench_tangent(x, &target, &self.k));
        bound_wrench(&mut w, MAX_FIXTURE_FORCE_N, MAX_FIXTURE_TORQUE_NM);
        if w.iter().any(|v| !v.is_finite()) {
            return Err(ControllerError::NonFinite("the hard switch's wrench"));
        }
        // The tank: it pays for the energy the fixture injects (P > 0), stores what it absorbs.
        let power_w = w.dot(input.v_ee);
        let demand_j = power_w * input.dt_s;
        let alpha = if demand_j <= 0.0 || self.tank_j - demand_j >= 0.0 { 1.0 } else { (self.tank_j / demand_j).clamp(0.0, 1.0) };
        self.tank_j = (self.tank_j - alpha * demand_j).clamp(0.0, self.tank_max_j);
        self.last_alpha = alpha;
        forces.wrench_world = alpha * w;
        forces.visual_n = forces.wrench_world.fixed_rows::<3>(0).norm();
        Ok(forces)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;
    use vfbench_controller::fixture::CheckedExperts;
    use vfbench_controller::manifold::{Cov6, Pose, Quat};
    use vfbench_controller::Gaussian;

    fn socket(x: f64, y: f64) -> Gaussian {
        Gaussian::new(Pose::new(nalgebra::Vector3::new(x, y, 0.1), Quat::IDENTITY), Cov6::from_diagonal_element(1e-8))
    }

    fn tick(design: &mut HardSwitch, experts: &CheckedExperts, x: &Pose, v: &nalgebra::Vector6<f64>) -> FixtureForces {
        let input = FixtureInput { t_s: 0.0, dt_s: 1e-3, x_ee: x, v_ee: v, experts, x_expected: x, vision_target: None };
        design.tick(&input, None).expect("tick")
    }

    #[test]
    fn the_active_fixture_is_the_nearest_detection_and_changes_only_past_the_hysteresis() {
        let mut experts = CheckedExperts::new();
        experts.replace([socket(0.0, 0.0), socket(0.03, 0.0)]);
        let mut d = HardSwitch::new(&HardSwitchParams::default()).expect("design");
        let still = nalgebra::Vector6::zeros();
        let at = |x: f64| Pose::new(nalgebra::Vector3::new(x, 0.0, 0.12), Quat::IDENTITY);
        tick(&mut d, &experts, &at(0.004), &still);
        assert_eq!(d.active().map(|p| p.position.x), Some(0.0));
        // Just past the midpoint (16 mm: 1 mm nearer the second, inside the 2 mm hysteresis).
        tick(&mut d, &experts, &at(0.0155), &still);
        assert_eq!(d.active().map(|p| p.position.x), Some(0.0));
        // Nearer the second by more than the hysteresis: switch.
        let f = tick(&mut d, &experts, &at(0.017), &still);
        assert_eq!(d.active().map(|p| p.position.x), Some(0.03));
        assert_eq!(d.switches(), 2);
        assert!(f.wrench_world[0] > 0.0, "pulls towards the new connector: {:?}", f.wrench_world);
        // No detection: no fixture, nothing forgotten.
        experts.replace(std::iter::empty());
        tick(&mut d, &experts, &at(0.02), &still);
        assert_eq!(d.active().map(|p| p.position.x), Some(0.03));
    }

    #[test]
    fn an_empty_tank_lets_the_switch_inject_nothing() {
        // Tank empty from the start: moving with the spring's pull (P > 0) gets no force; moving
        // against it (P < 0) fills the tank, which then pays for the pull.
        let p = HardSwitchParams { tank_initial_j: 0.0, ..HardSwitchParams::default() };
        let mut d = HardSwitch::new(&p).expect("design");
        let mut experts = CheckedExperts::new();
        experts.replace([socket(0.0, 0.0)]);
        let x = Pose::new(nalgebra::Vector3::new(0.005, 0.0, 0.12), Quat::IDENTITY);
        let towards = nalgebra::Vector6::new(-0.1, 0.0, 0.0, 0.0, 0.0, 0.0);
        let f = tick(&mut d, &experts, &x, &towards);
        assert_eq!(f.wrench_world, nalgebra::Vector6::zeros());
        assert_eq!(d.tank_j(), 0.0);
        let away = -towards;
        let f = tick(&mut d, &experts, &x, &away);
        assert!(f.wrench_world[0] < 0.0);
        assert!(d.tank_j() > 0.0);
        let f = tick(&mut d, &experts, &x, &towards);
        assert!(f.wrench_world[0] < 0.0 && d.last_alpha() > 0.0);
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(64))]
        /// Whatever the motion and however the detections jump between connectors, the tank never
        /// goes negative, never exceeds its maximum, and the energy the fixture injects never
        /// exceeds what the tank started with plus what the fixture absorbed.
        #[test]
        fn the_tank_never_goes_negative(moves in proptest::collection::vec((-0.03f64..0.03, -0.03f64..0.03, -0.5f64..0.5, -0.5f64..0.5, 0usize..3), 50..400)) {
            let mut d = HardSwitch::new(&HardSwitchParams::default()).expect("design");
            let sockets = [socket(0.0, 0.0), socket(0.03, 0.0), socket(0.0, 0.048)];
            let mut experts = CheckedExperts::new();
            let (mut injected, mut absorbed) = (0.0, 0.0);
            for (x, y, vx, vy, shown) in moves {
                experts.replace(sockets.iter().take(shown + 1).copied());
                let pose = Pose::new(nalgebra::Vector3::new(x, y, 0.12), Quat::IDENTITY);
                let v = nalgebra::Vector6::new(vx, vy, 0.0, 0.0, 0.0, 0.0);
                let f = tick(&mut d, &experts, &pose, &v);
                let e = f.wrench_world.dot(&v) * 1e-3;
                if e > 0.0 { injected += e } else { absorbed -= e }
                prop_assert!(d.tank_j() >= 0.0 && d.tank_j() <= 0.1 + 1e-15, "tank {}", d.tank_j());
            }
            prop_assert!(injected <= 0.1 + absorbed + 1e-9, "injected {injected} J > 0.1 J + absorbed {absorbed} J");
        }
    }
}
