//! Trials over the communication link (`TrialSettings::link`, trial/src/link.rs): an ideal link
//! with the plain coupling is the undelayed trial to the last digit; over a delayed link the
//! plain coupling generates energy and the time delay power network keeps the channel passive;
//! jitter and loss are seeded (the same trial twice is the same); the fixture's side takes effect
//! and changes nothing without a fixture; bad settings are refused by name.

// A test or benchmark: its failure is its panic.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use vfbench_trial::demos::load_fixtures;
use vfbench_trial::link::{CouplingSetting, FixtureSide, LinkSettings};
use vfbench_trial::{run_trial, Condition, Metrics, Outputs, TrialConfig};

fn trial(seed: u64, time_limit_s: f64, link: Option<LinkSettings>) -> Metrics {
    let fixtures = load_fixtures(&vfbench_sim::repo_root()).unwrap();
    let mut c = TrialConfig::new(Condition::ProbMultiModal, seed);
    c.settings.time_limit_s = time_limit_s;
    c.settings.link = link;
    run_trial(&c, &fixtures, &Outputs::default()).unwrap().metrics
}

fn link(json: &str) -> LinkSettings {
    serde_json::from_str(json).unwrap()
}

#[test]
fn an_ideal_link_with_the_plain_coupling_is_the_undelayed_trial() {
    let undelayed = trial(3, 30.0, None);
    let mut over_link = trial(3, 30.0, Some(link(r#"{"profile": "ideal", "coupling": "plain"}"#)));
    let measured = over_link.link.take().expect("link metrics");
    assert!(undelayed.success);
    assert_eq!(over_link, undelayed);
    assert_eq!((measured.controller_activations, measured.packets_lost), (0, [0, 0]));
    assert!(measured.min_network_energy_j.abs() < 1e-9, "{measured:?}");
}

#[test]
fn over_a_delayed_link_the_plain_coupling_is_active_and_the_tdpn_passive() {
    let plain = trial(3, 8.0, Some(link(r#"{"round_trip_s": 0.3, "coupling": "plain"}"#))).link.unwrap();
    let tdpa = trial(3, 8.0, Some(link(r#"{"round_trip_s": 0.3, "coupling": "tdpa"}"#))).link.unwrap();
    // The plain coupling over 0.3 s gives out far more than it takes in (measured −10² J and
    // beyond within 8 s); the TDPN never lets the channel go below zero.
    assert!(plain.min_network_energy_j < -10.0, "{plain:?}");
    assert!(tdpa.min_network_energy_j > -1e-6, "{tdpa:?}");
    assert!(tdpa.controller_activations > 0 && tdpa.dissipated_j > 0.0, "{tdpa:?}");
    assert_eq!(plain.controller_activations, 0);
    assert_eq!(tdpa.coupling, CouplingSetting::Tdpa);
    // Wave variables: passive by construction, whatever the delay.
    let wave = trial(3, 8.0, Some(link(r#"{"round_trip_s": 0.3, "coupling": "wave"}"#))).link.unwrap();
    assert!(wave.min_network_energy_j > -1e-6, "{wave:?}");
    assert_eq!((wave.coupling, wave.controller_activations), (CouplingSetting::Wave, 0));
}

/// The fixtures on the operator's side: with no fixture the side makes no difference, to the
/// last digit; with the paper's fixture over an ideal link each operator side is another trial
/// than the robot's side, and the record says where the fixture was.
/// Against the remote's delivered state (`operator`) the fixture senses the remote and pushes the
/// input device, with the coupling between them: this seed ends 7.8 mm and 9.5° off at 30 s,
/// where the robot's side inserts. Against the input device's own pose (`operator-input`) it
/// inserts.
#[test]
fn the_fixture_side_takes_effect_and_nothing_else() {
    let on = |condition: Condition, side: &str| {
        let fixtures = load_fixtures(&vfbench_sim::repo_root()).unwrap();
        let mut c = TrialConfig::new(condition, 3);
        c.settings.time_limit_s = 30.0;
        c.settings.link = Some(link(&format!(r#"{{"profile": "ideal", "coupling": "plain", "fixture_side": "{side}"}}"#)));
        run_trial(&c, &fixtures, &Outputs::default()).unwrap().metrics
    };
    let (mut remote, mut operator) = (on(Condition::NoFixture, "remote"), on(Condition::NoFixture, "operator"));
    let mut input = on(Condition::NoFixture, "operator-input");
    let (a, b, c) = (remote.link.take().unwrap(), operator.link.take().unwrap(), input.link.take().unwrap());
    assert_eq!((a.fixture_side, b.fixture_side, c.fixture_side), (FixtureSide::Remote, FixtureSide::Operator, FixtureSide::OperatorInput));
    assert_eq!(remote, operator);
    assert_eq!(remote, input);
    let (remote, operator) = (on(Condition::ProbMultiModal, "remote"), on(Condition::ProbMultiModal, "operator"));
    eprintln!(
        "remote side: {} at {:.2} mm, {:.2}°; operator side: {} at {:.2} mm, {:.2}°",
        remote.reason,
        remote.final_position_error_mm,
        remote.final_angle_error_deg,
        operator.reason,
        operator.final_position_error_mm,
        operator.final_angle_error_deg
    );
    assert!(remote.success, "{}", remote.reason);
    assert!(operator.final_position_error_mm < 30.0, "{operator:?}");
    assert_ne!(remote, operator);
    // Against the input device's own pose the fixture senses where it acts, and this seed
    // inserts as on the robot's side (measured 5.8 s against 5.1 s).
    let input = on(Condition::ProbMultiModal, "operator-input");
    assert!(input.success, "{}", input.reason);
    assert_ne!(remote, input);
}

/// The forces kept every 10 ms carry the channel's energy over a link (none without one): never
/// below the least the trial's link metrics saw over every tick, and over 0.3 s with the plain
/// coupling below zero by the end, as those metrics say.
#[test]
fn the_kept_forces_carry_the_channel_energy() {
    let fixtures = load_fixtures(&vfbench_sim::repo_root()).unwrap();
    let outputs = Outputs { record_forces: true, ..Default::default() };
    let mut c = TrialConfig::new(Condition::ProbMultiModal, 3);
    c.settings.time_limit_s = 4.0;
    let without = run_trial(&c, &fixtures, &outputs).unwrap();
    assert!(!without.forces.is_empty() && without.forces.iter().all(|s| s.network_energy_j.is_none()));
    c.settings.link = Some(link(r#"{"round_trip_s": 0.3, "coupling": "plain"}"#));
    let over = run_trial(&c, &fixtures, &outputs).unwrap();
    let least = over.metrics.link.as_ref().unwrap().min_network_energy_j;
    let energies: Vec<f64> = over.forces.iter().map(|s| s.network_energy_j.unwrap()).collect();
    assert_eq!(energies.len(), over.forces.len());
    assert!(energies.iter().all(|&e| e >= least - 1e-9), "least {least}");
    let lowest_sample = energies.iter().copied().fold(f64::INFINITY, f64::min);
    assert!(lowest_sample < 0.0 && lowest_sample - least < 0.05 * least.abs(), "samples {lowest_sample} vs ticks {least}");
}

#[test]
fn jitter_and_loss_are_seeded() {
    let lossy = r#"{"profile": "geo-relay", "jitter_s": 0.02, "loss_rate": 0.05, "mean_burst_packets": 10}"#;
    let a = trial(4, 4.0, Some(link(lossy)));
    let b = trial(4, 4.0, Some(link(lossy)));
    assert_eq!(a, b);
    let lost = a.link.as_ref().unwrap().packets_lost;
    // About 5 % of 4000 packets each way.
    assert!(lost.iter().all(|&n| (100..=320).contains(&n)), "{lost:?}");
}

#[test]
fn bad_link_settings_are_refused_by_name() {
    let refused = |json: &str| {
        let mut s = vfbench_trial::TrialSettings { link: Some(link(json)), ..Default::default() };
        s.time_limit_s = 1.0;
        s.validate().unwrap_err().to_string()
    };
    let e = refused(r#"{"profile": "mars"}"#);
    assert!(
        e.contains("trial.link.profile: unknown profile \"mars\"; the named ones are ideal, ground, geo-relay, analog-1, tdrss, rotex"),
        "{e}"
    );
    let e = refused(r#"{"profile": "tdrss", "round_trip_s": 1.0}"#);
    assert!(e.contains("trial.link: name either a profile or round_trip_s, not both or neither"), "{e}");
    let e = refused(r#"{"round_trip_s": 30}"#);
    assert!(e.contains("delay and jitter must be ≥ 0 s with delay + jitter ≤ 10 s, got 15 s and 0 s"), "{e}");
    let e = refused(r#"{"round_trip_s": 0.1, "loss_rate": 1.0}"#);
    assert!(e.contains("trial.link.loss_rate: must be within [0, 1), got 1"), "{e}");
    let e = refused(r#"{"round_trip_s": 0.1, "packet_rate_hz": 5000}"#);
    assert!(e.contains("trial.link.packet_rate_hz: must be within [1, 1000] Hz"), "{e}");
    let e = refused(r#"{"round_trip_s": 0.1, "coupling": "wave", "wave_impedance_n_s_per_m": 0}"#);
    assert!(e.contains("trial.link.wave_impedance_n_s_per_m: must be within [0.1, 10000] N·s/m, got 0"), "{e}");
    let e = refused(r#"{"round_trip_s": 0.1, "blackouts": [[2, 1]]}"#);
    assert!(e.contains("must be an interval 0 ≤ start < end (s), got [2, 1)"), "{e}");
    assert!(serde_json::from_str::<LinkSettings>(r#"{"delay": 1}"#).is_err(), "unknown keys are refused");
}

#[test]
fn a_predictive_display_takes_effect_and_is_named_only_where_it_is_on() {
    let plain = trial(3, 20.0, Some(link(r#"{"round_trip_s": 1.0, "coupling": "wave"}"#)));
    let predicted = trial(3, 20.0, Some(link(r#"{"round_trip_s": 1.0, "coupling": "wave", "predictive_display": true}"#)));
    assert_ne!(plain, predicted, "the console's picture and the waits changed nothing");
    assert!(predicted.link.as_ref().expect("link metrics").predictive_display);
    assert!(!plain.link.as_ref().expect("link metrics").predictive_display);
    // Off, it is not written: the records and configurations made before it read and write as
    // they did.
    let off = serde_json::to_string(&LinkSettings::default()).unwrap();
    assert!(!off.contains("predictive_display"), "{off}");
    let metrics = serde_json::to_string(plain.link.as_ref().unwrap()).unwrap();
    assert!(!metrics.contains("predictive_display"), "{metrics}");
}

/// `trial.operator_delay_adaptation` (`operator/hand.rs`): without a link it changes nothing, to
/// the last digit (the round trip is zero, the gain the participant's); over a 1 s round trip
/// it is another trial; with the predictive display the person sees no delay and does not adapt.
/// Off, it is not written.
#[test]
fn the_operators_delay_adaptation_acts_only_on_a_delayed_loop() {
    let fixtures = load_fixtures(&vfbench_sim::repo_root()).unwrap();
    let run = |adapted: bool, link: Option<LinkSettings>| {
        let mut c = TrialConfig::new(Condition::ProbMultiModal, 3);
        c.settings.time_limit_s = 20.0;
        c.settings.link = link;
        c.settings.operator_delay_adaptation = adapted;
        run_trial(&c, &fixtures, &Outputs::default()).unwrap().metrics
    };
    assert_eq!(run(true, None), run(false, None));
    let delayed = || Some(link(r#"{"round_trip_s": 1.0, "coupling": "wave"}"#));
    assert_ne!(run(true, delayed()), run(false, delayed()), "the adaptation changed nothing over 1 s");
    let predicted = || Some(link(r#"{"round_trip_s": 1.0, "coupling": "wave", "predictive_display": true}"#));
    assert_eq!(run(true, predicted()), run(false, predicted()));
    let off = serde_json::to_string(&vfbench_trial::TrialSettings::default()).unwrap();
    assert!(!off.contains("operator_delay_adaptation"), "{off}");
}
