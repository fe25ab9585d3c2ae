//! A predictive display's model of the remote that knows contact: the tool is shown where the
//! hand's command puts it, stopped where the board would stop it.
//!
//! ROTEX's predictive graphics (Hirzinger et al., "Sensor-based space robotics — ROTEX and its
//! telerobotic features", IEEE Trans. Robotics and Automation 9(5), 1993) simulated the remote's
//! contacts as well as its motion. The kinematic predictor of `link.rs` shows the tool at the
//! command, through the board if the command goes there; this one adds the board's geometry, as
//! the model's constants give it (`cubesat`), exactly (an optimistic model: the real one would be
//! calibrated, with errors of its own):
//!
//! - a plug within the judge's capture of a socket (lateral offset ≤ `INSERTED_LATERAL_M`, angle
//!   ≤ `INSERTED_ANGLE_DEG`) may go down to the socket's floor;
//! - a plug whose footprint overlaps a housing's stops on its rim;
//! - elsewhere it stops on the board's top.
//!
//! The shown tool keeps the command's orientation and horizontal position: the model has no
//! friction, no compliance and no fixtures (the fixtures act on the robot's side, through the
//! link). Footprints are compared as axis-aligned boxes in the world's x–y plane: a housing's
//! box is exact (every socket's yaw is ±90°), a plug's is exact when the plug is turned like the
//! sockets and slightly larger when it is turned otherwise.

use nalgebra::{Vector2, Vector3};
use vfbench_controller::manifold::Pose;
use vfbench_sim::models::cubesat;

use crate::geometry::{insertion_state, socket_insertion_pose};
use crate::judge::{INSERTED_ANGLE_DEG, INSERTED_LATERAL_M};

/// An axis-aligned box in the world's x–y plane: its lower and upper corners (m).
#[derive(Debug, Clone, Copy, PartialEq)]
struct Footprint {
    low: Vector2<f64>,
    high: Vector2<f64>,
}

impl Footprint {
    /// The box around a rectangle with centre `centre`, local x axis `x_axis` (a unit vector in
    /// the plane) and local extents `[x_low, x_high]` × `[y_low, y_high]` (m).
    fn of_rectangle(centre: Vector2<f64>, x_axis: Vector2<f64>, x_range: [f64; 2], y_range: [f64; 2]) -> Footprint {
        let y_axis = Vector2::new(-x_axis.y, x_axis.x);
        let mut low = Vector2::repeat(f64::INFINITY);
        let mut high = Vector2::repeat(f64::NEG_INFINITY);
        for x in x_range {
            for y in y_range {
                let corner = centre + x_axis * x + y_axis * y;
                low = low.inf(&corner);
                high = high.sup(&corner);
            }
        }
        Footprint { low, high }
    }

    fn overlaps(&self, other: &Footprint) -> bool {
        self.low.x < other.high.x && other.low.x < self.high.x && self.low.y < other.high.y && other.low.y < self.high.y
    }
}

/// One socket as the predictor knows it: its insertion pose (the plug tip at full depth) and
/// its housing's footprint.
#[derive(Debug, Clone, Copy, PartialEq)]
struct ModelSocket {
    insertion: Pose,
    housing: Footprint,
}

/// The board as a predictive display models it.
#[derive(Debug, Clone, PartialEq)]
pub struct ContactPredictor {
    sockets: [ModelSocket; cubesat::SOCKETS.len()],
}

impl Default for ContactPredictor {
    fn default() -> Self {
        ContactPredictor::new()
    }
}

impl ContactPredictor {
    /// The board of the model's constants.
    pub fn new() -> ContactPredictor {
        let (x_low, x_high) = cubesat::housing_extent_x_m();
        let half_width = cubesat::housing_half_width_m();
        let b = cubesat::BACKPLANE_POS_M;
        let sockets = cubesat::SOCKETS.map(|s| {
            let yaw = s.yaw_deg.to_radians();
            let centre = Vector2::new(b[0] + s.x_m, b[1] + s.y_m);
            ModelSocket {
                insertion: socket_insertion_pose(&s),
                housing: Footprint::of_rectangle(centre, Vector2::new(yaw.cos(), yaw.sin()), [x_low, x_high], [-half_width, half_width]),
            }
        });
        ContactPredictor { sockets }
    }

    /// The plug's footprint with its tip at `tool`: the plug's box about the tool's x axis.
    fn plug_footprint(tool: &Pose) -> Footprint {
        let x = tool.rotation.rotate(&Vector3::x());
        let along = Vector2::new(x.x, x.y);
        let norm = along.norm();
        // A plug turned on end (its long axis vertical) has no direction in the plane: its
        // smaller side stands for it.
        let x_axis = if norm > 1e-9 { along / norm } else { Vector2::x() };
        let [hx, hy, _] = cubesat::PLUG_HALF_M;
        Footprint::of_rectangle(tool.position.xy(), x_axis, [-hx, hx], [-hy, hy])
    }

    /// The lowest height the plug tip can reach at `tool`'s horizontal place and orientation
    /// (m, world z): a socket's floor, a housing's rim or the board's top.
    pub fn floor_z_m(&self, tool: &Pose) -> f64 {
        let plug = ContactPredictor::plug_footprint(tool);
        let mut floor = cubesat::BOARD_TOP_Z_M;
        for socket in &self.sockets {
            let state = insertion_state(tool, &socket.insertion);
            let captured = state.lateral_m <= INSERTED_LATERAL_M && state.angle_rad <= INSERTED_ANGLE_DEG.to_radians();
            // The site's z points into the cavity: its rim lies a cavity's depth above the
            // insertion pose, towards −z of the site.
            let rim = socket.insertion.position - socket.insertion.rotation.rotate(&Vector3::z()) * cubesat::CAVITY_DEPTH_M;
            if captured {
                // Inside the capture the plug slides in; it stops on the floor.
                floor = floor.max(socket.insertion.position.z);
            } else if plug.overlaps(&socket.housing) {
                floor = floor.max(rim.z);
            }
        }
        floor
    }

    /// The tool as the display shows it when the hand commands `command`: the command, lifted
    /// to where the board stops it.
    pub fn shown(&self, command: &Pose) -> Pose {
        let mut shown = *command;
        shown.position.z = shown.position.z.max(self.floor_z_m(command));
        shown
    }
}
