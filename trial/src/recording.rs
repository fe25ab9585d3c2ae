//! Recordings of a trial for the rerun viewer (rerun 0.36.3; open with `rerun FILE.rrd`, the
//! viewer from PyPI `rerun-sdk==0.36.3`).
//!
//! Entities (world frame, metres, z up; timeline `sim_time`):
//!
//! | entity | what | colour |
//! |---|---|---|
//! | `world/board`, `world/sockets` | backplane and socket housings (static), labels A–F | green, beige |
//! | `world/remote_arm/*`, `world/input_arm/*` | every geom of both LWRs (links, tool, plug) as the model has it: `capsules`, `cylinders`, `boxes`, `spheres` at their poses, in the model's colours | the model's |
//! | `world/ee`, `world/tool` | the plug tip; the tool's frame (the close-up view follows it) | blue |
//! | `world/connectors` | tracked connectors: 3σ position ellipsoids drawn [`TRACK_DRAW_SCALE`] × enlarged (at least [`TRACK_MIN_HALF_M`]), labelled "track ID → nearest socket", coloured by the normalised gating weight ĥ_m (grey 0 to yellow 1) | grey–yellow |
//! | `world/moe` | the MoE's Gaussian N(μ_VS, Σ_VS) (3σ) and its attractor | purple, green |
//! | `world/trajectory_fixture` | the trajectory fixture's GMM (static): each component's 3σ position ellipsoid (capped at 5 cm) labelled with its index (`k0`, …; times and priors in the table `/components`); its D sample means as a line (`/path`) | orange |
//! | `world/fused` | ŵ_VF as an arrow (5 mm per N) and Σ̂_VF at the tip (3σ, capped at 5 cm) | purple |
//! | `world/cam1` | CAM1 as a pinhole (its intrinsics, its pose at each image): the image sits in the 3D view | – |
//! | `world/cam1/image`, `…/detections` | the image the detector saw (the camera model's blur and noise applied) and one rectangle per detected connector (its middle sample), labelled with its index | image, red |
//! | `plots/force/*` | forces (N) at each state sample; `contact` is the **maximum over the logging interval** (every physics step counts), so no peak is missed | – |
//! | `plots/gating/*` | the normalised gating weights ĥ_m | – |
//! | `plots/stiffness/*` | K_VS of (11): `x`, `y` (N/m; z is zero along the insertion axis) in the layout, `rot_*` (N·m/rad) | – |
//! | `operator/phase`, `operator/jam` | the operator's phase (approach, align, insert, back-off, holding) at each change; each jam, with its count (a warning) | text log |
//! | `world/operator/perceived_target` | where the operator believes the target is (after the first look), labelled with the nearest socket | cyan |
//!
//! Every recording carries its layout ([`layout`], a rerun blueprint made active and default):
//! the viewer opens on it, not on one tile per series.
//!
//! The colours follow the paper's figures where they say one (Fig. 6: yellow covariances of the
//! detections, purple MoE Gaussian, green attractor, blue end effector).

use std::path::Path;

/// The SDK under the name its documentation uses: what the `rerun` umbrella crate's `sdk`
/// feature exports (re_sdk, and the archetypes, the components and datatypes used here), without
/// the umbrella's other dependencies (Cargo.toml says why).
mod rerun {
    pub use re_sdk::*;
    pub use re_sdk_types::archetypes::*;
    pub use re_sdk_types::components::{Color, FillMode, TextLogLevel};
    pub use re_sdk_types::datatypes::Quaternion;
    pub mod external {
        pub use re_log_encoding;
        pub use re_sdk::external::re_log_types;
    }
}

use anyhow::{Context, Result};
use nalgebra::{Matrix3, UnitQuaternion, Vector3};
use vfbench_controller::gaussian::Gaussian;
use vfbench_controller::gmm::Gmm;
use vfbench_controller::manifold::{Cov6, Pose};
use vfbench_controller::moe::MoeOutput;
use vfbench_controller::tracking::Track;
use vfbench_controller::trajectory::TrajectoryFixture;
use vfbench_sim::models::cubesat;
use vfbench_sim::{GeomInfo, GeomShape, Sim};

pub const TIMELINE: &str = "sim_time";
/// 3D state and scalars every 20 ms of simulated time, CAM1 images at 2 Hz.
pub const STATE_PERIOD_S: f64 = 0.02;
pub const IMAGE_PERIOD_S: f64 = 0.5;
/// Arrow length per newton of ŵ_VF (m/N).
pub const ARROW_M_PER_N: f32 = 0.005;
/// Tracked connectors' 3σ ellipsoids are drawn this many times larger: at their true size
/// (0.3–0.6 mm) they cannot be seen next to 16 mm housings.
pub const TRACK_DRAW_SCALE: f64 = 10.0;
/// … and with half axes of at least this (m).
pub const TRACK_MIN_HALF_M: f64 = 0.001;

fn v3(v: &Vector3<f64>) -> [f32; 3] {
    [v.x as f32, v.y as f32, v.z as f32]
}

/// Half axes (3σ) and orientation of the position block of a covariance.
fn ellipsoid(cov: &Matrix3<f64>, cap_m: f64) -> ([f32; 3], rerun::Quaternion) {
    let sym = 0.5 * (cov + cov.transpose());
    let eig = sym.symmetric_eigen();
    let mut axes = eig.eigenvectors;
    if axes.determinant() < 0.0 {
        axes.column_mut(2).neg_mut();
    }
    let q = UnitQuaternion::from_matrix(&axes);
    let half = eig.eigenvalues.map(|l| (3.0 * l.max(0.0).sqrt()).min(cap_m).max(1e-5));
    ([half.x as f32, half.y as f32, half.z as f32], rerun::Quaternion::from_xyzw([q.i as f32, q.j as f32, q.k as f32, q.w as f32]))
}

fn position_block(c: &Cov6) -> Matrix3<f64> {
    c.fixed_view::<3, 3>(0, 0).into_owned()
}

/// The force series and their colours (the study's figures' palette: fused purple, visual
/// yellow-green, trajectory orange, contact red, hand blue).
pub const FORCE_SERIES: &[(&str, [u8; 3])] = &[
    ("fused", [148, 103, 189]),
    ("visual", [188, 189, 34]),
    ("trajectory", [255, 127, 14]),
    ("contact", [214, 39, 40]),
    ("hand", [31, 119, 180]),
];

/// The stiffness series: K_VS's diagonal entries along x and y (N/m; z, the insertion axis, is
/// zero by VI-A(a)) and about the three axes (N·m/rad, `rot_*`, not in the layout's plot).
pub const STIFFNESS_SERIES: [(&str, usize); 5] = [("x", 0), ("y", 1), ("rot_x", 3), ("rot_y", 4), ("rot_z", 5)];

/// The names of the views of the layout every recording carries ([`layout`]).
pub const LAYOUT_VIEWS: [&str; 7] = [
    "Scene",
    "Tool close-up",
    "CAM1: what the detector saw",
    "Forces (N)",
    "Gating weights (normalised)",
    "Stiffness K_VS (N/m)",
    "Operator",
];

/// The layout sent with every recording (a rerun blueprint, made active and default): the whole
/// scene and a close-up that follows the tool (`world/tool`) on the left; CAM1's image with its
/// detections, the forces, the gating weights and the operator's phases on the right; the side
/// panels collapsed, the time cursor following the data (a finished file opens at its end).
pub fn layout() -> rerun::blueprint::Blueprint {
    use rerun::blueprint::components::{PanelState, PlayState};
    use rerun::blueprint::{
        Blueprint, BlueprintPanel, Horizontal, SelectionPanel, Spatial2DView, Spatial3DView, TextLogView, TimePanel, TimeSeriesView,
        Vertical,
    };
    let [scene, close, cam, forces, gating, stiffness, operator] = LAYOUT_VIEWS;
    Blueprint::new(
        Horizontal::new([
            Vertical::new([
                Spatial3DView::new(scene).with_origin("/world").into(),
                // Without the arms' links and the trajectory's path the view fits the board and
                // the tool: a close-up.
                Spatial3DView::new(close)
                    .with_origin("/world/tool")
                    .with_contents([
                        "/world/board",
                        "/world/sockets",
                        "/world/connectors",
                        "/world/ee",
                        "/world/moe/**",
                        "/world/fused/**",
                        "/world/remote_arm/boxes",
                        "/world/operator/**",
                    ])
                    .into(),
            ])
            .with_row_shares([0.55, 0.45])
            .into(),
            Vertical::new([
                Spatial2DView::new(cam).with_origin("/world/cam1/image").into(),
                TimeSeriesView::new(forces).with_origin("/plots/force").into(),
                TimeSeriesView::new(gating).with_origin("/plots/gating").into(),
                TimeSeriesView::new(stiffness).with_contents(["/plots/stiffness/x", "/plots/stiffness/y"]).into(),
                TextLogView::new(operator).with_origin("/operator").into(),
            ])
            .with_row_shares([0.3, 0.2, 0.18, 0.17, 0.15])
            .into(),
        ])
        .with_column_shares([0.55, 0.45]),
    )
    .with_auto_views(false)
    .with_blueprint_panel(BlueprintPanel::from_state(PanelState::Collapsed))
    .with_selection_panel(SelectionPanel::from_state(PanelState::Collapsed))
    // Opens at the end of the run (the outcome); scrub or press play from the start.
    // The time panel collapsed to its controls (the stream tree takes a third of the window).
    .with_time_panel(TimePanel::new().with_state(PanelState::Collapsed).with_timeline(TIMELINE).with_play_state(PlayState::Following))
}

/// What the episode hands over at a state sample.
pub struct StateSample<'a> {
    pub t_s: f64,
    pub ee: &'a Pose,
    pub tracks: &'a [Track],
    pub moe: Option<&'a MoeOutput>,
    pub fused_wrench: &'a nalgebra::Vector6<f64>,
    pub fused_cov: Option<Cov6>,
    pub visual_n: f64,
    pub trajectory_n: f64,
    pub contact_n: f64,
    pub hand_n: f64,
    /// K_VS of (11), when a probabilistic design computed it.
    pub stiffness_vs: Option<&'a nalgebra::Matrix6<f64>>,
    /// Where the operator believes the target socket is (after their first look).
    pub perceived_target: Option<&'a Pose>,
}

pub struct Recorder {
    rec: rerun::RecordingStream,
    /// Each arm's entity and its geoms (resolved once).
    arms: [(String, Vec<GeomInfo>); 2],
    /// Each socket's label and the position of its body (for the tracks' labels).
    sockets: Vec<(char, Vector3<f64>)>,
    next_state_s: f64,
    next_image_s: f64,
    /// The largest contact force since the last state sample (N).
    contact_max_n: f64,
    phase: Option<&'static str>,
    jams: u32,
    /// Nothing is logged after this simulated time (s).
    until_s: f64,
}

impl Recorder {
    /// Opens `path` and logs the static scene: board, sockets, the trajectory fixture and the
    /// trial's configuration.
    pub fn create(
        path: &Path,
        sim: &Sim,
        trajectory: Option<&TrajectoryFixture>,
        config_json: &str,
        until_s: Option<f64>,
    ) -> Result<Recorder> {
        let rec = rerun::RecordingStreamBuilder::new("vfbench").save(path).with_context(|| format!("opening {}", path.display()))?;
        layout().send(&rec, rerun::blueprint::BlueprintActivation { make_active: true, make_default: true })?;
        rec.log_static("world", &rerun::ViewCoordinates::RIGHT_HAND_Z_UP())?;
        for (name, colour) in FORCE_SERIES {
            rec.log_static(
                format!("plots/force/{name}"),
                &rerun::SeriesLines::new().with_names([*name]).with_colors([rerun::Color::from_rgb(colour[0], colour[1], colour[2])]),
            )?;
        }
        rec.log_static(
            "plots/gating/init_expert",
            &rerun::SeriesLines::new().with_names(["initialization expert"]).with_colors([rerun::Color::from_rgb(127, 127, 127)]),
        )?;
        rec.log_static("trial/config", &rerun::TextDocument::new(config_json.to_string()))?;
        let b = cubesat::BACKPLANE_POS_M;
        let h = cubesat::BOARD_HALF_M;
        rec.log_static(
            "world/board",
            &rerun::Boxes3D::from_centers_and_half_sizes(
                [[b[0] as f32, b[1] as f32, (cubesat::BOARD_TOP_Z_M - h[2]) as f32]],
                [[h[0] as f32, h[1] as f32, h[2] as f32]],
            )
            .with_colors([rerun::Color::from_rgb(13, 51, 28)]),
        )?;
        let (mut centers, mut halves, mut rotations, mut labels) = (Vec::new(), Vec::new(), Vec::new(), Vec::new());
        let mut sockets = Vec::new();
        let (x0, x1) = cubesat::housing_extent_x_m();
        let hw = cubesat::housing_half_width_m();
        let hz = cubesat::housing_height_m();
        for s in cubesat::SOCKETS.iter() {
            let body = sim.body(&format!("socket_{}", s.label))?;
            let pose = sim.body_pose(body)?;
            sockets.push((s.label, pose.translation.vector));
            let centre = pose * nalgebra::Point3::new(0.5 * (x0 + x1), 0.0, 0.5 * hz);
            centers.push(v3(&centre.coords));
            halves.push([(0.5 * (x1 - x0)) as f32, hw as f32, (0.5 * hz) as f32]);
            let q = pose.rotation;
            rotations.push(rerun::Quaternion::from_xyzw([q.i as f32, q.j as f32, q.k as f32, q.w as f32]));
            labels.push(s.label.to_string());
        }
        rec.log_static(
            "world/sockets",
            &rerun::Boxes3D::from_centers_and_half_sizes(centers, halves)
                .with_quaternions(rotations)
                .with_labels(labels)
                .with_colors([rerun::Color::from_rgb(219, 214, 199)]),
        )?;
        if let Some(tf) = trajectory {
            let orange = rerun::Color::from_rgb(255, 127, 14);
            match tf.gmm() {
                Some(gmm) => log_gmm(&rec, "world/trajectory_fixture", gmm, orange)?,
                // A fixture made from samples has no components: every tenth sample instead.
                None => {
                    let every_tenth: Vec<Gaussian> = tf.samples().iter().step_by(10).copied().collect();
                    log_gaussians(&rec, "world/trajectory_fixture", &every_tenth, orange, 0.02, true)?;
                }
            }
            let path: Vec<[f32; 3]> = tf.samples().iter().map(|g| v3(&g.mean.position)).collect();
            rec.log_static(
                "world/trajectory_fixture/path",
                &rerun::LineStrips3D::new([path]).with_colors([orange]).with_radii([0.0008f32]),
            )?;
        }
        let geoms = |prefix: &str| -> Result<Vec<GeomInfo>> {
            let mut names = vec![format!("{prefix}base")];
            names.extend((1..=7).map(|i| format!("{prefix}link{i}")));
            names.push(format!("{prefix}tool"));
            let mut bodies = names.iter().map(|n| sim.body(n)).collect::<Result<Vec<_>, _>>()?;
            // The plug, where the arm carries one.
            bodies.extend(sim.body(&format!("{prefix}plug")).ok());
            Ok(sim.geoms_of(&bodies)?)
        };
        let arms = [("world/remote_arm".to_string(), geoms("remote_")?), ("world/input_arm".to_string(), geoms("input_")?)];
        Ok(Recorder {
            rec,
            arms,
            sockets,
            next_state_s: 0.0,
            next_image_s: 0.0,
            contact_max_n: 0.0,
            phase: None,
            jams: 0,
            until_s: until_s.unwrap_or(f64::INFINITY),
        })
    }

    /// Called at every physics step: the contact force enters the next state sample's maximum.
    pub fn observe_contact(&mut self, contact_n: f64) {
        if contact_n.is_finite() {
            self.contact_max_n = self.contact_max_n.max(contact_n);
        }
    }

    /// The operator's events: the phase at each change, and each jam (the plug stopped at the
    /// socket and the person backs off) as a warning with its count.
    pub fn log_operator(&mut self, t_s: f64, phase: &'static str, jams: u32) -> Result<()> {
        if !self.records_at(t_s) {
            return Ok(());
        }
        if self.phase != Some(phase) {
            self.rec.set_duration_secs(TIMELINE, t_s);
            self.rec.log("operator/phase", &rerun::TextLog::new(phase.to_string()))?;
            self.phase = Some(phase);
        }
        if jams > self.jams {
            self.rec.set_duration_secs(TIMELINE, t_s);
            self.rec.log("operator/jam", &rerun::TextLog::new(format!("jam {jams}")).with_level(rerun::TextLogLevel::WARN))?;
            self.jams = jams;
        }
        Ok(())
    }

    /// The label of the socket nearest to a position.
    fn nearest_socket(&self, position: &Vector3<f64>) -> char {
        self.sockets.iter().min_by(|a, b| (a.1 - position).norm().total_cmp(&(b.1 - position).norm())).map(|s| s.0).unwrap_or('?')
    }

    /// Whether the recording still runs at `t_s` (it ends at `until_s`).
    fn records_at(&self, t_s: f64) -> bool {
        t_s <= self.until_s + 1e-9
    }

    pub fn wants_state(&self, t_s: f64) -> bool {
        t_s + 1e-9 >= self.next_state_s && self.records_at(t_s)
    }

    pub fn wants_image(&self, t_s: f64) -> bool {
        t_s + 1e-9 >= self.next_image_s && self.records_at(t_s)
    }

    /// The arms, the end effector, the tracks, the MoE, the fused wrench and the time series.
    pub fn log_state(&mut self, sim: &Sim, s: &StateSample) -> Result<()> {
        self.next_state_s += STATE_PERIOD_S;
        let contact_n = self.contact_max_n.max(if s.contact_n.is_finite() { s.contact_n } else { 0.0 });
        self.contact_max_n = 0.0;
        let rec = &self.rec;
        rec.set_duration_secs(TIMELINE, s.t_s);
        for (path, geoms) in &self.arms {
            log_geoms(rec, sim, path, geoms)?;
        }
        let q = s.ee.rotation;
        rec.log(
            "world/tool",
            &rerun::Transform3D::from_translation_rotation(
                v3(&s.ee.position),
                rerun::Quaternion::from_xyzw([q.x as f32, q.y as f32, q.z as f32, q.w as f32]),
            ),
        )?;
        rec.log(
            "world/ee",
            &rerun::Points3D::new([v3(&s.ee.position)]).with_radii([0.002f32]).with_colors([rerun::Color::from_rgb(31, 119, 180)]),
        )?;
        let weights: &[f64] = s.moe.map(|moe| moe.weights()).unwrap_or(&[]);
        let (mut centers, mut halves, mut rotations, mut labels, mut colours) =
            (Vec::new(), Vec::new(), Vec::new(), Vec::new(), Vec::new());
        for (i, t) in s.tracks.iter().enumerate() {
            let (h, q) = ellipsoid(&(position_block(&t.gaussian.cov) * TRACK_DRAW_SCALE * TRACK_DRAW_SCALE), 0.02);
            centers.push(v3(&t.gaussian.mean.position));
            halves.push(h.map(|x| x.max(TRACK_MIN_HALF_M as f32)));
            rotations.push(q);
            labels.push(format!("track {} → {}", t.id, self.nearest_socket(&t.gaussian.mean.position)));
            colours.push(weight_colour(weights.get(i).copied().unwrap_or(0.0)));
        }
        rec.log(
            "world/connectors",
            &rerun::Ellipsoids3D::from_centers_and_half_sizes(centers, halves)
                .with_quaternions(rotations)
                .with_labels(labels)
                .with_colors(colours),
        )?;
        if let Some(moe) = s.moe {
            log_gaussians(rec, "world/moe", std::slice::from_ref(&moe.gaussian), rerun::Color::from_rgb(148, 103, 189), 0.05, false)?;
            rec.log(
                "world/moe/attractor",
                &rerun::Points3D::new([v3(&moe.gaussian.mean.position)])
                    .with_radii([0.0015f32])
                    .with_colors([rerun::Color::from_rgb(44, 160, 44)]),
            )?;
            for (track, w) in s.tracks.iter().zip(moe.weights()) {
                rec.log(format!("plots/gating/track_{}", track.id), &rerun::Scalars::single(*w))?;
            }
            rec.log("plots/gating/init_expert", &rerun::Scalars::single(moe.init_weight))?;
        }
        let f = Vector3::new(s.fused_wrench[0], s.fused_wrench[1], s.fused_wrench[2]);
        rec.log(
            "world/fused",
            &rerun::Arrows3D::from_vectors([v3(&(f * ARROW_M_PER_N as f64))])
                .with_origins([v3(&s.ee.position)])
                .with_colors([rerun::Color::from_rgb(148, 103, 189)]),
        )?;
        if let Some(cov) = &s.fused_cov {
            let (half, q) = ellipsoid(&position_block(cov), 0.05);
            rec.log(
                "world/fused/uncertainty",
                &rerun::Ellipsoids3D::from_centers_and_half_sizes([v3(&s.ee.position)], [half])
                    .with_quaternions([q])
                    .with_colors([rerun::Color::from_unmultiplied_rgba(148, 103, 189, 80)]),
            )?;
        }
        if let Some(k) = s.stiffness_vs {
            for (name, i) in STIFFNESS_SERIES {
                rec.log(format!("plots/stiffness/{name}"), &rerun::Scalars::single(k[(i, i)]))?;
            }
        }
        if let Some(target) = s.perceived_target {
            rec.log(
                "world/operator/perceived_target",
                &rerun::Points3D::new([v3(&target.position)])
                    .with_radii([0.0015f32])
                    .with_labels([format!("operator's target → {}", self.nearest_socket(&target.position))])
                    .with_colors([rerun::Color::from_rgb(23, 190, 207)]),
            )?;
        }
        for (name, v) in
            [("fused", f.norm()), ("visual", s.visual_n), ("trajectory", s.trajectory_n), ("contact", contact_n), ("hand", s.hand_n)]
        {
            if v.is_finite() {
                rec.log(format!("plots/force/{name}"), &rerun::Scalars::single(v))?;
            }
        }
        Ok(())
    }

    /// CAM1 at an image: its pose and intrinsics (a pinhole, so that the image sits in the 3D
    /// view), the image the detector saw, and one rectangle per detected connector (the middle
    /// of its samples' rectangles; corner loops in pixels).
    pub fn log_image(&mut self, frame: &CameraView, seen: &[u8], connectors: &[Vec<[(f64, f64); 4]>]) -> Result<()> {
        self.next_image_s += IMAGE_PERIOD_S;
        let rec = &self.rec;
        rec.set_duration_secs(TIMELINE, frame.t_s);
        let q = frame.world_from_camera.rotation;
        rec.log(
            "world/cam1",
            &rerun::Transform3D::from_translation_rotation(
                v3(&frame.world_from_camera.translation.vector),
                rerun::Quaternion::from_xyzw([q.i as f32, q.j as f32, q.k as f32, q.w as f32]),
            ),
        )?;
        if let Some(k) = frame.intrinsics {
            rec.log(
                "world/cam1",
                &rerun::Pinhole::new([[k.fx_px as f32, 0.0, 0.0], [0.0, k.fy_px as f32, 0.0], [k.cx_px as f32, k.cy_px as f32, 1.0]])
                    .with_resolution([frame.size_px[0] as f32, frame.size_px[1] as f32])
                    .with_image_plane_distance(0.05f32),
            )?;
        }
        rec.log("world/cam1/image", &rerun::Image::from_l8(seen.to_vec(), frame.size_px))?;
        let loops: Vec<Vec<[f32; 2]>> = connectors
            .iter()
            .filter_map(|rects| rects.get(rects.len() / 2))
            .map(|c| c.iter().chain(std::iter::once(&c[0])).map(|&(u, v)| [u as f32, v as f32]).collect())
            .collect();
        let labels: Vec<String> = (0..loops.len()).map(|i| format!("det {i}")).collect();
        rec.log(
            "world/cam1/image/detections",
            &rerun::LineStrips2D::new(loops).with_labels(labels).with_colors([rerun::Color::from_rgb(214, 39, 40)]),
        )?;
        Ok(())
    }

    /// Logs the contact maximum since the last state sample (with the contact after the last
    /// step, `final_contact_n`, at the trial's end time) and flushes the file.
    pub fn finish(mut self, t_s: f64, final_contact_n: f64) -> Result<()> {
        if self.records_at(t_s) {
            self.observe_contact(final_contact_n);
            self.rec.set_duration_secs(TIMELINE, t_s);
            self.rec.log("plots/force/contact", &rerun::Scalars::single(self.contact_max_n))?;
        }
        self.rec.flush_blocking()?;
        Ok(())
    }
}

/// The geoms of one arm at their current poses, one batch per primitive.
fn log_geoms(rec: &rerun::RecordingStream, sim: &Sim, path: &str, geoms: &[GeomInfo]) -> Result<()> {
    let quat = |q: &UnitQuaternion<f64>| rerun::Quaternion::from_xyzw([q.i as f32, q.j as f32, q.k as f32, q.w as f32]);
    let colour = |g: &GeomInfo| {
        let c = g.rgba.map(|v| (v.clamp(0.0, 1.0) * 255.0).round() as u8);
        rerun::Color::from_unmultiplied_rgba(c[0], c[1], c[2], c[3])
    };
    let (mut capsules, mut cylinders, mut boxes, mut spheres) = (Vec::new(), Vec::new(), Vec::new(), Vec::new());
    for g in geoms {
        let pose = sim.geom_pose(g.id)?;
        match g.shape {
            // rerun's capsule runs from its origin along +z: start at the lower cap's centre.
            GeomShape::Capsule { radius_m, half_length_m } => {
                let start = pose * nalgebra::Point3::new(0.0, 0.0, -half_length_m);
                capsules.push((v3(&start.coords), quat(&pose.rotation), (2.0 * half_length_m) as f32, radius_m as f32, colour(g)));
            }
            GeomShape::Cylinder { radius_m, half_length_m } => {
                cylinders.push((
                    v3(&pose.translation.vector),
                    quat(&pose.rotation),
                    (2.0 * half_length_m) as f32,
                    radius_m as f32,
                    colour(g),
                ));
            }
            GeomShape::Box { half_extents_m: h } => {
                boxes.push((v3(&pose.translation.vector), quat(&pose.rotation), [h[0] as f32, h[1] as f32, h[2] as f32], colour(g)));
            }
            GeomShape::Sphere { radius_m } => spheres.push((v3(&pose.translation.vector), radius_m as f32, colour(g))),
            GeomShape::Other => {}
        }
    }
    if !capsules.is_empty() {
        rec.log(
            format!("{path}/capsules"),
            &rerun::Capsules3D::from_lengths_and_radii(capsules.iter().map(|c| c.2), capsules.iter().map(|c| c.3))
                .with_translations(capsules.iter().map(|c| c.0))
                .with_quaternions(capsules.iter().map(|c| c.1))
                .with_colors(capsules.iter().map(|c| c.4)),
        )?;
    }
    if !cylinders.is_empty() {
        rec.log(
            format!("{path}/cylinders"),
            &rerun::Cylinders3D::from_lengths_and_radii(cylinders.iter().map(|c| c.2), cylinders.iter().map(|c| c.3))
                .with_centers(cylinders.iter().map(|c| c.0))
                .with_quaternions(cylinders.iter().map(|c| c.1))
                .with_colors(cylinders.iter().map(|c| c.4)),
        )?;
    }
    if !boxes.is_empty() {
        rec.log(
            format!("{path}/boxes"),
            &rerun::Boxes3D::from_centers_and_half_sizes(boxes.iter().map(|b| b.0), boxes.iter().map(|b| b.2))
                .with_quaternions(boxes.iter().map(|b| b.1))
                .with_colors(boxes.iter().map(|b| b.3))
                .with_fill_mode(rerun::FillMode::Solid),
        )?;
    }
    if !spheres.is_empty() {
        rec.log(
            format!("{path}/spheres"),
            &rerun::Ellipsoids3D::from_centers_and_radii(spheres.iter().map(|s| s.0), spheres.iter().map(|s| s.1))
                .with_colors(spheres.iter().map(|s| s.2))
                .with_fill_mode(rerun::FillMode::Solid),
        )?;
    }
    Ok(())
}

/// Grey at ĥ = 0 to yellow at ĥ = 1.
fn weight_colour(h: f64) -> rerun::Color {
    let h = if h.is_finite() { h.clamp(0.0, 1.0) } else { 0.0 };
    let mix = |a: f64, b: f64| (a + (b - a) * h).round() as u8;
    rerun::Color::from_rgb(mix(140.0, 255.0), mix(140.0, 221.0), mix(140.0, 0.0))
}

/// Where CAM1 was and what it is, at one image.
pub struct CameraView {
    pub t_s: f64,
    pub size_px: [u32; 2],
    pub intrinsics: Option<vfbench_sim::PinholeIntrinsics>,
    /// The optical frame (OpenCV: x right, y down, z forward) in the world.
    pub world_from_camera: nalgebra::Isometry3<f64>,
}

fn log_gaussians(
    rec: &rerun::RecordingStream,
    path: &str,
    gaussians: &[Gaussian],
    colour: rerun::Color,
    cap_m: f64,
    is_static: bool,
) -> Result<()> {
    let (mut centers, mut halves, mut rotations) = (Vec::new(), Vec::new(), Vec::new());
    for g in gaussians {
        let (h, q) = ellipsoid(&position_block(&g.cov), cap_m);
        centers.push(v3(&g.mean.position));
        halves.push(h);
        rotations.push(q);
    }
    let e = rerun::Ellipsoids3D::from_centers_and_half_sizes(centers, halves).with_quaternions(rotations).with_colors([colour]);
    if is_static {
        rec.log_static(path, &e)?;
    } else {
        rec.log(path, &e)?;
    }
    Ok(())
}

/// The GMM's components on R¹ × R³ × S³ (static): each component's mean position and the 3σ
/// ellipsoid of its position marginal (the [dp] block of its [dt; dp; r] covariance, capped at
/// 5 cm), labelled with its index (short: longer labels of overlapping components clutter the
/// view); the components' times t_k and priors π_k as a table in `…/components`.
fn log_gmm(rec: &rerun::RecordingStream, path: &str, gmm: &Gmm, colour: rerun::Color) -> Result<()> {
    let rgb = colour.to_array();
    let (mut centers, mut halves, mut rotations, mut labels) = (Vec::new(), Vec::new(), Vec::new(), Vec::new());
    let mut table = String::from("| k | t_k | π_k | mean position (m) |\n|---|---:|---:|---|\n");
    for (k, c) in gmm.components.iter().enumerate() {
        let (h, q) = ellipsoid(&c.cov.fixed_view::<3, 3>(1, 1).into_owned(), 0.05);
        let p = c.pose.position;
        centers.push(v3(&p));
        halves.push(h);
        rotations.push(q);
        labels.push(format!("k{k}"));
        table.push_str(&format!("| {k} | {:.3} | {:.3} | ({:.4}, {:.4}, {:.4}) |\n", c.t, c.prior, p.x, p.y, p.z));
    }
    rec.log_static(
        path,
        &rerun::Ellipsoids3D::from_centers_and_half_sizes(centers, halves)
            .with_quaternions(rotations)
            .with_labels(labels)
            .with_colors([rerun::Color::from_unmultiplied_rgba(rgb[0], rgb[1], rgb[2], 110)]),
    )?;
    rec.log_static(format!("{path}/components"), &rerun::TextDocument::from_markdown(table))?;
    Ok(())
}

/// Calls `f` with every chunk of a recording (the layout's store included), in file order.
fn for_each_chunk(path: &Path, mut f: impl FnMut(&rerun::log::Chunk)) -> Result<()> {
    use rerun::external::re_log_encoding::DecoderApp;
    let file = std::fs::File::open(path).with_context(|| format!("opening {}", path.display()))?;
    for msg in DecoderApp::decode_lazy(std::io::BufReader::new(file)) {
        if let rerun::external::re_log_types::LogMsg::ArrowMsg(_, arrow) = msg? {
            f(&rerun::log::Chunk::from_arrow_msg(&arrow)?);
        }
    }
    Ok(())
}

/// (entity path, archetype or component name) of every chunk in a recording, with the number of
/// rows: what a test reads back.
pub fn read_back(path: &Path) -> Result<Vec<(String, String, usize)>> {
    let mut out = Vec::new();
    for_each_chunk(path, |chunk| {
        let entity = chunk.entity_path().to_string();
        for d in chunk.component_descriptors() {
            out.push((entity.clone(), d.to_string(), chunk.num_rows()));
        }
    })?;
    Ok(out)
}

/// The values of a scalar series (`plots/…`) of a recording, in the order logged.
pub fn read_scalars(path: &Path, entity: &str) -> Result<Vec<f64>> {
    let want = if entity.starts_with('/') { entity.to_string() } else { format!("/{entity}") };
    let mut out = Vec::new();
    for_each_chunk(path, |chunk| {
        if chunk.entity_path().to_string() == want {
            for values in chunk.iter_slices::<f64>("Scalars:scalars".into()) {
                out.extend_from_slice(values);
            }
        }
    })?;
    Ok(out)
}

/// Every string of a component (e.g. `ViewBlueprint:display_name`, `Ellipsoids3D:labels`,
/// `TextLog:text`) in a recording, with its entity path; the layout's store included.
pub fn read_texts(path: &Path, component: &'static str) -> Result<Vec<(String, String)>> {
    let mut out = Vec::new();
    for_each_chunk(path, |chunk| {
        let entity = chunk.entity_path().to_string();
        for texts in chunk.iter_slices::<String>(component.into()) {
            out.extend(texts.into_iter().map(|t| (entity.clone(), t.to_string())));
        }
    })?;
    Ok(out)
}
