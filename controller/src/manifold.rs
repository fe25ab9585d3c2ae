//! The manifold R³ × S³ with the conventions of Zeestraten et al. 2017 (the paper's ref. [21]).
//!
//! | math | method |
//! |---|---|
//! | q = [w, x, y, z], Hamilton product q ⊗ p | [`Quat`], `q * p` |
//! | Exp_e(u) = [cos‖u‖, sin‖u‖ · u/‖u‖] (tangent = axis × **half** angle) | [`Quat::exp`] |
//! | Log_e(q) = acos*(w) · v/‖v‖, acos*(w) = acos(w) − π if w < 0 | [`Quat::log`] |
//! | Log_g(x) = Log_e(g⁻¹ x), Exp_g(u) = g ⊗ Exp_e(u) | [`Pose::log`], [`Pose::exp`] |
//! | A_g→h = Eᵀ Q(h)ᵀ R∥ Q(g) E (parallel transport) | [`transport`], [`transport_cov`] |
//!
//! The wrap of acos* (footnote 1 of the paper) makes Log_q(−q) = 0: q and −q are the same
//! rotation and the same point of the tangent coordinates. As a consequence Exp_g(Log_g(x)) is x
//! or −x, never a different rotation.
//!
//! A pose tangent vector is [dp (3, world frame); r (3, local to the base, half angle)].

use nalgebra::{Matrix3, Matrix4, Matrix6, SMatrix, UnitQuaternion, Vector3, Vector4, Vector6};

/// Tangent vector of R³ × S³: [dp; r].
pub type Tangent = Vector6<f64>;
/// Covariance (or any 6×6 matrix) in a tangent space of R³ × S³.
pub type Cov6 = Matrix6<f64>;

/// A unit quaternion [w, x, y, z] with the Hamilton product.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Quat {
    /// Real part.
    pub w: f64,
    /// i part.
    pub x: f64,
    /// j part.
    pub y: f64,
    /// k part.
    pub z: f64,
}

impl Quat {
    /// The identity rotation.
    pub const IDENTITY: Quat = Quat { w: 1.0, x: 0.0, y: 0.0, z: 0.0 };

    /// From components; normalises (a zero or non-finite input gives the identity).
    pub fn new(w: f64, x: f64, y: f64, z: f64) -> Quat {
        let n = (w * w + x * x + y * y + z * z).sqrt();
        if !(n.is_finite() && n > 0.0) {
            return Quat::IDENTITY;
        }
        Quat { w: w / n, x: x / n, y: y / n, z: z / n }
    }
    /// Rotation by `angle_rad` about the unit axis.
    pub fn from_axis_angle(axis: &Vector3<f64>, angle_rad: f64) -> Quat {
        let n = axis.norm();
        if n == 0.0 {
            return Quat::IDENTITY;
        }
        let (s, c) = (0.5 * angle_rad).sin_cos();
        Quat::new(c, s * axis.x / n, s * axis.y / n, s * axis.z / n)
    }
    /// [w, x, y, z].
    pub fn as_vector(&self) -> Vector4<f64> {
        Vector4::new(self.w, self.x, self.y, self.z)
    }
    /// From [w, x, y, z]; normalises like [`Quat::new`].
    pub fn from_vector(v: &Vector4<f64>) -> Quat {
        Quat::new(v[0], v[1], v[2], v[3])
    }
    /// The vector part [x, y, z].
    pub fn vec(&self) -> Vector3<f64> {
        Vector3::new(self.x, self.y, self.z)
    }
    /// q* = [w, −x, −y, −z].
    pub fn conj(&self) -> Quat {
        Quat { w: self.w, x: -self.x, y: -self.y, z: -self.z }
    }
    /// The inverse of a unit quaternion (its conjugate).
    pub fn inv(&self) -> Quat {
        self.conj()
    }
    /// −q (the same rotation).
    pub fn neg(&self) -> Quat {
        Quat { w: -self.w, x: -self.x, y: -self.y, z: -self.z }
    }
    /// The 4-vector dot product (|q · p| = 1 for the same rotation).
    pub fn dot(&self, o: &Quat) -> f64 {
        self.w * o.w + self.x * o.x + self.y * o.y + self.z * o.z
    }
    /// Whether every component is finite.
    pub fn is_finite(&self) -> bool {
        self.w.is_finite() && self.x.is_finite() && self.y.is_finite() && self.z.is_finite()
    }
    /// ‖q‖ (1 for a rotation).
    pub fn norm(&self) -> f64 {
        (self.w * self.w + self.x * self.x + self.y * self.y + self.z * self.z).sqrt()
    }
    /// Q(q): the matrix of left multiplication, q ⊗ p = Q(q) p.
    pub fn left_matrix(&self) -> Matrix4<f64> {
        let (w, x, y, z) = (self.w, self.x, self.y, self.z);
        Matrix4::new(w, -x, -y, -z, x, w, -z, y, y, z, w, -x, z, -y, x, w)
    }
    /// Exp_e(u) = [cos‖u‖, sin‖u‖ · u/‖u‖].
    pub fn exp(u: &Vector3<f64>) -> Quat {
        let n = u.norm();
        if n < 1e-12 {
            // sin(n)/n → 1; renormalisation keeps it on S³.
            return Quat::new(1.0, u.x, u.y, u.z);
        }
        let s = n.sin() / n;
        Quat { w: n.cos(), x: s * u.x, y: s * u.y, z: s * u.z }
    }
    /// Log_e(q) = acos*(w) · v/‖v‖ with the wrap at a full rotation, so Log_e(−q) = Log_e(q) and
    /// Log_e(±1) = 0. Uses atan2 for accuracy near the identity; no NaN for any unit input.
    pub fn log(&self) -> Vector3<f64> {
        let v = self.vec();
        let nv = v.norm();
        if nv < 1e-12 {
            // θ/‖v‖ → 1/w on both branches.
            return if self.w.abs() > 0.0 { v / self.w } else { Vector3::zeros() };
        }
        let mut theta = nv.atan2(self.w);
        if self.w < 0.0 {
            theta -= std::f64::consts::PI;
        }
        v * (theta / nv)
    }
    /// The rotation matrix of q.
    pub fn to_rotation_matrix(&self) -> Matrix3<f64> {
        self.to_nalgebra().to_rotation_matrix().into_inner()
    }
    /// q v q*: `v` rotated by q.
    pub fn rotate(&self, v: &Vector3<f64>) -> Vector3<f64> {
        self.to_nalgebra() * v
    }
    /// As nalgebra's unit quaternion (no renormalisation).
    pub fn to_nalgebra(&self) -> UnitQuaternion<f64> {
        UnitQuaternion::new_unchecked(nalgebra::Quaternion::new(self.w, self.x, self.y, self.z))
    }
    /// From nalgebra's unit quaternion.
    pub fn from_nalgebra(q: &UnitQuaternion<f64>) -> Quat {
        Quat::new(q.w, q.i, q.j, q.k)
    }
    /// Angle of the rotation (rad, in [0, π]), the same for q and −q.
    pub fn angle(&self) -> f64 {
        2.0 * self.log().norm()
    }
}

impl std::ops::Mul for Quat {
    type Output = Quat;
    /// The Hamilton product.
    fn mul(self, p: Quat) -> Quat {
        Quat {
            w: self.w * p.w - self.x * p.x - self.y * p.y - self.z * p.z,
            x: self.w * p.x + self.x * p.w + self.y * p.z - self.z * p.y,
            y: self.w * p.y - self.x * p.z + self.y * p.w + self.z * p.x,
            z: self.w * p.z + self.x * p.y - self.y * p.x + self.z * p.w,
        }
    }
}

/// A pose x = (p ∈ R³, q ∈ S³), both in the world frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Pose {
    /// p (m, world frame).
    pub position: Vector3<f64>,
    /// q.
    pub rotation: Quat,
}

impl Pose {
    /// p = 0, q = identity.
    pub const IDENTITY: Pose = Pose { position: Vector3::new(0.0, 0.0, 0.0), rotation: Quat::IDENTITY };

    /// (p, q), unchecked.
    pub fn new(position: Vector3<f64>, rotation: Quat) -> Pose {
        Pose { position, rotation }
    }
    /// Whether every number is finite.
    pub fn is_finite(&self) -> bool {
        self.position.iter().all(|v| v.is_finite()) && self.rotation.is_finite()
    }
    /// Log_self(x) = [x.p − self.p; Log_e(self.q⁻¹ ⊗ x.q)].
    pub fn log(&self, x: &Pose) -> Tangent {
        let dp = x.position - self.position;
        let r = (self.rotation.inv() * x.rotation).log();
        Tangent::new(dp.x, dp.y, dp.z, r.x, r.y, r.z)
    }
    /// Exp_self(u) = [self.p + u_p; self.q ⊗ Exp_e(u_r)].
    pub fn exp(&self, u: &Tangent) -> Pose {
        let dp = Vector3::new(u[0], u[1], u[2]);
        let r = Vector3::new(u[3], u[4], u[5]);
        Pose { position: self.position + dp, rotation: self.rotation * Quat::exp(&r) }
    }
    /// Composition self ∘ other (rigid transform product).
    pub fn compose(&self, other: &Pose) -> Pose {
        Pose { position: self.position + self.rotation.rotate(&other.position), rotation: self.rotation * other.rotation }
    }
    /// x⁻¹ = (−q⁻¹ p, q⁻¹).
    pub fn inverse(&self) -> Pose {
        let qi = self.rotation.inv();
        Pose { position: -qi.rotate(&self.position), rotation: qi }
    }
    /// The physical displacement of a tangent vector at this base: [dp; full-angle rotation
    /// vector in the world frame] = [dp; 2 R(q) r]. This is the one place where the half-angle,
    /// base-local rotation coordinates become a world-frame torque direction.
    pub fn tangent_to_world_twist(&self, u: &Tangent) -> Vector6<f64> {
        let r = Vector3::new(u[3], u[4], u[5]);
        let w = self.rotation.rotate(&(2.0 * r));
        Vector6::new(u[0], u[1], u[2], w.x, w.y, w.z)
    }
    /// The matrix T of [`Pose::tangent_to_world_twist`]: twist = T u, T = diag(I, 2R(q)).
    pub fn tangent_to_world_matrix(&self) -> Matrix6<f64> {
        let mut t = Matrix6::identity();
        t.fixed_view_mut::<3, 3>(3, 3).copy_from(&(2.0 * self.rotation.to_rotation_matrix()));
        t
    }
}

/// The 3×3 parallel transport of S³ tangent coordinates from T_g to T_h (ref. [21]):
/// A = Eᵀ Q(h)ᵀ R∥ Q(g) E with R∥ = I₄ − sin(m) g uᵀ + (cos m − 1) u uᵀ, u the unit vector of
/// Q(g)[0; Log_g(h)] and m its norm. h is first taken on g's hemisphere (h and −h have the same
/// tangent coordinates, and the geodesic to the nearer one is the meaningful one).
pub fn transport_rotation(g: &Quat, h: &Quat) -> Matrix3<f64> {
    let h = if g.dot(h) < 0.0 { h.neg() } else { *h };
    let log_gh = (g.inv() * h).log();
    let m = log_gh.norm();
    let qg = g.left_matrix();
    let qh = h.left_matrix();
    let r_par = if m < 1e-12 {
        Matrix4::identity()
    } else {
        let u = qg * Vector4::new(0.0, log_gh.x, log_gh.y, log_gh.z) / m;
        let gv = g.as_vector();
        Matrix4::identity() - m.sin() * gv * u.transpose() + (m.cos() - 1.0) * u * u.transpose()
    };
    // Eᵀ selects rows 1–3 and E columns 1–3: taken directly rather than multiplied by 0s and 1s
    // (the same value to the bit, up to the sign of a zero; tested against the product with E).
    let rows: SMatrix<f64, 3, 4> = qh.transpose().fixed_view::<3, 4>(1, 0).into_owned();
    (rows * r_par * qg).fixed_view::<3, 3>(0, 1).into_owned()
}

/// Parallel transport of a pose tangent vector from T_g to T_h (identity on the position part).
pub fn transport(g: &Pose, h: &Pose, u: &Tangent) -> Tangent {
    transport_matrix(g, h) * u
}

/// The 6×6 transport matrix diag(I₃, A_g→h).
pub fn transport_matrix(g: &Pose, h: &Pose) -> Matrix6<f64> {
    let mut a = Matrix6::identity();
    a.fixed_view_mut::<3, 3>(3, 3).copy_from(&transport_rotation(&g.rotation, &h.rotation));
    a
}

/// Moves a covariance from T_g to T_h: A Σ Aᵀ with A = diag(I₃, A_r), symmetrised.
///
/// Computed by blocks, M = A Σ (only its rotation rows change: A_r Σ_r·) and M Aᵀ (only its
/// rotation columns: M_·r A_rᵀ), a quarter of the full 6×6 products' work. Each entry sums the
/// same products in the same order as the full product `a * cov * a.transpose()` (whose other
/// terms are exact zeros and ones), so the result is the same to the bit, up to the sign of a
/// zero (tested against the full product).
pub fn transport_cov(g: &Pose, h: &Pose, cov: &Cov6) -> Cov6 {
    let a_r = transport_rotation(&g.rotation, &h.rotation);
    let mut m = *cov;
    let rows_r: SMatrix<f64, 3, 6> = a_r * cov.fixed_view::<3, 6>(3, 0);
    m.fixed_view_mut::<3, 6>(3, 0).copy_from(&rows_r);
    let cols_r: SMatrix<f64, 6, 3> = m.fixed_view::<6, 3>(0, 3) * a_r.transpose();
    m.fixed_view_mut::<6, 3>(0, 3).copy_from(&cols_r);
    0.5 * (m + m.transpose())
}

/// On-manifold linear interpolation: Exp_a(s · Log_a(b)).
pub fn interpolate(a: &Pose, b: &Pose, s: f64) -> Pose {
    a.exp(&(s * a.log(b)))
}
