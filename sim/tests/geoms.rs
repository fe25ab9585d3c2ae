//! The geoms a recording draws are the model's: shapes and sizes as the MJCF writes them, poses
//! that move with the arm.

// A test or benchmark: its failure is its panic.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use approx::assert_relative_eq;
use vfbench_sim::{GeomShape, Sim};

#[test]
fn an_arms_geoms_are_the_models() {
    let mut sim = Sim::load(vfbench_sim::default_scene_path()).unwrap();
    let link1 = sim.body("remote_link1").unwrap();
    let link6 = sim.body("remote_link6").unwrap();
    let plug = sim.body("remote_plug").unwrap();
    let geoms = sim.geoms_of(&[link1, link6, plug]).unwrap();
    // models/lwr/lwr_remote.xml: link1 a capsule fromto 0..0.2 m of radius 0.06, link6 a sphere
    // of 0.05, the plug a box of half extents 12.7 × 2.5 × 3.5 mm.
    assert_eq!(geoms.len(), 3, "{geoms:?}");
    assert_eq!(geoms[0].body, link1);
    match geoms[0].shape {
        GeomShape::Capsule { radius_m, half_length_m } => {
            assert_relative_eq!(radius_m, 0.06);
            assert_relative_eq!(half_length_m, 0.1, epsilon = 1e-12);
        }
        other => panic!("link1: {other:?}"),
    }
    assert_eq!(geoms[1].shape, GeomShape::Sphere { radius_m: 0.05 });
    match geoms[2].shape {
        GeomShape::Box { half_extents_m } => assert_relative_eq!(half_extents_m.as_slice(), [0.0127, 0.0025, 0.0035].as_slice()),
        other => panic!("plug: {other:?}"),
    }
    // The capsule's centre is half-way along its segment from the body's origin.
    sim.step().unwrap();
    let body = sim.body_pose(link1).unwrap();
    let centre = sim.geom_pose(geoms[0].id).unwrap();
    assert_relative_eq!((body.inverse() * centre).translation.vector, nalgebra::Vector3::new(0.0, 0.0, 0.1), epsilon = 1e-9);
}
