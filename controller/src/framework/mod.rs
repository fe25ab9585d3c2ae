//! The authors' unified framework (Mühlbauer, Weber, Calinon, Stulp, Albu-Schäffer, Silvério,
//! "A Unified Framework for Probabilistic Dynamic-, Trajectory- and Vision-based Virtual
//! Fixtures", arXiv 2506.10239). Equation numbers here are that paper's, not the RA-L paper's.
//!
//! | concept | equations | file |
//! |---|---|---|
//! | coupled, geometry-aware stiffness from a precision | (17)–(24), (48)–(52) | `coupled_stiffness.rs` |
//! | damping by double diagonalisation | (53)–(54) | `damping.rs` |

mod coupled_stiffness;
mod damping;

pub use coupled_stiffness::{
    coupled_stiffness, diagonalising_rotation, eigenvalue_scale, limit_rotated_translational, rotate_precision, screw_scale_limit,
    split_precision, CoupledStiffness, CoupledStiffnessParams, NominalStiffness, TranslationalNominal,
};
pub use damping::{double_diagonalisation_damping, manifold_mass, DAMPING_RATIO};
