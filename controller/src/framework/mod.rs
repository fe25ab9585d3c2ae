//! The authors' unified framework (Mühlbauer, Weber, Calinon, Stulp, Albu-Schäffer, Silvério,
//! "A Unified Framework for Probabilistic Dynamic-, Trajectory- and Vision-based Virtual
//! Fixtures", arXiv 2506.10239). Equation numbers here are that paper's, not the RA-L paper's.
//!
//! | concept | equations | file |
//! |---|---|---|
//! | the circle S¹ and the sphere S²: Exp and Log | (III-A) | `circle.rs` |
//! | cylindrical (S¹ × R² × S³) and spherical (S² × R¹ × S³) poses, conversions, manifold Jacobians | (68)–(78) | `coordinates.rs` |
//! | coupled, geometry-aware stiffness from a precision | (17)–(24), (48)–(52) | `coupled_stiffness.rs` |
//! | damping by double diagonalisation | (53)–(54) | `damping.rs` |
//! | kernelized movement primitives, RBF kernel on a manifold | (8)–(9), (27) | `kmp.rs` |
//! | a GMM of (x, ẋ) and the KMP reference it gives (GMR, pose-space covariance) | (5)–(7), (57)–(59) | `joint_gmm.rs` |
//! | the trajectory fixture's attractor by covariance-aware interpolation | (60)–(61) | `attractor.rs` |
//! | geometry-aware gating of the visual experts, the dead-zoned logarithm, the additional expert | (39), (40), (62)–(67) | `gating.rs` |
//! | distance-based covariance adaptation of a trajectory fixture | (34) | `covariance_adaptation.rs` |
//! | the dynamical-system fixture: learned fields, stabilizing policy, product, wrench | (25)–(32) | `dynamical_system.rs` |
//! | automating a trajectory fixture: the demonstrated direction and its velocity controller | (35)–(36) | `automation.rs` |
//! | arbitration across manifolds: wrench and covariance carried to the end effector's tangent space, then fused | (11)–(16) | `arbitration.rs` |
//! | a trajectory fixture learnt and run on the cylindrical manifold M2 of a FIXTURE frame | VI-A, (5)–(6), (68)–(69) | `cylindrical_trajectory.rs` |
//! | the geometric visual-servoing fixture on M2: detections carried onto M2, gated, moment-matched, insertion DoF free | (38)–(40), VII-B | `geometric_visual_servoing.rs` |

mod arbitration;
mod attractor;
mod automation;
mod circle;
mod coordinates;
mod coupled_stiffness;
mod covariance_adaptation;
mod cylindrical_trajectory;
mod damping;
mod dynamical_system;
mod gating;
mod geometric_visual_servoing;
mod joint_gmm;
mod kmp;

pub use arbitration::{
    arbitrate, covariance_to_cartesian, covariance_to_world, half_angle_jacobian, wrench_to_cartesian, wrench_to_world, ManifoldExpert,
};
pub use attractor::interpolated_attractor;
pub use automation::{automation_direction, automation_wrench};
pub use circle::{sphere_exp, sphere_log, Circle};
pub use coordinates::{
    align_rotation, cylindrical_jacobian, spherical_coupling_as_printed, spherical_jacobian, CylindricalPose, SphericalPose,
};
pub use coupled_stiffness::{
    coupled_stiffness, diagonalising_rotation, eigenvalue_scale, limit_rotated_translational, rotate_precision, screw_scale_limit,
    split_precision, CoupledStiffness, CoupledStiffnessParams, NominalStiffness, TranslationalNominal,
};
pub use covariance_adaptation::{adapted_precision_scale, mahalanobis_distance};
pub use cylindrical_trajectory::{CylindricalChart, CylindricalTrajectory, MAX_CHART_ANGLE_RAD};
pub use damping::{double_diagonalisation_damping, manifold_mass, DAMPING_RATIO};
pub use dynamical_system::{
    closest_reference, product_of_velocity_experts, velocity_wrench, DsFixture, StabilizingPolicy, VelocityExpert, MAX_DS_FIELDS,
};
pub use gating::{additional_expert_gate, dead_zone_log, gate};
pub use geometric_visual_servoing::{
    detection_on_cylinder, geometric_moe, AdditionalExpertParams, CylindricalVisualServoing, GeometricGatingParams, GeometricMoeOutput,
};
pub use joint_gmm::{JointComponent, JointGmm};
pub use kmp::{rbf_kernel, KernelInput, Kmp, KmpParams, KmpReference};
