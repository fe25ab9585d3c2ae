//! The console's views as a person sees them: CAM1 (in the remote robot's hand) and the scene
//! camera, and what a person can read in them of the plug's tip and the socket's opening
//! ([`crate::operator::vision`]): the corners each view shows, quantised, hidden where the tool
//! is in front, with the person's constant error.
//!
//! This is the perception stage between the simulator and the simulated person: it reads the
//! simulator's poses (the images are made of them), and what leaves it is readings only.
//!
//! | object | corners (its own frame) | reference point |
//! |---|---|---|
//! | the plug | (±PLUG_HALF_x, ±PLUG_HALF_y, 0) (the tip) and (±PLUG_HALF_x, ±PLUG_HALF_y, −2 PLUG_HALF_z) (the top) in the end-effector frame | the end effector (the tip's centre) |
//! | the socket's opening | (±CAVITY_HALF_x, ±CAVITY_HALF_y, −CAVITY_DEPTH) in the insertion frame | the insertion pose (the cavity floor's centre) |
//!
//! Occluders are the tool's three boxes (plug, gripper, subsystem board), placed from the end
//! effector as `detection::ToolMask` places them, and the six socket housings (so the plug's tip
//! is hidden once it is inside a cavity). Not modelled: the arm's links and CAM1's own housing
//! (outside CAM1's view; in the scene view they are above the line to the board).

use std::collections::VecDeque;

use nalgebra::{Isometry3, Point3, Vector3};
use rand_chacha::ChaCha8Rng;
use vfbench_sim::models::cubesat;
use vfbench_sim::{CameraId, PinholeIntrinsics, Sim, SiteId};

use crate::operator::vision::{
    plug_corners_ee, read_object, socket_corners_insertion, Bias, Occluder, Reading, View, ViewGeometry, Viewer,
};
use crate::operator::{Eyes, Look};

/// The scene camera's name in the scene (`scenes/cubesat_insertion.xml`).
pub const SCENE_CAMERA: &str = "cam2";
/// The in-hand camera's name.
pub const HAND_CAMERA: &str = "cam1";

/// Which object a reading is of.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Object {
    /// The plug's tip.
    PlugTip = 0,
    /// The socket.
    Socket = 1,
}

/// The tool's boxes as occluders, from the end effector's pose (`detection::tool_boxes_ee`, the
/// boxes of the detector's tool mask).
pub fn tool_occluders(world_from_ee: &Isometry3<f64>) -> [Occluder; 3] {
    crate::detection::tool_boxes_ee().map(|(c, half)| Occluder {
        world_from_box: world_from_ee * Isometry3::translation(c[0], c[1], c[2]),
        half_m: Vector3::new(half[0], half[1], half[2]),
    })
}

/// The six socket housings as occluders (solid boxes: a ray from outside cannot pass through a
/// housing's open top without meeting a wall or the floor).
pub fn housing_occluders() -> [Occluder; 6] {
    let b = cubesat::BACKPLANE_POS_M;
    let (x_lo, x_hi) = cubesat::housing_extent_x_m();
    let half = Vector3::new(0.5 * (x_hi - x_lo), cubesat::housing_half_width_m(), 0.5 * cubesat::housing_height_m());
    cubesat::SOCKETS.map(|s| {
        let world_from_body = Isometry3::from_parts(
            nalgebra::Translation3::new(b[0] + s.x_m, b[1] + s.y_m, cubesat::BOARD_TOP_Z_M),
            nalgebra::UnitQuaternion::from_axis_angle(&Vector3::z_axis(), s.yaw_deg.to_radians()),
        );
        Occluder { world_from_box: world_from_body * Isometry3::translation(0.5 * (x_lo + x_hi), 0.0, half.z), half_m: half }
    })
}

/// Everything that can hide a corner from a view: the tool's boxes and the housings.
pub fn occluders(world_from_ee: &Isometry3<f64>) -> [Occluder; 9] {
    let (tool, housings) = (tool_occluders(world_from_ee), housing_occluders());
    std::array::from_fn(|i| if i < 3 { tool[i] } else { housings[i - 3] })
}

/// The console's views of the scene loaded in `sim`, at its current kinematics (the end
/// effector `ee_site`'s pose fixes CAM1's place on the tool), each shown at `image_px`.
pub fn view_geometry(sim: &Sim, ee_site: SiteId, image_px: [u32; 2], viewer: Viewer) -> Result<ViewGeometry, vfbench_sim::SimError> {
    let [w, h] = image_px;
    let view_of = |cam: CameraId| -> Result<View, vfbench_sim::SimError> {
        Ok(View {
            world_from_camera: vfbench_sim::render::optical_from_mujoco(sim.camera_pose_mujoco(cam)?),
            intrinsics: PinholeIntrinsics::from_fovy(sim.camera_fovy_deg(cam)?, w, h),
        })
    };
    let hand = view_of(sim.camera(HAND_CAMERA)?)?;
    let scene_view = view_of(sim.camera(SCENE_CAMERA)?)?;
    let ee_from_hand_camera = sim.site_pose(ee_site)?.inverse() * hand.world_from_camera;
    Ok(ViewGeometry { ee_from_hand_camera, hand_intrinsics: hand.intrinsics, scene_view, viewer })
}

/// How long the stage keeps the scene's past (s): longer than any visual delay a population
/// draws (at most 2 s, `population.rs`).
const HISTORY_S: f64 = 2.5;

/// The perception stage of a trial: it keeps the recent past of the end effector (a look shows
/// the scene as it was a visual delay ago), knows the true socket, and turns a look into the
/// readings a person takes, with this trial's constant errors.
#[derive(Debug, Clone)]
pub struct ConsoleStage {
    geometry: ViewGeometry,
    /// The person's constant errors, [object][view] (view 0 CAM1, 1 the scene camera), drawn
    /// once per trial.
    biases: [[Bias; 2]; 2],
    /// The views as this person believes them (`ViewGeometry::misjudged`), drawn once per trial.
    believed: ViewGeometry,
    history: VecDeque<(f64, Isometry3<f64>)>,
    world_from_socket: Isometry3<f64>,
    rng: ChaCha8Rng,
    plug: Vec<Reading>,
    socket: Vec<Reading>,
}

impl ConsoleStage {
    /// A stage for the views `geometry`, the target socket's insertion pose, and the trial's
    /// random stream (`Stream::Eyes`): the biases and the misjudged perspective are its first
    /// draws.
    pub fn new(geometry: ViewGeometry, world_from_socket: Isometry3<f64>, mut rng: ChaCha8Rng) -> ConsoleStage {
        let widths = [geometry.hand_intrinsics.width, geometry.scene_view.intrinsics.width];
        let biases = [0, 1].map(|_| [0, 1].map(|v| Bias::draw(&geometry.viewer, widths[v], &mut rng)));
        let believed = geometry.misjudged(&mut rng);
        ConsoleStage {
            geometry,
            biases,
            believed,
            history: VecDeque::with_capacity(4096),
            world_from_socket,
            rng,
            plug: Vec::with_capacity(8),
            socket: Vec::with_capacity(8),
        }
    }

    /// The person turns to another socket (a change of target).
    pub fn set_target(&mut self, world_from_socket: Isometry3<f64>) {
        self.world_from_socket = world_from_socket;
    }

    /// The scene at time `t_s`: where the end effector is (every tick).
    pub fn observe(&mut self, t_s: f64, world_from_ee: Isometry3<f64>) {
        self.history.push_back((t_s, world_from_ee));
        while self.history.len() > 2 && self.history[1].0 < t_s - HISTORY_S {
            self.history.pop_front();
        }
    }

    /// The views as this trial's person believes them: what the operator locates objects with.
    pub fn believed_geometry(&self) -> ViewGeometry {
        self.believed
    }
}

impl Eyes for ConsoleStage {
    fn look(&mut self, delay_s: f64) -> Look<'_> {
        let now = self.history.back().map(|(t, _)| *t).unwrap_or(0.0);
        let want = now - delay_s;
        let then = self.history.iter().rev().find(|(t, _)| *t <= want).or(self.history.front()).map(|(_, p)| *p);
        match then {
            Some(world_from_ee) => {
                let views = self.geometry.views(&world_from_ee);
                let occluders = occluders(&world_from_ee);
                let plug_world = plug_corners_ee().map(|d| world_from_ee * Point3::from(d));
                let socket_world = socket_corners_insertion().map(|d| self.world_from_socket * Point3::from(d));
                self.plug.clear();
                self.socket.clear();
                let viewer = self.geometry.viewer;
                read_object(
                    &views,
                    &plug_world,
                    &occluders,
                    &viewer,
                    &self.biases[Object::PlugTip as usize],
                    &mut self.rng,
                    &mut self.plug,
                );
                read_object(
                    &views,
                    &socket_world,
                    &occluders,
                    &viewer,
                    &self.biases[Object::Socket as usize],
                    &mut self.rng,
                    &mut self.socket,
                );
            }
            None => {
                self.plug.clear();
                self.socket.clear();
            }
        }
        Look { plug: &self.plug, socket: &self.socket }
    }
}
