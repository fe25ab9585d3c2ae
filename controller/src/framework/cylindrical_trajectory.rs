//! A trajectory fixture learnt and run on the cylindrical manifold M2 = S¹ × R² × S³ of a
//! FIXTURE frame (the follow-up's Section VI-A, learning on M, and its VIII-G example: an
//! approach to a bottle from several angles, learnt in coordinates centred on the bottle).
//!
//! | step | item |
//! |---|---|
//! | x ↦ (θ, r, z, q_M2) in the FIXTURE frame (68)–(69), θ read from a chart origin | [`CylindricalChart::chart_pose`] |
//! | the GMM (5) of (t, x_M2) and its GMR samples (6) | [`CylindricalTrajectory::fit`] |
//! | the attractor and covariance on M2, the variable stiffness, the wrench (3) on M2 | [`CylindricalTrajectory::expert`] |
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
//! logarithm), and the projection onto the segment between the two nearest uses the first's
//! P. A DoF the demonstrations disagree on then counts little in which sample is nearest, as
//! it counts little in the stiffness.

use nalgebra::{Matrix3, Vector3};

use super::arbitration::ManifoldExpert;
use super::circle::Circle;
use super::coordinates::{cylindrical_jacobian, CylindricalPose};
use crate::error::ControllerError;
use crate::fixture::fixture_wrench_tangent;
use crate::gaussian::Gaussian;
use crate::gmm::{EmReport, EmSettings, Gmm, TimedPose};
use crate::manifold::{interpolate, transport_cov, Pose};
use crate::mixture::MeanSettings;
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

    /// x in FIXTURE coordinates.
    pub fn fixture_from_world(&self, x_world: &Pose) -> Pose {
        self.world_from_fixture.inverse().compose(x_world)
    }

    /// (θ − θ₀, r, z; q_M2) of a world pose.
    pub fn chart_pose(&self, x_world: &Pose) -> Pose {
        let m2 = CylindricalPose::from_cartesian(&self.fixture_from_world(x_world));
        Pose::new(Vector3::new(self.angle_origin.log(&m2.angle), m2.radius_m, m2.z_m), m2.rotation)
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
        Ok(CylindricalTrajectory { chart, fixture, position_precisions })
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

    /// The two samples nearest to the chart pose in their own metric, ordered along the
    /// trajectory, and the projection s ∈ [0, 1] between them (the module's note); then the
    /// expert of `TrajectoryFixture::expert`: mean Exp_a(s Log_a(b)), covariance
    /// (1 − s) Σ_a∥ + s Σ_b∥. No allocation.
    pub fn chart_expert(&self, x_chart: &Pose) -> Result<Gaussian, ControllerError> {
        if !x_chart.is_finite() {
            return Err(ControllerError::NonFinite("end-effector pose"));
        }
        let c = x_chart.position;
        let (mut i1, mut d1, mut i2, mut d2) = (0usize, f64::INFINITY, 0usize, f64::INFINITY);
        for (i, p) in self.position_precisions.iter().enumerate() {
            let delta = self.difference(i, &c);
            let d = delta.dot(&(p * delta));
            if d < d1 {
                (i2, d2) = (i1, d1);
                (i1, d1) = (i, d);
            } else if d < d2 {
                (i2, d2) = (i, d);
            }
        }
        let (ia, ib) = if i1 < i2 { (i1, i2) } else { (i2, i1) };
        let samples = self.fixture.samples();
        let (a, b) = (&samples[ia], &samples[ib]);
        let p = &self.position_precisions[ia];
        let ab = self.difference(ia, &b.mean.position);
        let len2 = ab.dot(&(p * ab));
        let s = if len2 > 0.0 { (self.difference(ia, &c).dot(&(p * ab)) / len2).clamp(0.0, 1.0) } else { 0.0 };
        let mean = interpolate(&a.mean, &b.mean, s);
        let cov = (1.0 - s) * transport_cov(&a.mean, &mean, &a.cov) + s * transport_cov(&b.mean, &mean, &b.cov);
        Ok(Gaussian { mean, cov })
    }

    /// The fixture's output on M2 at the world pose x_ee: the expert of the two nearest samples
    /// ([`CylindricalTrajectory::chart_expert`]), its covariance carried to x_ee, the variable
    /// stiffness of `stiffness` from it and the wrench K Log(x_ee, attractor) (rotations
    /// doubled, `fixture::fixture_wrench_tangent`), with the Jacobian and frame (11)–(14) need.
    /// On the axis the angle is undefined and the Jacobian singular: refused there. No
    /// allocation.
    pub fn expert(&self, x_ee: &Pose, stiffness: &StiffnessParams, epsilon: f64) -> Result<ManifoldExpert, ControllerError> {
        if !x_ee.is_finite() {
            return Err(ControllerError::NonFinite("end-effector pose"));
        }
        let x_fixture = self.chart.fixture_from_world(x_ee);
        if x_fixture.position.x.hypot(x_fixture.position.y) <= 0.0 {
            return Err(ControllerError::Singular("the cylindrical chart on its axis"));
        }
        let mut x_chart = self.chart.chart_pose(x_ee);
        let g = self.chart_expert(&x_chart)?;
        // The end effector's angle on the branch nearest the attractor: Log is then S¹'s.
        let attractor_angle = Circle::from_angle(g.mean.position.x);
        x_chart.position.x = g.mean.position.x + attractor_angle.log(&Circle::from_angle(x_chart.position.x));
        let cov = transport_cov(&g.mean, &x_chart, &g.cov);
        let k = variable_stiffness(&cov, stiffness, epsilon)?;
        Ok(ManifoldExpert {
            wrench: fixture_wrench_tangent(&x_chart, &g.mean, &k),
            cov,
            jacobian: cylindrical_jacobian(&x_fixture),
            world_from_fixture: self.chart.world_from_fixture.rotation,
        })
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
