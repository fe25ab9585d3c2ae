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
//! | `plots/gating/*` | the normalised gating weights ĥ_m (`track_ID`, `init_expert`, and `unseen_target` where the design has the unseen-target hypothesis) | – |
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

mod draw;
mod layout;
mod read;
mod sdk;

use sdk as rerun;

use anyhow::{Context, Result};
use nalgebra::Vector3;
use vfbench_controller::manifold::{Cov6, Pose};
use vfbench_controller::moe::MoeOutput;
use vfbench_controller::tracking::Track;
use vfbench_controller::trajectory::TrajectoryFixture;
use vfbench_sim::{GeomInfo, Sim};

use draw::{ellipsoid, log_gaussians, log_geoms, position_block, v3, weight_colour};
pub use layout::{layout, FORCE_SERIES, LAYOUT_VIEWS, STIFFNESS_SERIES, TIMELINE};
pub use read::{read_back, read_scalars, read_texts};

/// 3D state and scalars every 20 ms of simulated time, CAM1 images at 2 Hz.
pub const STATE_PERIOD_S: f64 = 0.02;
/// … and CAM1's images every this (s).
pub const IMAGE_PERIOD_S: f64 = 0.5;
/// Arrow length per newton of ŵ_VF (m/N).
pub const ARROW_M_PER_N: f32 = 0.005;
/// Tracked connectors' 3σ ellipsoids are drawn this many times larger: at their true size
/// (0.3–0.6 mm) they cannot be seen next to 16 mm housings.
pub const TRACK_DRAW_SCALE: f64 = 10.0;
/// … and with half axes of at least this (m).
pub const TRACK_MIN_HALF_M: f64 = 0.001;

/// What the episode hands over at a state sample.
pub struct StateSample<'a> {
    /// Simulated time (s).
    pub t_s: f64,
    /// The end effector's pose.
    pub ee: &'a Pose,
    /// Every track.
    pub tracks: &'a [Track],
    /// The MoE's output, if any.
    pub moe: Option<&'a MoeOutput>,
    /// ŵ_VF (world frame).
    pub fused_wrench: &'a nalgebra::Vector6<f64>,
    /// Σ̂_VF at the tip, if computed.
    pub fused_cov: Option<Cov6>,
    /// ‖w_VS‖ (N).
    pub visual_n: f64,
    /// ‖w_PB‖ (N).
    pub trajectory_n: f64,
    /// Contact force (N).
    pub contact_n: f64,
    /// ‖hand force‖ (N).
    pub hand_n: f64,
    /// K_VS of (11), when a probabilistic design computed it.
    pub stiffness_vs: Option<&'a nalgebra::Matrix6<f64>>,
    /// Where the operator believes the target socket is (after their first look).
    pub perceived_target: Option<&'a Pose>,
}

/// A rerun recording of one trial (see the module).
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
        draw::log_series_styles(&rec)?;
        rec.log_static("trial/config", &rerun::TextDocument::new(config_json.to_string()))?;
        let sockets = draw::log_board(&rec, sim)?;
        if let Some(tf) = trajectory {
            draw::log_trajectory_fixture(&rec, tf)?;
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

    /// Whether a state sample is due at `t_s`.
    pub fn wants_state(&self, t_s: f64) -> bool {
        t_s + 1e-9 >= self.next_state_s && self.records_at(t_s)
    }

    /// Whether an image is due at `t_s`.
    pub fn wants_image(&self, t_s: f64) -> bool {
        t_s + 1e-9 >= self.next_image_s && self.records_at(t_s)
    }

    /// The arms, the end effector, the tracks, the MoE, the fused wrench and the time series.
    pub fn log_state(&mut self, sim: &Sim, s: &StateSample) -> Result<()> {
        self.next_state_s += STATE_PERIOD_S;
        let contact_n = self.contact_max_n.max(if s.contact_n.is_finite() { s.contact_n } else { 0.0 });
        self.contact_max_n = 0.0;
        self.rec.set_duration_secs(TIMELINE, s.t_s);
        for (path, geoms) in &self.arms {
            log_geoms(&self.rec, sim, path, geoms)?;
        }
        self.log_tool(s.ee)?;
        self.log_tracks(s)?;
        if let Some(moe) = s.moe {
            self.log_moe(s.tracks, moe)?;
        }
        self.log_fused(s)?;
        self.log_series(s, contact_n)
    }

    /// The tool's frame (the close-up follows it) and the plug tip.
    fn log_tool(&self, ee: &Pose) -> Result<()> {
        let q = ee.rotation;
        self.rec.log(
            "world/tool",
            &rerun::Transform3D::from_translation_rotation(
                v3(&ee.position),
                rerun::Quaternion::from_xyzw([q.x as f32, q.y as f32, q.z as f32, q.w as f32]),
            ),
        )?;
        self.rec.log(
            "world/ee",
            &rerun::Points3D::new([v3(&ee.position)]).with_radii([0.002f32]).with_colors([rerun::Color::from_rgb(31, 119, 180)]),
        )?;
        Ok(())
    }

    /// Every track's (enlarged) 3σ ellipsoid, labelled with its nearest socket and coloured by
    /// its gating weight.
    fn log_tracks(&self, s: &StateSample) -> Result<()> {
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
        self.rec.log(
            "world/connectors",
            &rerun::Ellipsoids3D::from_centers_and_half_sizes(centers, halves)
                .with_quaternions(rotations)
                .with_labels(labels)
                .with_colors(colours),
        )?;
        Ok(())
    }

    /// The MoE's Gaussian and attractor, and the gating weights as series.
    fn log_moe(&self, tracks: &[Track], moe: &MoeOutput) -> Result<()> {
        let rec = &self.rec;
        log_gaussians(rec, "world/moe", std::slice::from_ref(&moe.gaussian), rerun::Color::from_rgb(148, 103, 189), 0.05, false)?;
        rec.log(
            "world/moe/attractor",
            &rerun::Points3D::new([v3(&moe.gaussian.mean.position)])
                .with_radii([0.0015f32])
                .with_colors([rerun::Color::from_rgb(44, 160, 44)]),
        )?;
        for (track, w) in tracks.iter().zip(moe.weights()) {
            rec.log(format!("plots/gating/track_{}", track.id), &rerun::Scalars::single(*w))?;
        }
        rec.log("plots/gating/init_expert", &rerun::Scalars::single(moe.init_weight))?;
        // The unseen-target hypothesis' weight, where the design has it (a variant of P = 2, P = 1).
        if moe.unseen_weight > 0.0 {
            rec.log("plots/gating/unseen_target", &rerun::Scalars::single(moe.unseen_weight))?;
        }
        Ok(())
    }

    /// ŵ_VF as an arrow at the tip and Σ̂_VF's position ellipsoid there.
    fn log_fused(&self, s: &StateSample) -> Result<()> {
        let f = s.fused_wrench.fixed_rows::<3>(0).into_owned();
        self.rec.log(
            "world/fused",
            &rerun::Arrows3D::from_vectors([v3(&(f * ARROW_M_PER_N as f64))])
                .with_origins([v3(&s.ee.position)])
                .with_colors([rerun::Color::from_rgb(148, 103, 189)]),
        )?;
        if let Some(cov) = &s.fused_cov {
            let (half, q) = ellipsoid(&position_block(cov), 0.05);
            self.rec.log(
                "world/fused/uncertainty",
                &rerun::Ellipsoids3D::from_centers_and_half_sizes([v3(&s.ee.position)], [half])
                    .with_quaternions([q])
                    .with_colors([rerun::Color::from_unmultiplied_rgba(148, 103, 189, 80)]),
            )?;
        }
        Ok(())
    }

    /// K_VS's series, the operator's perceived target, and the force series (the contact as
    /// the maximum since the last sample).
    fn log_series(&self, s: &StateSample, contact_n: f64) -> Result<()> {
        let rec = &self.rec;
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
        let fused_n = s.fused_wrench.fixed_rows::<3>(0).norm();
        for (name, v) in
            [("fused", fused_n), ("visual", s.visual_n), ("trajectory", s.trajectory_n), ("contact", contact_n), ("hand", s.hand_n)]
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

/// Where CAM1 was and what it is, at one image.
pub struct CameraView {
    /// Simulated time of the capture (s).
    pub t_s: f64,
    /// Image size (px).
    pub size_px: [u32; 2],
    /// CAM1's intrinsics.
    pub intrinsics: Option<vfbench_sim::PinholeIntrinsics>,
    /// The optical frame (OpenCV: x right, y down, z forward) in the world.
    pub world_from_camera: nalgebra::Isometry3<f64>,
}
