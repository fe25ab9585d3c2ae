//! The coupled stiffness (17)–(24) and the damping (53) of the follow-up (arXiv 2506.10239),
//! against the paper's own worked examples and against properties the method promises.
//!
//! Reference values come from outside the code: the precision (41) and the stiffness (42) of
//! the follow-up's Section VIII-A and the precision (43) and stiffness (44) of Section VIII-B,
//! as printed. (41) and (43) are printed to two significant digits (resp. integers), so the
//! comparison allows the error that rounding propagates (stated at each check).

// A test or benchmark: its failure is its panic.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use nalgebra::{Matrix3, Matrix6, SMatrix, SymmetricEigen, Vector3, Vector6};
use proptest::prelude::*;
use vfbench_controller::framework::{
    coupled_stiffness, double_diagonalisation_damping, eigenvalue_scale, manifold_mass, CoupledStiffnessParams, NominalStiffness,
    TranslationalNominal, DAMPING_RATIO,
};
use vfbench_controller::stiffness::{stiffness_from_precision, StiffnessParams, StiffnessRule};
use vfbench_controller::ControllerError;

/// (41): the precision of the chess example's in-between attractor (Section VIII-A).
fn precision_41() -> Matrix6<f64> {
    Matrix6::from_row_slice(&[
        2.0e5, 2.4e3, -1.8e1, 1.4e-1, -1.4e-1, -2.2e4, //
        2.4e3, 2.0e5, 1.8e1, -1.4e-1, 1.4e-1, 2.2e4, //
        -1.8e1, 1.8e1, 2.0e5, 1.0e-3, -1.0e-3, -1.6e2, //
        1.4e-1, -1.4e-1, 1.0e-3, 2.0e5, -4.0, 1.2, //
        -1.4e-1, 1.4e-1, -1.0e-3, -4.0, 2.0e5, -1.3, //
        -2.2e4, 2.2e4, -1.6e2, 1.2, -1.3, 4.8e3,
    ])
}

/// `StiffnessRule::Coupled` takes a precision in the tangent's half-angle coordinates; (41) is
/// one in the full-angle coordinates K acts on, so it is handed over as S⁻¹ P S⁻¹ with
/// S = diag(1, 1, 1, ½, ½, ½). With (42)'s numbers (k_nom 1000 and 40, λ from 1000 to 2500)
/// the rule must give (42)'s ±111 N/rad couplings: a wrong conversion gives half or twice that.
#[test]
fn the_coupled_rule_carries_the_chess_example_through_the_half_angle_coordinates() {
    let s = [1.0, 1.0, 1.0, 0.5, 0.5, 0.5];
    let p41 = precision_41();
    let half = Matrix6::from_fn(|i, j| p41[(i, j)] / (s[i] * s[j]));
    let params = StiffnessParams {
        k_full: Matrix6::from_diagonal(&Vector6::new(1000.0, 1000.0, 1000.0, 40.0, 40.0, 40.0)),
        kappa: 1000.0,
        eta: 1.0 / 1500.0,
        zero_row: None,
        rule: StiffnessRule::Coupled,
    };
    // (41)'s rotational eigenvalues (2e5 and ~0) are far from the thresholds whether or not
    // they are quartered, so (42) is the reference under this rule's reading too.
    let k = stiffness_from_precision(&half, &params);
    assert!((k[(0, 5)] + 111.4).abs() < 2.5, "{k}");
    assert!((k[(1, 5)] - 111.5).abs() < 2.5, "{k}");
    assert!((k[(5, 5)] - 24.8).abs() < 0.5, "{k}");
    // With the insertion axis zeroed, its row and column are zero and the rest is unchanged.
    let zeroed = stiffness_from_precision(&half, &StiffnessParams { zero_row: Some(2), ..params });
    for j in 0..6 {
        assert_eq!((zeroed[(2, j)], zeroed[(j, 2)]), (0.0, 0.0));
    }
    assert_eq!(zeroed[(0, 5)], k[(0, 5)]);
    // The paper's (11) scales K's entries one by one: a diagonal K never couples.
    let eleven = stiffness_from_precision(&half, &StiffnessParams { rule: StiffnessRule::Precision, ..params });
    assert_eq!(eleven[(0, 5)], 0.0);
}

/// (43): the pointing task's precision on S² × R¹ × S³ (Section VIII-B).
fn precision_43() -> Matrix6<f64> {
    Matrix6::from_row_slice(&[
        344.0, -23.0, -109.0, -110.0, 280.0, -166.0, //
        -23.0, 46.0, 58.0, 133.0, 48.0, 31.0, //
        -109.0, 58.0, 723.0, -74.0, -22.0, 78.0, //
        -110.0, 133.0, -74.0, 794.0, 58.0, 112.0, //
        280.0, 48.0, -22.0, 58.0, 533.0, -81.0, //
        -166.0, 31.0, 78.0, 112.0, -81.0, 94.0,
    ])
}

/// Section VIII-A's hyperparameters: λ⁻ = 1000, λ⁺ = 2500 (both), k_t = 1000, k_r = 40.
fn params_42() -> CoupledStiffnessParams {
    CoupledStiffnessParams {
        nominal: NominalStiffness::uniform(1000.0, 40.0),
        lambda_trans: (1000.0, 2500.0),
        lambda_rot: (1000.0, 2500.0),
        translational_nominal: TranslationalNominal::RotatedAndLimited,
    }
}

/// Section VIII-B's: λ_rot = (0.5, 1.5), λ_trans = (400, 500), k_t = 500 scaled by r = 0.16 m on
/// S²'s two angles (48), k_r = 40, with each screw spring on its axis's nominal (the reading
/// that produced (44); see the module's note).
fn params_44(translational_nominal: TranslationalNominal) -> CoupledStiffnessParams {
    CoupledStiffnessParams {
        nominal: NominalStiffness::uniform(500.0, 40.0).scaled_by_radius(0.16, 2),
        lambda_trans: (400.0, 500.0),
        lambda_rot: (0.5, 1.5),
        translational_nominal,
    }
}

/// Compares with a printed matrix: `None` is a printed "∗" (|K_ij| below `star`), `Some(v)` a
/// printed value, allowed `abs + rel·|v|` (the printing's last digit plus the rounding of the
/// printed precision carried through).
fn assert_printed(k: &Matrix6<f64>, printed: &[[Option<f64>; 6]; 6], star: f64, abs: f64, rel: f64) {
    for i in 0..6 {
        for j in 0..6 {
            match printed[i][j] {
                None => assert!(k[(i, j)].abs() < star, "K[{i}{j}] = {} is printed ∗ (< {star})", k[(i, j)]),
                Some(v) => assert!((k[(i, j)] - v).abs() <= abs + rel * v.abs(), "K[{i}{j}] = {} is printed {v}", k[(i, j)]),
            }
        }
    }
}

#[test]
fn the_chess_example_41_gives_the_printed_stiffness_42() {
    let n = None;
    let printed: [[Option<f64>; 6]; 6] = [
        [Some(1000.0), n, n, n, n, Some(-111.4)],
        [n, Some(1000.0), n, n, n, Some(111.5)],
        [n, n, Some(1000.0), n, n, Some(-0.8)],
        [n, n, n, Some(40.0), n, n],
        [n, n, n, n, Some(40.0), n],
        [Some(-111.4), Some(111.5), Some(-0.8), n, n, Some(24.8)],
    ];
    let k = coupled_stiffness(&precision_41(), &params_42()).unwrap();
    // (41)'s two digits (2.2e4 is 2.15e4..2.25e4) move the couplings by up to ~2 %.
    assert_printed(&k.stiffness, &printed, 1e-3, 0.05, 0.02);
    // The two readings of the nominal agree when k_t is the same on every axis.
    let per_axis =
        coupled_stiffness(&precision_41(), &CoupledStiffnessParams { translational_nominal: TranslationalNominal::PerAxis, ..params_42() })
            .unwrap();
    assert!((per_axis.stiffness - k.stiffness).abs().max() < 1e-9);
}

#[test]
fn the_chess_stiffness_is_free_along_the_geodesic_between_the_two_detections() {
    // Section VIII-A: detections on fields 1a and 8h of a 40 cm board (5 cm fields: 0.35 m apart
    // on x and on y) turned 180° about z. K should give (almost) no force along the geodesic
    // between them, a translation on the board's diagonal coupled with π rad about z: a null
    // vector ∝ (0.35, ∓0.35, 0, 0, 0, π), whose rz/x ratio is π / 0.35 = 8.98 rad/m.
    let k = coupled_stiffness(&precision_41(), &params_42()).unwrap().stiffness;
    let eigen = SymmetricEigen::new(k);
    let (i_min, lambda_min) = eigen.eigenvalues.iter().enumerate().fold((0, f64::INFINITY), |a, (i, &l)| if l < a.1 { (i, l) } else { a });
    assert!(lambda_min.abs() < 0.1, "smallest stiffness {lambda_min} (the others are ≥ 40)");
    let v = eigen.eigenvectors.column(i_min);
    assert!((v[0] + v[1]).abs() < 1e-3 * v[0].abs(), "along the board's diagonal: {v}");
    let ratio = v[5] / v[0];
    assert!((ratio.abs() - std::f64::consts::PI / 0.35).abs() < 0.02 * 8.98, "rz/x = {ratio}");
}

#[test]
fn the_pointing_example_43_gives_the_printed_stiffness_44_with_per_axis_nominals() {
    let n = None;
    let s = Some;
    let printed: [[Option<f64>; 6]; 6] = [
        [s(5.0), s(-2.0), s(-20.0), n, s(2.0), s(-3.0)],
        [s(-2.0), n, s(7.0), n, n, s(1.0)],
        [s(-20.0), s(7.0), s(74.0), s(-3.0), s(-9.0), s(12.0)],
        [n, n, s(-3.0), s(40.0), n, n],
        [s(2.0), n, s(-9.0), n, s(41.0), s(-1.0)],
        [s(-3.0), s(1.0), s(12.0), n, s(-1.0), s(42.0)],
    ];
    let k = coupled_stiffness(&precision_43(), &params_44(TranslationalNominal::PerAxis)).unwrap();
    // Printed integers (±0.5) from an integer-rounded (43): 0.5 plus 1 %.
    assert_printed(&k.stiffness, &printed, 1.0, 0.5, 0.01);
    // Appendix B's rotated and limited nominal does not give (44): its K_zz is over 3× larger.
    let limited = coupled_stiffness(&precision_43(), &params_44(TranslationalNominal::RotatedAndLimited)).unwrap();
    assert!(limited.stiffness[(2, 2)] > 3.0 * 74.0, "K_zz = {}", limited.stiffness[(2, 2)]);
}

#[test]
fn the_eigenvalue_scale_20_is_zero_below_one_above_and_linear_between() {
    assert_eq!(eigenvalue_scale(999.0, 1000.0, 2500.0), 0.0);
    assert_eq!(eigenvalue_scale(1750.0, 1000.0, 2500.0), 0.5);
    assert_eq!(eigenvalue_scale(2500.0, 1000.0, 2500.0), 1.0);
    assert_eq!(eigenvalue_scale(1e9, 1000.0, 2500.0), 1.0);
}

#[test]
fn a_precision_with_a_singular_translational_block_or_a_nan_is_refused() {
    let mut p = precision_41();
    p[(2, 2)] = 0.0;
    p[(2, 0)] = 0.0;
    p[(0, 2)] = 0.0;
    p[(2, 1)] = 0.0;
    p[(1, 2)] = 0.0;
    assert_eq!(coupled_stiffness(&p, &params_42()).unwrap_err(), ControllerError::NotPositiveDefinite("precision's translational block"));
    let mut p = precision_41();
    p[(4, 1)] = f64::NAN;
    assert_eq!(coupled_stiffness(&p, &params_42()).unwrap_err(), ControllerError::NonFinite("precision"));
}

/// A random symmetric positive definite 6×6 matrix with eigenvalues spread over `scale`·[1e-2, 1e2].
fn spd(entries: &[f64], log_eigen: &[f64], scale: f64) -> Matrix6<f64> {
    let q = Matrix6::from_column_slice(entries).qr().q();
    let d = Vector6::from_iterator(log_eigen.iter().map(|l| scale * 10f64.powf(*l)));
    let m = q * Matrix6::from_diagonal(&d) * q.transpose();
    0.5 * (m + m.transpose())
}

fn spd3(entries: &[f64], log_eigen: &[f64], scale: f64) -> Matrix3<f64> {
    let q = Matrix3::from_column_slice(entries).qr().q();
    let d = Vector3::from_iterator(log_eigen.iter().map(|l| scale * 10f64.powf(*l)));
    let m = q * Matrix3::from_diagonal(&d) * q.transpose();
    0.5 * (m + m.transpose())
}

fn random_params(k_t: [f64; 3], k_r: f64, nominal: TranslationalNominal) -> CoupledStiffnessParams {
    CoupledStiffnessParams {
        nominal: NominalStiffness { translational_n_per_m: Vector3::from(k_t), rotational_n_m_per_rad: k_r },
        lambda_trans: (1e3, 1e5),
        lambda_rot: (1e1, 1e3),
        translational_nominal: nominal,
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    /// Any precision: K is symmetric positive semi-definite, every s_j in [0, 1], no screw
    /// spring stiffer than k_r in rotation (22), and with (49)–(52) no translational diagonal
    /// entry above its k_nom.
    #[test]
    fn the_stiffness_respects_its_limits(
        entries in proptest::collection::vec(-1.0f64..1.0, 36),
        log_eigen in proptest::collection::vec(-2.0f64..2.0, 6),
        k_t in (10.0f64..3000.0, 10.0f64..3000.0, 10.0f64..3000.0),
        k_r in 1.0f64..100.0,
    ) {
        let p = spd(&entries, &log_eigen, 1e4);
        let params = random_params([k_t.0, k_t.1, k_t.2], k_r, TranslationalNominal::RotatedAndLimited);
        let out = coupled_stiffness(&p, &params).unwrap();
        let k = out.stiffness;
        prop_assert!((k - k.transpose()).abs().max() <= 1e-9 * k.abs().max());
        let lambda_min = SymmetricEigen::new(k).eigenvalues.min();
        prop_assert!(lambda_min >= -1e-9 * k.abs().max().max(1.0), "λ_min = {lambda_min}");
        for j in 0..6 {
            prop_assert!((0.0..=1.0).contains(&out.scales[j]));
        }
        for j in 0..3 {
            let w_t = out.axes.fixed_view::<3, 1>(3, j).into_owned();
            prop_assert!(out.nominal[j] * out.scales[j] * w_t.norm_squared() <= k_r * (1.0 + 1e-9));
            prop_assert!(k[(j, j)] <= params.nominal.translational_n_per_m[j] * (1.0 + 1e-9), "K[{j}{j}] = {} > {}", k[(j, j)], params.nominal.translational_n_per_m[j]);
        }
    }

    /// Without translation–rotation coupling (B = 0) the method keeps the precision's own axes:
    /// K_t has A's eigenvectors with k_t s(λ) as eigenvalues, K_r has C's with k_r s(μ), and
    /// K_tr = 0 (uniform k_t, where (49)–(52) change nothing).
    #[test]
    fn an_uncoupled_precision_keeps_its_eigenvectors(
        a_entries in proptest::collection::vec(-1.0f64..1.0, 9),
        c_entries in proptest::collection::vec(-1.0f64..1.0, 9),
        a_log in proptest::collection::vec(2.0f64..6.0, 3),
        c_log in proptest::collection::vec(0.0f64..4.0, 3),
    ) {
        let a = spd3(&a_entries, &a_log, 1.0);
        let c = spd3(&c_entries, &c_log, 1.0);
        let mut p = Matrix6::zeros();
        p.fixed_view_mut::<3, 3>(0, 0).copy_from(&a);
        p.fixed_view_mut::<3, 3>(3, 3).copy_from(&c);
        let params = random_params([800.0; 3], 30.0, TranslationalNominal::RotatedAndLimited);
        let k = coupled_stiffness(&p, &params).unwrap().stiffness;
        prop_assert!(k.fixed_view::<3, 3>(0, 3).abs().max() < 1e-9);
        let k_t: Matrix3<f64> = k.fixed_view::<3, 3>(0, 0).into_owned();
        let k_r: Matrix3<f64> = k.fixed_view::<3, 3>(3, 3).into_owned();
        let ea = SymmetricEigen::new(a);
        for j in 0..3 {
            let v = ea.eigenvectors.column(j).into_owned();
            let expected = 800.0 * eigenvalue_scale(ea.eigenvalues[j], 1e3, 1e5);
            prop_assert!((k_t * v - expected * v).norm() < 1e-6 * 800.0, "A's axis {j}");
        }
        let ec = SymmetricEigen::new(c);
        for j in 0..3 {
            let v = ec.eigenvectors.column(j).into_owned();
            let expected = 30.0 * eigenvalue_scale(ec.eigenvalues[j], 1e1, 1e3);
            prop_assert!((k_r * v - expected * v).norm() < 1e-6 * 30.0, "C's axis {j}");
        }
    }

    /// (53): every mode of M ẍ + D ẋ + K x = 0 has the damping ratio ζ — read from the
    /// eigenvalues of the 12 × 12 state matrix, an independent computation — and D M⁻¹ D = 4ζ²K.
    #[test]
    fn double_diagonalisation_damps_every_mode_at_zeta(
        m_entries in proptest::collection::vec(-1.0f64..1.0, 36),
        m_log in proptest::collection::vec(-1.0f64..1.0, 6),
        k_entries in proptest::collection::vec(-1.0f64..1.0, 36),
        k_log in proptest::collection::vec(0.0f64..3.0, 6),
    ) {
        let m = spd(&m_entries, &m_log, 1.0);
        let k = spd(&k_entries, &k_log, 10.0);
        let d = double_diagonalisation_damping(&m, &k, DAMPING_RATIO).unwrap();
        let m_inv = m.try_inverse().unwrap();
        let residual = d * m_inv * d - 4.0 * DAMPING_RATIO * DAMPING_RATIO * k;
        prop_assert!(residual.abs().max() < 1e-8 * k.abs().max());
        let mut a = SMatrix::<f64, 12, 12>::zeros();
        a.fixed_view_mut::<6, 6>(0, 6).copy_from(&Matrix6::identity());
        a.fixed_view_mut::<6, 6>(6, 0).copy_from(&(-m_inv * k));
        a.fixed_view_mut::<6, 6>(6, 6).copy_from(&(-m_inv * d));
        for lambda in a.complex_eigenvalues().iter() {
            let zeta = -lambda.re / lambda.norm();
            prop_assert!((zeta - DAMPING_RATIO).abs() < 1e-5, "mode {lambda}: ζ = {zeta}");
        }
    }
}

#[test]
fn a_scalar_mass_and_stiffness_give_two_zeta_root_km() {
    let m = Matrix6::from_diagonal_element(2.5);
    let k = Matrix6::from_diagonal(&Vector6::new(1000.0, 1000.0, 400.0, 40.0, 40.0, 0.0));
    let d = double_diagonalisation_damping(&m, &k, 0.7).unwrap();
    for j in 0..6 {
        assert!((d[(j, j)] - 2.0 * 0.7 * (k[(j, j)] * 2.5).sqrt()).abs() < 1e-9, "D[{j}{j}] = {}", d[(j, j)]);
    }
    assert!((d - Matrix6::from_diagonal(&d.diagonal())).abs().max() < 1e-9);
}

#[test]
fn the_floored_stiffness_damps_the_zero_stiffness_directions() {
    let out = coupled_stiffness(&precision_41(), &params_42()).unwrap();
    let m = Matrix6::from_diagonal_element(3.0);
    let bare = double_diagonalisation_damping(&m, &out.stiffness, DAMPING_RATIO).unwrap();
    let floored = double_diagonalisation_damping(&m, &out.with_scale_floor(1e-3), DAMPING_RATIO).unwrap();
    // The torsional spring about z has s = 0 in (42); its direction is undamped by the bare K
    // and damped by the floored one.
    let dz_bare = SymmetricEigen::new(bare).eigenvalues.min();
    let dz_floored = SymmetricEigen::new(floored).eigenvalues.min();
    assert!(dz_bare.abs() < 1e-3, "{dz_bare}");
    assert!(dz_floored > 0.05, "{dz_floored}");
}

#[test]
fn the_manifold_mass_54_is_the_mass_itself_under_the_identity_and_refuses_a_singular_one() {
    let m = Matrix6::from_diagonal(&Vector6::new(3.0, 3.0, 3.0, 0.1, 0.1, 0.1));
    assert!((manifold_mass(&m, &Matrix6::identity()).unwrap() - m).abs().max() < 1e-12);
    // A Jacobian that doubles the first coordinate's velocity quarters its mass.
    let mut j = Matrix6::identity();
    j[(0, 0)] = 2.0;
    assert!((manifold_mass(&m, &j).unwrap()[(0, 0)] - 0.75).abs() < 1e-12);
    let mut singular = Matrix6::identity();
    singular[(4, 4)] = 0.0;
    assert!(matches!(manifold_mass(&m, &singular), Err(ControllerError::NotPositiveDefinite(_))));
    assert!(matches!(double_diagonalisation_damping(&Matrix6::zeros(), &m, 0.7), Err(ControllerError::NotPositiveDefinite(_))));
    assert!(matches!(double_diagonalisation_damping(&m, &(m * f64::NAN), 0.7), Err(ControllerError::NonFinite(_))));
}
