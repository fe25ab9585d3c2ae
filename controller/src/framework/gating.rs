//! Geometry-aware gating of the visual-servoing experts (the follow-up's Section VII-A and
//! VII-B, (39), (40), and Appendix G, (62)–(67)), on tangent vectors u = Log_{x_ee}(μ_m) of any
//! of the manifolds (their first entries position or angle DoFs, their last three rotation).
//!
//! | equation | item |
//! |---|---|
//! | h_m = exp(−½ d_L(x_ee, μ_m)) + γ, L = diag(l⁻²) (39) | [`gate`] |
//! | L_dead = diag(l_dead⁻²), r = √(uᵀ L_dead u), d = u / r (62)–(64) | [`dead_zone_log`] |
//! | r_crop = min(r, r_dead); d′_j = d_j where l_dead,j > 0, else 0 (65)–(66) | [`dead_zone_log`] |
//! | Log′ = u − r_crop d′ (67) | [`dead_zone_log`] |
//! | h_{M+1} = 1 − exp(−½ d′_{L_add}(x_ee, μ)) (40) | [`additional_expert_gate`] |
//!
//! A length of 0 in l_dead leaves that DoF out of the dead zone (66) and out of r; a length of
//! 0 in l (39) or l_add (40) is refused by giving that DoF no weight (its term is skipped), a
//! documented safe reading of an infinite precision that the printed equations leave open.
//!
//! On M1 these are the RA-L paper's MoE gating (8) with its dead zone (17) and its
//! initialization expert (18) (`crate::moe`), with l_dead = (1, 1, 0, 0, 0, 0) m and
//! r_dead = 5 mm, and l_add = λ^−½ on the positions behind a dead zone on all three:
//! `controller/tests/geometric_gating.rs` shows it on random poses.

use nalgebra::Vector6;

/// uᵀ diag(l⁻²) u over the DoFs whose length is positive and finite.
fn weighted_squared(u: &Vector6<f64>, lengths: &Vector6<f64>) -> f64 {
    u.iter().zip(lengths.iter()).filter(|(_, l)| l.is_finite() && **l > 0.0).map(|(v, l)| (v / l) * (v / l)).sum()
}

/// (39): the expert's gate at tangent distance u, with per-DoF lengths and the floor γ.
pub fn gate(u: &Vector6<f64>, lengths: &Vector6<f64>, gamma: f64) -> f64 {
    (-0.5 * weighted_squared(u, lengths)).exp() + gamma
}

/// (62)–(67): the logarithm with a dead zone of radius r_dead (in the l_dead-weighted metric).
pub fn dead_zone_log(u: &Vector6<f64>, dead_lengths: &Vector6<f64>, dead_radius: f64) -> Vector6<f64> {
    let r = weighted_squared(u, dead_lengths).sqrt();
    if !(r > 0.0 && r.is_finite()) {
        return *u;
    }
    let r_crop = r.min(dead_radius.max(0.0));
    let mut out = *u;
    for j in 0..6 {
        if dead_lengths[j].is_finite() && dead_lengths[j] > 0.0 {
            out[j] -= r_crop * u[j] / r;
        }
    }
    out
}

/// (40): the additional expert's gate from the dead-zoned logarithm toward the expected target.
pub fn additional_expert_gate(u_dead: &Vector6<f64>, add_lengths: &Vector6<f64>) -> f64 {
    1.0 - (-0.5 * weighted_squared(u_dead, add_lengths)).exp()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_dead_zone_clears_inside_its_radius_and_shortens_outside() {
        let l = Vector6::new(0.01, 0.01, 0.0, 0.0, 0.0, 0.0);
        // 5 mm off in x with l = 1 cm: r = 0.5 < r_dead = 1: inside, x cleared, z untouched.
        let u = Vector6::new(0.005, 0.0, 0.02, 0.0, 0.0, 0.1);
        let d = dead_zone_log(&u, &l, 1.0);
        assert!(d[0].abs() < 1e-15 && d[2] == 0.02 && d[5] == 0.1);
        // 30 mm off: r = 3, the x entry shortened by r_dead / r = 1/3.
        let u = Vector6::new(0.03, 0.0, 0.0, 0.0, 0.0, 0.0);
        assert!((dead_zone_log(&u, &l, 1.0)[0] - 0.02).abs() < 1e-15);
    }

    #[test]
    fn the_gate_is_one_plus_gamma_at_the_expert_and_gamma_far_away() {
        let l = Vector6::new(0.06, 0.06, 0.06, 0.2, 0.2, 0.2);
        assert_eq!(gate(&Vector6::zeros(), &l, 1e-20), 1.0 + 1e-20);
        assert!((gate(&Vector6::new(10.0, 0.0, 0.0, 0.0, 0.0, 0.0), &l, 1e-20) - 1e-20).abs() < 1e-30);
        // One length away on x: e^(−1/2).
        assert!((gate(&Vector6::new(0.06, 0.0, 0.0, 0.0, 0.0, 0.0), &l, 0.0) - (-0.5f64).exp()).abs() < 1e-15);
        assert!((additional_expert_gate(&Vector6::new(0.06, 0.0, 0.0, 0.0, 0.0, 0.0), &l) - (1.0 - (-0.5f64).exp())).abs() < 1e-15);
    }
}
