//! A trial's state as text, for debugging (`vfbench trial --trace`): a few lines every
//! [`PERIOD_S`] of simulated time through `log` (target `vfbench_trial::trace`, level debug; the
//! binary decides where they go).

use nalgebra::{Vector3, Vector6};
use vfbench_controller::manifold::Pose;
use vfbench_controller::tracking::Track;

use crate::geometry::insertion_state;
use crate::operator::Operator;

/// Simulated time between two state lines (s).
pub const PERIOD_S: f64 = 0.25;

/// Is `t_s` a multiple of [`PERIOD_S`] (on the 1 ms grid)?
pub fn due(t_s: f64) -> bool {
    on_grid(t_s, (PERIOD_S * 1000.0) as u64)
}

/// Is `t_s` on the grid of `every_ms` milliseconds?
pub fn on_grid(t_s: f64, every_ms: u64) -> bool {
    ((t_s * 1000.0).round() as u64).is_multiple_of(every_ms)
}

/// What the state lines show.
pub struct TraceState<'a> {
    /// Simulated time (s).
    pub t_s: f64,
    /// The end effector's pose.
    pub x_ee: &'a Pose,
    /// The target's insertion pose.
    pub target_site: &'a Pose,
    /// ref. [3]'s vision target.
    pub vision_target: Option<&'a Pose>,
    /// Every track.
    pub tracks: &'a [Track],
    /// The fixtures' wrench.
    pub fixture_wrench: &'a Vector6<f64>,
    /// The coupling's wrench on the remote robot.
    pub coupling_wrench: &'a Vector6<f64>,
    /// Contact force (N).
    pub contact_n: f64,
    /// The simulated person.
    pub operator: &'a Operator,
}

/// The tool against the target, the fixture and coupling wrenches, the operator's view and
/// every track.
pub fn state(s: &TraceState) {
    let target = s.target_site;
    let e = (s.x_ee.position - target.position) * 1e3;
    let tilt = s.x_ee.rotation.rotate(&Vector3::z()).angle(&target.rotation.rotate(&Vector3::z())).to_degrees();
    let vision = s.vision_target.map(|v| (v.rotation.inv() * target.rotation).angle().to_degrees()).unwrap_or(f64::NAN);
    let (w, c) = (s.fixture_wrench, s.coupling_wrench);
    log::debug!(
        target: crate::TRACE_TARGET,
        "t {:6.2} {:?} ee-target [{:7.2} {:7.2} {:7.2}] mm angle {:6.2} tilt {tilt:5.2} vision {vision:5.2} deg tracks {} \
         w_vf [{:6.2} {:6.2} {:6.2}] coupling [{:6.2} {:6.2} {:6.2}] contact {:.2}",
        s.t_s,
        s.operator.phase,
        e.x,
        e.y,
        e.z,
        insertion_state(s.x_ee, target).angle_rad.to_degrees(),
        s.tracks.len(),
        w[0],
        w[1],
        w[2],
        c[0],
        c[1],
        c[2],
        s.contact_n
    );
    let pt = (s.operator.perceived_target().position - target.position) * 1e3;
    let corr = s.operator.correction() * 1e3;
    log::debug!(
        target: crate::TRACE_TARGET,
        "      operator: perceived target [{:6.2} {:6.2}] mm, correction [{:6.2} {:6.2}] mm",
        pt.x,
        pt.y,
        corr.x,
        corr.y
    );
    for tr in s.tracks {
        let d = (tr.gaussian.mean.position - target.position) * 1e3;
        log::debug!(
            target: crate::TRACE_TARGET,
            "      track {} [{:7.2} {:7.2} {:7.2}] mm angle {:6.1} deg hits {} missed {} sd {:.2} mm",
            tr.id,
            d.x,
            d.y,
            d.z,
            (target.rotation.inv() * tr.gaussian.mean.rotation).angle().to_degrees(),
            tr.hits,
            tr.missed,
            tr.gaussian.cov[(0, 0)].sqrt() * 1e3
        );
    }
}

/// ref. [3]'s view of one frame: how many detections, the best one's distance (mm) and angle
/// (deg) to the target.
pub fn baseline_frame(detections: usize, best: Option<&(f64, Pose)>, target_site: &Pose) {
    log::debug!(
        target: crate::TRACE_TARGET,
        "      frame: {detections} detections, best {:?} mm",
        best.map(|(d, p)| (d * 1e3, (p.rotation.inv() * target_site.rotation).angle().to_degrees()))
    );
}
