//! What a trial's settings cost in wall time, estimated before it runs, so that settings each
//! within range but together slow (a long limit, a fast camera, heavy sensor noise) are warned
//! about with the estimate instead of discovered hours later.
//!
//! The model: one 1 ms physics and control step, and per camera frame a render and Algorithm 1
//! on the sensor's image, whose cost grows with the noise (each noisy pixel cluster is a contour
//! to fit) and the blur. The per-frame figures were measured on this project's 2-core machine
//! with the stages' own costs of a 2 s trial of `prob-visual-servoing` at 640×480
//! (`bash scripts/camera-cost.sh`, its output in results/bench/camera_cost.md):
//!
//! | noise σ (grey levels) | blur σ (px) | detection per frame (ms) |
//! |---:|---:|---:|
//! | 0–2 | 1.2 (the default) | 1.8 |
//! | 16 | 1.2 | 5.5 |
//! | 32 (the bound) | 1.2 | 15.3 |
//! | 2 | 20 (the bound) | 10.1 |
//! | 32 | 20 | 29.4 |
//!
//! A render costs 3–4 ms. Before the noise was bounded at 32, noise 64 cost 267 ms and 128
//! cost 1.67 s per frame (revision 3931382, the same trial): about eightfold per doubling.
//!
//! The noise's bound (`ranges::NOISE_SIGMA`, 32 grey levels) keeps the worst frame (with the
//! largest blur) within one camera period, 33 ms. The model takes the larger blur slope (at noise
//! 32), so it overestimates blur's cost at low noise: an upper estimate.

use crate::config::TrialSettings;

/// Physics and control per simulated millisecond (s), measured with the per-frame figures.
pub const STEP_WALL_S: f64 = 40e-6;
/// A CAM1 render at 640×480 (s).
pub const RENDER_WALL_S: f64 = 4.0e-3;
/// Detection per frame at noise 0 … 32 grey levels (the measured points, 640×480; linear between).
pub const DETECTION_WALL_S_BY_NOISE: [(f64, f64); 4] = [(0.0, 1.8e-3), (2.0, 1.8e-3), (16.0, 5.5e-3), (32.0, 15.3e-3)];
/// Added detection per pixel of blur σ past the default 1.2 px (s/px): (29.4 − 15.3) ms over
/// 18.8 px, at noise 32 (at noise 2 it is 0.44 ms/px).
pub const DETECTION_WALL_S_PER_BLUR_PX: f64 = 0.75e-3;
/// A study estimated to take longer than this (s, on its threads) is warned about.
pub const WARN_STUDY_WALL_S: f64 = 12.0 * 3600.0;

/// Detection per frame (s) at `noise_sigma` grey levels and `blur_sigma_px`, at 640×480.
pub fn detection_wall_s(noise_sigma: f64, blur_sigma_px: f64) -> f64 {
    let table = DETECTION_WALL_S_BY_NOISE;
    let noise = noise_sigma.clamp(0.0, table[table.len() - 1].0);
    let by_noise = table
        .windows(2)
        .find(|w| noise <= w[1].0)
        .map(|w| w[0].1 + (w[1].1 - w[0].1) * (noise - w[0].0) / (w[1].0 - w[0].0))
        .unwrap_or(table[table.len() - 1].1);
    by_noise + DETECTION_WALL_S_PER_BLUR_PX * (blur_sigma_px - 1.2).max(0.0)
}

/// The wall time (s) of a trial that runs to its time limit with these settings: an upper
/// estimate (most trials end well before their limit).
pub fn trial_upper_wall_s(settings: &TrialSettings) -> f64 {
    let [w, h] = settings.camera_size_px;
    let pixels = f64::from(w) * f64::from(h) / (640.0 * 480.0);
    let frames = settings.time_limit_s * settings.camera_rate_hz;
    let frame_s = (RENDER_WALL_S + detection_wall_s(settings.camera.noise_sigma, settings.camera.blur_sigma_px)) * pixels;
    settings.time_limit_s / 1e-3 * STEP_WALL_S + frames * frame_s
}

/// A warning when `trials` trials with these settings on `threads` threads could take longer
/// than [`WARN_STUDY_WALL_S`]: the estimate and what drives it.
pub fn study_cost_warning(settings: &TrialSettings, trials: usize, threads: usize) -> Option<String> {
    let per_trial_s = trial_upper_wall_s(settings);
    let study_s = per_trial_s * trials as f64 / threads.max(1) as f64;
    (study_s > WARN_STUDY_WALL_S).then(|| {
        format!(
            "these settings could take up to {:.1} h ({trials} trials of up to {:.0} min each on {threads} threads: time limit {} s, \
             camera {} Hz at {}×{} px, noise {} grey levels, blur {} px; estimated as in trial/src/cost.rs)",
            study_s / 3600.0,
            per_trial_s / 60.0,
            settings.time_limit_s,
            settings.camera_rate_hz,
            settings.camera_size_px[0],
            settings.camera_size_px[1],
            settings.camera.noise_sigma,
            settings.camera.blur_sigma_px
        )
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_model_passes_through_its_measured_points() {
        for (noise, s) in DETECTION_WALL_S_BY_NOISE {
            assert!((detection_wall_s(noise, 1.2) - s).abs() < 1e-12);
        }
        assert!((detection_wall_s(32.0, 20.0) - 29.4e-3).abs() < 0.01e-3);
        assert!((detection_wall_s(24.0, 1.2) - (5.5e-3 + 15.3e-3) / 2.0).abs() < 1e-12);
        // Above the measured points: no extrapolation down, the bound's figure beyond it.
        assert_eq!(detection_wall_s(40.0, 1.2), detection_wall_s(32.0, 1.2));
    }

    #[test]
    fn the_default_study_is_not_warned_about_and_a_slow_one_is() {
        let default = TrialSettings::default();
        // 90 000 steps and 2 700 frames: 3.6 s + 15.7 s for a trial that runs to its limit.
        assert!((trial_upper_wall_s(&default) - 19.26).abs() < 0.01, "{}", trial_upper_wall_s(&default));
        assert_eq!(study_cost_warning(&default, 270, 2), None);
        let mut slow = default.clone();
        slow.time_limit_s = 3600.0;
        slow.camera_rate_hz = 1000.0;
        slow.camera.noise_sigma = 32.0;
        let warning = study_cost_warning(&slow, 135, 2).expect("a warning");
        assert!(warning.starts_with("these settings could take up to "), "{warning}");
        assert!(warning.contains("time limit 3600 s, camera 1000 Hz at 640×480 px, noise 32 grey levels"), "{warning}");
        // 3.6e6 frames × 19.3 ms + 3.6e6 steps × 40 µs = 19.34 h per trial.
        assert!((trial_upper_wall_s(&slow) / 3600.0 - 19.34).abs() < 0.01, "{}", trial_upper_wall_s(&slow) / 3600.0);
    }
}
