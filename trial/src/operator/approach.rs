//! The approach: a new target found among the board's connectors through the views (visual
//! search, `search.rs`), a look at it from afar, and the primary movement aimed short of it
//! (Elliott et al. 2001), then the movement to above it.

use vfbench_controller::manifold::Pose;

use super::*;

impl Operator {
    /// A new target: through the views, first found among the board's connectors (the hand
    /// holds still meanwhile); then a look at it from afar and the approach to above it.
    pub(super) fn start_approach(&mut self, t: f64, s: &mut Senses, seen: &Pose, height: f64) {
        self.yaw_evidence = (0.0, 0.0);
        self.target_layout = *s.target_layout;
        self.phase = Phase::Approach;
        self.phase_start = t;
        self.approach_goal = None;
        if self.geometry.is_some() {
            let fixations = search::fixations_to_find(&mut self.rng, vfbench_sim::models::cubesat::SOCKETS.len());
            let duration = search::search_time_s(fixations, self.participant.fixation_s);
            let here = self.intended_at(t, seen);
            self.plan = Some(MinJerk { from: here, to: here, t0: t, duration });
            self.searching_until_s = Some(t + duration);
            // Each connector inspected is a look.
            self.work.looks += fixations;
            log::debug!(target: crate::TRACE_TARGET, "t {t:6.2} searching the views: the target is the {fixations}-th connector looked at ({duration:.2} s)");
        } else {
            self.aim_approach(t, s, seen, height);
        }
    }

    /// The far look at the target and the approach planned to above it.
    pub(super) fn aim_approach(&mut self, t: f64, s: &mut Senses, seen: &Pose, height: f64) {
        self.approach_sd_m = match (self.geometry, s.eyes.as_deref_mut()) {
            (Some(g), Some(eyes)) => self.look_at_target_views(t, &g, eyes, s.board_z_m),
            _ => self.look_at_target(t, s.target_truth, height),
        };
        let goal = above(&self.perceived_target, PRE_INSERT_M);
        let from = self.intended_at(t, seen);
        if self.geometry.is_some() {
            // Through the views: a primary movement aimed short, then the rest (below).
            let short = Pose::new(goal.position + (from.position - goal.position) * APPROACH_UNDERSHOOT_FRACTION, goal.rotation);
            self.plan_to(from, short, t, 0.005);
            self.approach_goal = Some(goal);
        } else {
            self.plan_to(from, goal, t, 0.005);
        }
    }
}
