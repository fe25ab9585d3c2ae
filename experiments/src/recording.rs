//! Recordings of a trial for the rerun viewer (rerun 0.36.3; open with `rerun FILE.rrd`, the
//! viewer from PyPI `rerun-sdk==0.36.3`).
//!
//! Entities (world frame, metres, z up; timeline `sim_time`):
//!
//! | entity | what | colour |
//! |---|---|---|
//! | `world/board`, `world/sockets` | backplane and socket housings (static), labels A–F | green, beige |
//! | `world/remote_arm`, `world/input_arm` | the link chains of both LWRs (body origins) | grey |
//! | `world/ee` | the plug tip | blue |
//! | `world/connectors` | tracked connectors: means, 3σ position ellipsoids, ids | yellow |
//! | `world/moe` | the MoE's Gaussian N(μ_VS, Σ_VS) (3σ) and its attractor | purple, green |
//! | `world/trajectory_fixture` | the trajectory fixture's Gaussians (static, 3σ) | orange |
//! | `world/fused` | ŵ_VF as an arrow (5 mm per N) and Σ̂_VF at the tip (3σ, capped at 5 cm) | purple |
//! | `cam1/image`, `cam1/image/detections` | CAM1's frame and the detected rectangles | image, red |
//! | `plots/force/*`, `plots/gating/*` | forces (N) and the normalised gating weights ĥ_m | – |
//!
//! The colours follow the paper's figures where they say one (Fig. 6: yellow covariances of the
//! detections, purple MoE Gaussian, green attractor, blue end effector).

use std::path::Path;

use anyhow::{Context, Result};
use nalgebra::{Matrix3, UnitQuaternion, Vector3};
use vfbench_controller::gaussian::Gaussian;
use vfbench_controller::manifold::{Cov6, Pose};
use vfbench_controller::moe::MoeOutput;
use vfbench_controller::tracking::Track;
use vfbench_controller::trajectory::TrajectoryFixture;
use vfbench_sim::models::cubesat;
use vfbench_sim::{BodyId, Sim};

pub const TIMELINE: &str = "sim_time";
/// 3D state and scalars every 20 ms of simulated time, CAM1 images at 2 Hz.
pub const STATE_PERIOD_S: f64 = 0.02;
pub const IMAGE_PERIOD_S: f64 = 0.5;
/// Arrow length per newton of ŵ_VF (m/N).
pub const ARROW_M_PER_N: f32 = 0.005;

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

/// What the episode hands over at a state sample.
pub struct StateSample<'a> {
    pub t_s: f64,
    pub ee: &'a Pose,
    pub tracks: &'a [Track],
    pub moe: Option<&'a MoeOutput>,
    pub fused_wrench: &'a nalgebra::Vector6<f64>,
    pub fused_cov: Option<&'a Cov6>,
    pub visual_n: f64,
    pub trajectory_n: f64,
    pub contact_n: f64,
    pub hand_n: f64,
}

pub struct Recorder {
    rec: rerun::RecordingStream,
    arms: [(String, Vec<BodyId>); 2],
    next_state_s: f64,
    next_image_s: f64,
}

impl Recorder {
    /// Opens `path` and logs the static scene: board, sockets, the trajectory fixture and the
    /// trial's configuration.
    pub fn create(path: &Path, sim: &Sim, trajectory: Option<&TrajectoryFixture>, config_json: &str) -> Result<Recorder> {
        let rec = rerun::RecordingStreamBuilder::new("vfbench").save(path).with_context(|| format!("opening {}", path.display()))?;
        rec.log_static("world", &rerun::ViewCoordinates::RIGHT_HAND_Z_UP())?;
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
        let (x0, x1) = cubesat::housing_extent_x_m();
        let hw = cubesat::housing_half_width_m();
        let hz = cubesat::housing_height_m();
        for s in cubesat::SOCKETS.iter() {
            let body = sim.body(&format!("socket_{}", s.label))?;
            let pose = sim.body_pose(body)?;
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
            log_gaussians(&rec, "world/trajectory_fixture", tf.samples(), rerun::Color::from_rgb(255, 127, 14), 0.05, true)?;
        }
        let chain = |prefix: &str| -> Result<Vec<BodyId>> {
            let mut names = vec![format!("{prefix}base")];
            names.extend((1..=7).map(|i| format!("{prefix}link{i}")));
            names.push(format!("{prefix}tool"));
            Ok(names.iter().map(|n| sim.body(n)).collect::<Result<Vec<_>, _>>()?)
        };
        let arms = [("world/remote_arm".to_string(), chain("remote_")?), ("world/input_arm".to_string(), chain("input_")?)];
        Ok(Recorder { rec, arms, next_state_s: 0.0, next_image_s: 0.0 })
    }

    pub fn wants_state(&self, t_s: f64) -> bool {
        t_s + 1e-9 >= self.next_state_s
    }

    pub fn wants_image(&self, t_s: f64) -> bool {
        t_s + 1e-9 >= self.next_image_s
    }

    /// The arms, the end effector, the tracks, the MoE, the fused wrench and the time series.
    pub fn log_state(&mut self, sim: &Sim, s: &StateSample) -> Result<()> {
        self.next_state_s += STATE_PERIOD_S;
        let rec = &self.rec;
        rec.set_duration_secs(TIMELINE, s.t_s);
        for (path, bodies) in &self.arms {
            let points: Vec<[f32; 3]> = bodies.iter().map(|&b| Ok(v3(&sim.body_pose(b)?.translation.vector))).collect::<Result<_>>()?;
            rec.log(
                path.as_str(),
                &rerun::LineStrips3D::new([points]).with_colors([rerun::Color::from_rgb(150, 150, 150)]).with_radii([0.01f32]),
            )?;
        }
        rec.log(
            "world/ee",
            &rerun::Points3D::new([v3(&s.ee.position)]).with_radii([0.002f32]).with_colors([rerun::Color::from_rgb(31, 119, 180)]),
        )?;
        let gaussians: Vec<Gaussian> = s.tracks.iter().map(|t| t.gaussian).collect();
        log_gaussians(rec, "world/connectors", &gaussians, rerun::Color::from_rgb(255, 221, 0), 0.02, false)?;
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
        if let Some(cov) = s.fused_cov {
            let (half, q) = ellipsoid(&position_block(cov), 0.05);
            rec.log(
                "world/fused/uncertainty",
                &rerun::Ellipsoids3D::from_centers_and_half_sizes([v3(&s.ee.position)], [half])
                    .with_quaternions([q])
                    .with_colors([rerun::Color::from_unmultiplied_rgba(148, 103, 189, 80)]),
            )?;
        }
        for (name, v) in
            [("fused", f.norm()), ("visual", s.visual_n), ("trajectory", s.trajectory_n), ("contact", s.contact_n), ("hand", s.hand_n)]
        {
            if v.is_finite() {
                rec.log(format!("plots/force/{name}"), &rerun::Scalars::single(v))?;
            }
        }
        Ok(())
    }

    /// CAM1's (ideal) gray frame and the detected rectangles (corner loops in pixels).
    pub fn log_image(&mut self, t_s: f64, gray: &[u8], size: [u32; 2], rectangles: &[[(f64, f64); 4]]) -> Result<()> {
        self.next_image_s += IMAGE_PERIOD_S;
        let rec = &self.rec;
        rec.set_duration_secs(TIMELINE, t_s);
        rec.log("cam1/image", &rerun::Image::from_l8(gray.to_vec(), size))?;
        let loops: Vec<Vec<[f32; 2]>> =
            rectangles.iter().map(|c| c.iter().chain(std::iter::once(&c[0])).map(|&(u, v)| [u as f32, v as f32]).collect()).collect();
        rec.log("cam1/image/detections", &rerun::LineStrips2D::new(loops).with_colors([rerun::Color::from_rgb(214, 39, 40)]))?;
        Ok(())
    }

    pub fn finish(self) -> Result<()> {
        self.rec.flush_blocking()?;
        Ok(())
    }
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

/// (entity path, archetype or component name) of every chunk in a recording, with the number of
/// rows: what a test reads back.
pub fn read_back(path: &Path) -> Result<Vec<(String, String, usize)>> {
    use rerun::external::re_log_encoding::DecoderApp;
    let file = std::fs::File::open(path).with_context(|| format!("opening {}", path.display()))?;
    let mut out = Vec::new();
    for msg in DecoderApp::decode_lazy(std::io::BufReader::new(file)) {
        if let rerun::external::re_log_types::LogMsg::ArrowMsg(_, arrow) = msg? {
            let chunk = rerun::log::Chunk::from_arrow_msg(&arrow)?;
            let rows = chunk.num_rows();
            let entity = chunk.entity_path().to_string();
            for d in chunk.component_descriptors() {
                out.push((entity.clone(), d.to_string(), rows));
            }
        }
    }
    Ok(out)
}
