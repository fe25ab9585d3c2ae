//! Teleoperation coupling (paper Section III-A):
//!
//! w_ee,remote = α (K Δx + D Δẋ) + w_VF                                      (1)
//! w_ee,input  = −α Ad_ir w_ee,remote                                         (2)
//!
//! and joint torques τ = Jᵀ w for a 7-DoF arm, with damping in the null space of J.
//!
//! Δx is the displacement from the remote end effector to the input end effector mapped into the
//! remote robot's world ([dp; full-angle rotation vector], world frame), Δẋ the velocity
//! difference. Ad_ir maps a wrench at the remote end effector to the corresponding point of the
//! input device: with the two end-effector points in correspondence the moment arm vanishes and
//! Ad_ir = diag(R_ir, R_ir), R_ir the rotation from the remote world to the input world.
//!
//! What (2) feeds back ([`Feedback`]): read literally, w_ee,remote includes w_VF, and then at the
//! remote's quasi-static equilibrium in free space (coupling = −w_VF) the input gets zero: the
//! hand would feel a fixture only while the remote accelerates, and the fixture would merely pull
//! the remote away from the hand against the coupling spring. The paper says the opposite: w_VF
//! "is applied to the end effector of the remote robot only" and "the user also receives useful
//! feedback through the coupling" of a "position-computed force architecture". The default,
//! [`Feedback::Coupling`], therefore feeds back the position-computed coupling force:
//! w_ee,input = −α Ad_ir α (K Δx + D Δẋ). At equilibrium that equals α Ad_ir w_VF in free space
//! and the environment's reaction in contact: the hand feels both the fixture and the contact.
//! [`Feedback::RemoteWrench`] keeps the literal reading for comparison.

use nalgebra::{Matrix6, SMatrix, SVector, Vector3, Vector6};

use crate::error::ControllerError;
use crate::manifold::Pose;

/// Which wrench (2) sends to the input device (module docs).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Feedback {
    /// −α Ad_ir α (K Δx + D Δẋ): the position-computed coupling force (default).
    #[default]
    Coupling,
    /// −α Ad_ir w_ee,remote with w_ee,remote of (1), fixture included (the literal reading).
    RemoteWrench,
}

/// Parameters of (1)–(2). The paper gives none of these; defaults and reasons:
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TeleopParams {
    /// What the input device feels (module docs). Default [`Feedback::Coupling`].
    pub feedback: Feedback,
    /// α: force scaling of the coupling. Default 1 (a symmetric coupling; the paper's system
    /// scales motions but gives no value).
    pub alpha: f64,
    /// K (diagonal): translation N/m, rotation N·m/rad. Default 1000 N/m and 15 N·m/rad, of the
    /// order of LWR Cartesian impedance settings in teleoperation (DLR practice), stable at 1 ms.
    pub stiffness: Vector6<f64>,
    /// D (diagonal): N·s/m, N·m·s/rad. Default 40 and 0.6 (about 0.7 of critical damping for a
    /// few kg of effective mass at the tool).
    pub damping: Vector6<f64>,
}

impl Default for TeleopParams {
    fn default() -> Self {
        TeleopParams {
            feedback: Feedback::Coupling,
            alpha: 1.0,
            stiffness: Vector6::new(1000.0, 1000.0, 1000.0, 15.0, 15.0, 15.0),
            damping: Vector6::new(40.0, 40.0, 40.0, 0.6, 0.6, 0.6),
        }
    }
}

/// How the input device's frame maps to the remote robot's: remote_world_from_input_world.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FrameMap {
    /// The remote robot's world frame from the input device's.
    pub remote_from_input: Pose,
}

impl FrameMap {
    /// The input device's end-effector pose in the remote world frame.
    pub fn input_pose_in_remote(&self, input_ee: &Pose) -> Pose {
        self.remote_from_input.compose(input_ee)
    }
    /// A twist or wrench of the input world expressed in the remote world (rotation only: the
    /// points correspond).
    pub fn input_to_remote(&self, v: &Vector6<f64>) -> Vector6<f64> {
        rotate6(&self.remote_from_input.rotation.to_rotation_matrix(), v)
    }
    /// Ad_ir: a wrench of the remote world expressed in the input world.
    pub fn remote_to_input(&self, w: &Vector6<f64>) -> Vector6<f64> {
        rotate6(&self.remote_from_input.rotation.to_rotation_matrix().transpose(), w)
    }
}

fn rotate6(r: &nalgebra::Matrix3<f64>, v: &Vector6<f64>) -> Vector6<f64> {
    let a = r * Vector3::new(v[0], v[1], v[2]);
    let b = r * Vector3::new(v[3], v[4], v[5]);
    Vector6::new(a.x, a.y, a.z, b.x, b.y, b.z)
}

/// The world-frame displacement from `from` to `to`: [p_to − p_from; θ·axis of q_to q_from⁻¹].
pub fn displacement(from: &Pose, to: &Pose) -> Vector6<f64> {
    from.tangent_to_world_twist(&from.log(to))
}

/// The two wrenches of (1)–(2).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CouplingWrenches {
    /// w_ee,remote in the remote world (force; torque about the end-effector point).
    pub remote: Vector6<f64>,
    /// w_ee,input in the input world.
    pub input: Vector6<f64>,
    /// The coupling part α (K Δx + D Δẋ), remote world.
    pub coupling: Vector6<f64>,
}

/// (1)–(2). Twists are [v; ω] in each robot's world frame.
pub fn couple(
    params: &TeleopParams,
    frames: &FrameMap,
    remote_ee: &Pose,
    remote_twist: &Vector6<f64>,
    input_ee: &Pose,
    input_twist: &Vector6<f64>,
    w_vf: &Vector6<f64>,
) -> Result<CouplingWrenches, ControllerError> {
    if !(remote_ee.is_finite() && input_ee.is_finite())
        || remote_twist.iter().chain(input_twist.iter()).chain(w_vf.iter()).any(|v| !v.is_finite())
    {
        return Err(ControllerError::NonFinite("teleoperation state"));
    }
    let target = frames.input_pose_in_remote(input_ee);
    let dx = displacement(remote_ee, &target);
    let dxd = frames.input_to_remote(input_twist) - remote_twist;
    let coupling = params.alpha * (params.stiffness.component_mul(&dx) + params.damping.component_mul(&dxd));
    let remote = coupling + w_vf;
    let fed_back = match params.feedback {
        Feedback::Coupling => coupling,
        Feedback::RemoteWrench => remote,
    };
    let input = -params.alpha * frames.remote_to_input(&fed_back);
    Ok(CouplingWrenches { remote, input, coupling })
}

/// τ = Jᵀ w − (I − Jᵀ J⁺ᵀ) d_null q̇: the wrench through the Jacobian transpose plus joint damping
/// `d_null` (N·m·s/rad) confined to the null space of J, which keeps the redundant seventh joint
/// from drifting without disturbing the end effector. J⁺ = Jᵀ (J Jᵀ + εI)⁻¹, ε = 1e-8.
pub fn joint_torques(jacobian: &SMatrix<f64, 6, 7>, wrench: &Vector6<f64>, qd: &SVector<f64, 7>, d_null: f64) -> SVector<f64, 7> {
    let jt = jacobian.transpose();
    let mut tau = jt * wrench;
    if d_null > 0.0 {
        if let Some(inv) = (jacobian * jt + Matrix6::identity() * 1e-8).try_inverse() {
            let pinv = jt * inv; // 7×6
            let null = SMatrix::<f64, 7, 7>::identity() - jt * pinv.transpose();
            tau -= null * (qd * d_null);
        }
    }
    tau
}
