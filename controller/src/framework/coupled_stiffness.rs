//! A fully populated, geometry-aware stiffness from a fixture's precision (the follow-up's
//! Section IV-B, (17)–(24), and Appendix B, (48)–(52)).
//!
//! | equation | item |
//! |---|---|
//! | K = [K_t K_tr; K_trᵀ K_r] (17) | [`CoupledStiffness::stiffness`] |
//! | P′ = [A B; Bᵀ C] = P_t + P_r (18) | [`split_precision`] |
//! | P′ = diag(R_diag, R_diag)ᵀ P diag(R_diag, R_diag), A diagonal (19) | [`diagonalising_rotation`], [`rotate_precision`] |
//! | s_j: 0 below λ⁻, 1 above λ⁺, linear between (20) | [`eigenvalue_scale`] |
//! | torsional springs K′_j = k_nom,j s_j w_j w_jᵀ, j = 4, 5, 6 (21) | [`coupled_stiffness`] |
//! | screw springs' rotational limit (22) | [`screw_scale_limit`] |
//! | screw springs K′_j, j = 1, 2, 3 (23) | [`coupled_stiffness`] |
//! | K = diag(R_diag, R_diag) Σ K′_j diag(R_diag, R_diag)ᵀ (24) | [`coupled_stiffness`] |
//! | k*_nom,j = r k_nom,j on angular DoFs (48) | [`NominalStiffness::scaled_by_radius`] |
//! | the rotated translational limit (49)–(52) | [`limit_rotated_translational`] |
//!
//! Three readings of the printed text, each forced by the paper's own examples (Section VIII-A,
//! (41) → (42), and VIII-B, (43) → (44), reproduced by `controller/tests/coupled_stiffness.rs`):
//! - (22) prints the bound as s_j ≤ k_r / (k_nom,j √(w_tx² + w_ty² + w_tz²)). With the square
//!   root the example's screw springs would be cut to a coupling of 40 N/rad, where (42) shows
//!   ±111 N/rad; without it (s_j ≤ k_r / (k_nom,j ‖w_t‖²): the screw spring's rotational
//!   stiffness k_nom,j s_j ‖w_t‖² stays below k_r, which is also the bound whose units agree)
//!   (42) comes out to its printed digits. We implement the bound without the root.
//! - Appendix B's (49)–(52) are not what produced the printed (44): the example comes out to
//!   its last digit when each screw spring takes the k_nom of its axis index unrotated
//!   ([`TranslationalNominal::PerAxis`]), and 3.5 times stiffer in translation with (49)–(52)
//!   ([`TranslationalNominal::RotatedAndLimited`], the default, which follows the text). Both
//!   are offered; they agree whenever k_nom is the same on the three axes (the Cartesian case).
//! - (52) prints k′ = β k_rot with β the largest increase (51), β ≥ 1. Multiplying would raise
//!   the stiffness the appendix sets out to cap; we divide, k′ = k_rot / β, which keeps every
//!   rotated-back value within k_nom (a property test checks it).
//!
//! Rows and columns are [x, y, z, rx, ry, rz] in the fixture's tangent space; the precision's
//! units are those of its covariance (m⁻², rad⁻² in the tangent's own rotation coordinate).

use nalgebra::{Matrix3, Matrix6, SymmetricEigen, Vector3, Vector6};

use crate::error::ControllerError;

/// The nominal stiffnesses k_nom = (k_t,x, k_t,y, k_t,z, k_r, k_r, k_r) of (21), (23).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NominalStiffness {
    /// Translational nominal stiffness per tangent axis (N/m; N·m/rad on an angular DoF of
    /// M2/M3 after (48)).
    pub translational_n_per_m: Vector3<f64>,
    /// Rotational nominal stiffness k_r (N·m/rad).
    pub rotational_n_m_per_rad: f64,
}

impl NominalStiffness {
    /// The same k_t on the three translational axes.
    pub fn uniform(translational_n_per_m: f64, rotational_n_m_per_rad: f64) -> NominalStiffness {
        NominalStiffness { translational_n_per_m: Vector3::repeat(translational_n_per_m), rotational_n_m_per_rad }
    }

    /// (48): k*_nom,j = r · k_nom,j on the angular DoFs (the first `angular_dofs` tangent axes:
    /// 1 on S¹ × R² × S³, 2 on S² × R¹ × S³), so an angle's stiffness is comparable to the
    /// Cartesian one at radius r.
    pub fn scaled_by_radius(&self, radius_m: f64, angular_dofs: usize) -> NominalStiffness {
        let mut out = *self;
        for j in 0..angular_dofs.min(3) {
            out.translational_n_per_m[j] *= radius_m;
        }
        out
    }
}

/// Parameters of (20)–(23).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CoupledStiffnessParams {
    /// k_nom.
    pub nominal: NominalStiffness,
    /// (λ⁻_trans, λ⁺_trans): translational eigenvalues giving zero and full stiffness.
    pub lambda_trans: (f64, f64),
    /// (λ⁻_rot, λ⁺_rot): rotational eigenvalues giving zero and full stiffness.
    pub lambda_rot: (f64, f64),
    /// Which translational nominal each screw spring gets.
    pub translational_nominal: TranslationalNominal,
}

/// The translational nominal stiffness of the screw spring along the j-th rotated axis.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum TranslationalNominal {
    /// Appendix B, (49)–(52): k_nom expressed on the rotated axes and scaled down so that,
    /// rotated back, no axis exceeds its k_nom. What the text prescribes.
    #[default]
    RotatedAndLimited,
    /// k_nom,j of the j-th tangent axis, whatever the rotation: the reading that reproduces the
    /// printed example (44) to its last digit (with (49)–(52) applied, (44)'s translational
    /// entries come out 3.5 times larger). Equal to the default when k_nom is the same on the
    /// three axes, as in (42).
    PerAxis,
}

/// The stiffness of (24) and the springs it was built from.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CoupledStiffness {
    /// K of (17)/(24), symmetric positive semi-definite.
    pub stiffness: Matrix6<f64>,
    /// R_diag of (19): a rotation (det +1) making A diagonal.
    pub r_diag: Matrix3<f64>,
    /// The springs' axes w_j in the rotated coordinates (columns; j = 1, 2, 3 screw, 4, 5, 6
    /// torsional).
    pub axes: Matrix6<f64>,
    /// The springs' eigenvalues λ_j (diagonal of A for j ≤ 3, eigenvalues of P_r after).
    pub eigenvalues: Vector6<f64>,
    /// The scales s_j after (20) and (22).
    pub scales: Vector6<f64>,
    /// The nominal stiffness of each spring after (49)–(52).
    pub nominal: Vector6<f64>,
}

impl CoupledStiffness {
    /// The springs of (24) rebuilt with every s_j ≥ `floor` (Appendix C: the stiffness the
    /// damping design sees, so zero-stiffness DoFs are still damped).
    pub fn with_scale_floor(&self, floor: f64) -> Matrix6<f64> {
        let mut scales = self.scales;
        for s in scales.iter_mut() {
            *s = s.max(floor);
        }
        assemble(&self.axes, &self.nominal, &scales, &self.r_diag)
    }
}

/// (20): 0 for λ < λ⁻, 1 for λ ≥ λ⁺, linear between. A degenerate band (λ⁺ ≤ λ⁻) is a step at λ⁻.
pub fn eigenvalue_scale(lambda: f64, low: f64, high: f64) -> f64 {
    if lambda < low {
        0.0
    } else if lambda >= high || high <= low {
        1.0
    } else {
        (lambda - low) / (high - low)
    }
}

/// (22) read without the square root (see the module's note): the largest s_j for which the
/// screw spring's rotational stiffness k_nom,j s_j ‖w_t,j‖² stays below k_r.
pub fn screw_scale_limit(nominal_j: f64, rotational_n_m_per_rad: f64, w_t: &Vector3<f64>) -> f64 {
    let denom = nominal_j * w_t.norm_squared();
    if denom > 0.0 {
        rotational_n_m_per_rad / denom
    } else {
        f64::INFINITY
    }
}

/// R_diag of (19): the eigenvectors of P's translational block as columns, with det +1.
pub fn diagonalising_rotation(precision: &Matrix6<f64>) -> Matrix3<f64> {
    let a: Matrix3<f64> = precision.fixed_view::<3, 3>(0, 0).into_owned();
    let mut r = SymmetricEigen::new(a).eigenvectors;
    if r.determinant() < 0.0 {
        r.column_mut(2).neg_mut();
    }
    r
}

/// The block rotation diag(R, R).
fn block_rotation(r: &Matrix3<f64>) -> Matrix6<f64> {
    let mut b = Matrix6::zeros();
    b.fixed_view_mut::<3, 3>(0, 0).copy_from(r);
    b.fixed_view_mut::<3, 3>(3, 3).copy_from(r);
    b
}

/// (19): P′ = diag(R, R)ᵀ P diag(R, R).
pub fn rotate_precision(precision: &Matrix6<f64>, r_diag: &Matrix3<f64>) -> Matrix6<f64> {
    let b = block_rotation(r_diag);
    b.transpose() * precision * b
}

/// (18): P′ = P_t + P_r with P_t = [A B; Bᵀ BᵀA⁻¹B] and P_r = [0 0; 0 C − BᵀA⁻¹B].
/// Refused when A is not positive definite (P is then no precision).
pub fn split_precision(rotated: &Matrix6<f64>) -> Result<(Matrix6<f64>, Matrix6<f64>), ControllerError> {
    let [a, b, c, schur] = schur_complement(rotated)?;
    let mut p_t = Matrix6::zeros();
    p_t.fixed_view_mut::<3, 3>(0, 0).copy_from(&a);
    p_t.fixed_view_mut::<3, 3>(0, 3).copy_from(&b);
    p_t.fixed_view_mut::<3, 3>(3, 0).copy_from(&b.transpose());
    p_t.fixed_view_mut::<3, 3>(3, 3).copy_from(&schur);
    let mut p_r = Matrix6::zeros();
    p_r.fixed_view_mut::<3, 3>(3, 3).copy_from(&(c - schur));
    Ok((p_t, p_r))
}

/// P′'s blocks A, B, C and BᵀA⁻¹B, what (18) is made of; refused when A is not positive
/// definite.
fn schur_complement(rotated: &Matrix6<f64>) -> Result<[Matrix3<f64>; 4], ControllerError> {
    let a: Matrix3<f64> = rotated.fixed_view::<3, 3>(0, 0).into_owned();
    let b: Matrix3<f64> = rotated.fixed_view::<3, 3>(0, 3).into_owned();
    let c: Matrix3<f64> = rotated.fixed_view::<3, 3>(3, 3).into_owned();
    let a_inv = a.cholesky().ok_or(ControllerError::NotPositiveDefinite("precision's translational block"))?.inverse();
    let schur = b.transpose() * a_inv * b;
    Ok([a, b, c, schur])
}

/// (49)–(52): the translational nominal stiffness expressed on the rotated axes, k_rot =
/// diag(R_diagᵀ diag(k) R_diag), scaled down by β = max(k_rotback ⊘ k) (≥ 1) so that rotated
/// back it exceeds k on no axis.
pub fn limit_rotated_translational(k: &Vector3<f64>, r_diag: &Matrix3<f64>) -> Vector3<f64> {
    let k_rot = (r_diag.transpose() * Matrix3::from_diagonal(k) * r_diag).diagonal();
    let k_rotback = (r_diag * Matrix3::from_diagonal(&k_rot) * r_diag.transpose()).diagonal();
    let mut beta: f64 = 1.0;
    for j in 0..3 {
        if k[j] > 0.0 {
            beta = beta.max(k_rotback[j] / k[j]);
        }
    }
    k_rot / beta
}

/// (24): K = diag(R, R) (Σ_j k_j s_j w_j w_jᵀ) diag(R, R)ᵀ.
fn assemble(axes: &Matrix6<f64>, nominal: &Vector6<f64>, scales: &Vector6<f64>, r_diag: &Matrix3<f64>) -> Matrix6<f64> {
    let mut k_rotated = Matrix6::zeros();
    for j in 0..6 {
        let w = axes.column(j);
        k_rotated += (nominal[j] * scales[j]) * (w * w.transpose());
    }
    let b = block_rotation(r_diag);
    let k = b * k_rotated * b.transpose();
    0.5 * (k + k.transpose())
}

/// (17)–(24): the coupled stiffness of a precision matrix P (6×6, symmetric positive definite
/// in its translational block; a non-finite entry is refused).
pub fn coupled_stiffness(precision: &Matrix6<f64>, params: &CoupledStiffnessParams) -> Result<CoupledStiffness, ControllerError> {
    if !precision.iter().all(|v| v.is_finite()) {
        return Err(ControllerError::NonFinite("precision"));
    }
    let symmetric = 0.5 * (precision + precision.transpose());
    let r_diag = diagonalising_rotation(&symmetric);
    let rotated = rotate_precision(&symmetric, &r_diag);
    // Only P_r's block C − BᵀA⁻¹B of (18) is needed: the screw springs are read off P′ itself.
    let [_, _, c, schur] = schur_complement(&rotated)?;
    let k_t = match params.translational_nominal {
        TranslationalNominal::RotatedAndLimited => limit_rotated_translational(&params.nominal.translational_n_per_m, &r_diag),
        TranslationalNominal::PerAxis => params.nominal.translational_n_per_m,
    };
    let k_r = params.nominal.rotational_n_m_per_rad;
    let mut axes = Matrix6::zeros();
    let mut eigenvalues = Vector6::zeros();
    let mut scales = Vector6::zeros();
    let mut nominal = Vector6::zeros();
    // Screw springs (23): w_j = (e_j, B_j / a_j), λ_j = a_j, since A is diagonal.
    for j in 0..3 {
        let a_j = rotated[(j, j)];
        let w_t = Vector3::new(rotated[(j, 3)], rotated[(j, 4)], rotated[(j, 5)]) / a_j;
        axes[(j, j)] = 1.0;
        axes.fixed_view_mut::<3, 1>(3, j).copy_from(&w_t);
        eigenvalues[j] = a_j;
        nominal[j] = k_t[j];
        let s = eigenvalue_scale(a_j, params.lambda_trans.0, params.lambda_trans.1);
        scales[j] = s.min(screw_scale_limit(k_t[j], k_r, &w_t));
    }
    // Torsional springs (21): the eigenvectors of P_r's rotational block.
    let c_r: Matrix3<f64> = c - schur;
    let eigen = SymmetricEigen::new(c_r);
    for j in 0..3 {
        axes.fixed_view_mut::<3, 1>(3, 3 + j).copy_from(&eigen.eigenvectors.column(j));
        eigenvalues[3 + j] = eigen.eigenvalues[j];
        nominal[3 + j] = k_r;
        scales[3 + j] = eigenvalue_scale(eigen.eigenvalues[j], params.lambda_rot.0, params.lambda_rot.1);
    }
    let stiffness = assemble(&axes, &nominal, &scales, &r_diag);
    Ok(CoupledStiffness { stiffness, r_diag, axes, eigenvalues, scales, nominal })
}
