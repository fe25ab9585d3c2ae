//! Where an object of known shape is, from a person's readings of its corners in the views:
//! the maximum a posteriori translation and its covariance (Gauss–Newton in information form).
//!
//! The person knows the object's shape (its corners d_i about a reference point, as they judge
//! them: a misjudged size scales every d_i) and its orientation, and looks for its position t.
//! A reading z of corner i in view v is modelled as π_v(t + d_i) plus an error of SD σ_v px.
//! From one view, depth comes only from the corners' spread (the known size); from two, from
//! the rays' intersection, so that its error follows from the geometry of the views.
//!
//! | quantity | formula | method |
//! |---|---|---|
//! | residual | r = z − π_v(t + d_i) | [`locate`] |
//! | Jacobian of the projection | ∂π/∂t = [f_x/Z, 0, −f_x X/Z²; 0, f_y/Z, −f_y Y/Z²] R_cw, (X, Y, Z) = camera_from_world (t + d_i) | [`projection_jacobian`] |
//! | information | H = P₀⁻¹ + Σ Jᵀ J / σ_v² | [`locate`] |
//! | Gauss–Newton step | t ← t + H⁻¹ (P₀⁻¹ (m₀ − t) + Σ Jᵀ r / σ_v²) | [`locate`] |
//! | posterior | N(t*, H(t*)⁻¹) | [`Gaussian3`] |
//!
//! A corner not read (hidden, outside the image) contributes nothing: with no readings the
//! posterior is the prior.

use nalgebra::{Matrix2x3, Matrix3, Point3, Vector3};

use super::vision::{Reading, View};

/// A Gaussian belief over a position (m, world frame).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Gaussian3 {
    /// The estimate's mean (m, world).
    pub mean_m: Vector3<f64>,
    /// Its covariance (m²).
    pub cov_m2: Matrix3<f64>,
}

impl Gaussian3 {
    /// An isotropic belief of SD `sd_m` about `mean_m`.
    pub fn isotropic(mean_m: Vector3<f64>, sd_m: f64) -> Gaussian3 {
        Gaussian3 { mean_m, cov_m2: Matrix3::identity() * (sd_m * sd_m) }
    }

    /// The SD along a unit direction (m): √(uᵀ Σ u).
    pub fn sd_along_m(&self, direction: &Vector3<f64>) -> f64 {
        let u = direction.normalize();
        (u.dot(&(self.cov_m2 * u))).max(0.0).sqrt()
    }
}

/// ∂π/∂t for the world point `world_point` in `view` (2×3, px per m); None behind the camera.
pub fn projection_jacobian(view: &View, world_point: &Point3<f64>) -> Option<Matrix2x3<f64>> {
    let p = view.world_from_camera.inverse_transform_point(world_point);
    if p.z <= 1e-9 {
        return None;
    }
    let (fx, fy) = (view.intrinsics.fx_px, view.intrinsics.fy_px);
    let d_pi = Matrix2x3::new(fx / p.z, 0.0, -fx * p.x / (p.z * p.z), 0.0, fy / p.z, -fy * p.y / (p.z * p.z));
    let camera_from_world = view.world_from_camera.rotation.inverse().to_rotation_matrix();
    Some(d_pi * camera_from_world.matrix())
}

/// Gauss–Newton iterations at most, and the step (m) below which it stops.
const MAX_ITERATIONS: usize = 20;
const STEP_TOLERANCE_M: f64 = 1e-10;

/// The posterior over the object's position t given the readings (each names its view and its
/// corner, an index into `shape_m`), the per-view reading SDs `sd_px` (indexed like `views`)
/// and the prior. Readings of unknown views or corners, or behind the camera at the current
/// estimate, are left out. Returns the prior if its covariance or the information is singular.
pub fn locate(views: &[View], shape_m: &[Vector3<f64>], readings: &[Reading], sd_px: &[f64], prior: &Gaussian3) -> Gaussian3 {
    let Some(prior_information) = prior.cov_m2.try_inverse() else { return *prior };
    let mut t = prior.mean_m;
    for _ in 0..MAX_ITERATIONS {
        let (h, g) = normal_equations(views, shape_m, readings, sd_px, prior, &prior_information, &t);
        let Some(step) = h.cholesky().map(|c| c.solve(&g)) else { return *prior };
        t += step;
        if step.norm() < STEP_TOLERANCE_M {
            break;
        }
    }
    let (information, _) = normal_equations(views, shape_m, readings, sd_px, prior, &prior_information, &t);
    match information.try_inverse() {
        Some(cov) if cov.iter().all(|v| v.is_finite()) && t.iter().all(|v| v.is_finite()) => Gaussian3 { mean_m: t, cov_m2: cov },
        _ => *prior,
    }
}

/// H and g of the Gauss–Newton step at `t` (the module's table).
fn normal_equations(
    views: &[View],
    shape_m: &[Vector3<f64>],
    readings: &[Reading],
    sd_px: &[f64],
    prior: &Gaussian3,
    prior_information: &Matrix3<f64>,
    t: &Vector3<f64>,
) -> (Matrix3<f64>, Vector3<f64>) {
    let mut h = *prior_information;
    let mut g = prior_information * (prior.mean_m - t);
    for r in readings {
        let (Some(view), Some(d), Some(&sd)) = (views.get(r.view), shape_m.get(r.corner), sd_px.get(r.view)) else { continue };
        if !(sd.is_finite() && sd > 0.0) {
            continue;
        }
        let p = Point3::from(t + d);
        let (Some(j), Some(uv)) = (projection_jacobian(view, &p), view.project(&p)) else { continue };
        let w = 1.0 / (sd * sd);
        h += j.transpose() * j * w;
        g += j.transpose() * (r.uv_px - uv) * w;
    }
    (h, g)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::operator::vision::{read_object, Bias, Occluder, Viewer};
    use nalgebra::{Isometry3, UnitQuaternion, Vector2};
    use rand::SeedableRng;
    use vfbench_sim::PinholeIntrinsics;

    /// A camera at `centre` looking along `forward`, with image x along `right`.
    fn camera(centre: Vector3<f64>, forward: Vector3<f64>, right: Vector3<f64>) -> View {
        let z = forward.normalize();
        let x = right.normalize();
        let y = z.cross(&x);
        let r = nalgebra::Rotation3::from_matrix_unchecked(nalgebra::Matrix3::from_columns(&[x, y, z]));
        View {
            world_from_camera: Isometry3::from_parts(centre.into(), UnitQuaternion::from_rotation_matrix(&r)),
            intrinsics: PinholeIntrinsics::from_fovy(45.0, 640, 480),
        }
    }

    fn down_from(height_m: f64) -> View {
        camera(Vector3::new(0.0, 0.0, height_m), -Vector3::z(), Vector3::x())
    }

    /// The socket's opening as a shape: corners (±a, ±b, 0).
    const A: f64 = 0.0128;
    const B: f64 = 0.0026;
    fn rectangle() -> Vec<Vector3<f64>> {
        vec![Vector3::new(A, B, 0.0), Vector3::new(-A, B, 0.0), Vector3::new(-A, -B, 0.0), Vector3::new(A, -B, 0.0)]
    }

    fn exact_readings(views: &[View], shape: &[Vector3<f64>], at: Vector3<f64>) -> Vec<Reading> {
        let mut out = Vec::new();
        for (v, view) in views.iter().enumerate() {
            for (c, d) in shape.iter().enumerate() {
                if let Some(uv) = view.project(&Point3::from(at + d)) {
                    out.push(Reading { view: v, corner: c, uv_px: uv });
                }
            }
        }
        out
    }

    #[test]
    fn one_view_resolves_as_the_hand_computation_says_at_two_depths() {
        // Straight down on the rectangle: four corners of σ px give σ_x = σ_y = Zσ / (2f); the
        // spread gives the depth, σ_Z = Z²σ / (2f √(a² + b²)) (∂u/∂Z = −f dx/Z², summed over
        // the corners; the cross terms vanish by symmetry). A loose 1 m prior adds nothing.
        let sigma = 0.25 / 3f64.sqrt();
        for depth in [0.1, 0.5] {
            let view = down_from(depth);
            let f = view.intrinsics.fx_px;
            let shape = rectangle();
            let readings = exact_readings(&[view], &shape, Vector3::zeros());
            let prior = Gaussian3::isotropic(Vector3::new(0.002, -0.001, 0.01), 1.0);
            let post = locate(&[view], &shape, &readings, &[sigma], &prior);
            // The prior's pull on the depth: 0.01 m × (prior information 1) / H_zz ≈ 6e-8 m at 0.5 m.
            assert!(post.mean_m.norm() < 1e-6, "depth {depth}: converged to {}", post.mean_m);
            let want_xy = depth * sigma / (2.0 * f);
            let want_z = depth * depth * sigma / (2.0 * f * (A * A + B * B).sqrt());
            assert!((post.sd_along_m(&Vector3::x()) / want_xy - 1.0).abs() < 1e-3, "{} vs {want_xy}", post.sd_along_m(&Vector3::x()));
            assert!((post.sd_along_m(&Vector3::y()) / want_xy - 1.0).abs() < 1e-3);
            assert!((post.sd_along_m(&Vector3::z()) / want_z - 1.0).abs() < 1e-3, "{} vs {want_z}", post.sd_along_m(&Vector3::z()));
        }
        // At 0.5 m the depth is 5² = 25 times worse than at 0.1 m, the lateral error 5 times.
    }

    #[test]
    fn two_views_triangulate_a_point_one_view_cannot() {
        // One corner: from one view its depth is the prior's; a second view at right angles
        // measures it. By hand: view 1 (down, 0.3 m) gives x and y with σ₁ = 0.3σ/f, view 2
        // (along −x, 0.6 m) gives y and z with σ₂ = 0.6σ/f; so σ_x = σ₁, σ_z = σ₂ and
        // σ_y = (σ₁⁻² + σ₂⁻²)^(−1/2).
        let sigma = 0.2;
        let v1 = down_from(0.3);
        let v2 = camera(Vector3::new(0.6, 0.0, 0.0), -Vector3::x(), Vector3::y());
        let f = v1.intrinsics.fx_px;
        let shape = vec![Vector3::zeros()];
        let prior = Gaussian3::isotropic(Vector3::zeros(), 0.05);
        let one = locate(&[v1], &shape, &exact_readings(&[v1], &shape, Vector3::zeros()), &[sigma], &prior);
        assert!((one.sd_along_m(&Vector3::z()) - 0.05).abs() < 1e-9, "depth from one view is the prior's");
        let both = locate(&[v1, v2], &shape, &exact_readings(&[v1, v2], &shape, Vector3::zeros()), &[sigma, sigma], &prior);
        let (s1, s2) = (0.3 * sigma / f, 0.6 * sigma / f);
        // The 5 cm prior adds 1/0.05² to each information; relative effect < 1e-6 here.
        assert!((both.sd_along_m(&Vector3::x()) / s1 - 1.0).abs() < 1e-4);
        assert!((both.sd_along_m(&Vector3::z()) / s2 - 1.0).abs() < 1e-4);
        let sy = (1.0 / (s1 * s1) + 1.0 / (s2 * s2)).powf(-0.5);
        assert!((both.sd_along_m(&Vector3::y()) / sy - 1.0).abs() < 1e-4);
    }

    #[test]
    fn a_hidden_object_leaves_the_belief_as_it_was() {
        // The socket under the plug, seen from straight above: no corner is read, and the
        // belief's mean and uncertainty are the prior's, exactly.
        let view = down_from(0.08);
        let viewer = Viewer::default();
        let plug =
            Occluder { world_from_box: Isometry3::translation(0.0, 0.0, 0.015 + 0.0035), half_m: Vector3::new(0.0127, 0.0025, 0.0035) };
        let socket: Vec<Point3<f64>> = rectangle().iter().map(|d| Point3::from(d * 0.98)).collect();
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(1);
        let mut readings = Vec::new();
        read_object(&[view], &socket, &[plug], &viewer, &[], &mut rng, &mut readings);
        assert!(readings.is_empty(), "{readings:?}");
        let prior = Gaussian3::isotropic(Vector3::new(0.001, 0.0, 0.0), 2e-3);
        assert_eq!(locate(&[view], &rectangle(), &readings, &[0.2], &prior), prior);
        // Unmasked, the same look is informative.
        read_object(&[view], &socket, &[], &viewer, &[], &mut rng, &mut readings);
        assert_eq!(readings.len(), 4);
        assert!(locate(&[view], &rectangle(), &readings, &[0.2], &prior).sd_along_m(&Vector3::x()) < 0.1 * 2e-3);
    }

    #[test]
    fn a_misjudged_view_direction_shifts_objects_by_their_depth_difference() {
        // The plug's tip 15 mm above the socket's opening, both seen straight down from 10 cm
        // above the opening, located in a view the person believes turned by 3° about the
        // camera's x axis. By hand: each object moves by Z tan 3° along the camera's y axis
        // (world y here), so their offset moves by (0.1 − 0.085) tan 3° = 0.786 mm; looking
        // again (exact readings, no jitter) gives the same.
        let view = down_from(0.1);
        let turn = UnitQuaternion::from_axis_angle(&Vector3::x_axis(), 3f64.to_radians());
        let believed =
            View { world_from_camera: view.world_from_camera * Isometry3::from_parts(nalgebra::Translation3::identity(), turn), ..view };
        let shape = rectangle();
        let at_plug = Vector3::new(0.0, 0.0, 0.015);
        let sd = [0.144];
        let locate_at = |at: Vector3<f64>| {
            let readings = exact_readings(&[view], &shape, at);
            locate(&[believed], &shape, &readings, &sd, &Gaussian3::isotropic(at, 0.01)).mean_m
        };
        let offset_error = (locate_at(at_plug) - locate_at(Vector3::zeros())) - at_plug;
        let want = 0.015 * 3f64.to_radians().tan();
        assert!((offset_error.y.abs() / want - 1.0).abs() < 0.05, "{:.4} mm vs {:.4} mm", offset_error.y * 1e3, want * 1e3);
        assert!(offset_error.x.abs() < 0.02 * want, "no shift across the turn's axis: {:e}", offset_error.x);
        // The same view believed right: no shift at all.
        let readings = exact_readings(&[view], &shape, at_plug);
        let right = locate(&[view], &shape, &readings, &sd, &Gaussian3::isotropic(at_plug, 0.01));
        assert!((right.mean_m - at_plug).norm() < 1e-7);
    }

    #[test]
    fn a_bias_survives_repeated_looks() {
        // 400 looks from 0.3 m, each located and fused (information-weighted): without a bias the
        // fused error is ~ σ/√400; with a 0.3 px bias along u it stays at Z b / f = 0.155 mm.
        let view = down_from(0.3);
        let viewer = Viewer::default();
        let sd = viewer.reading_sd_px(640);
        let f = view.intrinsics.fx_px;
        let shape = rectangle();
        let corners: Vec<Point3<f64>> = shape.iter().map(|d| Point3::from(*d)).collect();
        let fused_error = |bias: Bias, seed: u64| {
            let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
            let (mut info, mut weighted) = (Matrix3::zeros(), Vector3::zeros());
            let mut readings = Vec::new();
            for _ in 0..400 {
                readings.clear();
                read_object(&[view], &corners, &[], &viewer, &[bias], &mut rng, &mut readings);
                let post = locate(&[view], &shape, &readings, &[sd], &Gaussian3::isotropic(Vector3::zeros(), 0.01));
                let w = post.cov_m2.try_inverse().expect("informative");
                info += w;
                weighted += w * post.mean_m;
            }
            info.try_inverse().expect("informative") * weighted
        };
        let unbiased = fused_error(Bias::NONE, 5);
        assert!(unbiased.xy().norm() < 0.01e-3, "no bias: {:.4} mm", unbiased.xy().norm() * 1e3);
        let b = 0.3;
        let biased = fused_error(Bias { offset_px: Vector2::new(b, 0.0) }, 5);
        let want = 0.3 * b / f;
        assert!((biased.x - want).abs() < 0.1 * want, "bias: {:.4} mm vs {:.4} mm", biased.x * 1e3, want * 1e3);
    }
}
