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
//! | the plug's tip | (±PLUG_HALF_x, ±PLUG_HALF_y, 0) in the end-effector frame | the end effector (the tip's centre) |
//! | the socket's opening | (±CAVITY_HALF_x, ±CAVITY_HALF_y, −CAVITY_DEPTH) in the insertion frame | the insertion pose (the cavity floor's centre) |
//!
//! Occluders are the tool's three boxes (plug, gripper, subsystem board), placed from the end
//! effector as `detection::ToolMask` places them, and the six socket housings (so the plug's tip
//! is hidden once it is inside a cavity). Not modelled: the arm's links and CAM1's own housing
//! (outside CAM1's view; in the scene view they are above the line to the board).

use nalgebra::{Isometry3, Point3, Vector3};
use vfbench_sim::models::{cubesat, tool};
use vfbench_sim::{CameraId, PinholeIntrinsics, Sim, SiteId};

use crate::operator::vision::{read_object, Bias, Occluder, Reading, View, Viewer};

/// The scene camera's name in the scene (`scenes/cubesat_insertion.xml`).
pub const SCENE_CAMERA: &str = "cam2";
/// The in-hand camera's name.
pub const HAND_CAMERA: &str = "cam1";

/// Which object a reading is of.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Object {
    PlugTip = 0,
    Socket = 1,
}

/// The plug tip's corners in the end-effector frame.
pub fn plug_tip_corners_ee() -> [Vector3<f64>; 4] {
    let [a, b, _] = cubesat::PLUG_HALF_M;
    [Vector3::new(a, b, 0.0), Vector3::new(-a, b, 0.0), Vector3::new(-a, -b, 0.0), Vector3::new(a, -b, 0.0)]
}

/// The socket opening's corners in the insertion frame (its z points into the cavity).
pub fn socket_corners_insertion() -> [Vector3<f64>; 4] {
    let [a, b] = cubesat::CAVITY_HALF_M;
    let z = -cubesat::CAVITY_DEPTH_M;
    [Vector3::new(a, b, z), Vector3::new(-a, b, z), Vector3::new(-a, -b, z), Vector3::new(a, -b, z)]
}

/// The tool's boxes as occluders, from the end effector's pose (the plug, the gripper block, the
/// subsystem board: `detection::ToolMask`'s boxes).
pub fn tool_occluders(world_from_ee: &Isometry3<f64>) -> [Occluder; 3] {
    let plug = cubesat::PLUG_HALF_M;
    let ee_z = tool::EE_Z_M;
    let boxes = [
        ([0.0, 0.0, -plug[2]], plug),
        ([0.0, 0.0, 2.0 * tool::GRIPPER_HALF_M[2] + tool::SUBSYSTEM_HALF_M[2] - ee_z], tool::SUBSYSTEM_HALF_M),
        ([0.0, 0.0, tool::GRIPPER_HALF_M[2] - ee_z], tool::GRIPPER_HALF_M),
    ];
    boxes.map(|(c, half)| Occluder {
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

/// The console's two views: where they are, how they are shown, and the person's constant
/// errors in them.
#[derive(Debug, Clone)]
pub struct ConsoleViews {
    /// CAM1's optical frame in the end-effector frame (fixed: the camera is on the tool).
    ee_from_hand_camera: Isometry3<f64>,
    /// The scene camera's optical frame in the world (fixed).
    scene_view: View,
    hand_intrinsics: PinholeIntrinsics,
    pub viewer: Viewer,
    /// The person's constant errors, [object][view] (view 0 CAM1, 1 the scene camera).
    biases: [[Bias; 2]; 2],
}

impl ConsoleViews {
    /// The views of the scene loaded in `sim` (at its current kinematics: the end effector
    /// `ee_site`'s pose fixes CAM1's place on the tool), shown at `image_px` each.
    pub fn new(sim: &Sim, ee_site: SiteId, image_px: [u32; 2], viewer: Viewer) -> Result<ConsoleViews, vfbench_sim::SimError> {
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
        Ok(ConsoleViews { ee_from_hand_camera, scene_view, hand_intrinsics: hand.intrinsics, viewer, biases: [[Bias::NONE; 2]; 2] })
    }

    /// Draws the person's constant errors for this trial (one per object and view).
    pub fn draw_biases(&mut self, rng: &mut impl rand::Rng) {
        let widths = [self.hand_intrinsics.width, self.scene_view.intrinsics.width];
        for object in &mut self.biases {
            for (v, bias) in object.iter_mut().enumerate() {
                *bias = Bias::draw(&self.viewer, widths[v], rng);
            }
        }
    }

    /// The two views with the end effector at `world_from_ee`: [CAM1, scene camera].
    pub fn views(&self, world_from_ee: &Isometry3<f64>) -> [View; 2] {
        [View { world_from_camera: world_from_ee * self.ee_from_hand_camera, intrinsics: self.hand_intrinsics }, self.scene_view]
    }

    /// The SD the person takes a reading in each view to have (px).
    pub fn reading_sd_px(&self) -> [f64; 2] {
        [self.viewer.reading_sd_px(self.hand_intrinsics.width), self.viewer.reading_sd_px(self.scene_view.intrinsics.width)]
    }

    /// One look at the scene as it was with the end effector at `world_from_ee` (the delayed
    /// image) and the socket's insertion pose `world_from_socket`: the readings of the plug's tip
    /// and of the socket, appended to `plug` and `socket` (cleared first).
    pub fn look(
        &self,
        world_from_ee: &Isometry3<f64>,
        world_from_socket: &Isometry3<f64>,
        rng: &mut impl rand::Rng,
        plug: &mut Vec<Reading>,
        socket: &mut Vec<Reading>,
    ) {
        let views = self.views(world_from_ee);
        let occluders = occluders(world_from_ee);
        let plug_world = plug_tip_corners_ee().map(|d| world_from_ee * Point3::from(d));
        let socket_world = socket_corners_insertion().map(|d| world_from_socket * Point3::from(d));
        plug.clear();
        socket.clear();
        read_object(&views, &plug_world, &occluders, &self.viewer, &self.biases[Object::PlugTip as usize], rng, plug);
        read_object(&views, &socket_world, &occluders, &self.viewer, &self.biases[Object::Socket as usize], rng, socket);
    }
}
