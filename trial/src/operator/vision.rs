//! What a person at the console can read from one camera view: the image positions of an
//! object's corners, each quantised by what the display and the eye resolve, hidden where the
//! tool (or the object itself) is in front of it, with a constant personal error that looking
//! again does not remove.
//!
//! A view is a pinhole camera (`PinholeIntrinsics`, OpenCV's convention) whose image is shown on
//! the console's monitor beside the other views. One image pixel then subtends
//! θ_px = (W_monitor / n_views / W_image) / D_view at the eye.
//!
//! | quantity | formula | method |
//! |---|---|---|
//! | angle of one image pixel at the eye | θ_px = W_monitor / (n_views W_image D_view) | [`Viewer::pixel_angle_rad`] |
//! | resolution of a reading (image px) | q = max(s_sub, θ_acuity / θ_px) | [`Viewer::resolution_px`] |
//! | a reading of corner p in view v of object o | z = q · round((π_v(p) + b_{v,o} + ε) / q), ε ~ N(0, (q/2)² I₂) | [`read_object`] |
//! | the SD a person takes a reading to have | σ_z = q √(1/12 + 1/4) = q / √3 (quantiser and jitter) | [`Viewer::reading_sd_px`] |
//! | the personal constant error | b_{v,o} ~ N(0, (k_b q)² I₂), drawn once per trial | [`Bias::draw`] |
//! | visibility | in front of the camera, inside the image, no occluder on the segment camera → p | [`is_visible`] |
//! | the misjudged perspective | each view turned about its centre by exp([δ]×), δ ~ N(0, σ_θ² I₃), once per trial | [`ViewGeometry::misjudged`] |
//! | the lateral footprint of σ_z at depth Z | δ = Z σ_z / f | [`footprint_m`] |
//!
//! The jitter ε (fixational eye movements, the tool's tremor in the image) makes successive
//! readings of a still scene differ by about one quantum, so that repeated looks do reduce the
//! random part; the bias b stays. Every number and its source is in the table of
//! `trial/src/operator/README.md`.

use nalgebra::{Isometry3, Point3, Vector2, Vector3};
use rand::Rng;
use rand_distr::{Distribution, Normal};
use vfbench_sim::PinholeIntrinsics;

/// One arcsecond in radians.
pub const ARCSEC_RAD: f64 = std::f64::consts::PI / (180.0 * 3600.0);

/// The console's display and the person's eye: how finely an image position can be read.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Viewer {
    /// Width of the monitor's picture (m): a 24-inch 16:9 monitor is 0.531 m wide
    /// (assumption: a common console monitor).
    pub monitor_width_m: f64,
    /// Eye to screen (m): 0.6 m, within the 0.5–1.0 m that display ergonomics recommends
    /// (ANSI/HFES 100-2007, ISO 9241-5).
    pub viewing_distance_m: f64,
    /// Views shown side by side on the monitor, each at the same width: CAM1 and the scene view.
    pub views_across: u32,
    /// The finest difference of position the eye reports (rad): vernier and position acuity
    /// reach 5–10 arcsec in the laboratory (Westheimer & McKee 1977); 30 arcsec is taken for a
    /// moving, low-contrast teleoperation image (assumption).
    pub position_acuity_rad: f64,
    /// The finest fraction of one displayed image pixel a feature is located to (image
    /// interpolation across pixels, Westheimer's hyperacuity applied to a sampled edge):
    /// assumption 0.25 px.
    pub subpixel_fraction: f64,
    /// The personal constant error's SD in units of the resolution q (assumption: 1, a bias of
    /// the order of what one can resolve).
    pub bias_in_quanta: f64,
    /// How far off the person's idea of each view's direction is (SD per axis, degrees), drawn
    /// once per trial: the misjudged perspective of a picture. Settings of local surface
    /// attitude in pictures scatter by several degrees between and within observers (Koenderink,
    /// van Doorn & Kappers 1992); 3° is an assumption within that. Objects at different depths
    /// then appear shifted against each other by their depth difference times the error's
    /// tangent: 15 mm × tan 3° = 0.8 mm for the plug held above the socket.
    pub view_direction_sd_deg: f64,
}

impl Default for Viewer {
    fn default() -> Self {
        Viewer {
            monitor_width_m: 0.531,
            viewing_distance_m: 0.6,
            views_across: 2,
            position_acuity_rad: 30.0 * ARCSEC_RAD,
            subpixel_fraction: 0.25,
            bias_in_quanta: 1.0,
            view_direction_sd_deg: 3.0,
        }
    }
}

impl Viewer {
    /// θ_px: the angle one image pixel of an image `image_width_px` wide subtends at the eye.
    pub fn pixel_angle_rad(&self, image_width_px: u32) -> f64 {
        let shown_width_m = self.monitor_width_m / self.views_across.max(1) as f64;
        shown_width_m / (image_width_px.max(1) as f64 * self.viewing_distance_m)
    }

    /// q: the quantum of a reading in image pixels, the larger of the sub-pixel limit and the
    /// eye's acuity expressed in image pixels.
    pub fn resolution_px(&self, image_width_px: u32) -> f64 {
        self.subpixel_fraction.max(self.position_acuity_rad / self.pixel_angle_rad(image_width_px))
    }

    /// σ_z = q/√3: the error a person takes a reading to have (a uniform quantiser, q²/12, and
    /// the jitter, q²/4).
    pub fn reading_sd_px(&self, image_width_px: u32) -> f64 {
        self.resolution_px(image_width_px) / 3f64.sqrt()
    }
}

/// One camera view on the console: the optical frame's pose in the world (x right, y down,
/// z forward) and the pinhole intrinsics of the image shown.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct View {
    /// The optical frame in the world.
    pub world_from_camera: Isometry3<f64>,
    /// The image's intrinsics.
    pub intrinsics: PinholeIntrinsics,
}

impl View {
    /// π: the image position of a world point, None behind the camera.
    pub fn project(&self, world_point: &Point3<f64>) -> Option<Vector2<f64>> {
        let p = self.world_from_camera.inverse_transform_point(world_point);
        self.intrinsics.project(&p.coords).map(|(u, v)| Vector2::new(u, v))
    }

    /// Whether an image position lies inside the image (pixel centres at integers, so the
    /// image spans −0.5 … W − 0.5).
    pub fn inside(&self, uv: &Vector2<f64>) -> bool {
        let (w, h) = (self.intrinsics.width as f64, self.intrinsics.height as f64);
        uv.x >= -0.5 && uv.y >= -0.5 && uv.x < w - 0.5 && uv.y < h - 0.5
    }

    /// The camera centre in the world.
    pub fn centre(&self) -> Point3<f64> {
        Point3::from(self.world_from_camera.translation.vector)
    }
}

/// The console's views as the person knows them: CAM1 fixed on the tool (so it moves with the
/// hand), the scene camera fixed in the world, and how both are shown. Knowledge of the set-up,
/// not of the scene: where CAM1 is follows from where the person believes the tool to be.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ViewGeometry {
    /// CAM1's optical frame in the end-effector frame.
    pub ee_from_hand_camera: Isometry3<f64>,
    /// CAM1's intrinsics as shown.
    pub hand_intrinsics: PinholeIntrinsics,
    /// The scene camera's optical frame in the world, and its image.
    pub scene_view: View,
    /// How the person reads the views.
    pub viewer: Viewer,
}

impl ViewGeometry {
    /// The two views with the end effector at `world_from_ee`: [CAM1, scene camera].
    pub fn views(&self, world_from_ee: &Isometry3<f64>) -> [View; 2] {
        [View { world_from_camera: world_from_ee * self.ee_from_hand_camera, intrinsics: self.hand_intrinsics }, self.scene_view]
    }

    /// The views as a person misjudges them: each camera turned about its own centre by a
    /// rotation vector with components N(0, σ²), σ = `viewer.view_direction_sd_deg`.
    pub fn misjudged(&self, rng: &mut impl Rng) -> ViewGeometry {
        let sd_rad = self.viewer.view_direction_sd_deg.to_radians();
        let mut turn = || {
            let v = Vector3::new(gaussian(sd_rad, rng), gaussian(sd_rad, rng), gaussian(sd_rad, rng));
            nalgebra::UnitQuaternion::from_scaled_axis(v)
        };
        let hand_turn = turn();
        let scene_turn = turn();
        ViewGeometry {
            ee_from_hand_camera: self.ee_from_hand_camera * Isometry3::from_parts(nalgebra::Translation3::identity(), hand_turn),
            scene_view: View {
                world_from_camera: self.scene_view.world_from_camera
                    * Isometry3::from_parts(nalgebra::Translation3::identity(), scene_turn),
                ..self.scene_view
            },
            ..*self
        }
    }

    /// The SD the person takes a reading in each view to have (px), [CAM1, scene camera].
    pub fn reading_sd_px(&self) -> [f64; 2] {
        [self.viewer.reading_sd_px(self.hand_intrinsics.width), self.viewer.reading_sd_px(self.scene_view.intrinsics.width)]
    }
}

/// The plug tip's corners in the end-effector frame (the end effector is the tip's centre).
pub fn plug_tip_corners_ee() -> [Vector3<f64>; 4] {
    let [a, b, _] = vfbench_sim::models::cubesat::PLUG_HALF_M;
    [Vector3::new(a, b, 0.0), Vector3::new(-a, b, 0.0), Vector3::new(-a, -b, 0.0), Vector3::new(a, -b, 0.0)]
}

/// The plug's eight corners in the end-effector frame: the tip's four (z = 0) and the top's
/// (the plug's body reaches up the tool's z by its height); the top stays in sight when the tip
/// is inside a socket.
pub fn plug_corners_ee() -> [Vector3<f64>; 8] {
    let h = 2.0 * vfbench_sim::models::cubesat::PLUG_HALF_M[2];
    let tip = plug_tip_corners_ee();
    std::array::from_fn(|i| if i < 4 { tip[i] } else { tip[i - 4] - Vector3::new(0.0, 0.0, h) })
}

/// The socket opening's corners in the insertion frame (the cavity floor's centre, z into the
/// cavity).
pub fn socket_corners_insertion() -> [Vector3<f64>; 4] {
    use vfbench_sim::models::cubesat;
    let [a, b] = cubesat::CAVITY_HALF_M;
    let z = -cubesat::CAVITY_DEPTH_M;
    [Vector3::new(a, b, z), Vector3::new(-a, b, z), Vector3::new(-a, -b, z), Vector3::new(a, -b, z)]
}

/// A box in front of which nothing behind can be seen: a part of the tool, the plug.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Occluder {
    /// The box's frame in the world.
    pub world_from_box: Isometry3<f64>,
    /// Its half sizes (m).
    pub half_m: Vector3<f64>,
}

impl Occluder {
    /// Whether the segment from `a` to `b` passes through the box's interior (slab test on the
    /// open segment, the box shrunk by 1 µm so that a point on its surface is not hidden by
    /// the face it lies on).
    pub fn blocks(&self, a: &Point3<f64>, b: &Point3<f64>) -> bool {
        let (la, lb) = (self.world_from_box.inverse_transform_point(a), self.world_from_box.inverse_transform_point(b));
        let d = lb - la;
        let (mut t0, mut t1): (f64, f64) = (1e-9, 1.0 - 1e-9);
        for k in 0..3 {
            let h = (self.half_m[k] - 1e-6).max(0.0);
            if d[k].abs() < 1e-15 {
                if la[k].abs() >= h {
                    return false;
                }
                continue;
            }
            let (mut lo, mut hi) = ((-h - la[k]) / d[k], (h - la[k]) / d[k]);
            if lo > hi {
                std::mem::swap(&mut lo, &mut hi);
            }
            t0 = t0.max(lo);
            t1 = t1.min(hi);
            if t0 >= t1 {
                return false;
            }
        }
        true
    }
}

/// Whether a person sees the world point `p` in `view`: in front of the camera, inside the
/// image and with no occluder between the camera and it.
pub fn is_visible(view: &View, p: &Point3<f64>, occluders: &[Occluder]) -> bool {
    let Some(uv) = view.project(p) else { return false };
    view.inside(&uv) && !occluders.iter().any(|o| o.blocks(&view.centre(), p))
}

/// The person's constant error for one (view, object) pair: an image offset (px) that every
/// reading of that object in that view carries.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Bias {
    /// The offset (px).
    pub offset_px: Vector2<f64>,
}

impl Bias {
    /// No bias.
    pub const NONE: Bias = Bias { offset_px: Vector2::new(0.0, 0.0) };

    /// b ~ N(0, (k_b q)² I₂) for a view of width `image_width_px`.
    pub fn draw(viewer: &Viewer, image_width_px: u32, rng: &mut impl Rng) -> Bias {
        let sd = viewer.bias_in_quanta * viewer.resolution_px(image_width_px);
        Bias { offset_px: gaussian2(sd, rng) }
    }
}

fn gaussian(sd: f64, rng: &mut impl Rng) -> f64 {
    Normal::new(0.0, sd).map(|n| n.sample(rng)).unwrap_or(0.0)
}

fn gaussian2(sd: f64, rng: &mut impl Rng) -> Vector2<f64> {
    match Normal::new(0.0, sd) {
        Ok(n) => Vector2::new(n.sample(rng), n.sample(rng)),
        Err(_) => Vector2::zeros(),
    }
}

/// One reading: which corner of the object, in which view, and where the person saw it (px).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Reading {
    /// Which view.
    pub view: usize,
    /// Which corner of the object.
    pub corner: usize,
    /// Where the person saw it (px).
    pub uv_px: Vector2<f64>,
}

/// The readings a person takes of one object's corners (`corners_world`) in every view: the
/// visible corners only, each quantised by its view's resolution after the bias and the jitter.
/// `biases[v]` is the person's constant error for this object in view `v` (missing entries are
/// no bias). Appends to `out` (no allocation once it has grown).
pub fn read_object(
    views: &[View],
    corners_world: &[Point3<f64>],
    occluders: &[Occluder],
    viewer: &Viewer,
    biases: &[Bias],
    rng: &mut impl Rng,
    out: &mut Vec<Reading>,
) {
    for (v, view) in views.iter().enumerate() {
        let q = viewer.resolution_px(view.intrinsics.width);
        let bias = biases.get(v).copied().unwrap_or(Bias::NONE);
        for (c, p) in corners_world.iter().enumerate() {
            if !is_visible(view, p, occluders) {
                continue;
            }
            let Some(uv) = view.project(p) else { continue };
            let seen = uv + bias.offset_px + gaussian2(0.5 * q, rng);
            out.push(Reading { view: v, corner: c, uv_px: seen.map(|x| q * (x / q).round()) });
        }
    }
}

/// δ = Z σ / f: the world distance (m), at depth `depth_m` along the optical axis, that an
/// image error of `sd_px` stands for.
pub fn footprint_m(depth_m: f64, sd_px: f64, focal_px: f64) -> f64 {
    depth_m * sd_px / focal_px
}

/// What the person knows of their misjudged perspective, as a covariance of an offset Δ judged
/// within one view (m²): a view believed turned by a small rotation δ ~ N(0, σ_θ² I) moves
/// the offset by δ × Δ, of covariance σ_θ² (‖Δ‖² I − Δ Δᵀ). It is the person's own uncertainty
/// about the view, the same σ_θ their misjudgement is drawn with (`Viewer::view_direction_sd_deg`):
/// judged from afar (the plug 20 cm above the board) it is about a centimetre, at the rim of the
/// socket a few hundredths of a millimetre.
pub fn perspective_cov_m2(offset_m: &Vector3<f64>, view_direction_sd_rad: f64) -> nalgebra::Matrix3<f64> {
    let s2 = view_direction_sd_rad * view_direction_sd_rad;
    (nalgebra::Matrix3::identity() * offset_m.norm_squared() - offset_m * offset_m.transpose()) * s2
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_perspective_covariance_is_that_of_a_small_turn_of_the_offset() {
        // Analytic: an offset straight down the view (0, 0, h) turned by δ moves by δ × Δ,
        // laterally only: σ² h² on x and y, nothing on z.
        let (sd, h) = (3f64.to_radians(), 0.015);
        let c = perspective_cov_m2(&Vector3::new(0.0, 0.0, h), sd);
        assert!((c[(0, 0)] - (sd * h).powi(2)).abs() < 1e-18 && (c[(1, 1)] - (sd * h).powi(2)).abs() < 1e-18);
        assert!(c[(2, 2)].abs() < 1e-20 && c[(0, 1)].abs() < 1e-20);
        // 15 mm × 3° = 0.785 mm per lateral axis (the table's 0.8 mm).
        assert!(((c[(0, 0)]).sqrt() - 0.000785).abs() < 2e-6);
        // Monte Carlo against the formula: turn an oblique offset by rotations drawn as the
        // misjudgement is (`ViewGeometry::misjudged`) and compare the moved offsets' covariance.
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(3);
        let delta = Vector3::new(0.004, -0.01, 0.02);
        let n = 40_000;
        let mut m = nalgebra::Matrix3::zeros();
        for _ in 0..n {
            let turn = nalgebra::UnitQuaternion::from_scaled_axis(Vector3::new(
                gaussian(sd, &mut rng),
                gaussian(sd, &mut rng),
                gaussian(sd, &mut rng),
            ));
            let e = turn * delta - delta;
            m += e * e.transpose();
        }
        m /= n as f64;
        let want = perspective_cov_m2(&delta, sd);
        for i in 0..3 {
            for j in 0..3 {
                assert!((m[(i, j)] - want[(i, j)]).abs() < 0.03 * want.norm(), "({i}, {j}): {} against {}", m[(i, j)], want[(i, j)]);
            }
        }
    }
    use rand::SeedableRng;

    fn looking_down(height_m: f64) -> View {
        // Optical z down the world −z; x along world x, y along world −y.
        let rotation = nalgebra::UnitQuaternion::from_axis_angle(&Vector3::x_axis(), std::f64::consts::PI);
        View {
            world_from_camera: Isometry3::from_parts(Vector3::new(0.0, 0.0, height_m).into(), rotation),
            intrinsics: PinholeIntrinsics::from_fovy(45.0, 640, 480),
        }
    }

    #[test]
    fn the_resolution_is_the_coarser_of_pixels_and_eye() {
        let v = Viewer::default();
        // 0.531 m / 2 / 640 px at 0.6 m: 0.6914 mrad = 142.6 arcsec per image pixel (by hand).
        assert!((v.pixel_angle_rad(640) - 0.2655 / 640.0 / 0.6).abs() < 1e-12);
        assert!((v.pixel_angle_rad(640) / ARCSEC_RAD - 142.6).abs() < 0.1);
        // 30 arcsec is 0.21 image px: the sub-pixel limit 0.25 px is the coarser.
        assert_eq!(v.resolution_px(640), 0.25);
        // A 2560-px image on the same half monitor: 35.7 arcsec per px, 30/35.7 = 0.84 px.
        assert!((v.resolution_px(2560) - 30.0 / (v.pixel_angle_rad(2560) / ARCSEC_RAD)).abs() < 1e-12);
        assert!(v.resolution_px(2560) > 0.8);
    }

    #[test]
    fn an_occluder_hides_what_lies_behind_it_and_not_its_own_near_face() {
        let view = looking_down(0.5);
        let slab = Occluder { world_from_box: Isometry3::translation(0.0, 0.0, 0.1), half_m: Vector3::new(0.02, 0.02, 0.01) };
        assert!(!is_visible(&view, &Point3::new(0.0, 0.0, 0.0), &[slab]), "the point under the box");
        assert!(is_visible(&view, &Point3::new(0.05, 0.0, 0.0), &[slab]), "beside it");
        assert!(is_visible(&view, &Point3::new(0.02, 0.02, 0.11), &[slab]), "its top corner");
        assert!(!is_visible(&view, &Point3::new(0.02, 0.02, 0.09), &[slab]), "its bottom corner, seen through the box");
        assert!(!is_visible(&view, &Point3::new(0.0, 0.0, 0.6), &[]), "behind the camera");
        assert!(!is_visible(&view, &Point3::new(1.0, 0.0, 0.0), &[]), "outside the image");
    }

    #[test]
    fn readings_are_on_the_grid_and_within_jitter_and_bias() {
        let view = looking_down(0.3);
        let viewer = Viewer::default();
        let q = viewer.resolution_px(640);
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(3);
        let p = Point3::new(0.01, -0.004, 0.0);
        let truth = view.project(&p).expect("in front");
        let bias = Bias { offset_px: Vector2::new(0.7, -0.3) };
        let mut out = Vec::new();
        for _ in 0..2000 {
            read_object(&[view], &[p], &[], &viewer, &[bias], &mut rng, &mut out);
        }
        assert_eq!(out.len(), 2000);
        let mean = out.iter().map(|r| r.uv_px).sum::<Vector2<f64>>() / out.len() as f64;
        for r in &out {
            assert!((r.uv_px / q).map(|x| (x - x.round()).abs()).max() < 1e-9, "on the grid of {q} px");
        }
        // The mean of many looks is the truth plus the bias (jitter averages, the bias does
        // not): SD of the mean ≈ q/√3/√2000 ≈ 0.003 px.
        assert!((mean - (truth + bias.offset_px)).norm() < 0.02, "{mean} vs {}", truth + bias.offset_px);
        let var = out.iter().map(|r| (r.uv_px - mean).x.powi(2)).sum::<f64>() / out.len() as f64;
        let sd = viewer.reading_sd_px(640);
        assert!((var.sqrt() - sd).abs() < 0.1 * sd, "SD {} vs q/√3 = {sd}", var.sqrt());
    }

    #[test]
    fn the_footprint_grows_with_depth() {
        let f = PinholeIntrinsics::from_fovy(45.0, 640, 480).fy_px;
        // f = 240 / tan 22.5° = 579.4 px; 0.25/√3 px at 1.1 m: 0.274 mm (by hand).
        assert!((f - 579.41).abs() < 0.01);
        assert!((footprint_m(1.1, 0.25 / 3f64.sqrt(), f) - 0.274e-3).abs() < 1e-6);
        assert!((footprint_m(0.2, 1.0, f) * 5.5 - footprint_m(1.1, 1.0, f)).abs() < 1e-12);
    }
}
