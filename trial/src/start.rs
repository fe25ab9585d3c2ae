//! Where a trial starts: the plug above the board, checked against the scene and the remote
//! arm's reach before any trial runs, moved by a seeded draw in its disc, and both arms placed.

use anyhow::{Context, Result};
use nalgebra::{Isometry3, Vector3};
use vfbench_sim::models::cubesat;
use vfbench_sim::{ArmId, Sim};

use crate::seeds::{self, Stream};

/// The plug's tip starts at least this far above the housings' tops (m): a start inside a
/// housing or the board is a collision at t = 0, not a trial.
pub const MIN_START_CLEARANCE_M: f64 = 0.005;

/// Whether a trial can start with these settings, checked against the scene before any trial
/// runs: the plug above the housings, and the start pose reachable by the remote arm (inverse
/// kinematics from the home pose, as every trial does).
pub fn check_start(settings: &crate::TrialSettings) -> Result<()> {
    let min_m = cubesat::housing_height_m() + MIN_START_CLEARANCE_M;
    if settings.start_height_m < min_m {
        anyhow::bail!(
            "trial.start_height_m = {} m starts the plug inside a housing or the board: at least {min_m:.3} m (the housings' \
             {:.3} m plus {MIN_START_CLEARANCE_M} m)",
            settings.start_height_m,
            cubesat::housing_height_m()
        );
    }
    let mut sim = Sim::load(vfbench_sim::default_scene_path())?;
    let (remote, input) = (sim.arm("remote_")?, sim.arm("input_")?);
    // A randomised start may be anywhere in its disc: the centre and eight points of its rim.
    let r = settings.start_spread_m;
    let [x0, y0] = settings.start_offset_xy_m;
    let rim = (0..8).map(|k| f64::from(k) * std::f64::consts::FRAC_PI_4).map(|a| [x0 + r * a.cos(), y0 + r * a.sin()]);
    let points: Vec<[f64; 2]> = if r > 0.0 { std::iter::once([x0, y0]).chain(rim).collect() } else { vec![[x0, y0]] };
    for offset in points {
        place_start(&mut sim, &remote, &input, settings.start_height_m, offset).with_context(|| {
            format!(
                "trial.start_height_m = {} m, trial.start_offset_xy_m = {:?} m, trial.start_spread_m = {r} m: the remote arm cannot \
                 reach the start offset [{:.3}, {:.3}] m",
                settings.start_height_m, settings.start_offset_xy_m, offset[0], offset[1]
            )
        })?;
    }
    Ok(())
}

/// The trial's start offset (m, world x and y): `start_offset_xy_m`, moved by a point drawn
/// uniformly in the disc of radius `start_spread_m` (r = R√u, θ uniform) when it is above zero.
pub fn start_offset_of(settings: &crate::TrialSettings, seed: u64) -> [f64; 2] {
    use rand::Rng;
    let [x0, y0] = settings.start_offset_xy_m;
    if settings.start_spread_m <= 0.0 {
        return [x0, y0];
    }
    let mut rng = seeds::rng(seed, Stream::Start);
    let r = settings.start_spread_m * rng.random::<f64>().sqrt();
    let angle = rng.random_range(0.0..std::f64::consts::TAU);
    [x0 + r * angle.cos(), y0 + r * angle.sin()]
}

/// Both arms at the start: the plug `height_m` above the board centre (plus an offset), the
/// input device in the same joint configuration.
pub(crate) fn place_start(sim: &mut Sim, remote: &ArmId, input: &ArmId, height_m: f64, offset_xy_m: [f64; 2]) -> Result<()> {
    sim.reset_to_keyframe("home")?;
    let b = cubesat::BACKPLANE_POS_M;
    let start = Isometry3::from_parts(
        nalgebra::Translation3::new(b[0] + offset_xy_m[0], b[1] + offset_xy_m[1], cubesat::BOARD_TOP_Z_M + height_m),
        nalgebra::UnitQuaternion::from_axis_angle(&Vector3::z_axis(), std::f64::consts::FRAC_PI_2)
            * nalgebra::UnitQuaternion::from_axis_angle(&Vector3::x_axis(), std::f64::consts::PI),
    );
    let q = crate::ik::solve(sim, remote, &start).context("placing the remote arm at the start pose")?;
    sim.set_arm_state(remote, &q, &vfbench_sim::ArmVector::zeros())?;
    sim.set_arm_state(input, &q, &vfbench_sim::ArmVector::zeros())?;
    sim.refresh()?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn randomised_starts_fill_their_disc_uniformly_and_repeat_per_seed() {
        let settings = crate::TrialSettings { start_offset_xy_m: [0.01, -0.02], start_spread_m: 0.05, ..Default::default() };
        let offsets: Vec<[f64; 2]> = (0..4000u64).map(|seed| start_offset_of(&settings, seed)).collect();
        let r2: Vec<f64> = offsets.iter().map(|[x, y]| (x - 0.01).powi(2) + (y + 0.02).powi(2)).collect();
        assert!(r2.iter().all(|&v| v <= 0.05f64.powi(2) + 1e-15));
        // Uniform over the disc: E[r²] = R²/2 and a quarter of the points within R/2 (SE of the
        // mean of r² over 4000 draws: R²/√12/√4000 ≈ 1.1e-5 against R²/2 = 1.25e-3).
        let mean_r2 = r2.iter().sum::<f64>() / r2.len() as f64;
        assert!((mean_r2 - 1.25e-3).abs() < 6e-5, "{mean_r2}");
        let inner = r2.iter().filter(|&&v| v < 0.025f64.powi(2)).count() as f64 / r2.len() as f64;
        assert!((inner - 0.25).abs() < 0.03, "{inner}");
        // The same seed, the same start; no spread, the offset itself.
        assert_eq!(start_offset_of(&settings, 17), start_offset_of(&settings, 17));
        assert_ne!(start_offset_of(&settings, 17), start_offset_of(&settings, 18));
        let fixed = crate::TrialSettings { start_offset_xy_m: [0.01, -0.02], start_spread_m: 0.0, ..Default::default() };
        assert_eq!(start_offset_of(&fixed, 17), [0.01, -0.02]);
    }
}
