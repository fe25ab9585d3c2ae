//! The circle S¹ and the sphere S² with their exponential and logarithmic maps (the follow-up's
//! Section III-A; the maps of Zeestraten et al. and of Calinon's RCFS).
//!
//! | math | item |
//! |---|---|
//! | S¹ ∋ a = (cos φ, sin φ); Exp_a(u) = a rotated by u | [`Circle::exp`] |
//! | Log_a(b) = atan2(a × b, a · b) ∈ (−π, π] | [`Circle::log`] |
//! | S² ∋ p, ‖p‖ = 1; Exp_p(v) = cos‖v‖ p + sin‖v‖ v/‖v‖ (v ⊥ p) | [`sphere_exp`] |
//! | Log_p(q) = acos(p · q) (q − (p · q) p)/‖q − (p · q) p‖ | [`sphere_log`] |
//!
//! Log_p(−p) is not unique on S²; [`sphere_log`] returns zero there (a documented choice: no
//! direction is better than another). On S¹, Log_a(−a) = π.

use nalgebra::Vector3;

/// A point of S¹: a unit complex number (cos φ, sin φ).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Circle {
    /// cos φ.
    pub cos: f64,
    /// sin φ.
    pub sin: f64,
}

impl Circle {
    /// The point at angle φ (rad).
    pub fn from_angle(phi: f64) -> Circle {
        let (sin, cos) = phi.sin_cos();
        Circle { cos, sin }
    }

    /// From a complex number, normalised (zero or non-finite: the angle 0).
    pub fn new(cos: f64, sin: f64) -> Circle {
        let n = cos.hypot(sin);
        if n.is_finite() && n > 0.0 {
            Circle { cos: cos / n, sin: sin / n }
        } else {
            Circle { cos: 1.0, sin: 0.0 }
        }
    }

    /// φ ∈ (−π, π].
    pub fn angle(&self) -> f64 {
        self.sin.atan2(self.cos)
    }

    /// Exp_a(u): a turned by u radians.
    pub fn exp(&self, u: f64) -> Circle {
        let (s, c) = u.sin_cos();
        Circle { cos: self.cos * c - self.sin * s, sin: self.sin * c + self.cos * s }
    }

    /// Log_a(b) ∈ (−π, π]: the signed angle from a to b.
    pub fn log(&self, b: &Circle) -> f64 {
        let cross = self.cos * b.sin - self.sin * b.cos;
        let dot = self.cos * b.cos + self.sin * b.sin;
        cross.atan2(dot)
    }
}

/// Exp_p(v) on S² for a tangent v ⊥ p (its component along p is dropped first).
pub fn sphere_exp(p: &Vector3<f64>, v: &Vector3<f64>) -> Vector3<f64> {
    let v = v - p * p.dot(v);
    let n = v.norm();
    if n < 1e-300 {
        return *p;
    }
    (p * n.cos() + v * (n.sin() / n)).normalize()
}

/// Log_p(q) on S² (zero at q = p and at the antipode).
pub fn sphere_log(p: &Vector3<f64>, q: &Vector3<f64>) -> Vector3<f64> {
    let dot = p.dot(q).clamp(-1.0, 1.0);
    let perp = q - p * dot;
    let n = perp.norm();
    if n < 1e-300 {
        return Vector3::zeros();
    }
    perp * (n.atan2(dot) / n)
}
