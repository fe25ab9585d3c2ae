//! ref. [2] (Raiola, Restrepo, Chevalier, Rodriguez-Ayerbe, Lamy, Tliba & Stulp, "Co-manipulation
//! with a library of virtual guiding fixtures", Autonomous Robots 2018): a library of
//! probabilistic guiding fixtures learnt from demonstrations, arbitrated by how likely the
//! robot's motion is under each. Here the library is the trained trajectory fixtures (towards E
//! and towards F, models/fixtures/), each giving at x_ee its expert g_k = N(μ_k, Σ_k) (V-A), and:
//!
//! ℓ_k = log N_⊥z(x_ee | μ_k, Σ_k)                     the pose's log-likelihood under fixture k,
//!                                                     marginalised over the insertion axis z
//! L_k ← L_k + (Δt / τ)(ℓ_k − L_k)                     evidence over the recent path (memory τ)
//! h_k = exp(L_k) / Σ_j exp(L_j)                       the arbitration weights (equal priors)
//! φ_k = clamp((e_k − x_ee) · d_k / L, 0, 1)            1 until L before the end e_k of path k
//!                                                     (d_k its final direction), 0 past it
//! w = Σ_k h_k φ_k K (μ_k ⊟ x_ee)                      each fixture a spring to its expert,
//!                                                     K without the insertion axis (z) row
//!
//! Ref. [2] scores the observed trajectory so far; the first-order filter of ℓ with memory τ is
//! our reading of it for an online loop (τ → 0: the current pose alone). The demonstrations end
//! 15 mm above the socket, where alignment begins; a spring along z to their last sample would
//! hold the plug above the socket, so, as the paper does for its visual fixture (VI-A(a)), the
//! insertion axis is left to the operator, and for the same reason the arbitration marginalises
//! it out: a plug descending into the socket leaves the demonstrations' end height, and with z
//! in the likelihood the fixture whose end is vaguest in z took over during every insertion
//! (measured: the plug, aligned within 1 mm over F, was pulled 10 mm towards E as it went down;
//! 0 of 3 inserted). A guide ends where its demonstrations end (φ_k): they end at the start of
//! the alignment, spread 5 mm laterally, their mean 0.7 mm from F's axis, so a spring to it
//! during the alignment held the plug off by about the socket's 0.7 mm tolerance and every
//! insertion jammed (0 of 3 again, with z marginalised); the library guides the approach and
//! leaves the alignment, which no demonstration covers, to the operator. L = 1 cm is ours. No
//! vision: the library
//! guides along demonstrated paths only, so it cannot know a connector the demonstrations did not
//! reach.

use nalgebra::{Matrix5, Matrix6, Vector5};
use serde::{Deserialize, Serialize};
use vfbench_controller::fixture::{bound_wrench, fixture_wrench_tangent, tangent_wrench_to_world, FixtureOutput};
use vfbench_controller::manifold::Pose;
use vfbench_controller::trajectory::TrajectoryFixture;
use vfbench_controller::ControllerError;
use vfbench_controller::Gaussian;

use super::{FixtureDesign, FixtureForces, FixtureInput, MAX_FIXTURE_FORCE_N, MAX_FIXTURE_TORQUE_NM};
use crate::ranges::{self, ConfigError};

/// At most this many fixtures in a library (fixed-size state in the loop).
pub const MAX_LIBRARY: usize = 4;

/// ref. [2]'s parameters (`trial.designs.likelihood_library`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct LibraryParams {
    /// τ: the memory of the likelihood filter (s). Assumption: 0.5 s, a few hundred
    /// millimetres of approach at the operator's speeds.
    pub memory_s: f64,
    /// L: a guide fades out over this distance before the end of its path (m).
    pub fade_m: f64,
    /// K of every fixture: the paper's trajectory fixture stiffness (the controller's default).
    pub k_translation_n_per_m: f64,
    /// … and its rotational stiffness (N·m/rad).
    pub k_rotation_nm_per_rad: f64,
}

impl Default for LibraryParams {
    fn default() -> Self {
        let k = vfbench_controller::ControllerParams::default().k_trajectory;
        LibraryParams { memory_s: 0.5, fade_m: 0.01, k_translation_n_per_m: k[(0, 0)], k_rotation_nm_per_rad: k[(3, 3)] }
    }
}

impl LibraryParams {
    /// Whether every parameter is in its range (`ranges.rs`).
    pub fn validate(&self) -> Result<(), ConfigError> {
        ranges::MEMORY_S.check(self.memory_s)?;
        ranges::FADE_M.check(self.fade_m)?;
        super::validate_stiffness("likelihood_library", self.k_translation_n_per_m, self.k_rotation_nm_per_rad)
    }
}

/// e and d of a path: its last sample's position and the unit direction from the one before
/// (straight down for a path of one sample or two coincident ones).
fn path_end(f: &TrajectoryFixture) -> (nalgebra::Vector3<f64>, nalgebra::Vector3<f64>) {
    let samples = f.samples();
    let Some(last) = samples.last() else { return (nalgebra::Vector3::zeros(), -nalgebra::Vector3::z()) };
    let end = last.mean.position;
    let direction = samples
        .len()
        .checked_sub(2)
        .and_then(|i| (end - samples[i].mean.position).try_normalize(1e-9))
        .unwrap_or_else(|| -nalgebra::Vector3::z());
    (end, direction)
}

/// φ: 1 at `to_end_m` ≥ L before the path's end, falling linearly to 0 at the end and past it
/// (a step at the end when L = 0).
pub fn guide_extent(to_end_m: f64, fade_m: f64) -> f64 {
    if fade_m > 0.0 {
        (to_end_m / fade_m).clamp(0.0, 1.0)
    } else if to_end_m > 0.0 {
        1.0
    } else {
        0.0
    }
}

/// The tangent index of the insertion axis (world z), left to the operator.
const INSERTION_AXIS: usize = 2;

/// log N_⊥z(x | μ, Σ): the Gaussian's log-density at x marginalised over the insertion axis,
/// −½ uᵀ Σ₅⁻¹ u − ½ log((2π)⁵ |Σ₅|) with u = Log_μ(x) and Σ₅ the covariance without z's row and
/// column (a Gaussian's marginal keeps the other rows and columns of its covariance).
pub fn lateral_log_density(g: &Gaussian, x: &Pose) -> Result<f64, ControllerError> {
    let u6 = g.mean.log(x);
    let keep = |i: usize| if i < INSERTION_AXIS { i } else { i + 1 };
    let u = Vector5::from_fn(|i, _| u6[keep(i)]);
    let cov = Matrix5::from_fn(|i, j| g.cov[(keep(i), keep(j))]);
    let chol = cov.cholesky().ok_or(ControllerError::NotPositiveDefinite("library density"))?;
    let maha = u.dot(&chol.solve(&u));
    let log_det = 2.0 * chol.l().diagonal().iter().map(|d| d.ln()).sum::<f64>();
    Ok(-0.5 * maha - 0.5 * (5.0 * (2.0 * std::f64::consts::PI).ln() + log_det))
}

/// ref. [2]: a library of trajectory fixtures weighted by the pose's likelihood under each.
pub struct LikelihoodLibrary<'f> {
    fixtures: [Option<&'f TrajectoryFixture>; MAX_LIBRARY],
    count: usize,
    /// e_k and d_k: each path's end and final direction (unit).
    ends: [(nalgebra::Vector3<f64>, nalgebra::Vector3<f64>); MAX_LIBRARY],
    fade_m: f64,
    memory_s: f64,
    k: Matrix6<f64>,
    /// L_k, None until the first tick.
    evidence: Option<[f64; MAX_LIBRARY]>,
    weights: [f64; MAX_LIBRARY],
}

impl<'f> LikelihoodLibrary<'f> {
    /// The library of `fixtures` with `params`, refused if out of range.
    pub fn new(fixtures: &[&'f TrajectoryFixture], params: &LibraryParams) -> Result<Self, ControllerError> {
        if fixtures.is_empty() || fixtures.len() > MAX_LIBRARY {
            return Err(ControllerError::InvalidParameter {
                name: "library",
                reason: format!("needs 1 to {MAX_LIBRARY} fixtures, got {}", fixtures.len()),
            });
        }
        params.validate().map_err(|e| ControllerError::InvalidParameter { name: "likelihood_library", reason: e.to_string() })?;
        let mut slots = [None; MAX_LIBRARY];
        let mut ends = [(nalgebra::Vector3::zeros(), -nalgebra::Vector3::z()); MAX_LIBRARY];
        for ((slot, end), f) in slots.iter_mut().zip(ends.iter_mut()).zip(fixtures) {
            *slot = Some(*f);
            *end = path_end(f);
        }
        let (t, r) = (params.k_translation_n_per_m, params.k_rotation_nm_per_rad);
        Ok(LikelihoodLibrary {
            fixtures: slots,
            count: fixtures.len(),
            ends,
            fade_m: params.fade_m,
            memory_s: params.memory_s,
            k: Matrix6::from_diagonal(&nalgebra::Vector6::new(t, t, 0.0, r, r, r)),
            evidence: None,
            weights: [0.0; MAX_LIBRARY],
        })
    }

    /// h_k after the last tick (zero beyond the library's size).
    pub fn weights(&self) -> &[f64] {
        &self.weights[..self.count]
    }
}

impl FixtureDesign for LikelihoodLibrary<'_> {
    fn tick(&mut self, input: &FixtureInput, _: Option<&mut Option<FixtureOutput>>) -> Result<FixtureForces, ControllerError> {
        let mut experts = [None; MAX_LIBRARY];
        let mut loglik = [f64::NEG_INFINITY; MAX_LIBRARY];
        for k in 0..self.count {
            let Some(fixture) = self.fixtures[k] else { continue };
            let g = fixture.expert(input.x_ee)?;
            loglik[k] = lateral_log_density(&g, input.x_ee)?;
            experts[k] = Some(g);
        }
        // L_k: the filtered log-likelihood (started at the first tick's values).
        let gain = if self.memory_s > 0.0 { (input.dt_s / self.memory_s).min(1.0) } else { 1.0 };
        let evidence = self.evidence.get_or_insert(loglik);
        for (l, new) in evidence[..self.count].iter_mut().zip(&loglik[..self.count]) {
            *l += gain * (new - *l);
        }
        // h = softmax(L), shifted by the maximum so that no weight underflows to 0/0.
        let top = evidence[..self.count].iter().copied().fold(f64::NEG_INFINITY, f64::max);
        if !top.is_finite() {
            return Err(ControllerError::NonFinite("the library's log-likelihoods"));
        }
        let n = self.count;
        let mut total = 0.0;
        for (h, l) in self.weights[..n].iter_mut().zip(&evidence[..n]) {
            *h = (l - top).exp();
            total += *h;
        }
        let mut w_tangent = nalgebra::Vector6::zeros();
        for ((h, expert), (end, direction)) in self.weights[..n].iter_mut().zip(&experts[..n]).zip(&self.ends[..n]) {
            *h /= total;
            if let Some(g) = expert {
                let phi = guide_extent((end - input.x_ee.position).dot(direction), self.fade_m);
                w_tangent += *h * phi * fixture_wrench_tangent(input.x_ee, &g.mean, &self.k);
            }
        }
        let mut w = tangent_wrench_to_world(input.x_ee, &w_tangent);
        if w.iter().any(|v| !v.is_finite()) {
            return Err(ControllerError::NonFinite("the library's wrench"));
        }
        bound_wrench(&mut w, MAX_FIXTURE_FORCE_N, MAX_FIXTURE_TORQUE_NM);
        let mut forces = super::no_forces();
        forces.wrench_world = w;
        forces.trajectory_n = w.fixed_rows::<3>(0).norm();
        Ok(forces)
    }

    fn trajectory(&self) -> Option<&TrajectoryFixture> {
        // The library's most likely fixture (recordings draw one).
        let best = (0..self.count).max_by(|&a, &b| self.weights[a].total_cmp(&self.weights[b])).unwrap_or(0);
        self.fixtures[best]
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use vfbench_controller::fixture::CheckedExperts;
    use vfbench_controller::manifold::{Cov6, Pose, Quat};
    use vfbench_controller::Gaussian;

    /// A straight fixture along x, `y` to the side, at height 0.1 m, 10 samples, isotropic σ.
    fn line(y: f64, sigma: f64) -> TrajectoryFixture {
        let samples = (0..10)
            .map(|i| {
                Gaussian::new(
                    Pose::new(nalgebra::Vector3::new(0.01 * i as f64, y, 0.1), Quat::IDENTITY),
                    Cov6::from_diagonal_element(sigma * sigma),
                )
            })
            .collect();
        TrajectoryFixture::from_samples(samples).expect("valid samples")
    }

    /// The marginal over z of N(x | μ, σ² I₆) by hand: the five other coordinates' independent
    /// normal log-densities.
    fn by_hand(x: &Pose, mu: &Pose, sigma: f64) -> f64 {
        let u = mu.log(x);
        [0, 1, 3, 4, 5].iter().map(|&i| -0.5 * (u[i] / sigma).powi(2) - 0.5 * (2.0 * std::f64::consts::PI * sigma * sigma).ln()).sum()
    }

    const STILL: nalgebra::Vector6<f64> = nalgebra::Vector6::new(0.0, 0.0, 0.0, 0.0, 0.0, 0.0);

    fn input<'a>(x: &'a Pose, experts: &'a CheckedExperts, dt_s: f64) -> FixtureInput<'a> {
        FixtureInput { t_s: 0.0, dt_s, x_ee: x, v_ee: &STILL, experts, x_expected: x, vision_target: None }
    }

    #[test]
    fn the_weights_are_the_softmax_of_the_lateral_pose_likelihoods() {
        // Memory 0: h_k ∝ N_⊥z(x | g_k(x)), computed here by hand from the fixtures' experts.
        let (sa, sb) = (0.01, 0.04);
        let (a, b) = (line(0.0, sa), line(0.02, sb));
        let params = LibraryParams { memory_s: 0.0, ..LibraryParams::default() };
        let mut library = LikelihoodLibrary::new(&[&a, &b], &params).expect("library");
        let experts = CheckedExperts::new();
        for (y, z) in [(-0.005, 0.1), (0.005, 0.09), (0.01, 0.1), (0.018, 0.06), (0.03, 0.1)] {
            let x = Pose::new(nalgebra::Vector3::new(0.043, y, z), Quat::IDENTITY);
            library.tick(&input(&x, &experts, 1e-3), None).expect("tick");
            let la = by_hand(&x, &a.expert(&x).unwrap().mean, sa);
            let lb = by_hand(&x, &b.expert(&x).unwrap().mean, sb);
            let ha = 1.0 / (1.0 + (lb - la).exp());
            assert!((library.weights()[0] - ha).abs() < 1e-9, "y {y} z {z}: {} vs {ha}", library.weights()[0]);
            assert!((library.weights().iter().sum::<f64>() - 1.0).abs() < 1e-12);
        }
        // The insertion axis does not arbitrate: going down 5 cm below a's path keeps a.
        let on_a = Pose::new(nalgebra::Vector3::new(0.05, 0.0005, 0.1), Quat::IDENTITY);
        library.tick(&input(&on_a, &experts, 1e-3), None).expect("tick");
        let before = library.weights()[0];
        let below = Pose::new(nalgebra::Vector3::new(0.05, 0.0005, 0.05), Quat::IDENTITY);
        let f = library.tick(&input(&below, &experts, 1e-3), None).expect("tick");
        assert!(before > 0.5 && (library.weights()[0] - before).abs() < 1e-9, "{before} vs {:?}", library.weights());
        // It pulls laterally onto the path and leaves z free.
        assert_eq!(f.wrench_world[2], 0.0, "{:?}", f.wrench_world);
        let off = Pose::new(nalgebra::Vector3::new(0.05, -0.003, 0.1), Quat::IDENTITY);
        let f = library.tick(&input(&off, &experts, 1e-3), None).expect("tick");
        assert!(f.wrench_world[1] > 0.0, "pulls back onto the path: {:?}", f.wrench_world);
    }

    #[test]
    fn with_memory_the_weights_follow_the_likelihoods_with_a_lag() {
        // σ 5 mm, 20 mm apart: at one path the other's log-likelihood is 8 lower.
        let (a, b) = (line(0.0, 0.005), line(0.02, 0.005));
        let mut library = LikelihoodLibrary::new(&[&a, &b], &LibraryParams::default()).expect("library");
        let experts = CheckedExperts::new();
        let near_a = Pose::new(nalgebra::Vector3::new(0.04, 0.0, 0.10), Quat::IDENTITY);
        let near_b = Pose::new(nalgebra::Vector3::new(0.04, 0.02, 0.10), Quat::IDENTITY);
        library.tick(&input(&near_a, &experts, 1e-3), None).unwrap();
        assert!(library.weights()[0] > 0.99);
        // One tick at b does not yet overturn 0.5 s of evidence for a; half a second does.
        library.tick(&input(&near_b, &experts, 1e-3), None).unwrap();
        assert!(library.weights()[0] > 0.99, "{:?}", library.weights());
        for _ in 0..2000 {
            library.tick(&input(&near_b, &experts, 1e-3), None).unwrap();
        }
        assert!(library.weights()[1] > 0.99, "{:?}", library.weights());
    }

    #[test]
    fn a_guide_fades_out_before_the_end_of_its_path() {
        // The line ends at x = 9 cm, heading +x; L = 1 cm.
        let a = line(0.0, 0.01);
        let mut library = LikelihoodLibrary::new(&[&a], &LibraryParams::default()).expect("library");
        let experts = CheckedExperts::new();
        let pull_at = |library: &mut LikelihoodLibrary, x: f64| {
            let off = Pose::new(nalgebra::Vector3::new(x, 0.002, 0.1), Quat::IDENTITY);
            library.tick(&input(&off, &experts, 1e-3), None).expect("tick").wrench_world[1]
        };
        let full = pull_at(&mut library, 0.07);
        assert!((full + 300.0 * 0.002).abs() < 1e-9, "300 N/m × 2 mm back onto the path: {full}");
        assert!((pull_at(&mut library, 0.085) - 0.5 * full).abs() < 1e-9, "half-way through the fade");
        assert_eq!(pull_at(&mut library, 0.09), 0.0);
        assert_eq!(pull_at(&mut library, 0.12), 0.0, "past the end");
        assert_eq!(guide_extent(-0.001, 0.0), 0.0);
        assert_eq!(guide_extent(0.001, 0.0), 1.0);
    }

    #[test]
    fn a_library_needs_fixtures_and_sane_parameters() {
        assert!(LikelihoodLibrary::new(&[], &LibraryParams::default()).is_err());
        let a = line(0.1, 0.01);
        assert!(LikelihoodLibrary::new(&[&a], &LibraryParams { memory_s: -1.0, ..LibraryParams::default() }).is_err());
    }
}
