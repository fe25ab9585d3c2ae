//! A trial steered from outside, tick by tick: an arbitration that sets the share of the
//! fixture wrench applied between ticks, and the loop's state after each tick, as a learning
//! agent sees it (the Python binding's Gymnasium environment, python/).
//!
//! The share α scales the design's fixture wrench ŵ_VF before the coupling (1)–(2): α = 1 is the
//! design as it is (the same trial, to the digit: the wrench is then left untouched), α = 0 no
//! fixture at all, α > 1 a stiffer one, up to [`MAX_FIXTURE_SCALE`]. The fixture's own bound
//! (the design's maximum force and torque) applies before the scaling.
//!
//! ```text
//! let mut episode = Episode::new(&config, fixtures, &Outputs::default())?;
//! loop {
//!     episode.set_fixture_scale(alpha)?;          // the agent's action
//!     if let Some(end) = episode.tick()? { break episode.finish(end)?; }
//!     let seen = episode.view();                   // the agent's observation
//! }
//! ```

use nalgebra::{Vector3, Vector6};
use vfbench_controller::manifold::Pose;
use vfbench_sim::{Channels, Renderer, Sim};

use crate::designs::FixtureForces;
use crate::ranges::{ConfigError, Range};

/// The largest share of the fixture wrench an arbitration may set.
pub const MAX_FIXTURE_SCALE: f64 = 2.0;

/// The share's valid range, for its errors.
pub const FIXTURE_SCALE: Range = Range {
    path: "fixture_scale",
    low: 0.0,
    low_open: false,
    high: MAX_FIXTURE_SCALE,
    unit: "(a share of the fixture wrench)",
    absolute: false,
};

/// The loop's state after a tick, in the remote world frame (SI units).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct TickView {
    /// The tick's simulated time (s).
    pub t_s: f64,
    /// The remote tool's position relative to the board centre at insertion height, the
    /// expected target of (18) (m).
    pub tool_from_board_m: [f64; 3],
    /// The remote tool's linear velocity (m/s).
    pub tool_velocity_m_per_s: [f64; 3],
    /// The fixture force applied this tick, after the share α (N).
    pub fixture_force_n: [f64; 3],
    /// The operator's hand force on the input device (N, input world frame).
    pub hand_force_n: [f64; 3],
    /// The force the coupling (and a fixture on the operator's side) puts on the input device,
    /// what a haptic device renders to the hand (N, input world frame).
    pub felt_force_n: [f64; 3],
    /// The torque of the same wrench (N·m, input world frame).
    pub felt_torque_n_m: [f64; 3],
    /// The net contact force between plug and board (N).
    pub contact_force_n: f64,
    /// The operator's effort so far, ∫ ‖hand force‖ dt (N·s).
    pub effort_n_s: f64,
}

/// What the episode keeps for steering.
#[derive(Default)]
pub(crate) struct Steer {
    /// α, None for 1 (the design untouched).
    scale: Option<f64>,
    pub(crate) view: TickView,
    renderer: Option<Renderer>,
    /// A person's hand instead of the simulated operator's (`person.rs`).
    pub(crate) person: Option<crate::person::PersonHand>,
    /// No hand on the input device (full automation): the operator's wrench is zero.
    pub(crate) hands_off: bool,
}

impl Steer {
    /// The design's forces with the share α applied.
    pub(crate) fn scaled(&self, mut forces: FixtureForces) -> FixtureForces {
        if let Some(alpha) = self.scale {
            forces.wrench_world *= alpha;
        }
        forces
    }

    /// Keeps what the tick at `t_s` saw and did.
    pub(crate) fn observed(&mut self, t_s: f64, x_ee: &Pose, v_ee: &Vector6<f64>, fixture: &FixtureForces, hand_felt: [&Vector6<f64>; 2]) {
        let [w_hand, w_felt] = hand_felt;
        self.view.felt_force_n = [w_felt[0], w_felt[1], w_felt[2]];
        self.view.felt_torque_n_m = [w_felt[3], w_felt[4], w_felt[5]];
        let f = fixture.wrench_world;
        self.view.t_s = t_s;
        self.view.tool_velocity_m_per_s = [v_ee[0], v_ee[1], v_ee[2]];
        self.view.fixture_force_n = [f[0], f[1], f[2]];
        self.view.hand_force_n = [w_hand[0], w_hand[1], w_hand[2]];
        self.view.tool_from_board_m = [x_ee.position.x, x_ee.position.y, x_ee.position.z];
    }
}

/// A camera image of the remote scene: `width` × `height`, 3 bytes per pixel, top row first.
#[derive(Debug, Clone, PartialEq)]
pub struct RgbImage {
    /// Width (px).
    pub width: u32,
    /// Height (px).
    pub height: u32,
    /// The pixels, row-major, RGB.
    pub rgb: Vec<u8>,
}

impl Steer {
    /// Sets α (see `Episode::set_fixture_scale`).
    pub(crate) fn set_scale(&mut self, alpha: f64) -> Result<(), ConfigError> {
        FIXTURE_SCALE.check(alpha)?;
        self.scale = (alpha != 1.0).then_some(alpha);
        Ok(())
    }

    /// α now.
    pub(crate) fn scale(&self) -> f64 {
        self.scale.unwrap_or(1.0)
    }

    /// The view after the last tick, the tool's position taken from `board_m` and the effort
    /// so far `effort_n_s`.
    pub(crate) fn view(&self, board_m: &Vector3<f64>, effort_n_s: f64) -> TickView {
        let mut view = self.view;
        for (k, p) in view.tool_from_board_m.iter_mut().enumerate() {
            *p -= board_m[k];
        }
        view.effort_n_s = effort_n_s;
        view
    }

    /// An image of `sim` from `camera` (see `Episode::render`).
    pub(crate) fn render(&mut self, sim: &mut Sim, camera: &str, width: u32, height: u32) -> anyhow::Result<RgbImage> {
        let cam = sim.camera(camera)?;
        let renderer = match &mut self.renderer {
            Some(r) => r,
            slot => slot.insert(Renderer::new(sim, width, height)?),
        };
        let frame = renderer.render(sim, cam, Channels::Rgb)?;
        Ok(RgbImage { width: frame.width, height: frame.height, rgb: frame.rgb })
    }
}
