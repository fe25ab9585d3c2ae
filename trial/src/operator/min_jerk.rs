//! A minimum-jerk movement between two poses (Flash & Hogan 1985):
//! x(τ) = x0 + (xf − x0)(10τ³ − 15τ⁴ + 6τ⁵), τ = (t − t0)/T, the rotation by slerp with the same
//! profile.

use vfbench_controller::manifold::{Pose, Quat};

#[derive(Debug, Clone, Copy)]
pub(crate) struct MinJerk {
    pub from: Pose,
    pub to: Pose,
    pub t0: f64,
    pub duration: f64,
}

impl MinJerk {
    /// The pose at time `t` (the start before t0, the end after t0 + T).
    pub fn at(&self, t: f64) -> Pose {
        let tau = ((t - self.t0) / self.duration.max(1e-6)).clamp(0.0, 1.0);
        let s = tau * tau * tau * (10.0 - 15.0 * tau + 6.0 * tau * tau);
        let p = self.from.position + (self.to.position - self.from.position) * s;
        let q = self.from.rotation.to_nalgebra().slerp(&self.to.rotation.to_nalgebra(), s);
        Pose::new(p, Quat::from_nalgebra(&q))
    }

    pub fn done(&self, t: f64) -> bool {
        t >= self.t0 + self.duration
    }
}
