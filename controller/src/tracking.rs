//! Tracking of detected connectors (paper Section IV-A, last paragraph): each new measurement
//! (an MLE Gaussian in the world frame) is associated with the nearest tracked connector within a
//! gate; associated pairs are fused by an on-manifold Kalman update; unmatched measurements start
//! new tracks; tracks not seen for `max_missed` updates are removed, so fixtures appear and
//! disappear.
//!
//! Which tracks the fixtures see ([`Confirmation`]): the paper's rule gives every track a
//! fixture from its first detection; the named variants confirm a track first, as radar and
//! vision trackers do — M hits in the last N updates (SORT's `min_hits`, MATLAB's
//! `trackHistoryLogic`), or a sequential log-likelihood-ratio score — and delete a tentative
//! track that fails to confirm. A true connector detected with probability P_d per update is
//! confirmed within its first N updates in view with probability
//! Σ_{i=M..N} C(N,i) P_d^i (1 − P_d)^(N−i) ([`m_of_n_confirmation_probability`]).
//!
//! Kalman update on R³ × S³ (identity measurement model, static target):
//! P⁻ = P + Q; ν = Log_μ(z); R∥ = R moved from T_z to T_μ; K = P⁻ (P⁻ + R∥)⁻¹;
//! μ⁺ = Exp_μ(K ν); P⁺ = (I − K) P⁻ moved from T_μ to T_μ⁺.

use crate::error::ControllerError;
use crate::gaussian::Gaussian;
use crate::manifold::{transport_cov, Cov6};

/// When a track counts as a connector (is *confirmed*) and has a fixture.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub enum Confirmation {
    /// The paper's rule (Section IV-A): every track, from the detection that starts it.
    #[default]
    FirstDetection,
    /// At least `m` of the last `n` updates associated a measurement (1 ≤ m ≤ n ≤ 32); a
    /// tentative track that is `n` updates old and unconfirmed is deleted. Once confirmed, a
    /// track stays so until the usual deletion (`max_missed`, `max_unseen`).
    MOfN {
        /// Hits needed …
        m: u32,
        /// … within this many updates.
        n: u32,
    },
    /// The track's log-likelihood ratio (true connector against clutter), started at 0 by its
    /// first detection plus ln(P_d / P_fa) and moved by ln(P_d / P_fa) per hit and by
    /// ln((1 − P_d) / (1 − P_fa)) per miss in view: confirmed at `confirm_llr`, a tentative track
    /// deleted below `delete_llr`. P_d is the detection probability of a true connector per
    /// update, P_fa the probability of a clutter measurement in its gate per update.
    Score {
        /// P_d.
        p_detect: f64,
        /// P_fa.
        p_false_alarm: f64,
        /// Confirmed at this score.
        confirm_llr: f64,
        /// A tentative track below this is deleted.
        delete_llr: f64,
    },
}

impl Confirmation {
    /// What a hit adds to a track's score: ln(P_d / P_fa) under [`Confirmation::Score`], 0 else.
    fn hit_llr(&self) -> f64 {
        match *self {
            Confirmation::Score { p_detect, p_false_alarm, .. } => (p_detect / p_false_alarm).ln(),
            _ => 0.0,
        }
    }

    /// What a miss in view adds: ln((1 − P_d) / (1 − P_fa)) under [`Confirmation::Score`], 0 else.
    fn miss_llr(&self) -> f64 {
        match *self {
            Confirmation::Score { p_detect, p_false_alarm, .. } => ((1.0 - p_detect) / (1.0 - p_false_alarm)).ln(),
            _ => 0.0,
        }
    }

    /// Whether the rule's numbers are usable (counts within 1 ≤ m ≤ n ≤ 32, probabilities in
    /// (0, 1) with P_d > P_fa, finite thresholds with delete < confirm).
    pub fn is_valid(&self) -> bool {
        match *self {
            Confirmation::FirstDetection => true,
            Confirmation::MOfN { m, n } => 1 <= m && m <= n && n <= 32,
            Confirmation::Score { p_detect, p_false_alarm, confirm_llr, delete_llr } => {
                p_false_alarm > 0.0
                    && p_detect < 1.0
                    && p_false_alarm < p_detect
                    && confirm_llr.is_finite()
                    && delete_llr.is_finite()
                    && delete_llr < confirm_llr
            }
        }
    }
}

/// Σ_{i=m..n} C(n, i) p^i (1 − p)^(n − i): the probability that at least `m` of `n` independent
/// updates, each a detection with probability `p`, detect — the M-of-N rule's probability of
/// confirming a connector within its first `n` updates in view.
pub fn m_of_n_confirmation_probability(m: u32, n: u32, p: f64) -> f64 {
    (m..=n).map(|i| binomial(n, i) * p.powi(i as i32) * (1.0 - p).powi((n - i) as i32)).sum()
}

/// C(n, k) as a float.
fn binomial(n: u32, k: u32) -> f64 {
    (0..k).fold(1.0, |c, i| c * f64::from(n - i) / f64::from(i + 1))
}

/// The tracker's association gates, deletion and confirmation rule.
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
    /// Which tracks are confirmed (have a fixture). Default: the paper's, from the first detection.
    pub confirmation: Confirmation,
    /// A second gate on the innovation's squared Mahalanobis distance νᵀ(P + Q + R)⁻¹ν (6 degrees
    /// of freedom), where set: a measurement far outside both covariances (a phantom a few mm
    /// from a well-known connector) starts a track of its own instead of pulling this one.
    /// Default none (the paper's distance gate only).
    pub gate_chi2: Option<f64>,
}

impl Default for TrackerParams {
    fn default() -> Self {
        let mut q = Cov6::zeros();
        for i in 0..3 {
            q[(i, i)] = 4e-8;
            q[(i + 3, i + 3)] = 4e-6;
        }
        TrackerParams {
            gate_m: 0.01,
            gate_rad: 0.8,
            max_missed: 10,
            max_unseen: 1800,
            process_noise: q,
            confirmation: Confirmation::FirstDetection,
            gate_chi2: None,
        }
    }
}

/// One tracked connector.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Track {
    /// Stable id, increasing in order of creation.
    pub id: u64,
    /// Its fused estimate (insertion pose, world frame).
    pub gaussian: Gaussian,
    /// Updates with a measurement.
    pub hits: u32,
    /// Consecutive updates without one while it was in view.
    pub missed: u32,
    /// Consecutive updates without one, in view or not.
    pub unseen: u32,
    /// Updates since the track started, the starting one included.
    pub updates: u32,
    /// The last 32 updates, newest in bit 0: 1 where a measurement was associated.
    pub history: u32,
    /// The log-likelihood ratio of [`Confirmation::Score`] (0 under the other rules).
    pub score: f64,
    /// Whether the track counts as a connector (see [`Confirmation`]).
    pub confirmed: bool,
}

impl Track {
    fn started(id: u64, gaussian: Gaussian, confirmation: &Confirmation) -> Track {
        let mut track =
            Track { id, gaussian, hits: 1, missed: 0, unseen: 0, updates: 1, history: 1, score: confirmation.hit_llr(), confirmed: false };
        track.confirmed = track.meets(confirmation);
        track
    }

    /// Whether the rule confirms the track as it stands.
    fn meets(&self, confirmation: &Confirmation) -> bool {
        match *confirmation {
            Confirmation::FirstDetection => true,
            Confirmation::MOfN { m, n } => {
                let window = if n >= 32 { u32::MAX } else { (1u32 << n) - 1 };
                (self.history & window).count_ones() >= m
            }
            Confirmation::Score { confirm_llr, .. } => self.score >= confirm_llr,
        }
    }

    /// Whether a tentative track is given up: too old to confirm, or its score too low.
    fn fails(&self, confirmation: &Confirmation) -> bool {
        !self.confirmed
            && match *confirmation {
                Confirmation::FirstDetection => false,
                Confirmation::MOfN { n, .. } => self.updates >= n,
                Confirmation::Score { delete_llr, .. } => self.score < delete_llr,
            }
    }
}

/// What one update did.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct UpdateSummary {
    /// Measurements fused into a track.
    pub associated: usize,
    /// Tracks started by unassociated measurements.
    pub created: usize,
    /// Tracks deleted (missed, unseen too long, or failing confirmation).
    pub removed: usize,
    /// Measurements refused (non-finite, not positive definite, or a failed Kalman update).
    pub rejected: usize,
}

/// The connectors tracked over frames (Section IV-A).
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
    /// An empty tracker.
    pub fn new(params: TrackerParams) -> Tracker {
        Tracker { params, tracks: Vec::new(), next_id: 0 }
    }
    /// Its parameters.
    pub fn params(&self) -> &TrackerParams {
        &self.params
    }
    /// The tracks, sorted by id, tentative ones included.
    pub fn tracks(&self) -> &[Track] {
        &self.tracks
    }
    /// The confirmed tracks (every track under the paper's rule), sorted by id.
    pub fn confirmed(&self) -> impl Iterator<Item = &Track> {
        self.tracks.iter().filter(|t| t.confirmed)
    }
    /// Forgets every track.
    pub fn clear(&mut self) {
        self.tracks.clear();
    }

    /// Whether `measurement` passes the Mahalanobis gate of a track at `prior` (always, without one).
    fn within_chi2_gate(&self, prior: &Gaussian, measurement: &Gaussian) -> bool {
        let Some(bound) = self.params.gate_chi2 else { return true };
        let s = prior.cov + self.params.process_noise + transport_cov(&measurement.mean, &prior.mean, &measurement.cov);
        let nu = prior.mean.log(&measurement.mean);
        s.cholesky().is_some_and(|c| nu.dot(&c.solve(&nu)) <= bound)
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
                if d <= self.params.gate_m && a <= self.params.gate_rad && self.within_chi2_gate(&t.gaussian, m) {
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
                    let track = &mut self.tracks[ti];
                    track.gaussian = g;
                    track.hits += 1;
                    track.missed = 0;
                    track.unseen = 0;
                    track.history = (track.history << 1) | 1;
                    track.score += self.params.confirmation.hit_llr();
                    track_used[ti] = true;
                    meas_used[mi] = true;
                    summary.associated += 1;
                }
                Err(_) => summary.rejected += 1,
            }
        }
        let confirmation = self.params.confirmation;
        for (ti, used) in track_used.iter().enumerate() {
            let track = &mut self.tracks[ti];
            track.updates = track.updates.saturating_add(1);
            if !used {
                track.unseen += 1;
                track.history <<= 1;
                if in_view(&track.gaussian) {
                    track.missed += 1;
                    track.score += confirmation.miss_llr();
                }
            }
            track.confirmed = track.confirmed || track.meets(&confirmation);
        }
        let before = self.tracks.len();
        let (max_missed, max_unseen) = (self.params.max_missed, self.params.max_unseen);
        self.tracks.retain(|t| t.missed < max_missed && t.unseen < max_unseen && !t.fails(&confirmation));
        summary.removed = before - self.tracks.len();
        for (mi, m) in valid.iter().enumerate() {
            if !meas_used[mi] {
                self.tracks.push(Track::started(self.next_id, **m, &confirmation));
                self.next_id += 1;
                summary.created += 1;
            }
        }
        summary
    }
}
