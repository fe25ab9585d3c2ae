//! Arbitration of fixtures that live on different manifolds (the follow-up's Section IV-A,
//! (11)–(16)): each fixture's wrench and covariance are carried from its own manifold M to
//! Cartesian coordinates M1 of its FIXTURE frame by the manifold Jacobian, then into the
//! controller's tangent space at the end effector, and fused there by the product of experts.
//!
//! | equation | item |
//! |---|---|
//! | μ_M1 = J_Mᵀ μ_M (11) | [`wrench_to_cartesian`] |
//! | Σ_M1 = J_M⁻¹ Σ_M J_M⁻ᵀ (12) | [`covariance_to_cartesian`] |
//! | μ_SE3 = diag(R, I) μ_M1 (13) | [`wrench_to_world`] |
//! | Σ_SE3 = diag(R, I) Σ_M1 diag(Rᵀ, I) (14) | [`covariance_to_world`] |
//! | ŵ = Σ̂ Σ_i Σ_i⁻¹ μ_i, Σ̂ = (Σ_i Σ_i⁻¹)⁻¹, the minimiser of (15) (16) | [`arbitrate`] |
//!
//! **Coordinates.** J_M is the Jacobian of `coordinates.rs`: ẋ_M = J_M [ṗ; ω] with ṗ in the
//! FIXTURE frame and ω the body rate (full angles). A wrench is its dual, so its torques are in
//! N·m per full radian, as everywhere in the controller (`fixture::fixture_wrench_tangent`).
//! Covariances are in the controller's tangent coordinates, whose rotation part is the half
//! angle (`manifold.rs`); (12) therefore uses J_h = S J_M S⁻¹ with S = diag(1, 1, 1, ½, ½, ½),
//! the same Jacobian written for half-angle rotations.
//!
//! **(13)–(14) here rotate by the FIXTURE frame, not by the end effector.** The follow-up's
//! SE(3) wrench carries its forces in TOOL coordinates, so (13) turns them from FIXTURE to TOOL
//! by R_eeᵀ. The controller's tangent space at x_ee carries forces in the world frame and
//! torques in the body frame (`manifold.rs`), so the forces turn from FIXTURE to world by
//! R_world_from_fixture, and the torques, already body-frame on every manifold (a constant
//! FIXTURE frame does not change the body rate), pass unchanged.
//!
//! (15)–(16) is the controller's product of experts ([`crate::poe`]), used as it is.

use nalgebra::{Matrix3, Matrix6, Vector6};

use crate::error::ControllerError;
use crate::manifold::{Cov6, Quat};
use crate::poe::{regularized_precision, FusedWrench, InformationSum, WrenchExpert};

/// One fixture's output on its own manifold, with what carries it to the controller's tangent
/// space at x_ee.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ManifoldExpert {
    /// μ_M: the wrench on M's cotangent space at x_ee (torques per full radian).
    pub wrench: Vector6<f64>,
    /// Σ_M: its covariance on M's tangent space (half-angle rotations).
    pub cov: Cov6,
    /// J_M at x_ee, ẋ_M = J_M [ṗ (FIXTURE); ω (body)].
    pub jacobian: Matrix6<f64>,
    /// The FIXTURE frame's rotation in the world.
    pub world_from_fixture: Quat,
}

/// S J S⁻¹, S = diag(1, 1, 1, ½, ½, ½): J for half-angle rotation coordinates.
pub fn half_angle_jacobian(j: &Matrix6<f64>) -> Matrix6<f64> {
    let s = [1.0, 1.0, 1.0, 0.5, 0.5, 0.5];
    Matrix6::from_fn(|r, c| s[r] * j[(r, c)] / s[c])
}

/// (11): the cotangent vector μ_M carried to M1, J_Mᵀ μ_M.
pub fn wrench_to_cartesian(jacobian: &Matrix6<f64>, wrench: &Vector6<f64>) -> Vector6<f64> {
    jacobian.transpose() * wrench
}

/// (12): the tangent covariance Σ_M carried to M1, J_h⁻¹ Σ_M J_h⁻ᵀ (symmetrised). A Jacobian
/// without an inverse (on M2's axis, at M3's centre) is refused.
pub fn covariance_to_cartesian(jacobian: &Matrix6<f64>, cov: &Cov6) -> Result<Cov6, ControllerError> {
    let inverse = half_angle_jacobian(jacobian).try_inverse().ok_or(ControllerError::Singular("the manifold Jacobian of (12)"))?;
    let carried = inverse * cov * inverse.transpose();
    Ok(0.5 * (carried + carried.transpose()))
}

/// diag(R, I).
fn force_rotation(world_from_fixture: &Quat) -> Matrix6<f64> {
    let mut m = Matrix6::identity();
    let r: Matrix3<f64> = world_from_fixture.to_rotation_matrix();
    m.fixed_view_mut::<3, 3>(0, 0).copy_from(&r);
    m
}

/// (13), in the controller's frames (the module's note): forces from FIXTURE to world.
pub fn wrench_to_world(world_from_fixture: &Quat, wrench: &Vector6<f64>) -> Vector6<f64> {
    force_rotation(world_from_fixture) * wrench
}

/// (14), in the controller's frames: the position block turned from FIXTURE to world.
pub fn covariance_to_world(world_from_fixture: &Quat, cov: &Cov6) -> Cov6 {
    let m = force_rotation(world_from_fixture);
    let carried = m * cov * m.transpose();
    0.5 * (carried + carried.transpose())
}

impl ManifoldExpert {
    /// (11)–(14): the expert in the controller's tangent space at x_ee, ready for (16).
    pub fn to_world(&self) -> Result<WrenchExpert, ControllerError> {
        let wrench = wrench_to_world(&self.world_from_fixture, &wrench_to_cartesian(&self.jacobian, &self.wrench));
        let cov = covariance_to_world(&self.world_from_fixture, &covariance_to_cartesian(&self.jacobian, &self.cov)?);
        Ok(WrenchExpert { wrench, cov })
    }
}

/// (15)–(16): every expert carried by (11)–(14) and fused by the product of experts, each
/// covariance regularised by `epsilon` I ([`regularized_precision`]). An expert whose carried
/// covariance is not positive definite is skipped, as in [`crate::poe::product_of_experts`]; a
/// singular Jacobian is an error. No allocation.
pub fn arbitrate(experts: &[ManifoldExpert], epsilon: f64) -> Result<Option<FusedWrench>, ControllerError> {
    let mut sum = InformationSum::<6>::default();
    for expert in experts {
        let carried = expert.to_world()?;
        if let Some(precision) = regularized_precision(&carried.cov, epsilon) {
            sum.add(&carried.wrench, &precision, &carried.cov);
        }
    }
    sum.fuse()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_identity_jacobian_and_frame_leave_an_expert_as_it_is() {
        let wrench = Vector6::new(1.0, -2.0, 3.0, 0.1, 0.2, -0.3);
        let cov = Cov6::from_diagonal(&Vector6::new(1.0, 2.0, 3.0, 4.0, 5.0, 6.0));
        let e = ManifoldExpert { wrench, cov, jacobian: Matrix6::identity(), world_from_fixture: Quat::IDENTITY };
        let carried = e.to_world().expect("regular");
        assert_eq!(carried.wrench, wrench);
        assert_eq!(carried.cov, cov);
    }

    #[test]
    fn a_singular_jacobian_is_refused_by_name() {
        let mut j = Matrix6::identity();
        j[(0, 0)] = 0.0;
        let err = covariance_to_cartesian(&j, &Cov6::identity()).expect_err("singular");
        assert_eq!(err, ControllerError::Singular("the manifold Jacobian of (12)"));
    }
}
