//! `vfbench bench`: physics steps per second and render frames per second on this machine.
//! Each figure is the median of several repetitions, with the spread, written to
//! `results/bench/sim.json` and `results/bench/sim.md` with the provenance; and `vfbench
//! bench-loop`'s closed-loop real-time factor (its page in `loop_page.rs`).

mod loop_page;

use std::path::Path;
use std::time::Instant;

use anyhow::{Context, Result};
use nalgebra::{Isometry3, Vector6};
use serde::{Deserialize, Serialize};
use vfbench_sim::{Channels, Frame, Renderer, Sim};

use vfbench_study::provenance::Provenance;

pub use loop_page::loop_markdown;

/// One benchmark figure: the median of its repetitions with their range.
#[derive(Debug, Clone, Serialize)]
pub struct Figure {
    /// What was measured.
    pub name: String,
    /// Its unit.
    pub unit: String,
    /// Median over the repetitions.
    pub median: f64,
    /// Smallest.
    pub min: f64,
    /// Largest.
    pub max: f64,
    /// Repetitions.
    pub repetitions: usize,
    /// How it was measured.
    pub note: String,
}

fn figure(name: &str, unit: &str, mut samples: Vec<f64>, note: String) -> Figure {
    samples.sort_by(|a, b| a.total_cmp(b));
    let median = samples[samples.len() / 2];
    Figure {
        name: name.into(),
        unit: unit.into(),
        median,
        min: samples[0],
        max: samples[samples.len() - 1],
        repetitions: samples.len(),
        note,
    }
}

/// Steps/s of the study scene with both arms gravity compensated through the per-step API
/// (arm_state + set_arm_torque + step), i.e. the physics part of the 1 kHz loop.
fn physics_free(scene: &Path, steps: usize, reps: usize) -> Result<Figure> {
    let (samples, ncon) = physics_free_samples(scene, steps, reps)?;
    Ok(figure(PHYSICS_FREE, "steps/s", samples, format!("{steps} steps per repetition, ncon = {ncon}")))
}

const PHYSICS_FREE: &str = "physics, study scene, no contact";

/// The samples of [`physics_free`], and the contacts at the end.
fn physics_free_samples(scene: &Path, steps: usize, reps: usize) -> Result<(Vec<f64>, usize)> {
    let mut sim = Sim::load(scene)?;
    let arms = [sim.arm("remote_")?, sim.arm("input_")?];
    let mut samples = Vec::new();
    for _ in 0..reps {
        sim.reset_to_keyframe("home")?;
        let t = Instant::now();
        for _ in 0..steps {
            for arm in &arms {
                let s = sim.arm_state(arm)?;
                sim.set_arm_torque(arm, &s.bias_torque)?;
            }
            sim.step()?;
        }
        samples.push(steps as f64 / t.elapsed().as_secs_f64());
    }
    Ok((samples, sim.ncon()))
}

/// Steps/s with the remote plug pushed into socket F (5 N along the insertion axis).
fn physics_contact(scene: &Path, steps: usize, reps: usize) -> Result<Figure> {
    let mut sim = Sim::load(scene)?;
    sim.reset_to_keyframe("home")?;
    let remote = sim.arm("remote_")?;
    let input = sim.arm("input_")?;
    let socket = sim.site("socket_F")?;
    let target: Isometry3<f64> = sim.site_pose(socket)?;
    let q = vfbench_trial::ik::solve(&mut sim, &remote, &target).context("placing the plug in socket F")?;
    let push = Vector6::new(0.0, 0.0, -5.0, 0.0, 0.0, 0.0);
    let mut samples = Vec::new();
    let mut contacts = 0usize;
    for _ in 0..reps {
        sim.reset_to_keyframe("home")?;
        sim.set_arm_state(&remote, &q, &vfbench_sim::ArmVector::zeros())?;
        sim.refresh()?;
        contacts = 0;
        let t = Instant::now();
        for _ in 0..steps {
            let s = sim.arm_state(&remote)?;
            let tau = s.bias_torque + s.jacobian_ee.transpose() * push;
            sim.set_arm_torque(&remote, &tau)?;
            let si = sim.arm_state(&input)?;
            sim.set_arm_torque(&input, &si.bias_torque)?;
            sim.step()?;
            contacts += sim.ncon();
        }
        samples.push(steps as f64 / t.elapsed().as_secs_f64());
    }
    Ok(figure(
        "physics, study scene, plug pushed into socket F",
        "steps/s",
        samples,
        format!("{steps} steps per repetition, mean ncon = {:.1}", contacts as f64 / steps as f64),
    ))
}

/// Render fps of CAM1 seen from `view`.
fn render_fps(scene: &Path, width: u32, height: u32, channels: Channels, frames: usize, reps: usize, view: View) -> Result<Figure> {
    let samples = render_samples(scene, width, height, channels, frames, reps, view)?;
    Ok(render_figure(width, height, channels, frames, view.name, samples))
}

/// Where CAM1 looks from, and how the planes are drawn.
#[derive(Debug, Clone, Copy)]
struct View {
    /// The remote tool's end-effector site, placed by IK; `None`: the home keyframe.
    tool_pose: Option<Isometry3<f64>>,
    /// Drawn and read back by MuJoCo's own calls alone (every quad of the table's grid, RGB
    /// read back by `mjr_readPixels`) instead of the renderer's faster paths (the same image,
    /// `Renderer::set_mujoco_reference`).
    mujoco_reference: bool,
    /// How the figure names it; `None` for the home keyframe with the faster paths.
    name: Option<&'static str>,
}

impl View {
    const HOME: View = View { tool_pose: None, mujoco_reference: false, name: None };
    const MUJOCO_REFERENCE: View = View { tool_pose: None, mujoco_reference: true, name: Some("MuJoCo's own calls") };
}

fn render_figure(width: u32, height: u32, channels: Channels, frames: usize, at: Option<&str>, samples: Vec<f64>) -> Figure {
    let what = match channels {
        Channels::Rgb => "RGB",
        Channels::RgbDepth => "RGB + linear depth",
    };
    let at = at.map(|name| format!(", {name}")).unwrap_or_default();
    figure(
        &format!("render + readback, CAM1 {width}x{height}, {what}{at}"),
        "frames/s",
        samples,
        format!("{frames} frames per repetition; OSMesa llvmpipe, no MSAA, no shadows"),
    )
}

/// Frames per second of each repetition, seen from `view`.
fn render_samples(scene: &Path, width: u32, height: u32, channels: Channels, frames: usize, reps: usize, view: View) -> Result<Vec<f64>> {
    let mut sim = Sim::load(scene)?;
    sim.reset_to_keyframe("home")?;
    if let Some(pose) = &view.tool_pose {
        let remote = sim.arm("remote_")?;
        let q = vfbench_trial::ik::solve(&mut sim, &remote, pose).context("placing the tool for the render benchmark")?;
        sim.set_arm_state(&remote, &q, &vfbench_sim::ArmVector::zeros())?;
        sim.refresh()?;
    }
    let cam = sim.camera("cam1")?;
    let mut renderer = Renderer::new(&sim, width, height)?;
    renderer.set_mujoco_reference(view.mujoco_reference);
    let mut frame = Frame::default();
    renderer.render_into(&mut sim, cam, channels, &mut frame)?; // warm-up
    let mut samples = Vec::new();
    for _ in 0..reps {
        let t = Instant::now();
        for _ in 0..frames {
            renderer.render_into(&mut sim, cam, channels, &mut frame)?;
        }
        samples.push(frames as f64 / t.elapsed().as_secs_f64());
    }
    Ok(samples)
}

/// `vfbench bench`'s report: physics steps/s and render frames/s.
#[derive(Debug, Serialize)]
pub struct Report {
    /// Where and by what it was measured.
    pub provenance: Provenance,
    /// The scene measured.
    pub scene: String,
    /// Every figure.
    pub figures: Vec<Figure>,
}

/// Measures the scene's physics and rendering (`quick`: fewer repetitions).
pub fn run(scene: &Path, quick: bool) -> Result<Report> {
    let (steps, reps, frames) = if quick { (2_000, 3, 20) } else { (20_000, 7, 200) };
    let figures = vec![
        physics_free(scene, steps, reps)?,
        physics_contact(scene, steps, reps)?,
        render_fps(scene, 640, 480, Channels::Rgb, frames, reps, View::HOME)?,
        render_fps(scene, 640, 480, Channels::Rgb, frames, reps, View::MUJOCO_REFERENCE)?,
        render_fps(scene, 640, 480, Channels::RgbDepth, frames, reps, View::HOME)?,
        render_fps(scene, 320, 240, Channels::Rgb, frames, reps, View::HOME)?,
        render_fps(scene, 320, 240, Channels::RgbDepth, frames, reps, View::HOME)?,
    ];
    // Relative to the repository root when inside it: no machine path in committed results.
    let root = vfbench_sim::repo_root().canonicalize().ok();
    let shown = match (root, scene.canonicalize().ok()) {
        (Some(r), Some(s)) => s.strip_prefix(&r).map(|p| p.display().to_string()).unwrap_or_else(|_| s.display().to_string()),
        _ => scene.display().to_string(),
    };
    Ok(Report { provenance: Provenance::collect(), scene: shown, figures })
}

/// The report as Markdown (results/bench/sim.md).
pub fn markdown(report: &Report) -> String {
    let mut s = String::from("# Simulation benchmarks\n\n");
    s.push_str(&format!(
        "Command: `{}` — revision `{}`{} — {} — {} ({} cores).\n\n",
        report.provenance.command,
        report.provenance.git_revision,
        if report.provenance.git_dirty { " (uncommitted changes)" } else { "" },
        report.provenance.date_utc,
        report.provenance.cpu,
        report.provenance.cores
    ));
    s.push_str("| what | median | min | max | unit | reps | note |\n|---|---:|---:|---:|---|---:|---|\n");
    for f in &report.figures {
        s.push_str(&format!(
            "| {} | {:.0} | {:.0} | {:.0} | {} | {} | {} |\n",
            f.name, f.median, f.min, f.max, f.unit, f.repetitions, f.note
        ));
    }
    s
}

/// Real-time factor of closed-loop trials with the per-stage breakdown.
#[derive(Debug, Serialize)]
pub struct LoopReport {
    /// Where and by what it was measured.
    pub provenance: Provenance,
    /// The condition of the trials.
    pub condition: String,
    /// Their seeds.
    pub seeds: Vec<u64>,
    /// Simulated time over all trials (s).
    pub sim_time_s: f64,
    /// Wall time over all trials (s).
    pub wall_time_s: f64,
    /// Simulated seconds per wall-clock second, the camera pipeline threaded.
    pub real_time_factor: f64,
    /// Wall-clock seconds of each stage per simulated second.
    pub per_sim_second_s: Vec<(String, f64)>,
    /// Mean and worst cost of one call of each stage (µs).
    pub per_call_us: Vec<(String, f64, f64)>,
    /// The machine's limit for this loop, measured in the same run outside the loop.
    pub limit: LoopLimit,
    /// real_time_factor / limit.real_time_factor.
    pub fraction_of_limit: f64,
    /// Each threaded trial's factor over the mean of the limits measured just before and just
    /// after it (each from that round's own repetitions): the spread the VM's drift leaves.
    pub fraction_of_limit_per_trial: Vec<f64>,
    /// The same trials with the render and detection in the loop's thread, as a study's workers
    /// run them.
    pub real_time_factor_inline: f64,
    /// Wall-clock seconds of each stage per simulated second, inline.
    pub per_sim_second_inline_s: Vec<(String, f64)>,
    /// How the loop's process rasterised, and the limit's child ([`vfbench_trial::rasteriser`]).
    pub rasteriser_loop: String,
    /// … and the limit's child process.
    pub rasteriser_limit_child: String,
}

/// What the loop could reach if it did nothing but step and render: physics steps/s of the study
/// scene (both arms gravity compensated, no contact) and CAM1 render + readback fps at the loop's
/// size, each the median of repetitions as `vfbench bench` measures them, taken between the
/// loop's trials, the render at the faster of Mesa's default rasteriser threads and the loop's
/// setting;
/// RTF_limit = 1 / (1000 / steps_per_s + camera_rate_hz / fps).
#[derive(Debug, Serialize)]
pub struct LoopLimit {
    /// Physics steps per second.
    pub physics: Figure,
    /// At Mesa's default rasteriser threads (in a child process).
    pub render: Figure,
    /// Rasterised as the loop's process rasterises ([`vfbench_trial::rasteriser`]); the limit takes the
    /// faster of this and `render`.
    pub render_loop_setting: Figure,
    /// CAM1's rate (Hz).
    pub camera_rate_hz: f64,
    /// RTF_limit.
    pub real_time_factor: f64,
    /// The same with CAM1 rendered where the loop spends most frames: the tool 15 mm above the
    /// target F (the board fills more of the image, and llvmpipe's cost grows with covered pixels).
    pub render_near_board: Figure,
    /// RTF_limit with that render.
    pub real_time_factor_near_board: f64,
    /// The same with CAM1 drawn and read back by MuJoCo's own calls alone, every quad of the
    /// table's grid on every frame and RGB from `mjr_readPixels` (the renderer before its
    /// faster paths; the same image): the limit as raw MuJoCo + OSMesa sets it.
    pub render_mujoco_reference: Figure,
    /// RTF_limit with that render.
    pub real_time_factor_mujoco_reference: f64,
}

/// One round of the limit's measurements as a process left at Mesa's default rasteriser
/// threads takes them (`vfbench bench-limit-round`, run by bench-loop as a child process: the
/// setting is the whole process's, see [`vfbench_trial::rasteriser`]): two repetitions of the physics and
/// of the render, one near the board, one by MuJoCo's own calls.
#[derive(Debug, Serialize, Deserialize)]
pub struct LimitRound {
    /// Physics steps/s of each repetition.
    pub physics: Vec<f64>,
    /// Contacts at the end of the physics.
    pub ncon: usize,
    /// CAM1 frames/s of each repetition, home keyframe.
    pub render: Vec<f64>,
    /// The near-board render's fps of each repetition.
    pub render_near_board: Vec<f64>,
    /// The reference render's fps of each repetition.
    pub render_mujoco_reference: Vec<f64>,
    /// How that process rasterised ([`vfbench_trial::rasteriser::describe`]).
    pub rasteriser: String,
}

/// What `vfbench bench-limit-round` measures, in this process.
pub fn limit_round(camera_size_px: [u32; 2]) -> Result<LimitRound> {
    let scene = vfbench_sim::default_scene_path();
    let [w, h] = camera_size_px;
    let (physics, ncon) = physics_free_samples(&scene, LIMIT_PHYSICS_STEPS, 2)?;
    let render = render_samples(&scene, w, h, Channels::Rgb, LIMIT_FRAMES, 2, View::HOME)?;
    let render_near_board = render_samples(&scene, w, h, Channels::Rgb, LIMIT_FRAMES, 1, near_board(&scene)?)?;
    let render_mujoco_reference = render_samples(&scene, w, h, Channels::Rgb, LIMIT_FRAMES, 1, View::MUJOCO_REFERENCE)?;
    Ok(LimitRound { physics, ncon, render, render_near_board, render_mujoco_reference, rasteriser: vfbench_trial::rasteriser::describe() })
}

const NEAR_BOARD: &str = "tool 15 mm above F";

/// CAM1 where the loop spends most frames: the tool 15 mm above the target F.
fn near_board(scene: &Path) -> Result<View> {
    let sim = Sim::load(scene)?;
    let above_f = Isometry3::translation(0.0, 0.0, 0.015) * sim.site_pose(sim.site("socket_F")?)?;
    Ok(View { tool_pose: Some(above_f), mujoco_reference: false, name: Some(NEAR_BOARD) })
}

/// The limit's measurements, taken in rounds between the loop's trials so that both see the
/// same machine (a shared VM's speed drifts by tens of per cent within minutes): each round's
/// [`LimitRound`] from a child process at Mesa's default rasteriser threads, and two repetitions
/// of the home render in this process, rasterised as the loop rasterises. The limit takes the
/// faster of the two renders.
struct LimitSamples {
    scene: std::path::PathBuf,
    camera_size_px: [u32; 2],
    physics: Vec<f64>,
    ncon: usize,
    render: Vec<f64>,
    render_here: Vec<f64>,
    render_near_board: Vec<f64>,
    render_mujoco_reference: Vec<f64>,
    rasteriser_child: String,
}

const LIMIT_PHYSICS_STEPS: usize = 20_000;
const LIMIT_FRAMES: usize = 200;

/// Measures one [`LimitRound`] at this size (bench-loop's: in a child process).
pub type LimitProbe<'a> = &'a dyn Fn([u32; 2]) -> Result<LimitRound>;

impl LimitSamples {
    fn new(camera_size_px: [u32; 2]) -> LimitSamples {
        LimitSamples {
            scene: vfbench_sim::default_scene_path(),
            camera_size_px,
            physics: Vec::new(),
            ncon: 0,
            render: Vec::new(),
            render_here: Vec::new(),
            render_near_board: Vec::new(),
            render_mujoco_reference: Vec::new(),
            rasteriser_child: String::new(),
        }
    }

    /// One round. Returns this round's own means (physics steps/s, render frames/s of the faster
    /// rasteriser setting).
    fn round(&mut self, probe: LimitProbe) -> Result<(f64, f64)> {
        let [w, h] = self.camera_size_px;
        let child = probe(self.camera_size_px).context("the limit's round in a child process")?;
        let here = render_samples(&self.scene, w, h, Channels::Rgb, LIMIT_FRAMES, 2, View::HOME)?;
        let mean = |v: &[f64]| v.iter().sum::<f64>() / v.len().max(1) as f64;
        let this_round = (mean(&child.physics), mean(&child.render).max(mean(&here)));
        self.physics.extend(child.physics);
        self.ncon = child.ncon;
        self.render.extend(child.render);
        self.render_here.extend(here);
        self.render_near_board.extend(child.render_near_board);
        self.render_mujoco_reference.extend(child.render_mujoco_reference);
        self.rasteriser_child = child.rasteriser;
        Ok(this_round)
    }

    fn limit(self, camera_rate_hz: f64, steps_per_sim_s: f64) -> LoopLimit {
        let [w, h] = self.camera_size_px;
        let physics =
            figure(PHYSICS_FREE, "steps/s", self.physics, format!("{LIMIT_PHYSICS_STEPS} steps per repetition, ncon = {}", self.ncon));
        let with = |mut f: Figure, how: &str| {
            f.note = format!("{}; {how}", f.note);
            f
        };
        let render = with(render_figure(w, h, Channels::Rgb, LIMIT_FRAMES, View::HOME.name, self.render), &self.rasteriser_child);
        let here = vfbench_trial::rasteriser::describe();
        let render_loop_setting = with(render_figure(w, h, Channels::Rgb, LIMIT_FRAMES, View::HOME.name, self.render_here), &here);
        let render_near_board =
            with(render_figure(w, h, Channels::Rgb, LIMIT_FRAMES, Some(NEAR_BOARD), self.render_near_board), &self.rasteriser_child);
        let render_mujoco_reference = with(
            render_figure(w, h, Channels::Rgb, LIMIT_FRAMES, View::MUJOCO_REFERENCE.name, self.render_mujoco_reference),
            &self.rasteriser_child,
        );
        let rtf = |fps: f64| limit_real_time_factor(steps_per_sim_s, camera_rate_hz, physics.median, fps);
        LoopLimit {
            real_time_factor: rtf(render.median.max(render_loop_setting.median)),
            real_time_factor_near_board: rtf(render_near_board.median),
            real_time_factor_mujoco_reference: rtf(render_mujoco_reference.median),
            render_mujoco_reference,
            physics,
            render,
            render_loop_setting,
            camera_rate_hz,
            render_near_board,
        }
    }
}

/// The loop's physics steps per simulated second (1 kHz).
const STEPS_PER_SIM_S: f64 = 1000.0;

/// RTF_limit = 1 / (steps_per_sim_s / steps_per_s + camera_rate_hz / fps): what a loop that only
/// stepped and rendered could reach.
fn limit_real_time_factor(steps_per_sim_s: f64, camera_rate_hz: f64, steps_per_s: f64, fps: f64) -> f64 {
    1.0 / (steps_per_sim_s / steps_per_s + camera_rate_hz / fps)
}

/// The loop's stages as bench-loop reports them, in `StageCosts`' order.
const STAGES: usize = 8;

/// Summed costs of trials of one mode.
#[derive(Default)]
struct LoopTotals {
    sim_s: f64,
    wall_s: f64,
    total_s: [f64; STAGES],
    worst_us: [f64; STAGES],
    calls: [u64; STAGES],
}

impl LoopTotals {
    fn add(&mut self, r: &vfbench_trial::episode::TrialResult) {
        self.sim_s += r.metrics.sim_time_s;
        self.wall_s += r.wall_time_s;
        let c = &r.costs;
        let h = &c.camera_wakeups;
        let costs = [c.physics, c.render, c.detection, c.controller, c.camera_wait, h.render_wakeup, h.detection_wakeup, h.loop_wakeup];
        for (i, cost) in costs.iter().enumerate() {
            self.total_s[i] += cost.total_s();
            self.worst_us[i] = self.worst_us[i].max(cost.max_us);
            self.calls[i] += cost.calls;
        }
    }
}

/// bench-loop: the trials of `seeds` with the camera pipeline threaded (as `vfbench trial` runs
/// them), each followed by the same trial inline (as a study's workers run them), and the
/// machine's limit measured between them.
pub fn run_loop(
    condition: vfbench_trial::condition::Condition,
    seeds: &[u64],
    camera_size_px: [u32; 2],
    probe: LimitProbe,
) -> Result<LoopReport> {
    let fixtures = vfbench_trial::demos::load_fixtures(&vfbench_sim::repo_root())?;
    let (mut threaded, mut inline) = (LoopTotals::default(), LoopTotals::default());
    let mut limit = LimitSamples::new(camera_size_px);
    let was_threaded = vfbench_trial::camera_pipeline::threaded();
    // Each round's own limit, and each threaded trial's factor, for the per-trial fractions.
    let settings = vfbench_trial::config::TrialSettings::default();
    let rtf_limit = |(steps_per_s, fps): (f64, f64)| limit_real_time_factor(STEPS_PER_SIM_S, settings.camera_rate_hz, steps_per_s, fps);
    let mut round_limits = Vec::new();
    let mut trial_factors = Vec::new();
    for &seed in seeds {
        round_limits.push(rtf_limit(limit.round(probe)?));
        let mut config = vfbench_trial::config::TrialConfig::new(condition, seed);
        config.settings.camera_size_px = camera_size_px;
        for (on, totals) in [(true, &mut threaded), (false, &mut inline)] {
            vfbench_trial::camera_pipeline::set_threaded(on);
            let r = vfbench_trial::episode::run_trial(&config, &fixtures, &vfbench_trial::config::Outputs::default());
            vfbench_trial::camera_pipeline::set_threaded(was_threaded);
            let r = r?;
            if on {
                trial_factors.push(r.metrics.sim_time_s / r.wall_time_s);
            }
            totals.add(&r);
        }
    }
    round_limits.push(rtf_limit(limit.round(probe)?));
    let fraction_of_limit_per_trial =
        trial_factors.iter().enumerate().map(|(i, f)| f / (0.5 * (round_limits[i] + round_limits[i + 1]))).collect();
    let rasteriser_limit_child = limit.rasteriser_child.clone();
    let limit = limit.limit(settings.camera_rate_hz, STEPS_PER_SIM_S);
    let render = format!("render CAM1 {}x{}", camera_size_px[0], camera_size_px[1]);
    let names = [
        "physics step",
        render.as_str(),
        "camera model + detection + MLE + tracking",
        "controller tick",
        "loop waits for the camera threads",
        "wake-up: render thread (frame captured, thread free → drawing)",
        "wake-up: detection thread (frame drawn, thread free → detecting)",
        "wake-up: the loop (frame it waits for detected → running)",
    ];
    let t = &threaded;
    Ok(LoopReport {
        provenance: Provenance::collect(),
        condition: condition.name().into(),
        seeds: seeds.to_vec(),
        sim_time_s: t.sim_s,
        wall_time_s: t.wall_s,
        real_time_factor: t.sim_s / t.wall_s,
        fraction_of_limit: t.sim_s / t.wall_s / limit.real_time_factor,
        real_time_factor_inline: inline.sim_s / inline.wall_s,
        fraction_of_limit_per_trial,
        limit,
        per_sim_second_s: names.iter().zip(t.total_s.iter()).map(|(n, x)| (n.to_string(), x / t.sim_s)).collect(),
        per_call_us: names
            .iter()
            .enumerate()
            .map(|(i, n)| (n.to_string(), t.total_s[i] * 1e6 / t.calls[i].max(1) as f64, t.worst_us[i]))
            .collect(),
        per_sim_second_inline_s: names.iter().zip(inline.total_s.iter()).take(4).map(|(n, x)| (n.to_string(), x / inline.sim_s)).collect(),
        rasteriser_loop: vfbench_trial::rasteriser::describe(),
        rasteriser_limit_child,
    })
}
