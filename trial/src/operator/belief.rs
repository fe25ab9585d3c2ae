//! What the person believes of the plug's lateral offset from the socket during alignment, and
//! how sure they are that it is within the socket's capture range.
//!
//! The belief is an isotropic Gaussian over the offset o = plug − socket (world x, y):
//! o ~ N(m, s² I₂). It is a Kalman filter on a random walk (the textbook one, e.g. Thrun,
//! Burgard & Fox, *Probabilistic Robotics*, Table 3.1, with A = I, C = I):
//!
//! | event | formula | method |
//! |---|---|---|
//! | time passes (Δt) | s² ← s² + q Δt | [`AlignmentBelief::diffuse`] |
//! | own movement Δ with motor noise σ_u (efference copy) | m ← m + Δ, s² ← s² + σ_u² | [`AlignmentBelief::predict_move`] |
//! | a look z with noise σ_z | K = s² / (s² + σ_z²), m ← m + K (z − m), s² ← (1 − K) s² | [`AlignmentBelief::update`] |
//! | confidence of being within r | P(‖o‖ < r) | [`AlignmentBelief::p_within`], [`p_within_radius`] |

use nalgebra::Vector2;
use statrs::function::erf::erf;

/// The person's belief about the plug's lateral offset from the socket (m).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AlignmentBelief {
    mean_m: Vector2<f64>,
    var_m2: f64,
}

impl AlignmentBelief {
    /// A belief centred on zero offset with standard deviation `prior_sd_m`: the person aimed at
    /// the socket and knows how well they could see it when they aimed.
    pub fn new(prior_sd_m: f64) -> AlignmentBelief {
        AlignmentBelief { mean_m: Vector2::zeros(), var_m2: prior_sd_m * prior_sd_m }
    }

    /// The believed offset's mean (m).
    pub fn mean_m(&self) -> Vector2<f64> {
        self.mean_m
    }

    /// Its standard deviation (m).
    pub fn sd_m(&self) -> f64 {
        self.var_m2.sqrt()
    }

    /// Time passes: the offset may have drifted (tremor, the coupling, a fixture's pull),
    /// s² ← s² + q Δt with q in m²/s.
    pub fn diffuse(&mut self, q_m2_per_s: f64, dt_s: f64) {
        self.var_m2 += q_m2_per_s * dt_s.max(0.0);
    }

    /// The person moved the plug by `moved_m` (what they intended, known to them) with motor
    /// noise of standard deviation `motor_sd_m` per axis.
    pub fn predict_move(&mut self, moved_m: Vector2<f64>, motor_sd_m: f64) {
        self.mean_m += moved_m;
        self.var_m2 += motor_sd_m * motor_sd_m;
    }

    /// A look: the offset measured as `measured_m` with noise of standard deviation
    /// `measurement_sd_m` per axis.
    ///
    /// ```
    /// # use vfbench_trial::operator::belief::AlignmentBelief;
    /// # use nalgebra::Vector2;
    /// let mut b = AlignmentBelief::new(1e-3);
    /// b.update(Vector2::new(2e-3, 0.0), 1e-3);
    /// // Equal variances: the posterior mean is halfway, the variance halves.
    /// assert!((b.mean_m().x - 1e-3).abs() < 1e-15);
    /// assert!((b.sd_m() - 1e-3 / 2f64.sqrt()).abs() < 1e-15);
    /// ```
    pub fn update(&mut self, measured_m: Vector2<f64>, measurement_sd_m: f64) {
        let r = measurement_sd_m * measurement_sd_m;
        if r.is_nan() || r <= 0.0 || r.is_infinite() {
            // A perfect look (it cannot be with the sampled parameters): the offset is known.
            self.mean_m = measured_m;
            self.var_m2 = 0.0;
            return;
        }
        let k = self.var_m2 / (self.var_m2 + r);
        self.mean_m += (measured_m - self.mean_m) * k;
        self.var_m2 *= 1.0 - k;
    }

    /// P(‖o‖ < r) under the belief.
    pub fn p_within(&self, radius_m: f64) -> f64 {
        p_within_radius(self.mean_m.norm(), self.sd_m(), radius_m)
    }
}

/// Φ(x), the standard normal distribution function.
fn normal_cdf(x: f64) -> f64 {
    0.5 * (1.0 + erf(x / std::f64::consts::SQRT_2))
}

/// P(‖X‖ < r) for X ~ N(μ, s² I₂) with ‖μ‖ = `mean_dist`: one minus Marcum's Q₁(‖μ‖/s, r/s).
///
/// With μ on the x axis, P = ∫_{−r}^{r} φ((x − ‖μ‖)/s)/s · (2Φ(√(r² − x²)/s) − 1) dx. Computed
/// with x = r sin θ (so the chord √(r² − x²) = r cos θ is smooth) by Simpson's rule over the part
/// of the disc within 9 s of the mean (the rest weighs < 1e-18). At μ = 0 it is
/// 1 − exp(−r²/(2s²)) (tested, and against Monte Carlo).
pub fn p_within_radius(mean_dist: f64, sd: f64, radius: f64) -> f64 {
    if radius.is_nan() || radius <= 0.0 || !mean_dist.is_finite() || !sd.is_finite() || !radius.is_finite() {
        return 0.0;
    }
    if sd <= radius * 1e-9 {
        return if mean_dist < radius { 1.0 } else { 0.0 };
    }
    let lo = (mean_dist - 9.0 * sd).max(-radius);
    let hi = (mean_dist + 9.0 * sd).min(radius);
    if lo >= hi {
        return 0.0;
    }
    let (t0, t1) = ((lo / radius).clamp(-1.0, 1.0).asin(), (hi / radius).clamp(-1.0, 1.0).asin());
    const N: usize = 128;
    let h = (t1 - t0) / N as f64;
    let f = |theta: f64| {
        let (x, chord) = (radius * theta.sin(), radius * theta.cos());
        let u = (x - mean_dist) / sd;
        let density = (-0.5 * u * u).exp() / (sd * (2.0 * std::f64::consts::PI).sqrt());
        density * (2.0 * normal_cdf(chord / sd) - 1.0) * chord
    };
    let mut sum = f(t0) + f(t1);
    for i in 1..N {
        sum += f(t0 + i as f64 * h) * if i % 2 == 1 { 4.0 } else { 2.0 };
    }
    (sum * h / 3.0).clamp(0.0, 1.0)
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};

    #[test]
    fn centred_disc_probability_is_the_rayleigh_distribution() {
        for &(s, r) in &[(1.0f64, 0.1f64), (1.0, 1.0), (0.3, 0.7), (1e-3, 7e-4), (2.0, 9.0)] {
            let want = 1.0 - (-(r * r) / (2.0 * s * s)).exp();
            let got = p_within_radius(0.0, s, r);
            assert!((got - want).abs() < 1e-7, "s {s} r {r}: {got} vs {want}");
        }
    }

    #[test]
    fn off_centre_disc_probability_matches_monte_carlo() {
        // Reference: 400 000 draws of N(μ, s²I₂) per case (binomial SD ≤ 8e-4).
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
        for &(mu, s, r) in &[(0.5, 1.0, 1.0), (2.0, 0.5, 1.0), (0.7e-3, 0.3e-3, 0.7e-3), (0.1, 0.01, 0.7)] {
            let n = 400_000;
            let mut inside = 0;
            for _ in 0..n {
                let x: f64 = mu + s * rng.sample::<f64, _>(rand_distr::StandardNormal);
                let y: f64 = s * rng.sample::<f64, _>(rand_distr::StandardNormal);
                inside += (x * x + y * y < r * r) as u32;
            }
            let mc = inside as f64 / n as f64;
            let got = p_within_radius(mu, s, r);
            assert!((got - mc).abs() < 4e-3, "μ {mu} s {s} r {r}: {got} vs Monte Carlo {mc}");
        }
    }

    #[test]
    fn degenerate_inputs_are_safe() {
        assert_eq!(p_within_radius(0.1, 0.0, 0.7), 1.0);
        assert_eq!(p_within_radius(0.9, 0.0, 0.7), 0.0);
        assert_eq!(p_within_radius(f64::NAN, 1.0, 0.7), 0.0);
        assert_eq!(p_within_radius(0.0, 1.0, 0.0), 0.0);
        assert_eq!(p_within_radius(100.0, 1.0, 0.7), 0.0);
    }

    #[test]
    fn repeated_looks_shrink_the_belief_like_an_average() {
        // n looks of σ on a prior that knows nothing: s² → σ²/n.
        let mut b = AlignmentBelief::new(1e3);
        for _ in 0..9 {
            b.update(Vector2::new(1e-3, -1e-3), 0.9e-3);
        }
        assert!((b.sd_m() - 0.3e-3).abs() < 1e-9, "{}", b.sd_m());
        assert!((b.mean_m() - Vector2::new(1e-3, -1e-3)).norm() < 1e-9);
        b.predict_move(Vector2::new(-1e-3, 1e-3), 0.4e-3);
        assert!(b.mean_m().norm() < 1e-9);
        assert!((b.sd_m() - 0.5e-3).abs() < 1e-9);
        b.diffuse(1e-8, 2.0);
        assert!((b.sd_m() - (0.25e-6f64 + 2e-8).sqrt()).abs() < 1e-9);
    }
}
