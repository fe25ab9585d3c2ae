//! The physics: a loaded MuJoCo model and its state, behind a safe API.
//!
//! Invariant: between calls, every derived quantity (kinematics, Jacobians, bias forces, contact
//! list) is consistent with the current `qpos`/`qvel`. A step is `mj_step2` (actuation,
//! constraint solve, integration) followed by `mj_step1` (position and velocity stages of the next
//! state); contact forces are read in between, while the solver's forces are current.
//! Names are resolved to ids once ([`Sim::arm`], [`Sim::site`], ...); the per-step methods take ids
//! and do not allocate.

use std::ffi::{CStr, CString};
use std::path::Path;
use std::ptr::NonNull;
use std::sync::Once;

use mujoco_sys as sys;
use nalgebra::{Isometry3, Matrix3, Rotation3, SVector, Translation3, UnitQuaternion, Vector3};

use crate::error::{ElementKind, SimError};

mod ids;
mod state;

pub(crate) use ids::Branded;
pub use ids::{
    ActuatorId, ArmId, ArmState, BodyId, CameraId, ContactPairId, ContactReading, GeomId, GeomInfo, GeomShape, JointId, LightColor,
    LightId, ModelKey, SimWarning, SiteId,
};

/// Degrees of freedom of one LWR arm.
pub const ARM_DOF: usize = 7;
/// Joint torques or positions of one arm.
pub type ArmVector = SVector<f64, ARM_DOF>;
/// A 6×7 Jacobian (rows: linear then angular velocity).
pub type Matrix6x7<T> = nalgebra::SMatrix<T, 6, ARM_DOF>;

static INSTALL_HANDLERS: Once = Once::new();

/// Replaces MuJoCo's default error and warning handlers (which print, write MUJOCO_LOG.TXT and
/// exit) by the guard's. Called before any MuJoCo use.
pub(crate) fn install_handlers() {
    // SAFETY: the guard's handlers are plain C functions; installing them once, before any model exists, is what MuJoCo's API expects.
    INSTALL_HANDLERS.call_once(|| unsafe { sys::guard::vf_install_handlers() });
}

pub(crate) fn last_mujoco_error() -> String {
    // SAFETY: the guard returns a pointer to a NUL-terminated thread-local buffer.
    let msg = unsafe { CStr::from_ptr(sys::guard::vf_last_error()) };
    let text = msg.to_string_lossy().trim().to_string();
    if text.is_empty() {
        "unknown MuJoCo error".to_string()
    } else {
        text
    }
}

fn last_mujoco_warning() -> String {
    // SAFETY: as above.
    unsafe { CStr::from_ptr(sys::guard::vf_last_warning()) }.to_string_lossy().trim().to_string()
}

struct WatchedPair {
    in_a: Vec<bool>,
    in_b: Vec<bool>,
    last: ContactReading,
    net_world_n: Vector3<f64>,
}

/// A MuJoCo model with its data.
pub struct Sim {
    model: NonNull<sys::mjModel>,
    key: ModelKey,
    data: NonNull<sys::mjData>,
    poisoned: bool,
    warnings_seen: [i32; sys::mjNWARNING as usize],
    warnings: Vec<SimWarning>,
    jac_pos: Vec<f64>,
    jac_rot: Vec<f64>,
    pairs: Vec<WatchedPair>,
}

// SAFETY: mjModel and mjData are plain heap memory owned by this value; MuJoCo keeps no
// thread-affine state in them. `Sim` is not Sync: all access goes through &mut or &self on one
// thread at a time.
unsafe impl Send for Sim {}

impl Drop for Sim {
    fn drop(&mut self) {
        // SAFETY: both pointers come from mj_makeData/mj_loadXML and are freed once.
        unsafe {
            sys::mj_deleteData(self.data.as_ptr());
            sys::mj_deleteModel(self.model.as_ptr());
        }
    }
}

impl Sim {
    /// Loads an MJCF scene. Errors carry MuJoCo's own message; MuJoCo never exits the process.
    pub fn load(path: impl AsRef<Path>) -> Result<Sim, SimError> {
        install_handlers();
        let path = path.as_ref();
        if !path.is_file() {
            return Err(SimError::FileNotFound(path.to_path_buf()));
        }
        let c_path = path.to_str().and_then(|s| CString::new(s).ok()).ok_or_else(|| SimError::BadPath(path.to_path_buf()))?;
        let mut err = vec![0 as std::os::raw::c_char; 1024];
        let mut model: *mut sys::mjModel = std::ptr::null_mut();
        // SAFETY: reads a counter of the C shim; no MuJoCo state is touched.
        let warnings_before = unsafe { sys::guard::vf_warning_counter() };
        // SAFETY: c_path and err outlive the call; err's length is passed.
        let rc = unsafe { sys::guard::vf_load_xml(c_path.as_ptr(), err.as_mut_ptr(), err.len() as i32, &mut model) };
        let message = match rc {
            0 => None,
            1 => Some(last_mujoco_error()),
            // SAFETY: vf_load_xml wrote a NUL-terminated message into err (rc 2), whose length it was given.
            _ => Some(unsafe { CStr::from_ptr(err.as_ptr()) }.to_string_lossy().trim().to_string()),
        };
        let model = match (message, NonNull::new(model)) {
            (None, Some(m)) => m,
            (msg, m) => {
                if let Some(m) = m {
                    // SAFETY: m came from vf_load_xml and is deleted once, here, before the error is returned.
                    unsafe { sys::mj_deleteModel(m.as_ptr()) };
                }
                return Err(SimError::Load {
                    path: path.to_path_buf(),
                    message: msg.unwrap_or_else(|| "mj_loadXML returned no model".into()),
                });
            }
        };
        let mut data: *mut sys::mjData = std::ptr::null_mut();
        // SAFETY: model is valid.
        let rc = unsafe { sys::guard::vf_make_data(model.as_ptr(), &mut data) };
        let data = match (rc, NonNull::new(data)) {
            (0, Some(d)) => d,
            _ => {
                let message = last_mujoco_error();
                // SAFETY: model came from vf_load_xml, has no data, and is deleted once before returning.
                unsafe { sys::mj_deleteModel(model.as_ptr()) };
                return Err(SimError::Load { path: path.to_path_buf(), message });
            }
        };
        // SAFETY: model is a valid, non-null mjModel from vf_load_xml.
        let (nv, timestep) = unsafe { (model.as_ref().nv as usize, model.as_ref().opt.timestep) };
        if !(timestep.is_finite() && timestep > 0.0) {
            // SAFETY: data and model came from this load and are freed once, here.
            unsafe {
                sys::mj_deleteData(data.as_ptr());
                sys::mj_deleteModel(model.as_ptr());
            }
            return Err(SimError::Load {
                path: path.to_path_buf(),
                message: format!("the timestep must be positive and finite, got {timestep}"),
            });
        }
        // SAFETY: model is a valid, non-null mjModel from vf_load_xml.
        let key = model_key(unsafe { model.as_ref() });
        let mut sim = Sim {
            model,
            key,
            data,
            poisoned: false,
            warnings_seen: [0; sys::mjNWARNING as usize],
            warnings: Vec::new(),
            jac_pos: vec![0.0; 3 * nv.max(1)],
            jac_rot: vec![0.0; 3 * nv.max(1)],
            pairs: Vec::new(),
        };
        // SAFETY: reads a counter of the C shim; no MuJoCo state is touched.
        let warnings_after = unsafe { sys::guard::vf_warning_counter() };
        if warnings_after != warnings_before {
            sim.warnings.push(SimWarning { time_s: 0.0, message: last_mujoco_warning() });
        }
        sim.refresh()?;
        Ok(sim)
    }

    fn m(&self) -> &sys::mjModel {
        // SAFETY: valid for the lifetime of self.
        unsafe { self.model.as_ref() }
    }
    fn d(&self) -> &sys::mjData {
        // SAFETY: valid for the lifetime of self.
        unsafe { self.data.as_ref() }
    }
    pub(crate) fn raw_model(&self) -> *const sys::mjModel {
        self.model.as_ptr()
    }
    pub(crate) fn raw_data(&mut self) -> *mut sys::mjData {
        self.data.as_ptr()
    }

    fn id_of(&self, kind: ElementKind, name: &str) -> Result<usize, SimError> {
        let obj = match kind {
            ElementKind::Body => sys::mjOBJ_BODY,
            ElementKind::Joint => sys::mjOBJ_JOINT,
            ElementKind::Site => sys::mjOBJ_SITE,
            ElementKind::Camera => sys::mjOBJ_CAMERA,
            ElementKind::Actuator => sys::mjOBJ_ACTUATOR,
            ElementKind::Keyframe => sys::mjOBJ_KEY,
            ElementKind::Light => sys::mjOBJ_LIGHT,
        };
        let unknown = || SimError::UnknownName { kind, name: name.to_string() };
        let c_name = CString::new(name).map_err(|_| unknown())?;
        // SAFETY: valid model and NUL-terminated name.
        let id = unsafe { sys::mj_name2id(self.raw_model(), obj as i32, c_name.as_ptr()) };
        usize::try_from(id).map_err(|_| unknown())
    }

    /// The body named `name`, resolved once (no look-up by name in the loop).
    pub fn body(&self, name: &str) -> Result<BodyId, SimError> {
        self.id_of(ElementKind::Body, name).map(|i| BodyId(i, self.key))
    }
    /// The site named `name`.
    pub fn site(&self, name: &str) -> Result<SiteId, SimError> {
        self.id_of(ElementKind::Site, name).map(|i| SiteId(i, self.key))
    }
    /// The camera named `name`.
    pub fn camera(&self, name: &str) -> Result<CameraId, SimError> {
        self.id_of(ElementKind::Camera, name).map(|i| CameraId(i, self.key))
    }
    /// The actuator named `name`.
    pub fn actuator(&self, name: &str) -> Result<ActuatorId, SimError> {
        self.id_of(ElementKind::Actuator, name).map(|i| ActuatorId(i, self.key))
    }
    /// The light named `name`.
    pub fn light(&self, name: &str) -> Result<LightId, SimError> {
        self.id_of(ElementKind::Light, name).map(|i| LightId(i, self.key))
    }

    /// The key of this model: ids carry it, and every call that takes an id checks it.
    pub fn model_key(&self) -> ModelKey {
        self.key
    }

    /// Refuses an id resolved from another model.
    pub(crate) fn own<T: Branded>(&self, id: &T) -> Result<(), SimError> {
        if id.model_key() == self.key {
            Ok(())
        } else {
            Err(SimError::ForeignId { kind: T::KIND })
        }
    }

    /// A light's colours (the renderer reads them at every frame).
    pub fn light_color(&self, light: LightId) -> Result<LightColor, SimError> {
        self.own(&light)?;
        let m = self.m();
        // SAFETY: light.0 < nlight (resolved from this model); each colour array holds 3 floats per light.
        let get = |p: *mut f32| unsafe { [*p.add(3 * light.0), *p.add(3 * light.0 + 1), *p.add(3 * light.0 + 2)] };
        Ok(LightColor { ambient: get(m.light_ambient), diffuse: get(m.light_diffuse), specular: get(m.light_specular) })
    }
    /// Sets a light's colour terms.
    pub fn set_light_color(&mut self, light: LightId, color: &LightColor) -> Result<(), SimError> {
        self.own(&light)?;
        let m = self.model.as_ptr();
        // SAFETY: light.0 < nlight; each colour array of the model holds 3 floats per light; &mut self gives exclusive access.
        unsafe {
            for i in 0..3 {
                *(*m).light_ambient.add(3 * light.0 + i) = color.ambient[i];
                *(*m).light_diffuse.add(3 * light.0 + i) = color.diffuse[i];
                *(*m).light_specular.add(3 * light.0 + i) = color.specular[i];
            }
        }
        Ok(())
    }
    /// The headlight (a light at the camera) of the model's `<visual>`.
    pub fn headlight_color(&self) -> LightColor {
        let h = &self.m().vis.headlight;
        LightColor { ambient: h.ambient, diffuse: h.diffuse, specular: h.specular }
    }
    /// Sets the headlight's colour terms.
    pub fn set_headlight_color(&mut self, color: &LightColor) {
        let m = self.model.as_ptr();
        // SAFETY: vis.headlight is a plain struct inside the model; &mut self gives exclusive access.
        unsafe {
            (*m).vis.headlight.ambient = color.ambient;
            (*m).vis.headlight.diffuse = color.diffuse;
            (*m).vis.headlight.specular = color.specular;
        }
    }

    /// A hinge or slide joint.
    pub fn joint(&self, name: &str) -> Result<JointId, SimError> {
        let id = self.id_of(ElementKind::Joint, name)?;
        let m = self.m();
        // SAFETY: id < njnt.
        let jtype = unsafe { *m.jnt_type.add(id) } as u32;
        if jtype != sys::mjJNT_HINGE && jtype != sys::mjJNT_SLIDE {
            return Err(SimError::NotAOneDofJoint { name: name.to_string() });
        }
        // SAFETY: id < njnt (resolved by name from this model).
        let (qpos_adr, dof_adr) = unsafe { (*m.jnt_qposadr.add(id) as usize, *m.jnt_dofadr.add(id) as usize) };
        Ok(JointId { qpos_adr, dof_adr, model: self.key })
    }

    /// Resolves the arm whose elements carry `prefix` (see [`ArmId`]).
    pub fn arm(&self, prefix: &str) -> Result<ArmId, SimError> {
        let mut qpos_adr = [0; ARM_DOF];
        let mut dof_adr = [0; ARM_DOF];
        let mut actuator = [0; ARM_DOF];
        for i in 0..ARM_DOF {
            let jname = format!("{prefix}a{}", i + 1);
            let joint = self.joint(&jname)?;
            qpos_adr[i] = joint.qpos_adr;
            dof_adr[i] = joint.dof_adr;
            let aname = format!("{prefix}a{}_motor", i + 1);
            let act = self.actuator(&aname)?;
            let m = self.m();
            // SAFETY: act.0 < nu; actuator_trnid has 2 ints per actuator.
            let (trntype, trnid) = unsafe { (*m.actuator_trntype.add(act.0), *m.actuator_trnid.add(2 * act.0)) };
            let jid = self.id_of(ElementKind::Joint, &jname)?;
            if trntype as u32 != sys::mjTRN_JOINT || trnid as usize != jid {
                return Err(SimError::ActuatorMismatch { name: aname, joint: jname });
            }
            actuator[i] = act.0;
        }
        Ok(ArmId {
            qpos_adr,
            dof_adr,
            actuator,
            ee_site: self.site(&format!("{prefix}ee"))?,
            flange_site: self.site(&format!("{prefix}flange"))?,
        })
    }

    /// Watches contacts between the subtrees of two bodies; readings are updated every step.
    pub fn watch_contacts(&mut self, a: BodyId, b: BodyId) -> Result<ContactPairId, SimError> {
        self.own(&a)?;
        self.own(&b)?;
        let m = self.m();
        let nbody = m.nbody as usize;
        let ngeom = m.ngeom as usize;
        let in_subtree = |root: usize| {
            let mut inside = vec![false; nbody];
            for (body, flag) in inside.iter_mut().enumerate() {
                let mut cur = body;
                loop {
                    if cur == root {
                        *flag = true;
                        break;
                    }
                    if cur == 0 {
                        break;
                    }
                    // SAFETY: cur < nbody.
                    cur = unsafe { *m.body_parentid.add(cur) } as usize;
                }
            }
            // SAFETY: g < ngeom; geom_bodyid holds a body id < nbody for every geom.
            (0..ngeom).map(|g| inside[unsafe { *m.geom_bodyid.add(g) } as usize]).collect::<Vec<bool>>()
        };
        let pair =
            WatchedPair { in_a: in_subtree(a.0), in_b: in_subtree(b.0), last: ContactReading::default(), net_world_n: Vector3::zeros() };
        self.pairs.push(pair);
        Ok(ContactPairId(self.pairs.len() - 1, self.key))
    }

    /// Contacts of a watched pair during the last step.
    pub fn contact(&self, pair: ContactPairId) -> Result<ContactReading, SimError> {
        self.own(&pair)?;
        self.pairs.get(pair.0).map(|p| p.last).ok_or(SimError::ForeignId { kind: ContactPairId::KIND })
    }

    fn check_guard(&mut self, rc: i32) -> Result<(), SimError> {
        if rc != 0 {
            self.poisoned = true;
            return Err(SimError::MuJoCo(last_mujoco_error()));
        }
        Ok(())
    }

    /// Recomputes positions- and velocity-dependent quantities after a change of state.
    pub fn refresh(&mut self) -> Result<(), SimError> {
        if self.poisoned {
            return Err(SimError::Poisoned);
        }
        // SAFETY: model and data are valid and belong together; the guard turns MuJoCo errors into rc.
        let rc = unsafe { sys::guard::vf_step1(self.raw_model(), self.raw_data()) };
        self.check_guard(rc)?;
        self.collect_warnings()
    }

    /// Advances the simulation by one timestep with the controls currently set.
    pub fn step(&mut self) -> Result<(), SimError> {
        if self.poisoned {
            return Err(SimError::Poisoned);
        }
        let time_before = self.time_s();
        // SAFETY: model and data are valid and belong together; the guard turns MuJoCo errors into rc.
        let rc = unsafe { sys::guard::vf_step2(self.raw_model(), self.raw_data()) };
        self.check_guard(rc)?;
        self.collect_warnings()?;
        // MuJoCo's own reset (after a bad acceleration) also clears the warning counters, so a
        // second instability can leave them as they were; the time going back gives it away.
        if self.time_s() < time_before {
            self.poisoned = true;
            return Err(SimError::Unstable { time_s: time_before, warning: "MuJoCo reset the state (time went back)".into() });
        }
        self.read_contacts();
        // SAFETY: model and data are valid and belong together; the guard turns MuJoCo errors into rc.
        let rc = unsafe { sys::guard::vf_step1(self.raw_model(), self.raw_data()) };
        self.check_guard(rc)?;
        self.collect_warnings()
    }

    fn read_contacts(&mut self) {
        if self.pairs.is_empty() {
            return;
        }
        let m = self.model.as_ptr();
        let d = self.data.as_ptr();
        for pair in &mut self.pairs {
            pair.last = ContactReading::default();
            pair.net_world_n = Vector3::zeros();
        }
        // SAFETY: d is valid; contact has ncon entries.
        let ncon = unsafe { (*d).ncon } as usize;
        for i in 0..ncon {
            // SAFETY: i < ncon: the contact array holds ncon valid entries after the step.
            let con = unsafe { &*(*d).contact.add(i) };
            let (g1, g2) = (con.geom1 as usize, con.geom2 as usize);
            for pair in self.pairs.iter_mut() {
                let hit = (pair.in_a[g1] && pair.in_b[g2]) || (pair.in_a[g2] && pair.in_b[g1]);
                if !hit {
                    continue;
                }
                let mut local = [0.0f64; 6];
                // SAFETY: i < ncon and local holds the 6 values mj_contactForce writes.
                unsafe { sys::mj_contactForce(m, d, i as i32, local.as_mut_ptr()) };
                // con.frame rows are the contact axes in world coordinates (normal first).
                let f = &con.frame;
                let world = Vector3::new(
                    f[0] * local[0] + f[3] * local[1] + f[6] * local[2],
                    f[1] * local[0] + f[4] * local[1] + f[7] * local[2],
                    f[2] * local[0] + f[5] * local[1] + f[8] * local[2],
                );
                pair.last.count += 1;
                pair.last.normal_force_n += local[0].abs();
                pair.net_world_n += world;
            }
        }
        for pair in &mut self.pairs {
            pair.last.net_force_n = pair.net_world_n.norm();
        }
    }

    fn collect_warnings(&mut self) -> Result<(), SimError> {
        let time_s = self.time_s();
        let mut unstable = None;
        for i in 0..sys::mjNWARNING as usize {
            let number = self.d().warning[i].number;
            if number != self.warnings_seen[i] {
                self.warnings_seen[i] = number;
                let message = format!("{} (info {})", warning_name(i as u32), self.d().warning[i].lastinfo);
                if matches!(i as u32, sys::mjWARN_BADQACC | sys::mjWARN_BADQPOS | sys::mjWARN_BADQVEL) {
                    unstable = Some(message.clone());
                }
                self.warnings.push(SimWarning { time_s, message });
            }
        }
        match unstable {
            Some(warning) => {
                // The state MuJoCo left is its reset, not this trajectory's: nothing may go on
                // from it unnoticed.
                self.poisoned = true;
                Err(SimError::Unstable { time_s, warning })
            }
            None => Ok(()),
        }
    }

    /// Warnings MuJoCo raised since the last call; empties the list.
    pub fn take_warnings(&mut self) -> Vec<SimWarning> {
        std::mem::take(&mut self.warnings)
    }

    /// Resets to the model's initial state (clears a poisoned state).
    pub fn reset(&mut self) -> Result<(), SimError> {
        // SAFETY: model and data are valid and belong together.
        unsafe { sys::mj_resetData(self.raw_model(), self.raw_data()) };
        self.poisoned = false;
        self.warnings_seen = [0; sys::mjNWARNING as usize];
        self.refresh()
    }

    /// Resets to a named keyframe.
    pub fn reset_to_keyframe(&mut self, name: &str) -> Result<(), SimError> {
        let key = self.id_of(ElementKind::Keyframe, name)?;
        // SAFETY: key < nkey (resolved by name from this model).
        unsafe { sys::mj_resetDataKeyframe(self.raw_model(), self.raw_data(), key as i32) };
        self.poisoned = false;
        self.warnings_seen = [0; sys::mjNWARNING as usize];
        self.refresh()
    }

    /// Simulated time (s).
    pub fn time_s(&self) -> f64 {
        self.d().time
    }
    /// The model's timestep (s).
    pub fn timestep_s(&self) -> f64 {
        self.m().opt.timestep
    }
    /// Generalised coordinates (MuJoCo's nq).
    pub fn nq(&self) -> usize {
        self.m().nq as usize
    }
    /// Degrees of freedom (nv).
    pub fn nv(&self) -> usize {
        self.m().nv as usize
    }
    /// Actuators (nu).
    pub fn nu(&self) -> usize {
        self.m().nu as usize
    }
    /// Number of active contacts.
    pub fn ncon(&self) -> usize {
        self.d().ncon as usize
    }
}

/// FNV-1a over the model's sizes and its names buffer: equal for loads of one scene, different
/// (with overwhelming probability) for any two models whose elements differ.
fn model_key(m: &sys::mjModel) -> ModelKey {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    let mut eat = |bytes: &[u8]| {
        for &b in bytes {
            h ^= b as u64;
            h = h.wrapping_mul(0x0000_0100_0000_01b3);
        }
    };
    for n in [m.nq, m.nv, m.nu, m.nbody, m.njnt, m.ngeom, m.nsite, m.ncam, m.nlight, m.nkey, m.nmesh, m.nnames] {
        eat(&n.to_le_bytes());
    }
    if !m.names.is_null() && m.nnames > 0 {
        // SAFETY: names holds nnames bytes (MuJoCo's names buffer of the model).
        eat(unsafe { std::slice::from_raw_parts(m.names as *const u8, m.nnames as usize) });
    }
    ModelKey(h)
}

/// # Safety
/// `pos` points to 3 and `mat` to 9 (row-major) valid, initialised values.
unsafe fn pose_from(pos: *const f64, mat: *const f64) -> Isometry3<f64> {
    // SAFETY: the caller guarantees 3 readable values at pos and 9 at mat.
    let (p, r) = unsafe { (Vector3::new(*pos, *pos.add(1), *pos.add(2)), Matrix3::from_row_slice(std::slice::from_raw_parts(mat, 9))) };
    let rot = UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(r));
    Isometry3::from_parts(Translation3::from(p), rot)
}

fn warning_name(i: u32) -> &'static str {
    match i {
        sys::mjWARN_INERTIA => "mass or inertia too small",
        sys::mjWARN_CONTACTFULL => "too many contacts (raise nconmax)",
        sys::mjWARN_CNSTRFULL => "too many constraints (raise njmax)",
        sys::mjWARN_VGEOMFULL => "too many visual geoms",
        sys::mjWARN_BADQPOS => "bad qpos (NaN or huge)",
        sys::mjWARN_BADQVEL => "bad qvel (NaN or huge)",
        sys::mjWARN_BADQACC => "bad qacc (NaN or huge)",
        sys::mjWARN_BADCTRL => "bad ctrl (NaN or huge)",
        _ => "unknown warning",
    }
}
