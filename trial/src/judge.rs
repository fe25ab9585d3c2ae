//! When a trial ends, and why: inserted, in the wrong socket, given up, or out of time. Judged
//! on the simulator's ground truth, which the operator never sees.

use vfbench_controller::manifold::Pose;
use vfbench_sim::models::cubesat;

use crate::geometry::insertion_state;
use crate::operator::Phase;

/// Inserted: the plug tip within the socket's capture range of its axis — clearance plus
/// chamfer, 0.7 mm, the paper's position tolerance (VI-C) —
pub const INSERTED_LATERAL_M: f64 = cubesat::CLEARANCE_M + cubesat::CHAMFER_M;
/// … within the paper's 4° of its orientation …
pub const INSERTED_ANGLE_DEG: f64 = 4.0;
/// … at ≥ 95 % of full depth (a tilted plug wedges part-way in: DESIGN.md, contact probe) …
pub const INSERTED_DEPTH_FRACTION: f64 = 0.95;
/// … for this long (s).
pub const INSERTED_HOLD_S: f64 = 0.1;
/// In a wrong socket: at full depth within this distance of its axis (m). Assumption: a plug
/// that deep is inside the cavity, whose half-width is 2.6 mm.
pub const WRONG_SOCKET_LATERAL_M: f64 = 1e-3;
/// The operator gives up after this many jams. Assumption: about ten tries, what a person
/// attempts before asking for help.
pub const MAX_JAMS: u32 = 12;

/// Why a trial ended.
#[derive(Debug, Clone, PartialEq)]
pub enum End {
    /// The plug is in the target.
    Inserted,
    /// The plug went into this other socket.
    WrongSocket(char),
    /// The person gave up after too many jams.
    GaveUp,
    /// A person at the console (`vfbench play`) gave up.
    PersonGaveUp,
    /// The time ran out.
    Timeout,
    /// MuJoCo refused a step (its message).
    Simulation(String),
    /// The simulation went past a physical bound no real trial reaches (what and how far).
    Implausible(String),
}

/// A contact force between plug and board past which a trial is not physics any more (N):
/// the LWR 4+ carries 7 kg (≈ 70 N); the committed trials' largest peak is 1.4 kN (stiff
/// contacts for a millisecond); 100 kN is two orders of magnitude past both.
pub const MAX_PLAUSIBLE_CONTACT_N: f64 = 1e5;

impl std::fmt::Display for End {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            End::Inserted => write!(f, "inserted"),
            End::WrongSocket(label) => write!(f, "wrong socket {label}"),
            End::GaveUp => write!(f, "gave up after {MAX_JAMS} jams"),
            End::PersonGaveUp => write!(f, "gave up at the console"),
            End::Timeout => write!(f, "timeout"),
            End::Simulation(e) => write!(f, "simulation: {e}"),
            End::Implausible(e) => write!(f, "implausible: {e}"),
        }
    }
}

/// The end-of-trial judgement, with the sockets' insertion poses resolved once.
pub struct Judge {
    sockets: Vec<(char, Pose)>,
    inserted_since_s: Option<f64>,
}

impl Judge {
    /// A judge of the board whose sockets' insertion poses are `sockets`.
    pub fn new(sockets: Vec<(char, Pose)>) -> Judge {
        Judge { sockets, inserted_since_s: None }
    }

    /// The insertion pose of the socket `label`.
    pub fn site(&self, label: char) -> Option<Pose> {
        self.sockets.iter().find(|(l, _)| *l == label).map(|(_, p)| *p)
    }

    /// After a step: has the trial ended? `x_ee` is the tip before the step at `t_s`.
    pub fn judge(&mut self, t_s: f64, x_ee: &Pose, target: char, target_site: &Pose, phase: Phase, jams: u32) -> Option<End> {
        let s = insertion_state(x_ee, target_site);
        if s.depth_fraction >= INSERTED_DEPTH_FRACTION
            && s.lateral_m <= INSERTED_LATERAL_M
            && s.angle_rad <= INSERTED_ANGLE_DEG.to_radians()
        {
            let since = *self.inserted_since_s.get_or_insert(t_s);
            if t_s - since >= INSERTED_HOLD_S {
                return Some(End::Inserted);
            }
        } else {
            self.inserted_since_s = None;
        }
        // The last wrong socket in board order, as it was judged since the first study.
        let wrong = self.sockets.iter().filter(|(label, _)| *label != target).rev().find(|(_, site)| {
            let w = insertion_state(x_ee, site);
            w.depth_fraction >= INSERTED_DEPTH_FRACTION && w.lateral_m <= WRONG_SOCKET_LATERAL_M
        });
        if let Some((label, _)) = wrong {
            return Some(End::WrongSocket(*label));
        }
        if phase == Phase::Holding && jams > MAX_JAMS {
            return Some(End::GaveUp);
        }
        None
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    use nalgebra::Vector3;
    use vfbench_controller::manifold::Quat;

    /// The tip `lateral_m` off socket `label`'s axis (along the site's x), tilted `angle_deg`
    /// about that axis, at `depth_fraction` of full depth.
    fn tip_at(label: char, lateral_m: f64, angle_deg: f64, depth_fraction: f64) -> Pose {
        let site = crate::geometry::analytic_sockets().into_iter().find(|(l, _)| *l == label).map(|(_, p)| p).unwrap_or(Pose::IDENTITY);
        let local = Vector3::new(lateral_m, 0.0, (depth_fraction - 1.0) * cubesat::CAVITY_DEPTH_M);
        Pose {
            position: site.position + site.rotation.rotate(&local),
            rotation: site.rotation * Quat::from_axis_angle(&Vector3::x(), angle_deg.to_radians()),
        }
    }

    /// Whether the judge calls the trial inserted after holding `tip` from 0 to 0.2 s.
    fn held(tip: &Pose) -> Option<End> {
        let mut judge = Judge::new(crate::geometry::analytic_sockets());
        let site = judge.site('F').unwrap_or(Pose::IDENTITY);
        (0..=20).find_map(|k| judge.judge(f64::from(k) * 0.01, tip, 'F', &site, Phase::Insert, 0))
    }

    /// The paper's tolerances (0.7 mm, 4°) and the depth, each just inside and just outside,
    /// on the analytic board: the judge's decisions, not its constants.
    #[test]
    fn inserted_means_within_0_7_mm_and_4_degrees_at_full_depth() {
        assert_eq!(held(&tip_at('F', 0.69e-3, 0.0, 1.0)), Some(End::Inserted));
        assert_eq!(held(&tip_at('F', 0.71e-3, 0.0, 1.0)), None);
        assert_eq!(held(&tip_at('F', 0.0, 3.9, 1.0)), Some(End::Inserted));
        assert_eq!(held(&tip_at('F', 0.0, 4.1, 1.0)), None);
        assert_eq!(held(&tip_at('F', 0.0, 0.0, 0.96)), Some(End::Inserted));
        assert_eq!(held(&tip_at('F', 0.0, 0.0, 0.94)), None);
    }

    /// The pose must be held 0.1 s; leaving the tolerance starts the hold again.
    #[test]
    fn an_insertion_is_held_and_leaving_restarts_the_hold() {
        let mut judge = Judge::new(crate::geometry::analytic_sockets());
        let site = judge.site('F').unwrap_or(Pose::IDENTITY);
        let (inside, outside) = (tip_at('F', 0.0, 0.0, 1.0), tip_at('F', 1.0e-3, 0.0, 1.0));
        let mut at = |t: f64, tip: &Pose| judge.judge(t, tip, 'F', &site, Phase::Insert, 0);
        assert_eq!(at(0.0, &inside), None);
        assert_eq!(at(0.05, &outside), None);
        assert_eq!(at(0.10, &inside), None, "the hold restarted at 0.10 s");
        assert_eq!(at(0.15, &inside), None);
        assert_eq!(at(0.20, &inside), Some(End::Inserted));
    }

    /// A plug at full depth in another socket ends the trial there; a person holding after more
    /// than MAX_JAMS jams gives up, not before.
    #[test]
    fn a_wrong_socket_and_giving_up_end_the_trial() {
        let mut judge = Judge::new(crate::geometry::analytic_sockets());
        let site = judge.site('F').unwrap_or(Pose::IDENTITY);
        assert_eq!(judge.judge(0.0, &tip_at('E', 0.5e-3, 0.0, 1.0), 'F', &site, Phase::Insert, 0), Some(End::WrongSocket('E')));
        let above = tip_at('F', 0.0, 0.0, -2.0);
        assert_eq!(judge.judge(0.0, &above, 'F', &site, Phase::Holding, MAX_JAMS), None);
        assert_eq!(judge.judge(0.0, &above, 'F', &site, Phase::Holding, MAX_JAMS + 1), Some(End::GaveUp));
        assert_eq!(judge.judge(0.0, &above, 'F', &site, Phase::Insert, MAX_JAMS + 1), None);
    }
}
