//! Tracking of detected connectors (paper Section IV-A, last paragraph): each new measurement
//! (an MLE Gaussian in the world frame) is associated with the nearest tracked connector within a
//! gate; associated pairs are fused by an on-manifold Kalman update; unmatched measurements start
//! new tracks; tracks not seen for `max_missed` updates are removed, so fixtures appear and
//! disappear.
//!
//! Kalman update on R³ × S³ (identity measurement model, static target):
//! P⁻ = P + Q; ν = Log_μ(z); R∥ = R moved from T_z to T_μ; K = P⁻ (P⁻ + R∥)⁻¹;
//! μ⁺ = Exp_μ(K ν); P⁺ = (I − K) P⁻ moved from T_μ to T_μ⁺.

use crate::error::ControllerError;
use crate::gaussian::Gaussian;
use crate::manifold::{transport_cov, Cov6};

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TrackerParams {
    /// Association gate on the position distance (m). Default 0.01: half the 24–30 mm spacing of
    /// neighbouring connectors, far above the detector's error.
    pub gate_m: f64,
    /// Association also requires the rotation distance 2‖Log‖ (rad) below this. Default 0.8 rad
    /// (≈ 46°): a connector seen turned by 180° is a different target.
    pub gate_rad: f64,
    /// A track missed in this many consecutive updates while it should have been visible is
    /// removed. Default 10 (⅓ s at 30 Hz).
    pub max_missed: u32,
    /// A track not detected is kept at most this many updates (default 1800, 60 s at 30 Hz) while
    /// it does not count as missed: a connector
    /// hidden under the plug during a slow alignment is still there (connectors do not move).
    pub max_unseen: u32,
    /// Process noise Q added per update. The connectors do not move, but the detector's error
    /// changes with distance and view angle; Q lets the track follow better measurements.
    /// Default (0.2 mm)² and (2 mrad)².
    pub process_noise: Cov6,
}

impl Default for TrackerParams {
    fn default() -> Self {
        let mut q = Cov6::zeros();
        for i in 0..3 {
            q[(i, i)] = 4e-8;
            q[(i + 3, i + 3)] = 4e-6;
        }
        TrackerParams { gate_m: 0.01, gate_rad: 0.8, max_missed: 10, max_unseen: 1800, process_noise: q }
    }
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Track {
    /// Stable id, increasing in order of creation.
    pub id: u64,
    pub gaussian: Gaussian,
    /// Updates with a measurement.
    pub hits: u32,
    /// Consecutive updates without one while it was in view.
    pub missed: u32,
    /// Consecutive updates without one, in view or not.
    pub unseen: u32,
}

/// What one update did.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct UpdateSummary {
    pub associated: usize,
    pub created: usize,
    pub removed: usize,
    pub rejected: usize,
}

#[derive(Debug, Clone, PartialEq)]
pub struct Tracker {
    params: TrackerParams,
    tracks: Vec<Track>,
    next_id: u64,
}

/// One on-manifold Kalman update of a static state with a direct pose measurement.
pub fn kalman_update(prior: &Gaussian, measurement: &Gaussian, process_noise: &Cov6) -> Result<Gaussian, ControllerError> {
    let p = prior.cov + process_noise;
    let r = transport_cov(&measurement.mean, &prior.mean, &measurement.cov);
    let s = p + r;
    let s_inv = s.cholesky().ok_or(ControllerError::NotPositiveDefinite("innovation covariance"))?.inverse();
    let k = p * s_inv;
    let nu = prior.mean.log(&measurement.mean);
    let mean = prior.mean.exp(&(k * nu));
    let p_post = (Cov6::identity() - k) * p;
    let p_post = 0.5 * (p_post + p_post.transpose());
    Ok(Gaussian { mean, cov: transport_cov(&prior.mean, &mean, &p_post) })
}

impl Tracker {
    pub fn new(params: TrackerParams) -> Tracker {
        Tracker { params, tracks: Vec::new(), next_id: 0 }
    }
    pub fn params(&self) -> &TrackerParams {
        &self.params
    }
    /// The tracks, sorted by id.
    pub fn tracks(&self) -> &[Track] {
        &self.tracks
    }
    pub fn clear(&mut self) {
        self.tracks.clear();
    }

    /// One update with this frame's measurements (possibly none); every track counts as in view.
    pub fn update(&mut self, measurements: &[Gaussian]) -> UpdateSummary {
        self.update_with_visibility(measurements, |_| true)
    }

    /// One update; `in_view(track)` says whether a track could have been detected in this frame
    /// (inside the image, not too close). Misses count only for tracks in view; a track out of
    /// view goes after `max_unseen` updates.
    pub fn update_with_visibility(&mut self, measurements: &[Gaussian], in_view: impl Fn(&Gaussian) -> bool) -> UpdateSummary {
        let mut summary = UpdateSummary::default();
        let valid: Vec<&Gaussian> = measurements
            .iter()
            .filter(|m| {
                let ok = m.is_finite() && m.cov.cholesky().is_some();
                if !ok {
                    summary.rejected += 1;
                }
                ok
            })
            .collect();
        // Greedy association by distance over all gated pairs.
        let mut pairs: Vec<(f64, usize, usize)> = Vec::new();
        for (ti, t) in self.tracks.iter().enumerate() {
            for (mi, m) in valid.iter().enumerate() {
                let d = (t.gaussian.mean.position - m.mean.position).norm();
                let a = (t.gaussian.mean.rotation.inv() * m.mean.rotation).angle();
                if d <= self.params.gate_m && a <= self.params.gate_rad {
                    pairs.push((d, ti, mi));
                }
            }
        }
        pairs.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)).then(a.2.cmp(&b.2)));
        let mut track_used = vec![false; self.tracks.len()];
        let mut meas_used = vec![false; valid.len()];
        for (_, ti, mi) in pairs {
            if track_used[ti] || meas_used[mi] {
                continue;
            }
            match kalman_update(&self.tracks[ti].gaussian, valid[mi], &self.params.process_noise) {
                Ok(g) => {
                    self.tracks[ti].gaussian = g;
                    self.tracks[ti].hits += 1;
                    self.tracks[ti].missed = 0;
                    self.tracks[ti].unseen = 0;
                    track_used[ti] = true;
                    meas_used[mi] = true;
                    summary.associated += 1;
                }
                Err(_) => summary.rejected += 1,
            }
        }
        for (ti, used) in track_used.iter().enumerate() {
            if !used {
                self.tracks[ti].unseen += 1;
                if in_view(&self.tracks[ti].gaussian) {
                    self.tracks[ti].missed += 1;
                }
            }
        }
        let before = self.tracks.len();
        let (max_missed, max_unseen) = (self.params.max_missed, self.params.max_unseen);
        self.tracks.retain(|t| t.missed < max_missed && t.unseen < max_unseen);
        summary.removed = before - self.tracks.len();
        for (mi, m) in valid.iter().enumerate() {
            if !meas_used[mi] {
                self.tracks.push(Track { id: self.next_id, gaussian: **m, hits: 1, missed: 0, unseen: 0 });
                self.next_id += 1;
                summary.created += 1;
            }
        }
        summary
    }
}
