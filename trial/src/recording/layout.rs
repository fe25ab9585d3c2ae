//! The layout every recording carries (a rerun blueprint) and the names and colours of its
//! series.

use super::sdk as rerun;

/// The timeline every entity is logged on: simulated seconds.
pub const TIMELINE: &str = "sim_time";

/// The force series and their colours (the study's figures' palette: fused purple, visual
/// yellow-green, trajectory orange, contact red, hand blue).
pub const FORCE_SERIES: &[(&str, [u8; 3])] = &[
    ("fused", [148, 103, 189]),
    ("visual", [188, 189, 34]),
    ("trajectory", [255, 127, 14]),
    ("contact", [214, 39, 40]),
    ("hand", [31, 119, 180]),
];

/// The stiffness series: K_VS's diagonal entries along x and y (N/m; z, the insertion axis, is
/// zero by VI-A(a)) and about the three axes (N·m/rad, `rot_*`, not in the layout's plot).
pub const STIFFNESS_SERIES: [(&str, usize); 5] = [("x", 0), ("y", 1), ("rot_x", 3), ("rot_y", 4), ("rot_z", 5)];

/// The names of the views of the layout every recording carries ([`layout`]).
pub const LAYOUT_VIEWS: [&str; 7] = [
    "Scene",
    "Tool close-up",
    "CAM1: what the detector saw",
    "Forces (N)",
    "Gating weights (normalised)",
    "Stiffness K_VS (N/m)",
    "Operator",
];

/// The layout sent with every recording (a rerun blueprint, made active and default): the whole
/// scene and a close-up that follows the tool (`world/tool`) on the left; CAM1's image with its
/// detections, the forces, the gating weights and the operator's phases on the right; the side
/// panels collapsed, the time cursor following the data (a finished file opens at its end).
pub fn layout() -> rerun::blueprint::Blueprint {
    use rerun::blueprint::components::{PanelState, PlayState};
    use rerun::blueprint::{
        Blueprint, BlueprintPanel, Horizontal, SelectionPanel, Spatial2DView, Spatial3DView, TextLogView, TimePanel, TimeSeriesView,
        Vertical,
    };
    let [scene, close, cam, forces, gating, stiffness, operator] = LAYOUT_VIEWS;
    Blueprint::new(
        Horizontal::new([
            Vertical::new([
                Spatial3DView::new(scene).with_origin("/world").into(),
                // Without the arms' links and the trajectory's path the view fits the board and
                // the tool: a close-up.
                Spatial3DView::new(close)
                    .with_origin("/world/tool")
                    .with_contents([
                        "/world/board",
                        "/world/sockets",
                        "/world/connectors",
                        "/world/ee",
                        "/world/moe/**",
                        "/world/fused/**",
                        "/world/remote_arm/boxes",
                        "/world/operator/**",
                    ])
                    .into(),
            ])
            .with_row_shares([0.55, 0.45])
            .into(),
            Vertical::new([
                Spatial2DView::new(cam).with_origin("/world/cam1/image").into(),
                TimeSeriesView::new(forces).with_origin("/plots/force").into(),
                TimeSeriesView::new(gating).with_origin("/plots/gating").into(),
                TimeSeriesView::new(stiffness).with_contents(["/plots/stiffness/x", "/plots/stiffness/y"]).into(),
                TextLogView::new(operator).with_origin("/operator").into(),
            ])
            .with_row_shares([0.3, 0.2, 0.18, 0.17, 0.15])
            .into(),
        ])
        .with_column_shares([0.55, 0.45]),
    )
    .with_auto_views(false)
    .with_blueprint_panel(BlueprintPanel::from_state(PanelState::Collapsed))
    .with_selection_panel(SelectionPanel::from_state(PanelState::Collapsed))
    // Opens at the end of the run (the outcome); scrub or press play from the start.
    // The time panel collapsed to its controls (the stream tree takes a third of the window).
    .with_time_panel(TimePanel::new().with_state(PanelState::Collapsed).with_timeline(TIMELINE).with_play_state(PlayState::Following))
}
