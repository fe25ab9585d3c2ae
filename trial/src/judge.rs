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
    Inserted,
    WrongSocket(char),
    GaveUp,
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

    #[test]
    fn the_lateral_tolerance_is_the_papers_0_7_mm() {
        assert!((INSERTED_LATERAL_M - 0.7e-3).abs() < 1e-15);
    }
}
