//! A person's device driving a trial (trial/src/person.rs): with no input the hand holds the
//! handle and the remote stays; a person who descends and yields to the felt force inserts under
//! the P = 2 fixture, as the browser test's scripted person does (play/).

// A test or benchmark: its failure is its panic.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use vfbench_trial::demos::load_fixtures;
use vfbench_trial::episode::Episode;
use vfbench_trial::person::DeviceInput;
use vfbench_trial::steering::TickView;
use vfbench_trial::{Condition, Outputs, TrialConfig};

/// Runs `condition` on `seed` with the person's input from `policy`, asked every 20 ms.
fn play(
    condition: Condition,
    seed: u64,
    time_limit_s: f64,
    mut policy: impl FnMut(&TickView) -> ([f64; 6], bool),
) -> (vfbench_trial::TrialResult, Vec<TickView>) {
    let fixtures = load_fixtures(&vfbench_sim::repo_root()).unwrap();
    let mut c = TrialConfig::new(condition, seed);
    c.settings.time_limit_s = time_limit_s;
    let mut episode = Episode::new(&c, &fixtures, &Outputs::default()).unwrap();
    episode.drive_by_person();
    let mut views = Vec::new();
    let end = loop {
        let (axes, fine) = policy(&episode.view());
        episode.set_device_input(DeviceInput::new(axes, fine).unwrap());
        if let Some(end) = episode.advance(20).unwrap() {
            break end;
        }
        views.push(episode.view());
    };
    (episode.finish(end).unwrap(), views)
}

/// Descend, and yield to the felt force: the axes follow its lateral part (full deflection at
/// 4 N); slow down where the plug presses on something.
pub fn yield_to_the_force(v: &TickView) -> ([f64; 6], bool) {
    let (f, m) = (v.felt_force_n, v.felt_torque_n_m);
    let lateral = |x: f64| (x / 1.0).clamp(-1.0, 1.0);
    let down = if f[2] > 6.0 { 0.0 } else { -0.5 };
    ([lateral(f[0]), lateral(f[1]), down, 0.0, 0.0, (m[2] / 0.02).clamp(-1.0, 1.0)], false)
}

#[test]
fn with_no_input_the_hand_holds_the_handle() {
    let (r, views) = play(Condition::NoFixture, 4, 2.0, |_| ([0.0; 6], false));
    let first = views.first().unwrap().tool_from_board_m;
    let last = views.last().unwrap().tool_from_board_m;
    let moved: f64 = (0..3).map(|k| (last[k] - first[k]).powi(2)).sum::<f64>().sqrt();
    assert!(moved < 2e-3, "moved {moved} m");
    assert!(!r.metrics.success);
}

#[test]
fn a_person_who_descends_and_yields_to_the_force_inserts_under_p2_and_not_without_a_fixture() {
    for seed in [11, 12, 13] {
        let (r, _) = play(Condition::ProbMultiModal, seed, 30.0, yield_to_the_force);
        assert!(r.metrics.success, "seed {seed}: {}", r.metrics.reason);
    }
    // Without a fixture there is no force to yield to: the same person lands where they started.
    let (r, views) = play(Condition::NoFixture, 11, 15.0, yield_to_the_force);
    assert!(!r.metrics.success);
    let end = views.last().unwrap().tool_from_board_m;
    assert!(end[0].hypot(end[1]) > 0.01, "{end:?}");
}

/// The browser test's keyboard person (play/tests/browser.py, the same rules in the page's
/// script): each key is 0 or full deflection, Shift the fine modifier for all axes. Descends;
/// follows the felt force's lateral part and the felt torque with the keys, finely in contact;
/// stuck in contact for 1.5 s, lifts for 0.5 s and tries again.
pub fn keys_yield() -> impl FnMut(&TickView) -> ([f64; 6], bool) {
    let (mut stuck_since, mut lift_until) = (None::<f64>, 0.0);
    move |v: &TickView| {
        let (f, m) = (v.felt_force_n, v.felt_torque_n_m);
        let key = |x: f64, dead: f64| {
            if x > dead {
                1.0
            } else if x < -dead {
                -1.0
            } else {
                0.0
            }
        };
        let contact = v.contact_force_n > 0.5;
        stuck_since = if contact { stuck_since.or(Some(v.t_s)) } else { None };
        if stuck_since.is_some_and(|t0| v.t_s - t0 > 1.5) {
            lift_until = v.t_s + 0.5;
            stuck_since = None;
        }
        let dead = if contact { 0.05 } else { 0.3 };
        let vertical = if v.t_s < lift_until {
            1.0
        } else if f[2] > 6.0 {
            0.0
        } else {
            -1.0
        };
        ([key(f[0], dead), key(f[1], dead), vertical, key(m[0], 0.02), key(m[1], 0.02), key(m[2], 0.03)], contact)
    }
}

#[test]
fn the_browser_tests_keyboard_person_inserts_in_the_first_practice_trials() {
    // The practice seeds of participant 1 (play/src/session.rs): u64::MAX − 1 − 1000·k.
    // (The fourth runs out of time: the browser test practises until one inserts, at most five
    // times.)
    for k in 0..3 {
        let seed = u64::MAX - 1 - 1000 * k;
        let (r, _) = play(Condition::ProbMultiModal, seed, 30.0, keys_yield());
        assert!(r.metrics.success, "practice {k}: {}", r.metrics.reason);
    }
}
