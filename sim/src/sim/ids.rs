//! What a loaded model hands out: ids resolved from names once (each branded with its model's
//! key, so that an id of another model is refused), and the readings the simulator returns.

use nalgebra::Isometry3;

use super::{ArmVector, Matrix6x7, ARM_DOF};

/// A MuJoCo warning raised during a call, with the simulated time it was raised at.
#[derive(Debug, Clone, PartialEq)]
pub struct SimWarning {
    /// Simulated time when it was raised (s).
    pub time_s: f64,
    /// MuJoCo's message.
    pub message: String,
}

/// Ids of one 7-DoF arm, resolved once from its name prefix. Naming convention of the models
/// (`models/lwr/README.md`): joints `{p}a1`…`{p}a7`, motors `{p}a1_motor`…, sites `{p}ee`
/// (the tool point that the controller drives) and `{p}flange`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ArmId {
    pub(crate) qpos_adr: [usize; ARM_DOF],
    pub(crate) dof_adr: [usize; ARM_DOF],
    pub(crate) actuator: [usize; ARM_DOF],
    pub(crate) ee_site: SiteId,
    pub(crate) flange_site: SiteId,
}

impl ArmId {
    /// The tool point the controller drives.
    pub fn ee_site(&self) -> SiteId {
        self.ee_site
    }
    /// The flange's site.
    pub fn flange_site(&self) -> SiteId {
        self.flange_site
    }
}

/// Which model an id belongs to: a fingerprint of the model's sizes and names, taken at load.
/// Ids resolved from one load of a scene serve every load of the same scene; an id used on a
/// `Sim` of another model is refused ([`SimError::ForeignId`]) instead of indexing its arrays.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct ModelKey(pub(crate) u64);

/// An id resolved from a model, with the key of that model.
pub(crate) trait Branded {
    const KIND: &'static str;
    fn model_key(&self) -> ModelKey;
}

macro_rules! index_id {
    ($(#[$doc:meta])* $name:ident, $kind:literal) => {
        $(#[$doc])*
        #[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
        pub struct $name(pub(crate) usize, pub(crate) ModelKey);
        impl Branded for $name {
            const KIND: &'static str = $kind;
            fn model_key(&self) -> ModelKey {
                self.1
            }
        }
    };
}

index_id!(
    /// A site of one model.
    SiteId,
    "site"
);
index_id!(
    /// A body of one model.
    BodyId,
    "body"
);
index_id!(
    /// A camera of one model.
    CameraId,
    "camera"
);
index_id!(
    /// An actuator of one model.
    ActuatorId,
    "actuator"
);
index_id!(
    /// A light of one model.
    LightId,
    "light"
);
index_id!(
    /// A geom of one model.
    GeomId,
    "geom"
);

/// A geom's primitive shape (MuJoCo's conventions: centred at the geom's frame, capsules and
/// cylinders along its z axis).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum GeomShape {
    /// A sphere.
    Sphere {
        /// Its radius (m).
        radius_m: f64,
    },
    /// A capsule along z.
    Capsule {
        /// Its radius (m).
        radius_m: f64,
        /// Half the length of its cylinder (m).
        half_length_m: f64,
    },
    /// A cylinder along z.
    Cylinder {
        /// Its radius (m).
        radius_m: f64,
        /// Half its length (m).
        half_length_m: f64,
    },
    /// A box.
    Box {
        /// Its half sizes along x, y, z (m).
        half_extents_m: [f64; 3],
    },
    /// Planes, meshes, height fields, ellipsoids: not described here.
    Other,
}

/// What a model says of one geom (fixed at load).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GeomInfo {
    /// Its id.
    pub id: GeomId,
    /// The body it belongs to.
    pub body: BodyId,
    /// Its shape.
    pub shape: GeomShape,
    /// Its colour (RGBA, 0…1).
    pub rgba: [f32; 4],
    /// MuJoCo's geom group (visibility class of the model's `<default>`s).
    pub group: i32,
}
index_id!(
    /// A watched pair of bodies (each with its subtree) whose contact forces every step records.
    ContactPairId,
    "contact pair"
);

/// A one-degree-of-freedom joint of one model.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct JointId {
    pub(crate) qpos_adr: usize,
    pub(crate) dof_adr: usize,
    pub(crate) model: ModelKey,
}
impl Branded for JointId {
    const KIND: &'static str = "joint";
    fn model_key(&self) -> ModelKey {
        self.model
    }
}
impl Branded for ArmId {
    const KIND: &'static str = "arm";
    fn model_key(&self) -> ModelKey {
        self.ee_site.1
    }
}

/// Colour terms of a light (linear RGB, 0…1).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LightColor {
    /// Ambient term.
    pub ambient: [f32; 3],
    /// Diffuse term.
    pub diffuse: [f32; 3],
    /// Specular term.
    pub specular: [f32; 3],
}

/// One arm's state, all in the world frame.
#[derive(Debug, Clone, PartialEq)]
pub struct ArmState {
    /// Joint positions (rad).
    pub q: ArmVector,
    /// Joint velocities (rad/s).
    pub qd: ArmVector,
    /// Pose of the `{p}ee` site.
    pub world_from_ee: Isometry3<f64>,
    /// Geometric Jacobian of the `{p}ee` site: rows 0–2 map q̇ to the site's linear velocity, rows
    /// 3–5 to its angular velocity, both in world coordinates (`mj_jacSite`).
    pub jacobian_ee: Matrix6x7<f64>,
    /// Gravity, Coriolis and centrifugal torques (`qfrc_bias`); commanding them compensates gravity.
    pub bias_torque: ArmVector,
}

/// Contact between a watched pair during the last step.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct ContactReading {
    /// Number of active contacts between the two subtrees.
    pub count: usize,
    /// Sum of the contact normal forces (N).
    pub normal_force_n: f64,
    /// Magnitude of the vector sum of the full contact forces, world frame (N).
    pub net_force_n: f64,
}
