//! The predictive display that knows contact (`trial/src/predictor.rs`): the shown tool stops on
//! a socket's floor when it is captured, on a housing's rim when its footprint overlaps one, on the
//! board's top elsewhere, and is the command wherever the command is above that. The expected
//! heights are the model's constants summed by hand (board top, cavity floor, cavity depth), not
//! the predictor's own arithmetic; the link shows the lifted command only with such a display.

// A test or benchmark: its failure is its panic.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use nalgebra::Vector3;
use proptest::prelude::*;
use vfbench_controller::manifold::{Pose, Quat};
use vfbench_sim::models::cubesat;
use vfbench_trial::geometry::socket_insertion_pose;
use vfbench_trial::link::LinkSettings;
use vfbench_trial::predictor::ContactPredictor;

/// Socket F's insertion pose moved by (dx, dy) in the world and raised by dz (m).
fn near_f(dx: f64, dy: f64, dz: f64) -> Pose {
    let f = socket_insertion_pose(&cubesat::socket('F').unwrap());
    Pose::new(f.position + Vector3::new(dx, dy, dz), f.rotation)
}

/// The cavity floor's height (where the tip rests fully in), the rim's, and the board's top (m).
fn heights() -> (f64, f64, f64) {
    let floor = cubesat::BOARD_TOP_Z_M + cubesat::FLOOR_M;
    (floor, floor + cubesat::CAVITY_DEPTH_M, cubesat::BOARD_TOP_Z_M)
}

#[test]
fn a_captured_plug_goes_to_the_floor_and_an_uncaptured_one_stops_on_the_rim() {
    let predictor = ContactPredictor::new();
    let (floor, rim, _) = heights();
    // On the axis, commanded 5 mm below the floor: shown on the floor, nothing else changed.
    let command = near_f(0.0, 0.0, -0.005);
    let shown = predictor.shown(&command);
    assert!((shown.position.z - floor).abs() < 1e-12, "{} against {floor}", shown.position.z);
    assert_eq!((shown.position.x, shown.position.y, shown.rotation), (command.position.x, command.position.y, command.rotation));
    // 0.5 mm off the axis is within the capture (0.7 mm): the floor still.
    assert!((predictor.shown(&near_f(0.0005, 0.0, -0.005)).position.z - floor).abs() < 1e-12);
    // 3 mm off, across the housing's short side: on the rim.
    assert!((predictor.shown(&near_f(0.003, 0.0, -0.005)).position.z - rim).abs() < 1e-12);
    // On the axis but turned 10° about the vertical: on the rim.
    let turned = near_f(0.0, 0.0, -0.005);
    let turned = Pose::new(turned.position, Quat::from_axis_angle(&Vector3::z(), 10f64.to_radians()) * turned.rotation);
    assert!((predictor.shown(&turned).position.z - rim).abs() < 1e-12);
}

#[test]
fn between_the_housings_the_plug_stops_on_the_board_and_above_it_is_shown_where_commanded() {
    let predictor = ContactPredictor::new();
    let (_, rim, board_top) = heights();
    // Halfway between F (x = −30 mm) and E (x = 0) on the board: a housing is 4.1 mm wide on
    // either side of its axis, the plug 2.5 mm, so 15 mm from both axes nothing overlaps.
    let between = near_f(0.015, 0.0, -0.002);
    assert!((predictor.shown(&between).position.z - board_top).abs() < 1e-12);
    // 10 mm from F's axis the plug's 2.5 mm half-width still reaches F's housing (its edge 4.1 mm
    // from the axis, so 6.6 mm < 10 mm: no), while at 6 mm it does (6 − 2.5 = 3.5 < 4.1).
    assert!((predictor.shown(&near_f(0.010, 0.0, -0.002)).position.z - board_top).abs() < 1e-12);
    assert!((predictor.shown(&near_f(0.006, 0.0, -0.002)).position.z - rim).abs() < 1e-12);
    // A command above every obstacle is shown as it is.
    let above = near_f(0.003, 0.002, 0.02);
    assert_eq!(predictor.shown(&above), above);
}

#[test]
fn a_display_that_knows_contact_without_a_predictive_display_is_refused_by_name() {
    let settings: LinkSettings = serde_json::from_str(r#"{"round_trip_s": 7.0, "predictive_contact": true}"#).unwrap();
    let message = settings.validate().unwrap_err().to_string();
    assert!(message.contains("trial.link.predictive_contact") && message.contains("predictive_display"), "{message}");
    let settings: LinkSettings =
        serde_json::from_str(r#"{"round_trip_s": 7.0, "predictive_display": true, "predictive_contact": true}"#).unwrap();
    settings.validate().unwrap();
    // Off, the setting is not written (the studies made before it read as they were).
    let off: LinkSettings = serde_json::from_str(r#"{"round_trip_s": 7.0, "predictive_display": true}"#).unwrap();
    assert!(!serde_json::to_string(&off).unwrap().contains("predictive_contact"));
}

proptest! {
    /// Wherever the hand commands the tool, the display shows it at the command's place and
    /// orientation, never lower than the command and never below the board's top, and as the
    /// command itself once the command is above the rims.
    #[test]
    fn the_shown_tool_is_the_command_lifted_to_the_board(
        dx in -0.08f64..0.08, dy in -0.06f64..0.06, dz in -0.02f64..0.03, yaw_deg in -30f64..30.0,
    ) {
        let predictor = ContactPredictor::new();
        let (_, rim, board_top) = heights();
        let base = near_f(dx, dy, dz);
        let command = Pose::new(base.position, Quat::from_axis_angle(&Vector3::z(), yaw_deg.to_radians()) * base.rotation);
        let shown = predictor.shown(&command);
        prop_assert_eq!((shown.position.x, shown.position.y, shown.rotation), (command.position.x, command.position.y, command.rotation));
        prop_assert!(shown.position.z >= command.position.z && shown.position.z >= board_top);
        prop_assert!(shown.position.z <= rim + 1e-12 || shown.position.z == command.position.z);
        if command.position.z >= rim {
            prop_assert_eq!(shown, command);
        }
    }
}

#[test]
fn the_link_shows_the_lifted_command_only_with_a_display_that_knows_contact() {
    use vfbench_controller::teleop::FrameMap;
    use vfbench_trial::link::TrialLink;
    let frames = FrameMap { remote_from_input: Pose::new(Vector3::zeros(), Quat::new(1.0, 0.0, 0.0, 0.0)) };
    // The hand commands the plug 3 mm beside F's axis and 5 mm below its floor: into the housing.
    let command = near_f(0.003, 0.0, -0.005);
    let start = near_f(0.0, 0.0, 0.2);
    let settings = |json: &str| -> LinkSettings { serde_json::from_str(json).unwrap() };
    let delayed = TrialLink::new(&settings(r#"{"round_trip_s": 7.0}"#), 1, start).unwrap();
    let kinematic = TrialLink::new(&settings(r#"{"round_trip_s": 7.0, "predictive_display": true}"#), 1, start).unwrap();
    let contact =
        TrialLink::new(&settings(r#"{"round_trip_s": 7.0, "predictive_display": true, "predictive_contact": true}"#), 1, start).unwrap();
    // Without a predictive display the console shows the remote as the downlink last did.
    assert_eq!(delayed.console_remote(&frames, &command), start);
    // The kinematic display shows the command, inside the housing; the other stops it on the rim.
    assert_eq!(kinematic.console_remote(&frames, &command), command);
    let (_, rim, _) = heights();
    let shown = contact.console_remote(&frames, &command);
    assert!((shown.position.z - rim).abs() < 1e-12 && shown.position.xy() == command.position.xy());
    assert!(contact.metrics().predictive_contact && !kinematic.metrics().predictive_contact);
}
