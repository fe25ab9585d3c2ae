//! A trajectory fixture learnt and run on the cylindrical manifold M2 = S¹ × R² × S³ of a
//! FIXTURE frame (the follow-up's Section VI-A, learning on M, and its VIII-G example: an
//! approach to a bottle from several angles, learnt in coordinates centred on the bottle).
//!
//! | step | item |
//! |---|---|
//! | x ↦ (θ, r, z, q_M2) in the FIXTURE frame (68)–(69), θ read from a chart origin | [`CylindricalChart::chart_pose`] |
//! | the GMM (5) of (t, x_M2) and its GMR samples (6) | [`CylindricalTrajectory::fit`] |
//! | the attractor by (60)–(61) and the covariance on M2, the variable stiffness, the wrench (3) on M2 | [`CylindricalTrajectory::expert`] |
//! | the distance-based adaptation (34) | [`CylindricalTrajectory::adapted_expert`] |
//! | automation (35)–(36) on M2: the demonstrated chart direction, D (ẋ_aut δ̃ − ẋ_M2) | [`CylindricalTrajectory::direction`], [`CylindricalTrajectory::automation_wrench`] |
//! | carried to the controller's tangent space by (11)–(14) | [`super::ManifoldExpert::to_world`] |
//!
//! **The chart.** An M2 pose is held as a [`Pose`] whose position is (θ − θ₀, r, z), θ taken
//! by the S¹ logarithm from the chart origin θ₀, and whose rotation is q_M2. Differences of
//! such positions are M2's logarithm as long as the two angles are less than π apart. Every
//! demonstration angle must therefore lie within ±π/2 of θ₀ ([`MAX_CHART_ANGLE_RAD`]), which
//! keeps every pair of data points less than π apart, so the Euclidean EM on the chart is the
//! Riemannian EM on S¹. At run time the end effector's angle is taken on the branch nearest the
//! attractor, so its logarithm is S¹'s at any angle.
//!
//! **The nearest samples are found in each sample's own metric.** The Euclidean search of
//! `TrajectoryFixture::bracketing_samples` mixes radians with metres, and on M2 the angle is
//! the DoF the demonstrations disagree on most: an end effector 0.3 rad from the demonstrated
//! mean angle would pick its samples by the angle's noise (a hundredth of a radian outweighs a
//! centimetre of radius). Here the distance is the Mahalanobis distance Δᵀ P_i Δ with P_i the
//! inverse of sample i's position covariance (Δ the chart difference, its angle by S¹'s
//! logarithm); the attractor between the two nearest is (60)–(61), the follow-up's own
//! projection under the first's full precision. A DoF the demonstrations disagree on then
//! counts little in which sample is nearest, as it counts little in the stiffness.

use nalgebra::{Matrix3, Vector3};

use super::arbitration::{wrench_to_cartesian, wrench_to_world, ManifoldExpert};
use super::attractor::interpolated_attractor;
use super::circle::Circle;
use super::coordinates::{cylindrical_jacobian, CylindricalPose};
use super::covariance_adaptation::{adapted_precision_scale, mahalanobis_distance};
use super::dynamical_system::velocity_wrench;
use crate::error::ControllerError;
use crate::fixture::fixture_wrench_tangent;
use crate::gaussian::Gaussian;
use crate::gmm::{EmReport, EmSettings, Gmm, TimedPose};
use crate::manifold::{transport_cov, Cov6, Pose};
use crate::mixture::MeanSettings;
use crate::poe::{regularized_precision, POE_EPSILON};
use crate::stiffness::{variable_stiffness, StiffnessParams};
use crate::trajectory::TrajectoryFixture;

/// The largest |θ − θ₀| a demonstration may have (rad): a half circle around the chart origin.
pub const MAX_CHART_ANGLE_RAD: f64 = std::f64::consts::FRAC_PI_2;

/// Cylindrical coordinates about the z axis of a FIXTURE frame, angles read from θ₀.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CylindricalChart {
    /// The FIXTURE frame in the world (its z axis is the cylinder's axis).
    pub world_from_fixture: Pose,
    /// θ₀, the angle the chart is centred on (rad, about the FIXTURE z axis from its x axis).
    pub angle_origin: Circle,
}

impl CylindricalChart {
    /// The chart about `world_from_fixture`'s z axis, centred on the angle `angle_origin_rad`.
    pub fn new(world_from_fixture: Pose, angle_origin_rad: f64) -> CylindricalChart {
        CylindricalChart { world_from_fixture, angle_origin: Circle::from_angle(angle_origin_rad) }
    }

    /// The chart of a FIXTURE frame placed in a TASK frame (the follow-up's Fig. 3): moving the
    /// TASK frame (another placement of the object) moves the fixture with it.
    pub fn below_task(world_from_task: &Pose, task_from_fixture: &Pose, angle_origin_rad: f64) -> CylindricalChart {
        CylindricalChart::new(world_from_task.compose(task_from_fixture), angle_origin_rad)
    }

    /// x in FIXTURE coordinates.
    pub fn fixture_from_world(&self, x_world: &Pose) -> Pose {
        self.world_from_fixture.inverse().compose(x_world)
    }

    /// (θ − θ₀, r, z; q_M2) of a world pose.
    pub fn chart_pose(&self, x_world: &Pose) -> Pose {
        let m2 = CylindricalPose::from_cartesian(&self.fixture_from_world(x_world));
        Pose::new(Vector3::new(self.angle_origin.log(&m2.angle), m2.radius_m, m2.z_m), m2.rotation)
    }

    /// x in FIXTURE coordinates, refused if not finite or on the axis (where there is no
    /// angle and the manifold Jacobian is singular).
    pub fn checked_fixture_pose(&self, x_world: &Pose) -> Result<Pose, ControllerError> {
        if !x_world.is_finite() {
            return Err(ControllerError::NonFinite("end-effector pose"));
        }
        let x_fixture = self.fixture_from_world(x_world);
        if x_fixture.position.x.hypot(x_fixture.position.y) <= 0.0 {
            return Err(ControllerError::Singular("the cylindrical chart on its axis"));
        }
        Ok(x_fixture)
    }

    /// The world pose of a chart pose (the inverse of [`CylindricalChart::chart_pose`]).
    pub fn world_pose(&self, chart: &Pose) -> Pose {
        let p = chart.position;
        let m2 = CylindricalPose { angle: self.angle_origin.exp(p.x), radius_m: p.y, z_m: p.z, rotation: chart.rotation };
        self.world_from_fixture.compose(&m2.to_cartesian())
    }
}

/// A trajectory fixture whose samples are Gaussians on M2, in a chart.
#[derive(Debug, Clone, PartialEq)]
pub struct CylindricalTrajectory {
    chart: CylindricalChart,
    fixture: TrajectoryFixture,
    /// P_i: each sample's position precision, for the search (the module's note).
    position_precisions: Vec<Matrix3<f64>>,
    /// Σ_i⁻¹: each sample's precision, for (60)–(61).
    precisions: Vec<Cov6>,
}

impl CylindricalTrajectory {
    /// A fixture from samples already in `chart`'s coordinates (each sample's position block
    /// must be positive definite).
    pub fn new(chart: CylindricalChart, fixture: TrajectoryFixture) -> Result<CylindricalTrajectory, ControllerError> {
        let position_precisions = fixture
            .samples()
            .iter()
            .map(|g| {
                let block: Matrix3<f64> = g.cov.fixed_view::<3, 3>(0, 0).into_owned();
                block.cholesky().map(|c| c.inverse()).ok_or(ControllerError::NotPositiveDefinite("a sample's position covariance"))
            })
            .collect::<Result<Vec<_>, _>>()?;
        let precisions = fixture
            .samples()
            .iter()
            .map(|g| regularized_precision(&g.cov, POE_EPSILON).ok_or(ControllerError::NotPositiveDefinite("a sample's covariance")))
            .collect::<Result<Vec<_>, _>>()?;
        Ok(CylindricalTrajectory { chart, fixture, position_precisions, precisions })
    }

    /// Learns the fixture on M2 from time-normalised world poses: each pose put in the chart,
    /// a GMM of `components` fitted by EM, `samples` GMR samples over t ∈ [0, 1]. A pose
    /// farther than [`MAX_CHART_ANGLE_RAD`] from the chart origin, or on the axis, is refused.
    pub fn fit(
        chart: CylindricalChart,
        data_world: &[TimedPose],
        components: usize,
        em: &EmSettings,
        samples: usize,
    ) -> Result<(CylindricalTrajectory, EmReport), ControllerError> {
        let mut data = Vec::with_capacity(data_world.len());
        for d in data_world {
            if !(d.pose.is_finite() && d.t.is_finite()) {
                return Err(ControllerError::NonFinite("a demonstration pose"));
            }
            let pose = chart.chart_pose(&d.pose);
            if pose.position.x.abs() > MAX_CHART_ANGLE_RAD {
                return Err(ControllerError::InvalidParameter {
                    name: "demonstration angle",
                    reason: format!("must lie within ±π/2 rad of the chart origin, found {:.3} rad", pose.position.x),
                });
            }
            if pose.position.y <= 0.0 {
                return Err(ControllerError::InvalidParameter {
                    name: "demonstration radius",
                    reason: "a pose on the axis has no angle".into(),
                });
            }
            data.push(TimedPose { t: d.t, pose });
        }
        let (gmm, report) = Gmm::fit(&data, components, em)?;
        let fixture = TrajectoryFixture::from_gmm(&gmm, samples, (0.0, 1.0), &MeanSettings::default())?;
        Ok((CylindricalTrajectory::new(chart, fixture)?, report))
    }

    /// The chart.
    pub fn chart(&self) -> &CylindricalChart {
        &self.chart
    }

    /// The samples' fixture, in chart coordinates.
    pub fn fixture(&self) -> &TrajectoryFixture {
        &self.fixture
    }

    /// The chart difference from sample `i`'s mean to the chart pose `c`, its angle by S¹'s
    /// logarithm.
    fn difference(&self, i: usize, c: &Vector3<f64>) -> Vector3<f64> {
        let m = self.fixture.samples()[i].mean.position;
        Vector3::new(Circle::from_angle(m.x).log(&Circle::from_angle(c.x)), c.y - m.y, c.z - m.z)
    }

    /// The two samples nearest to the chart position `c` in their own metric (the module's
    /// note), in the order of the trajectory.
    fn bracketing(&self, c: &Vector3<f64>) -> (usize, usize) {
        let (mut i1, mut d1, mut i2, mut d2) = (0usize, f64::INFINITY, 0usize, f64::INFINITY);
        for (i, p) in self.position_precisions.iter().enumerate() {
            let delta = self.difference(i, c);
            let d = delta.dot(&(p * delta));
            if d < d1 {
                (i2, d2) = (i1, d1);
                (i1, d1) = (i, d);
            } else if d < d2 {
                (i2, d2) = (i, d);
            }
        }
        if i1 < i2 {
            (i1, i2)
        } else {
            (i2, i1)
        }
    }

    /// The chart pose with its angle on the branch nearest `angle_rad`.
    fn on_branch(x_chart: &Pose, angle_rad: f64) -> Pose {
        let mut x = *x_chart;
        x.position.x = angle_rad + Circle::from_angle(angle_rad).log(&Circle::from_angle(x.position.x));
        x
    }

    /// The expert at the chart pose: between the two nearest samples μ_j, μ_{j+1}
    /// ([`CylindricalTrajectory::bracketing`]), the attractor of (60)–(61) under Σ_j⁻¹
    /// (`framework::interpolated_attractor`), and the covariance (1 − ν) Σ_j∥ + ν Σ_{j+1}∥ at
    /// it; with ν. No allocation.
    pub fn chart_expert(&self, x_chart: &Pose) -> Result<(Gaussian, f64), ControllerError> {
        if !x_chart.is_finite() {
            return Err(ControllerError::NonFinite("end-effector pose"));
        }
        let (ia, ib) = self.bracketing(&x_chart.position);
        Ok(self.expert_between(ia, ib, x_chart))
    }

    /// The expert of (60)–(61) between samples `ia` < `ib` at the chart pose, with ν.
    fn expert_between(&self, ia: usize, ib: usize, x_chart: &Pose) -> (Gaussian, f64) {
        let samples = self.fixture.samples();
        let (a, b) = (&samples[ia], &samples[ib]);
        let x = Self::on_branch(x_chart, a.mean.position.x);
        let (mean, nu) = interpolated_attractor(&a.mean, &b.mean, &self.precisions[ia], &x);
        let cov = (1.0 - nu) * transport_cov(&a.mean, &mean, &a.cov) + nu * transport_cov(&b.mean, &mean, &b.cov);
        (Gaussian { mean, cov }, nu)
    }

    /// (35) on M2: the unit chart direction δ̃ = (μ_{j+1} − μ_j)/‖·‖ (its angle by S¹'s Log)
    /// at the chart pose, None at the trajectory's end or on a segment of zero length.
    pub fn direction(&self, x_chart: &Pose) -> Result<Option<Vector3<f64>>, ControllerError> {
        if !x_chart.is_finite() {
            return Err(ControllerError::NonFinite("end-effector pose"));
        }
        let (ia, ib) = self.bracketing(&x_chart.position);
        let (_, nu) = self.expert_between(ia, ib, x_chart);
        if ib + 1 == self.fixture.samples().len() && nu >= 1.0 - 1e-9 {
            return Ok(None);
        }
        let delta = self.difference(ia, &self.fixture.samples()[ib].mean.position);
        let norm = delta.norm();
        Ok((norm > 1e-12).then(|| delta / norm))
    }

    /// (36)'s automation term on M2, carried to the world by (11) and (13): the force
    /// D (ẋ_aut δ̃ − ẋ_M2) on (θ, r, z), with ẋ_M2 = J_M2 [ṗ; ω] the end effector's M2 velocity.
    /// `ee_twist` is [ṗ (world, m/s); ω (body, rad/s)]; the speed is in chart units per second
    /// (rad and m mixed, as δ̃ is), D in N·s per chart unit. Zero where (35) gives no direction.
    pub fn automation_wrench(
        &self,
        x_ee: &Pose,
        ee_twist: &nalgebra::Vector6<f64>,
        speed: f64,
        damping: f64,
    ) -> Result<nalgebra::Vector6<f64>, ControllerError> {
        let x_fixture = self.chart.checked_fixture_pose(x_ee)?;
        let Some(direction) = self.direction(&self.chart.chart_pose(x_ee))? else {
            return Ok(nalgebra::Vector6::zeros());
        };
        let r = self.chart.world_from_fixture.rotation;
        let v = r.inv().rotate(&Vector3::new(ee_twist[0], ee_twist[1], ee_twist[2]));
        let j = cylindrical_jacobian(&x_fixture);
        let m2_velocity = j * nalgebra::Vector6::new(v.x, v.y, v.z, ee_twist[3], ee_twist[4], ee_twist[5]);
        let force = velocity_wrench(damping, &(speed * direction), &m2_velocity.fixed_rows::<3>(0).into_owned());
        let on_m2 = nalgebra::Vector6::new(force.x, force.y, force.z, 0.0, 0.0, 0.0);
        Ok(wrench_to_world(&r, &wrench_to_cartesian(&j, &on_m2)))
    }

    /// [`CylindricalTrajectory::expert`] with the distance-based adaptation (34): its wrench
    /// scaled by s and its covariance divided by s, s from the Mahalanobis distance of
    /// Log(x_ee, attractor) under the expert's precision; None where s = 0 (beyond d_max).
    pub fn adapted_expert(
        &self,
        x_ee: &Pose,
        stiffness: &StiffnessParams,
        epsilon: f64,
        d_min: f64,
        d_max: f64,
    ) -> Result<Option<ManifoldExpert>, ControllerError> {
        let (mut e, g, x_chart) = self.expert_at(x_ee, stiffness, epsilon)?;
        let precision = regularized_precision(&e.cov, epsilon).ok_or(ControllerError::NotPositiveDefinite("the M2 expert's covariance"))?;
        let scale = adapted_precision_scale(mahalanobis_distance(&x_chart.log(&g.mean), &precision), d_min, d_max);
        if scale <= 0.0 {
            return Ok(None);
        }
        e.wrench *= scale;
        e.cov /= scale;
        Ok(Some(e))
    }

    /// The fixture's output on M2 at the world pose x_ee: the expert of the two nearest samples
    /// ([`CylindricalTrajectory::chart_expert`]), its covariance carried to x_ee, the variable
    /// stiffness of `stiffness` from it and the wrench K Log(x_ee, attractor) (rotations
    /// doubled, `fixture::fixture_wrench_tangent`), with the Jacobian and frame (11)–(14) need.
    /// On the axis the angle is undefined and the Jacobian singular: refused there. No
    /// allocation.
    pub fn expert(&self, x_ee: &Pose, stiffness: &StiffnessParams, epsilon: f64) -> Result<ManifoldExpert, ControllerError> {
        Ok(self.expert_at(x_ee, stiffness, epsilon)?.0)
    }

    /// [`CylindricalTrajectory::expert`] with the attractor's Gaussian and the end effector's
    /// chart pose (its angle on the attractor's branch) it was made from.
    fn expert_at(
        &self,
        x_ee: &Pose,
        stiffness: &StiffnessParams,
        epsilon: f64,
    ) -> Result<(ManifoldExpert, Gaussian, Pose), ControllerError> {
        let x_fixture = self.chart.checked_fixture_pose(x_ee)?;
        let x_chart = self.chart.chart_pose(x_ee);
        let (g, _) = self.chart_expert(&x_chart)?;
        // The end effector's angle on the branch nearest the attractor: Log is then S¹'s.
        let x_chart = Self::on_branch(&x_chart, g.mean.position.x);
        let cov = transport_cov(&g.mean, &x_chart, &g.cov);
        let k = variable_stiffness(&cov, stiffness, epsilon)?;
        let expert = ManifoldExpert {
            wrench: fixture_wrench_tangent(&x_chart, &g.mean, &k),
            cov,
            jacobian: cylindrical_jacobian(&x_fixture),
            world_from_fixture: self.chart.world_from_fixture.rotation,
        };
        Ok((expert, g, x_chart))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::manifold::Quat;

    #[test]
    fn the_chart_round_trips_and_reads_angles_from_its_origin() {
        let fixture = Pose::new(Vector3::new(0.5, 0.1, 0.2), Quat::from_axis_angle(&Vector3::z(), 0.4));
        let chart = CylindricalChart::new(fixture, 1.0);
        // A point at angle 1.3 rad and radius 0.2 m in the FIXTURE frame, 5 cm up.
        let local = Pose::new(Vector3::new(0.2 * 1.3f64.cos(), 0.2 * 1.3f64.sin(), 0.05), Quat::from_axis_angle(&Vector3::x(), 0.3));
        let x = fixture.compose(&local);
        let c = chart.chart_pose(&x);
        assert!((c.position - Vector3::new(0.3, 0.2, 0.05)).norm() < 1e-12, "{c:?}");
        let back = chart.world_pose(&c);
        assert!((back.position - x.position).norm() < 1e-12 && back.rotation.dot(&x.rotation).abs() > 1.0 - 1e-12);
    }
}
