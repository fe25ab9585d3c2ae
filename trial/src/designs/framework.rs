//! The authors' unified framework (arXiv 2506.10239) on the CubeSat task: its fixtures as
//! experts of one product (16), each with its own covariance:
//!
//! ŵ = (Σ_i Σ_i⁻¹)⁻¹ Σ_i Σ_i⁻¹ w_i over
//! - VS: the paper's MoE (7)–(10) with the follow-up's coupled stiffness (17)–(24)
//!   (`StiffnessRule::Coupled`: (11)'s κ, η and K as its thresholds and nominal, the insertion
//!   axis's row and column zero);
//! - DS: the dynamical-system fixture (25)–(32) learnt from the demonstrations of the trajectory
//!   fixture towards E (`velocity_fields.rs`): w = D (v̂(x) − ẋ_ee), a force (no torque) whose
//!   precision is the inverse of the KMP's pose-space covariance on the translation and zero on
//!   the rotation (it has no opinion there);
//! - PB: the trajectory fixture towards E (the P = 2 condition's, constant K_PB) with the
//!   follow-up's distance-based adaptation (34): its precision and its spring scaled by s(d),
//!   d the Mahalanobis distance to its attractor, s = 1 below [`D_MIN`], 0 beyond [`D_MAX`].
//!
//! | condition | experts |
//! |---|---|
//! | `framework-visual-servoing` | VS |
//! | `framework-ds-visual-servoing` | DS, VS (the follow-up's VIII-F) |
//! | `framework-semi-automated` | DS, PB, VS (the follow-up's VIII-G, all three) |
//!
//! The DS moves the remote robot on its own along the demonstrated approach (its force needs
//! no hand): the semi-automated level when the operator holds the device, full automation when
//! nobody does (`Episode::release_handle`; `trial/tests/framework.rs`: the DS brings the plug
//! down, the coupled MoE aligns it and it enters the connector nearest, with no effort).

use nalgebra::{Matrix3, Matrix6, Vector3, Vector6};
use vfbench_controller::fixture::{
    bound_wrench, tangent_wrench_to_world, trajectory_term, ControllerParams, FixtureOutput, VirtualFixtureController,
};
use vfbench_controller::framework::{adapted_precision_scale, mahalanobis_distance, DsFixture};
use vfbench_controller::stiffness::StiffnessRule;
use vfbench_controller::trajectory::TrajectoryFixture;
use vfbench_controller::ControllerError;

use super::probabilistic::PaperParams;
use super::{FixtureDesign, FixtureForces, FixtureInput, MAX_FIXTURE_FORCE_N, MAX_FIXTURE_TORQUE_NM};

/// d_min of (34) (Mahalanobis units): full precision within two standard deviations of the
/// attractor. The follow-up gives no value; ours.
pub const D_MIN: f64 = 2.0;
/// d_max of (34): none beyond six.
pub const D_MAX: f64 = 6.0;
/// The variance given to the DS expert's rotation where it is alone in the product (its
/// rotation precision is zero; this is only the Σ̂ reported, never inverted).
const NO_OPINION_VARIANCE: f64 = 1e6;

/// One expert of the product in tangent terms at x_ee: its wrench, precision and covariance.
type ProductExpert = (Vector6<f64>, Matrix6<f64>, Matrix6<f64>);

/// The framework's fixtures on the task.
pub struct Framework<'f> {
    controller: VirtualFixtureController,
    trajectory: Option<&'f TrajectoryFixture>,
    velocity_field: Option<DsFixture>,
}

impl<'f> Framework<'f> {
    /// The design with the MoE's gating length, (11)'s numbers from `p`, and the DS and PB
    /// experts where given.
    pub fn new(
        gating_length_xy_m: f64,
        p: &PaperParams,
        velocity_field: Option<DsFixture>,
        trajectory: Option<&'f TrajectoryFixture>,
    ) -> Result<Self, ControllerError> {
        let mut params = ControllerParams { max_force_n: MAX_FIXTURE_FORCE_N, max_torque_nm: MAX_FIXTURE_TORQUE_NM, ..Default::default() };
        params.moe.gating_lengths[0] = gating_length_xy_m;
        params.moe.gating_lengths[1] = gating_length_xy_m;
        params.stiffness.kappa = p.kappa;
        params.stiffness.eta = p.eta;
        params.stiffness.rule = StiffnessRule::Coupled;
        Ok(Framework { controller: VirtualFixtureController::new(params)?, trajectory, velocity_field })
    }

    /// The PB expert with (34): its tangent wrench, precision and covariance at x_ee, None
    /// beyond d_max.
    fn trajectory_expert(&self, input: &FixtureInput, traj: &TrajectoryFixture) -> Result<Option<ProductExpert>, ControllerError> {
        let params = &self.controller.params;
        let term = trajectory_term(input.x_ee, traj, &params.k_trajectory, params.covariance_epsilon)?;
        let s = adapted_precision_scale(mahalanobis_distance(&input.x_ee.log(&term.expert.mean), &term.precision), D_MIN, D_MAX);
        if s <= 0.0 {
            return Ok(None);
        }
        Ok(Some((s * term.wrench_tangent, s * term.precision, term.cov_at_ee / s)))
    }
}

/// The DS expert in the product's 6-D terms: force, precision (translation only), covariance.
fn velocity_field_expert(ds: &mut DsFixture, input: &FixtureInput) -> Option<ProductExpert> {
    let v = Vector3::new(input.v_ee[0], input.v_ee[1], input.v_ee[2]);
    let (force, cov3) = ds.wrench(&input.x_ee.position, &v);
    let precision3: Matrix3<f64> = cov3.cholesky()?.inverse();
    let mut precision = Matrix6::zeros();
    precision.fixed_view_mut::<3, 3>(0, 0).copy_from(&precision3);
    let mut cov = Matrix6::from_diagonal_element(NO_OPINION_VARIANCE);
    cov.fixed_view_mut::<3, 3>(0, 0).copy_from(&cov3);
    Some((Vector6::new(force.x, force.y, force.z, 0.0, 0.0, 0.0), precision, cov))
}

impl FixtureDesign for Framework<'_> {
    fn tick(&mut self, input: &FixtureInput, keep: Option<&mut Option<FixtureOutput>>) -> Result<FixtureForces, ControllerError> {
        let mut out = self.controller.tick_checked(input.x_ee, input.experts, Some(input.x_expected), None)?;
        let mut product = out.product.unwrap_or_default();
        let mut forces = super::no_forces();
        forces.visual_n = out.wrench_vs_world.fixed_rows::<3>(0).norm();
        if let Some(traj) = self.trajectory {
            forces.trajectory_n = 0.0;
            if let Some((w, precision, cov)) = self.trajectory_expert(input, traj)? {
                out.wrench_pb_world = tangent_wrench_to_world(input.x_ee, &w);
                forces.trajectory_n = out.wrench_pb_world.fixed_rows::<3>(0).norm();
                product.add(&w, &precision, &cov);
            }
        }
        if let Some(ds) = self.velocity_field.as_mut() {
            if let Some((w, precision, cov)) = velocity_field_expert(ds, input) {
                product.add(&w, &precision, &cov);
            }
        }
        if let Some(fused) = product.fused_wrench()? {
            let mut w = tangent_wrench_to_world(input.x_ee, &fused);
            if w.iter().any(|v| !v.is_finite()) {
                return Err(ControllerError::NonFinite("fused wrench"));
            }
            out.saturated = bound_wrench(&mut w, MAX_FIXTURE_FORCE_N, MAX_FIXTURE_TORQUE_NM);
            out.wrench_world = w;
            out.product = Some(product);
            forces.wrench_world = w;
            if self.trajectory.is_some() || self.velocity_field.is_some() {
                forces.trajectory_added_n = Some((w - out.wrench_vs_world).fixed_rows::<3>(0).norm());
            }
        }
        if let Some(slot) = keep {
            *slot = Some(out);
        }
        Ok(forces)
    }

    fn trajectory(&self) -> Option<&TrajectoryFixture> {
        self.trajectory
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use vfbench_controller::fixture::CheckedExperts;
    use vfbench_controller::manifold::{Cov6, Pose, Quat};
    use vfbench_controller::Gaussian;

    const STILL: Vector6<f64> = Vector6::new(0.0, 0.0, 0.0, 0.0, 0.0, 0.0);

    #[test]
    fn beside_a_precise_connector_the_coupled_fixture_pulls_like_the_papers_and_not_along_the_insertion_axis() {
        let socket = Pose::new(Vector3::new(0.5, 0.0, 0.1), Quat::IDENTITY);
        let mut experts = CheckedExperts::new();
        experts.replace([Gaussian::new(socket, Cov6::from_diagonal_element(1e-8))]);
        // 1 mm beside the socket in x and 10 mm above it.
        let x = Pose::new(Vector3::new(0.501, 0.0, 0.11), Quat::IDENTITY);
        let input =
            FixtureInput { t_s: 0.0, dt_s: 1e-3, x_ee: &x, v_ee: &STILL, experts: &experts, x_expected: &socket, vision_target: None };
        let mut design = Framework::new(0.01, &PaperParams::default(), None, None).expect("design");
        let w = design.tick(&input, None).expect("tick").wrench_world;
        // A precise, uncoupled Gaussian: K = diag(1500, 1500, 0, …): −1.5 N in x, none in z.
        assert!((w[0] + 1.5).abs() < 1e-6, "{w}");
        assert!(w[2].abs() < 1e-9, "{w}");
    }
}
