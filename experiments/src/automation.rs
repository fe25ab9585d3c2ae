//! The follow-up's evaluation of its automated trajectory fixture (arXiv 2506.10239, VIII-D), on
//! the CubeSat task: nobody holds the device, the robot starts at the fixture's first sample ("we
//! first move the robot to the start position of the fixture") and the trajectory fixture towards
//! F, pushed along by (35)–(36) at a constant 3000 N/m (`framework-automated-trajectory`), moves
//! it alone. The paper reports the standard deviations of the end effector's position from the
//! fixture's attractor point while it moves: (2, 2, 1) mm.
//!
//! | measured, each tick from the start until the fixture's end or the first contact | item |
//! |---|---|
//! | e = p_ee − μ_PB,pos, μ_PB the attractor (the expert's mean, `TrajectoryFixture::expert`) | [`Deviation::of`] |
//! | per world axis: the mean ē_k and the standard deviation √(Σ (e_k − ē_k)² / n) | [`Deviation::of`] |
//! | the root mean square √(Σ ‖e‖² / n) and the largest ‖e‖ | [`Deviation::of`] |
//!
//! The attractor is the projection of the end effector onto the segment of its two nearest
//! samples (the trajectory fixture's, Section V-A of the RA-L paper), so e lies across the path
//! wherever the projection falls inside a segment: the deviation measured is how far the robot
//! leaves the path, not how far it lags along it. The end is reached when (35) has no direction
//! left (`automation_direction`).

use anyhow::{Context, Result};
use nalgebra::Vector3;
use serde::{Deserialize, Serialize};
use vfbench_controller::framework::automation_direction;
use vfbench_controller::manifold::{Pose, Quat};
use vfbench_sim::models::cubesat;
use vfbench_trial::episode::Episode;
use vfbench_trial::{Condition, Outputs, TrialConfig};

/// The automation speeds ẋ_aut run (m/s): half, once and twice the design's default (the
/// follow-up pressed its spring "with different velocities" and gives none of them).
pub const SPEEDS_M_PER_S: [f64; 3] = [0.025, 0.05, 0.1];
/// The fixture sets run: the committed pair (0) and the five trained sets.
pub const SETS: [u32; 6] = [0, 1, 2, 3, 4, 5];
/// After its end is reached a run goes on this long (s), for where the plug comes to rest.
pub const SETTLE_S: f64 = 1.0;
/// The paper's standard deviations (m), VIII-D: "(0.002, 0.002, 0.001) m both during flight as
/// well as on ground at a constant stiffness of 3000 N/m".
pub const PAPER_SD_M: [f64; 3] = [0.002, 0.002, 0.001];

/// The runs' file beside the page, one JSON record per line.
pub const RUNS_FILE: &str = "runs.jsonl";
/// The runs a page's folder holds, in their order.
pub fn read_runs(folder: &std::path::Path) -> Result<Vec<AutomationRun>> {
    let path = folder.join(RUNS_FILE);
    let text = std::fs::read_to_string(&path).with_context(|| format!("reading {}", path.display()))?;
    text.lines()
        .enumerate()
        .map(|(i, line)| serde_json::from_str(line).with_context(|| format!("{} line {}", path.display(), i + 1)))
        .collect()
}

/// The deviations of a run's path from its attractors.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Deviation {
    /// Ticks measured.
    pub ticks: usize,
    /// Per world axis x, y, z: the mean (mm).
    pub mean_mm: [f64; 3],
    /// … the standard deviation about it (mm).
    pub sd_mm: [f64; 3],
    /// √(mean ‖e‖²) (mm).
    pub rms_mm: f64,
    /// The largest ‖e‖ (mm).
    pub max_mm: f64,
}

impl Deviation {
    /// The statistics of the module's table over `errors_m` (None if there are none).
    pub fn of(errors_m: &[Vector3<f64>]) -> Option<Deviation> {
        if errors_m.is_empty() {
            return None;
        }
        let n = errors_m.len() as f64;
        let mean = errors_m.iter().fold(Vector3::zeros(), |sum, e| sum + e) / n;
        let var = errors_m.iter().fold(Vector3::zeros(), |sum: Vector3<f64>, e| sum + (e - mean).component_mul(&(e - mean))) / n;
        let mm = |v: f64| v * 1e3;
        Some(Deviation {
            ticks: errors_m.len(),
            mean_mm: [mm(mean.x), mm(mean.y), mm(mean.z)],
            sd_mm: [mm(var.x.sqrt()), mm(var.y.sqrt()), mm(var.z.sqrt())],
            rms_mm: mm((errors_m.iter().map(|e| e.norm_squared()).sum::<f64>() / n).sqrt()),
            max_mm: mm(errors_m.iter().map(|e| e.norm()).fold(0.0, f64::max)),
        })
    }
}

/// One automated run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct AutomationRun {
    /// The fixture set (0: models/fixtures, K: models/fixtures/sets/K).
    pub set: u32,
    /// ẋ_aut (m/s).
    pub speed_m_per_s: f64,
    /// The fixture's spring (N/m).
    pub k_translation_n_per_m: f64,
    /// The fixture's length along its samples (m).
    pub path_length_m: f64,
    /// Where its last sample is from F's insertion pose (mm, world x, y, z): the demonstrations'
    /// end, above the socket.
    pub end_from_insertion_mm: [f64; 3],
    /// Whether (35) ran out of direction (the fixture's end) before the time limit.
    pub reached_end: bool,
    /// When it did (s).
    pub end_s: Option<f64>,
    /// The first contact between plug and board or housing (s), if any.
    pub first_contact_s: Option<f64>,
    /// The deviations until the end or the first contact, whichever came first.
    pub deviation: Deviation,
    /// When the largest of them was (s).
    pub max_at_s: f64,
    /// At the run's last tick, the plug's distance from the fixture's last sample (mm).
    pub final_from_end_mm: f64,
    /// The largest contact force of the run (N).
    pub peak_contact_n: f64,
    /// The largest fixture force of the run (N), bounded by the designs' 15 N.
    pub peak_fixture_n: f64,
}

/// Runs the automated fixture of `set` at `speed_m_per_s` from its first sample, hands off.
pub fn run(root: &std::path::Path, set: u32, speed_m_per_s: f64) -> Result<AutomationRun> {
    let fixtures = vfbench_trial::demos::load_fixtures_from(&vfbench_trial::demos::set_dir(root, set))?;
    let trajectory = fixtures.towards('F').context("the trajectory fixture towards F is not trained: run `vfbench train-fixture`")?;
    let samples = trajectory.samples();
    let (first, last) = (samples[0].mean.position, samples[samples.len() - 1].mean.position);
    let path_length_m: f64 = samples.windows(2).map(|w| (w[1].mean.position - w[0].mean.position).norm()).sum();
    let socket = cubesat::socket('F').context("no socket F on the board")?;
    let end_from_insertion = (last - vfbench_trial::geometry::socket_insertion_pose(&socket).position) * 1e3;
    let mut config = TrialConfig::new(Condition::FrameworkAutomatedTrajectory, 1);
    let board = cubesat::BACKPLANE_POS_M;
    config.settings.start_spread_m = 0.0;
    config.settings.start_height_m = first.z - cubesat::BOARD_TOP_Z_M;
    config.settings.start_offset_xy_m = [first.x - board[0], first.y - board[1]];
    config.settings.designs.automated_trajectory.speed_m_per_s = speed_m_per_s;
    config.settings.time_limit_s = 2.0 * path_length_m / speed_m_per_s + 2.0 * SETTLE_S;
    let k_translation_n_per_m = config.settings.designs.automated_trajectory.k_translation_n_per_m;
    let mut episode = Episode::new(&config, &fixtures, &Outputs::default())?;
    episode.release_handle();
    let board_m = episode.expected_target().position;
    let (mut errors, mut end_s, mut first_contact_s, mut max_at_s, mut max_m) = (Vec::new(), None, None, 0.0, 0.0);
    let (mut peak_contact_n, mut peak_fixture_n, mut final_from_end_mm) = (0.0f64, 0.0f64, f64::NAN);
    for _ in 0..episode.ticks_allowed() {
        if episode.tick()?.is_some() {
            break;
        }
        let view = episode.view();
        let position = board_m + Vector3::from(view.tool_from_board_m);
        let x_ee = Pose::new(position, Quat::IDENTITY);
        peak_contact_n = peak_contact_n.max(view.contact_force_n);
        peak_fixture_n = peak_fixture_n.max(Vector3::from(view.fixture_force_n).norm());
        final_from_end_mm = (position - last).norm() * 1e3;
        if first_contact_s.is_none() && view.contact_force_n > 0.0 {
            first_contact_s = Some(view.t_s);
        }
        if end_s.is_none() && automation_direction(trajectory, &x_ee)?.is_none() {
            end_s = Some(view.t_s);
        }
        if end_s.is_none() && first_contact_s.is_none() {
            let e = position - trajectory.expert(&x_ee)?.mean.position;
            if e.norm() > max_m {
                (max_m, max_at_s) = (e.norm(), view.t_s);
            }
            errors.push(e);
        }
        if end_s.is_some_and(|t| view.t_s >= t + SETTLE_S) {
            break;
        }
    }
    let deviation = Deviation::of(&errors).context("the run ended before its first tick was measured")?;
    Ok(AutomationRun {
        set,
        speed_m_per_s,
        k_translation_n_per_m,
        path_length_m,
        end_from_insertion_mm: [end_from_insertion.x, end_from_insertion.y, end_from_insertion.z],
        reached_end: end_s.is_some(),
        end_s,
        first_contact_s,
        deviation,
        max_at_s,
        final_from_end_mm,
        peak_contact_n,
        peak_fixture_n,
    })
}

fn opt(v: Option<f64>, decimals: usize) -> String {
    v.map_or_else(|| "–".to_string(), |v| format!("{v:.decimals$}"))
}

/// The page: every run, then the paper's figures beside the range of ours.
pub fn markdown(runs: &[AutomationRun], command: &str) -> String {
    let mut md = String::from("# The automated trajectory fixture's accuracy (arXiv 2506.10239, VIII-D)\n\n");
    md += &format!("`{command}`\n\n");
    md += "Nobody holds the device; each run starts at its fixture's first sample and the trajectory fixture towards F \
           (3000 N/m) with the push (35)–(36) moves the robot alone (`experiments/src/automation.rs`). Deviations are the \
           end effector's from the fixture's attractor, each tick until the fixture's end or the first contact.\n\n";
    md += "| set | ẋ_aut m/s | path m | its end from F's insertion pose mm | end reached s | first contact s | SD x mm | SD y mm | SD z mm | mean x mm | mean y mm | mean z mm | RMS mm | max mm | max at s | rest from end mm | peak contact N | peak fixture N |\n";
    md += "|---:|---:|---:|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n";
    for r in runs {
        let d = &r.deviation;
        md += &format!(
            "| {} | {} | {:.3} | ({:.1}, {:.1}, {:.1}) | {} | {} | {:.2} | {:.2} | {:.2} | {:.2} | {:.2} | {:.2} | {:.2} | {:.2} | {:.2} | {:.2} | {:.0} | {:.1} |\n",
            r.set,
            r.speed_m_per_s,
            r.path_length_m,
            r.end_from_insertion_mm[0],
            r.end_from_insertion_mm[1],
            r.end_from_insertion_mm[2],
            opt(r.end_s, 2),
            opt(r.first_contact_s, 2),
            d.sd_mm[0],
            d.sd_mm[1],
            d.sd_mm[2],
            d.mean_mm[0],
            d.mean_mm[1],
            d.mean_mm[2],
            d.rms_mm,
            d.max_mm,
            r.max_at_s,
            r.final_from_end_mm,
            r.peak_contact_n,
            r.peak_fixture_n
        );
    }
    let reached = runs.iter().filter(|r| r.reached_end).count();
    md += &format!("\nThe end was reached in {reached} of {} runs.\n\n", runs.len());
    md += "| axis | the paper's SD mm | ours, smallest–largest over the runs, mm |\n|---|---:|---:|\n";
    for (k, axis) in ["x", "y", "z"].iter().enumerate() {
        let sds = runs.iter().map(|r| r.deviation.sd_mm[k]);
        let (lo, hi) = sds.fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| (lo.min(v), hi.max(v)));
        md += &format!("| {axis} | {:.0} | {lo:.2}–{hi:.2} |\n", PAPER_SD_M[k] * 1e3);
    }
    md
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_deviations_statistics_are_the_hand_computed_ones() {
        // e = (±1 mm, 0, 2 mm) alternating: mean (0, 0, 2), SD (1, 0, 0), RMS √5, max √5 mm.
        let errors = [Vector3::new(1e-3, 0.0, 2e-3), Vector3::new(-1e-3, 0.0, 2e-3)];
        let d = Deviation::of(&errors).expect("two ticks");
        assert_eq!(d.ticks, 2);
        for (got, want) in d.mean_mm.iter().chain(&d.sd_mm).zip([0.0, 0.0, 2.0, 1.0, 0.0, 0.0]) {
            assert!((got - want).abs() < 1e-12, "{d:?}");
        }
        assert!((d.rms_mm - 5f64.sqrt()).abs() < 1e-12 && (d.max_mm - 5f64.sqrt()).abs() < 1e-12, "{d:?}");
        assert_eq!(Deviation::of(&[]), None);
    }
}
