//! Reading and writing a loaded model's state: the arms (state, Jacobian, torques), joints,
//! actuators, applied wrenches, and the poses of sites, bodies, geoms and cameras. Every method
//! takes ids resolved once ([`Sim::arm`], [`Sim::site`], ...) and refuses another model's.

use super::*;

impl Sim {
    /// The state of one arm (reads only; no allocation).
    pub fn arm_state(&mut self, arm: &ArmId) -> Result<ArmState, SimError> {
        self.own(arm)?;
        let mut q = ArmVector::zeros();
        let mut qd = ArmVector::zeros();
        let mut bias = ArmVector::zeros();
        {
            let d = self.d();
            for i in 0..ARM_DOF {
                // SAFETY: addresses were resolved from this model.
                unsafe {
                    q[i] = *d.qpos.add(arm.qpos_adr[i]);
                    qd[i] = *d.qvel.add(arm.dof_adr[i]);
                    bias[i] = *d.qfrc_bias.add(arm.dof_adr[i]);
                }
            }
        }
        let world_from_ee = self.site_pose(arm.ee_site)?;
        let jacobian_ee = self.arm_jacobian(arm, arm.ee_site)?;
        Ok(ArmState { q, qd, world_from_ee, jacobian_ee, bias_torque: bias })
    }

    /// Geometric Jacobian (linear; angular, world frame) of a site with respect to one arm's joints.
    pub fn arm_jacobian(&mut self, arm: &ArmId, site: SiteId) -> Result<Matrix6x7<f64>, SimError> {
        self.own(arm)?;
        self.own(&site)?;
        let nv = self.nv();
        let (m, d) = (self.model.as_ptr(), self.data.as_ptr());
        // SAFETY: the scratch buffers hold 3*nv values; site is a valid id.
        unsafe { sys::mj_jacSite(m, d, self.jac_pos.as_mut_ptr(), self.jac_rot.as_mut_ptr(), site.0 as i32) };
        let mut jac = Matrix6x7::zeros();
        for (col, &dof) in arm.dof_adr.iter().enumerate() {
            for row in 0..3 {
                jac[(row, col)] = self.jac_pos[row * nv + dof];
                jac[(row + 3, col)] = self.jac_rot[row * nv + dof];
            }
        }
        Ok(jac)
    }

    /// Commands joint torques (Nm) through the arm's motors; MuJoCo clamps them to the motors'
    /// ctrlrange (the published torque limits).
    pub fn set_arm_torque(&mut self, arm: &ArmId, torque_nm: &ArmVector) -> Result<(), SimError> {
        self.own(arm)?;
        if torque_nm.iter().any(|t| !t.is_finite()) {
            return Err(SimError::NonFinite { what: "arm torque" });
        }
        let d = self.data.as_ptr();
        for i in 0..ARM_DOF {
            // SAFETY: actuator ids were resolved from this model (< nu); &mut self gives exclusive access to ctrl.
            unsafe { *(*d).ctrl.add(arm.actuator[i]) = torque_nm[i] };
        }
        Ok(())
    }

    /// Sets an arm's joint positions and velocities (then call [`Sim::refresh`]).
    pub fn set_arm_state(&mut self, arm: &ArmId, q: &ArmVector, qd: &ArmVector) -> Result<(), SimError> {
        self.own(arm)?;
        if q.iter().chain(qd.iter()).any(|v| !v.is_finite()) {
            return Err(SimError::NonFinite { what: "arm state" });
        }
        let d = self.data.as_ptr();
        for i in 0..ARM_DOF {
            // SAFETY: joint addresses were resolved from this model (< nq, < nv); &mut self gives exclusive access.
            unsafe {
                *(*d).qpos.add(arm.qpos_adr[i]) = q[i];
                *(*d).qvel.add(arm.dof_adr[i]) = qd[i];
            }
        }
        Ok(())
    }

    /// Control range (min, max) of one arm's motors.
    pub fn arm_torque_limits(&self, arm: &ArmId) -> Result<[(f64, f64); ARM_DOF], SimError> {
        self.own(arm)?;
        let m = self.m();
        let mut out = [(0.0, 0.0); ARM_DOF];
        for (i, &a) in arm.actuator.iter().enumerate() {
            // SAFETY: a < nu; actuator_ctrlrange holds 2 values per actuator.
            unsafe { out[i] = (*m.actuator_ctrlrange.add(2 * a), *m.actuator_ctrlrange.add(2 * a + 1)) };
        }
        Ok(out)
    }

    /// A one-DoF joint's position (rad or m).
    pub fn joint_position(&self, joint: JointId) -> Result<f64, SimError> {
        self.own(&joint)?;
        // SAFETY: qpos_adr < nq (resolved from this model, checked above).
        Ok(unsafe { *self.d().qpos.add(joint.qpos_adr) })
    }
    /// … its velocity (rad/s or m/s).
    pub fn joint_velocity(&self, joint: JointId) -> Result<f64, SimError> {
        self.own(&joint)?;
        // SAFETY: dof_adr < nv (resolved from this model, checked above).
        Ok(unsafe { *self.d().qvel.add(joint.dof_adr) })
    }
    /// Sets a one-DoF joint's position (a non-finite value is refused); call `refresh` to update what depends on it.
    pub fn set_joint_position(&mut self, joint: JointId, value: f64) -> Result<(), SimError> {
        self.own(&joint)?;
        if !value.is_finite() {
            return Err(SimError::NonFinite { what: "joint position" });
        }
        let d = self.data.as_ptr();
        // SAFETY: qpos_adr < nq (resolved from this model); &mut self gives exclusive access.
        unsafe { *(*d).qpos.add(joint.qpos_adr) = value };
        Ok(())
    }
    /// Sets an actuator's control (a non-finite value is refused).
    pub fn set_ctrl(&mut self, actuator: ActuatorId, value: f64) -> Result<(), SimError> {
        self.own(&actuator)?;
        if !value.is_finite() {
            return Err(SimError::NonFinite { what: "actuator control" });
        }
        let d = self.data.as_ptr();
        // SAFETY: actuator.0 < nu (resolved from this model); &mut self gives exclusive access.
        unsafe { *(*d).ctrl.add(actuator.0) = value };
        Ok(())
    }
    /// Sets every control to zero.
    pub fn clear_ctrl(&mut self) {
        let nu = self.nu();
        let d = self.data.as_ptr();
        for i in 0..nu {
            // SAFETY: i < nu; &mut self gives exclusive access to ctrl.
            unsafe { *(*d).ctrl.add(i) = 0.0 };
        }
    }
    /// Control range (min, max) of every actuator, in actuator order.
    pub fn ctrl_ranges(&self) -> Vec<(f64, f64)> {
        let m = self.m();
        // SAFETY: a < nu; actuator_ctrlrange holds 2 values per actuator.
        (0..self.nu()).map(|a| unsafe { (*m.actuator_ctrlrange.add(2 * a), *m.actuator_ctrlrange.add(2 * a + 1)) }).collect()
    }
    /// Sets every control at once (length nu).
    pub fn set_all_ctrl(&mut self, values: &[f64]) -> Result<(), SimError> {
        if values.iter().any(|v| !v.is_finite()) {
            return Err(SimError::NonFinite { what: "actuator control" });
        }
        let d = self.data.as_ptr();
        for (i, &v) in values.iter().take(self.nu()).enumerate() {
            // SAFETY: i < nu (take(nu)); &mut self gives exclusive access to ctrl.
            unsafe { *(*d).ctrl.add(i) = v };
        }
        Ok(())
    }

    /// Applies an external force (N) and torque (Nm), world frame, at a body's centre of mass
    /// (`xfrc_applied`); it stays until changed.
    pub fn apply_body_wrench(&mut self, body: BodyId, force_n: Vector3<f64>, torque_nm: Vector3<f64>) -> Result<(), SimError> {
        self.own(&body)?;
        if force_n.iter().chain(torque_nm.iter()).any(|v| !v.is_finite()) {
            return Err(SimError::NonFinite { what: "body wrench" });
        }
        let d = self.data.as_ptr();
        for i in 0..3 {
            // SAFETY: joint addresses were resolved from this model; &mut self gives exclusive access.
            unsafe {
                *(*d).xfrc_applied.add(6 * body.0 + i) = force_n[i];
                *(*d).xfrc_applied.add(6 * body.0 + 3 + i) = torque_nm[i];
            }
        }
        Ok(())
    }

    /// A site's pose in the world (as of the last step or `refresh`).
    pub fn site_pose(&self, site: SiteId) -> Result<Isometry3<f64>, SimError> {
        self.own(&site)?;
        let d = self.d();
        // SAFETY: site.0 < nsite (resolved from this model, checked above); site_xpos holds 3 and site_xmat 9 values per site.
        Ok(unsafe { pose_from(d.site_xpos.add(3 * site.0), d.site_xmat.add(9 * site.0)) })
    }
    /// A body's pose in the world (as of the last step or `refresh`).
    pub fn body_pose(&self, body: BodyId) -> Result<Isometry3<f64>, SimError> {
        self.own(&body)?;
        let d = self.d();
        // SAFETY: body.0 < nbody (checked above); xpos holds 3 and xmat 9 values per body.
        Ok(unsafe { pose_from(d.xpos.add(3 * body.0), d.xmat.add(9 * body.0)) })
    }
    /// Every geom attached to one of `bodies`, in the model's order.
    pub fn geoms_of(&self, bodies: &[BodyId]) -> Result<Vec<GeomInfo>, SimError> {
        for b in bodies {
            self.own(b)?;
        }
        let m = self.m();
        let mut out = Vec::new();
        for g in 0..usize::try_from(m.ngeom).unwrap_or(0) {
            // SAFETY: g < ngeom; geom_bodyid, geom_type, geom_group hold one, geom_size 3 and
            // geom_rgba 4 values per geom.
            let (body, kind, group, size, rgba) = unsafe {
                (
                    *m.geom_bodyid.add(g),
                    *m.geom_type.add(g),
                    *m.geom_group.add(g),
                    [*m.geom_size.add(3 * g), *m.geom_size.add(3 * g + 1), *m.geom_size.add(3 * g + 2)],
                    [*m.geom_rgba.add(4 * g), *m.geom_rgba.add(4 * g + 1), *m.geom_rgba.add(4 * g + 2), *m.geom_rgba.add(4 * g + 3)],
                )
            };
            let Some(body) = bodies.iter().find(|b| usize::try_from(body).ok() == Some(b.0)) else { continue };
            let shape = match u32::try_from(kind).unwrap_or(u32::MAX) {
                sys::mjGEOM_SPHERE => GeomShape::Sphere { radius_m: size[0] },
                sys::mjGEOM_CAPSULE => GeomShape::Capsule { radius_m: size[0], half_length_m: size[1] },
                sys::mjGEOM_CYLINDER => GeomShape::Cylinder { radius_m: size[0], half_length_m: size[1] },
                sys::mjGEOM_BOX => GeomShape::Box { half_extents_m: size },
                _ => GeomShape::Other,
            };
            out.push(GeomInfo { id: GeomId(g, self.key), body: *body, shape, rgba, group });
        }
        Ok(out)
    }
    /// World pose of a geom (after the last step's kinematics).
    pub fn geom_pose(&self, geom: GeomId) -> Result<Isometry3<f64>, SimError> {
        self.own(&geom)?;
        let d = self.d();
        // SAFETY: geom.0 < ngeom (checked above); geom_xpos holds 3 and geom_xmat 9 values per geom.
        Ok(unsafe { pose_from(d.geom_xpos.add(3 * geom.0), d.geom_xmat.add(9 * geom.0)) })
    }
    /// Pose of a camera in MuJoCo's convention (looks along −z, y up in the image).
    pub fn camera_pose_mujoco(&self, cam: CameraId) -> Result<Isometry3<f64>, SimError> {
        self.own(&cam)?;
        let d = self.d();
        // SAFETY: cam.0 < ncam (checked above); cam_xpos holds 3 and cam_xmat 9 values per camera.
        Ok(unsafe { pose_from(d.cam_xpos.add(3 * cam.0), d.cam_xmat.add(9 * cam.0)) })
    }
    /// Vertical field of view of a camera (degrees).
    pub fn camera_fovy_deg(&self, cam: CameraId) -> Result<f64, SimError> {
        self.own(&cam)?;
        // SAFETY: cam.0 < ncam (checked above); cam_fovy holds one value per camera.
        Ok(unsafe { *self.m().cam_fovy.add(cam.0) })
    }
    /// Model extent and clip planes used for depth linearisation: (extent, znear, zfar).
    pub(crate) fn depth_params(&self) -> (f64, f64, f64) {
        let m = self.m();
        (m.stat.extent, m.vis.map.znear as f64, m.vis.map.zfar as f64)
    }
    pub(crate) fn offscreen_size(&self) -> (u32, u32) {
        let g = &self.m().vis.global;
        (g.offwidth.max(0) as u32, g.offheight.max(0) as u32)
    }
}
