//! ref. [2] (Raiola, Restrepo, Chevalier, Rodriguez-Ayerbe, Lamy, Tliba & Stulp, "Co-manipulation
//! with a library of virtual guiding fixtures", Autonomous Robots 2018): a library of
//! probabilistic guiding fixtures learnt from demonstrations, arbitrated by how likely the
//! robot's motion is under each. Here the library is the trained trajectory fixtures (towards E
//! and towards F, models/fixtures/), each giving at x_ee its expert g_k = N(μ_k, Σ_k) (V-A), and:
//!
//! ℓ_k = log N(x_ee | μ_k, Σ_k)                        the pose's log-likelihood under fixture k
//! L_k ← L_k + (Δt / τ)(ℓ_k − L_k)                     evidence over the recent path (memory τ)
//! h_k = exp(L_k) / Σ_j exp(L_j)                       the arbitration weights (equal priors)
//! w = Σ_k h_k K (μ_k ⊟ x_ee)                          each fixture a spring to its expert,
//!                                                     K without the insertion axis (z) row
//!
//! Ref. [2] scores the observed trajectory so far; the first-order filter of ℓ with memory τ is
//! our reading of it for an online loop (τ → 0: the current pose alone). The demonstrations end
//! 15 mm above the socket, where alignment begins; a spring along z to their last sample would
//! hold the plug above the socket, so, as the paper does for its visual fixture (VI-A(a)), the
//! insertion axis is left to the operator. No vision: the library
//! guides along demonstrated paths only, so it cannot know a connector the demonstrations did not
//! reach.

use nalgebra::Matrix6;
use serde::{Deserialize, Serialize};
use vfbench_controller::fixture::{bound_wrench, fixture_wrench_tangent, tangent_wrench_to_world, FixtureOutput};
use vfbench_controller::trajectory::TrajectoryFixture;
use vfbench_controller::ControllerError;

use super::FixtureDesign;
use crate::condition::{FixtureForces, FixtureInput, MAX_FIXTURE_FORCE_N, MAX_FIXTURE_TORQUE_NM};

/// At most this many fixtures in a library (fixed-size state in the loop).
pub const MAX_LIBRARY: usize = 4;

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct LibraryParams {
    /// τ: the memory of the likelihood filter (s). Assumption: 0.5 s, a few hundred
    /// millimetres of approach at the operator's speeds.
    pub memory_s: f64,
    /// K of every fixture: the paper's trajectory fixture stiffness (the controller's default).
    pub k_translation_n_per_m: f64,
    pub k_rotation_nm_per_rad: f64,
}

impl Default for LibraryParams {
    fn default() -> Self {
        let k = vfbench_controller::ControllerParams::default().k_trajectory;
        LibraryParams { memory_s: 0.5, k_translation_n_per_m: k[(0, 0)], k_rotation_nm_per_rad: k[(3, 3)] }
    }
}

impl LibraryParams {
    pub fn validate(&self) -> Result<(), String> {
        let ok = |v: f64, max: f64| v.is_finite() && v > 0.0 && v <= max;
        if !(self.memory_s.is_finite() && self.memory_s >= 0.0 && self.memory_s <= 60.0) {
            return Err(format!("designs.likelihood_library.memory_s must be within [0, 60] s, got {}", self.memory_s));
        }
        if !(ok(self.k_translation_n_per_m, 1e5) && ok(self.k_rotation_nm_per_rad, 1e3)) {
            return Err(format!(
                "designs.likelihood_library: k_translation_n_per_m must be within (0, 1e5] N/m and k_rotation_nm_per_rad within (0, 1e3] N·m/rad, got {} and {}",
                self.k_translation_n_per_m, self.k_rotation_nm_per_rad
            ));
        }
        Ok(())
    }
}

pub struct LikelihoodLibrary<'f> {
    fixtures: [Option<&'f TrajectoryFixture>; MAX_LIBRARY],
    count: usize,
    memory_s: f64,
    k: Matrix6<f64>,
    /// L_k, None until the first tick.
    evidence: Option<[f64; MAX_LIBRARY]>,
    weights: [f64; MAX_LIBRARY],
}

impl<'f> LikelihoodLibrary<'f> {
    pub fn new(fixtures: &[&'f TrajectoryFixture], params: &LibraryParams) -> Result<Self, ControllerError> {
        if fixtures.is_empty() || fixtures.len() > MAX_LIBRARY {
            return Err(ControllerError::InvalidParameter {
                name: "library",
                reason: format!("needs 1 to {MAX_LIBRARY} fixtures, got {}", fixtures.len()),
            });
        }
        params.validate().map_err(|reason| ControllerError::InvalidParameter { name: "likelihood_library", reason })?;
        let mut slots = [None; MAX_LIBRARY];
        for (slot, f) in slots.iter_mut().zip(fixtures) {
            *slot = Some(*f);
        }
        let (t, r) = (params.k_translation_n_per_m, params.k_rotation_nm_per_rad);
        Ok(LikelihoodLibrary {
            fixtures: slots,
            count: fixtures.len(),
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
            loglik[k] = g.log_density(input.x_ee)?;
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
        for (h, expert) in self.weights[..n].iter_mut().zip(&experts[..n]) {
            *h /= total;
            if let Some(g) = expert {
                w_tangent += *h * fixture_wrench_tangent(input.x_ee, &g.mean, &self.k);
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

    /// A straight fixture along x at height z, 10 samples, isotropic σ.
    fn line(z: f64, sigma: f64) -> TrajectoryFixture {
        let samples = (0..10)
            .map(|i| {
                Gaussian::new(
                    Pose::new(nalgebra::Vector3::new(0.01 * i as f64, 0.0, z), Quat::IDENTITY),
                    Cov6::from_diagonal_element(sigma * sigma),
                )
            })
            .collect();
        TrajectoryFixture::from_samples(samples).expect("valid samples")
    }

    const STILL: nalgebra::Vector6<f64> = nalgebra::Vector6::new(0.0, 0.0, 0.0, 0.0, 0.0, 0.0);

    fn input<'a>(x: &'a Pose, experts: &'a CheckedExperts, dt_s: f64) -> FixtureInput<'a> {
        FixtureInput { t_s: 0.0, dt_s, x_ee: x, v_ee: &STILL, experts, x_expected: x, vision_target: None }
    }

    #[test]
    fn the_weights_are_the_softmax_of_the_pose_likelihoods() {
        // Memory 0: h_k ∝ N(x | g_k(x)), computed here from the fixtures' experts independently.
        let (a, b) = (line(0.10, 0.01), line(0.12, 0.04));
        let params = LibraryParams { memory_s: 0.0, ..LibraryParams::default() };
        let mut library = LikelihoodLibrary::new(&[&a, &b], &params).expect("library");
        let experts = CheckedExperts::new();
        for z in [0.095, 0.105, 0.11, 0.118, 0.13] {
            let x = Pose::new(nalgebra::Vector3::new(0.043, 0.002, z), Quat::IDENTITY);
            library.tick(&input(&x, &experts, 1e-3), None).expect("tick");
            let la = a.expert(&x).unwrap().log_density(&x).unwrap();
            let lb = b.expert(&x).unwrap().log_density(&x).unwrap();
            let ha = 1.0 / (1.0 + (lb - la).exp());
            assert!((library.weights()[0] - ha).abs() < 1e-12, "z {z}: {} vs {ha}", library.weights()[0]);
            assert!((library.weights().iter().sum::<f64>() - 1.0).abs() < 1e-12);
        }
        // On a fixture's path its weight dominates and the wrench pulls onto it.
        let x = Pose::new(nalgebra::Vector3::new(0.05, 0.0, 0.1005), Quat::IDENTITY);
        let f = library.tick(&input(&x, &experts, 1e-3), None).expect("tick");
        assert!(library.weights()[0] > 0.99, "{:?}", library.weights());
        // It pulls laterally onto the path (x = 5 mm further along, y on it) and leaves z free.
        assert_eq!(f.wrench_world[2], 0.0, "{:?}", f.wrench_world);
        let off = Pose::new(nalgebra::Vector3::new(0.05, 0.003, 0.1), Quat::IDENTITY);
        let f = library.tick(&input(&off, &experts, 1e-3), None).expect("tick");
        assert!(f.wrench_world[1] < 0.0, "pulls back onto the path: {:?}", f.wrench_world);
    }

    #[test]
    fn with_memory_the_weights_follow_the_likelihoods_with_a_lag() {
        // σ 5 mm, 20 mm apart: at one path the other's log-likelihood is 8 lower.
        let (a, b) = (line(0.10, 0.005), line(0.12, 0.005));
        let mut library = LikelihoodLibrary::new(&[&a, &b], &LibraryParams::default()).expect("library");
        let experts = CheckedExperts::new();
        let near_a = Pose::new(nalgebra::Vector3::new(0.04, 0.0, 0.10), Quat::IDENTITY);
        let near_b = Pose::new(nalgebra::Vector3::new(0.04, 0.0, 0.12), Quat::IDENTITY);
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
    fn a_library_needs_fixtures_and_sane_parameters() {
        assert!(LikelihoodLibrary::new(&[], &LibraryParams::default()).is_err());
        let a = line(0.1, 0.01);
        assert!(LikelihoodLibrary::new(&[&a], &LibraryParams { memory_s: -1.0, ..LibraryParams::default() }).is_err());
    }
}
