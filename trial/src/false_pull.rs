//! The false-fixture pull: how much of a tick's fixture force points at a socket other than the
//! operator's target (issue 37's false-fixture impulse, `Metrics::false_fixture_impulse_n_s`).
//!
//! With f the fixture force's board-plane part (N), p the plug tip and s_j the sockets' insertion
//! points (world x, y): the force's line from p leads to socket j when s_j lies ahead of p
//! along f̂ = f / ‖f‖ and within [`CAPTURE_M`] of the line. The force points at the target when
//! its line leads to the target (even past another socket: the ambiguous collinear case is given
//! to the design, so the impulse is a lower bound), else at the nearest socket, along the line,
//! that it leads to, else at none:
//!
//! pull = f · (s_j − p) / ‖s_j − p‖    for that socket j, if it is not the target; 0 otherwise
//!
//! A socket under the tip (within [`UNDER_TIP_M`]) has no direction and is not a candidate; while
//! the tip is that close to the target the tick counts nothing (the forces there hold the plug
//! on its target). The impulse is Σ pull · dt over the trial (N·s). A design that follows a
//! wrong connector, a phantom's fixture, and P = 2's and ref. [3]'s trajectory fixtures leading
//! to E while the target is F all count: each is fixture force towards another socket.

use nalgebra::Vector2;

/// A socket within this lateral distance of the tip (m) is under it, where a direction to it
/// means nothing: the plug is at that socket (`geometry::AT_SOCKET_LATERAL_M`, the metrics'
/// at-target radius too).
pub const UNDER_TIP_M: f64 = crate::geometry::AT_SOCKET_LATERAL_M;
/// A force's line leads to a socket that lies within this distance of it (m): half the 30 mm
/// between neighbours in a row (`vfbench_sim::models::cubesat::SOCKETS`), so every point of a
/// row's line belongs to one of its sockets.
pub const CAPTURE_M: f64 = 0.015;

/// The part of `force_xy_n` pointing at a socket other than `target` (N), as the module says.
/// `sockets_xy_m` are the board's sockets, `target` an index into them.
pub fn false_pull_n(force_xy_n: &Vector2<f64>, tip_xy_m: &Vector2<f64>, sockets_xy_m: &[Vector2<f64>], target: usize) -> f64 {
    let Some(target_xy) = sockets_xy_m.get(target) else { return 0.0 };
    let f_norm = force_xy_n.norm();
    if (target_xy - tip_xy_m).norm() < UNDER_TIP_M || !(f_norm.is_finite() && f_norm > 0.0) {
        return 0.0;
    }
    let along = force_xy_n / f_norm;
    // (index, distance along the line) of every socket the line leads to.
    let led_to = sockets_xy_m.iter().enumerate().filter_map(|(j, s)| {
        let to = s - tip_xy_m;
        let (d, ahead) = (to.norm(), to.dot(&along));
        let off_line = (d * d - ahead * ahead).max(0.0).sqrt();
        (d >= UNDER_TIP_M && ahead > 0.0 && off_line <= CAPTURE_M).then_some((j, ahead))
    });
    let mut first: Option<(usize, f64)> = None;
    for (j, ahead) in led_to {
        if j == target {
            return 0.0;
        }
        if first.is_none_or(|(_, a)| ahead < a) {
            first = Some((j, ahead));
        }
    }
    first.map_or(0.0, |(j, _)| {
        let to = sockets_xy_m[j] - tip_xy_m;
        force_xy_n.dot(&(to / to.norm()))
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// F and E of the board (30 mm apart along x) and A, 48 mm from F along y.
    fn sockets() -> [Vector2<f64>; 3] {
        [Vector2::new(0.52, -0.024), Vector2::new(0.55, -0.024), Vector2::new(0.52, 0.024)]
    }

    #[test]
    fn a_force_that_leads_to_another_socket_counts_and_one_that_leads_to_the_target_does_not() {
        let s = sockets();
        // Tip 10 mm left of F, target F: a 2 N force to +x leads to F (and past it to E): F's.
        let tip = Vector2::new(0.51, -0.024);
        assert_eq!(false_pull_n(&Vector2::new(2.0, 0.0), &tip, &s, 0), 0.0);
        // The same with E the target: the line leads to E, past F; given to the design.
        assert_eq!(false_pull_n(&Vector2::new(2.0, 0.0), &tip, &s, 1), 0.0);
        // Tip 10 mm right of F, target F: a force to +x leads to E only (F lies behind).
        let tip = Vector2::new(0.53, -0.024);
        assert!((false_pull_n(&Vector2::new(2.0, 0.0), &tip, &s, 0) - 2.0).abs() < 1e-12);
        // Towards F: nothing.
        assert_eq!(false_pull_n(&Vector2::new(-2.0, 0.0), &tip, &s, 0), 0.0);
        // Up (+y) from there: A lies 48 mm ahead and 10 mm beside the line (within the
        // capture), so A's, by its component towards A.
        assert!((false_pull_n(&Vector2::new(0.0, 1.0), &tip, &s, 0) - 48.0 / (48f64.powi(2) + 100.0).sqrt()).abs() < 1e-12);
        // A force with no socket ahead of it (below the front row, pointing away) leads nowhere.
        assert_eq!(false_pull_n(&Vector2::new(0.0, -1.0), &Vector2::new(0.50, -0.030), &s, 0), 0.0);
    }

    #[test]
    fn an_oblique_force_counts_its_component_towards_the_socket() {
        let s = sockets();
        // Tip 10 mm right of F; a 3 N force at 10° from +x: its line passes 20 mm × sin 10° =
        // 3.5 mm from E (within the capture); the pull is its component along the way to E.
        let tip = Vector2::new(0.53, -0.024);
        let f = 3.0 * Vector2::new(10f64.to_radians().cos(), 10f64.to_radians().sin());
        assert!((false_pull_n(&f, &tip, &s, 0) - 3.0 * 10f64.to_radians().cos()).abs() < 1e-12);
    }

    #[test]
    fn on_the_target_nothing_counts_and_a_socket_under_the_tip_is_no_direction() {
        let s = sockets();
        // 1 mm from F (its target): whatever the force, nothing.
        assert_eq!(false_pull_n(&Vector2::new(5.0, 0.0), &Vector2::new(0.521, -0.024), &s, 0), 0.0);
        // 1 mm from E with F the target: E is under the tip and not a candidate; a force to
        // −x points at F, the target.
        assert_eq!(false_pull_n(&Vector2::new(-5.0, 0.0), &Vector2::new(0.549, -0.024), &s, 0), 0.0);
        // No force, a NaN force, a target out of the list: nothing.
        assert_eq!(false_pull_n(&Vector2::zeros(), &Vector2::new(0.53, -0.024), &s, 0), 0.0);
        assert_eq!(false_pull_n(&Vector2::new(f64::NAN, 0.0), &Vector2::new(0.53, -0.024), &s, 0), 0.0);
        assert_eq!(false_pull_n(&Vector2::new(1.0, 0.0), &Vector2::new(0.53, -0.024), &s, 7), 0.0);
    }
}
