//! What the recording draws, as rerun archetypes: covariance ellipsoids, the arms' geoms, the
//! trajectory fixture's GMM, the gating weights' colours.

use anyhow::Result;
use nalgebra::{Matrix3, UnitQuaternion, Vector3};
use vfbench_controller::gaussian::Gaussian;
use vfbench_controller::gmm::Gmm;
use vfbench_controller::manifold::Cov6;
use vfbench_controller::trajectory::TrajectoryFixture;
use vfbench_sim::models::cubesat;
use vfbench_sim::{GeomInfo, GeomShape, Sim};

use super::layout::FORCE_SERIES;
use super::sdk as rerun;

pub(super) fn v3(v: &Vector3<f64>) -> [f32; 3] {
    [v.x as f32, v.y as f32, v.z as f32]
}

/// Half axes (3σ) and orientation of the position block of a covariance.
pub(super) fn ellipsoid(cov: &Matrix3<f64>, cap_m: f64) -> ([f32; 3], rerun::Quaternion) {
    let sym = 0.5 * (cov + cov.transpose());
    let eig = sym.symmetric_eigen();
    let mut axes = eig.eigenvectors;
    if axes.determinant() < 0.0 {
        axes.column_mut(2).neg_mut();
    }
    let q = UnitQuaternion::from_matrix(&axes);
    let half = eig.eigenvalues.map(|l| (3.0 * l.max(0.0).sqrt()).min(cap_m).max(1e-5));
    ([half.x as f32, half.y as f32, half.z as f32], rerun::Quaternion::from_xyzw([q.i as f32, q.j as f32, q.k as f32, q.w as f32]))
}

pub(super) fn position_block(c: &Cov6) -> Matrix3<f64> {
    c.fixed_view::<3, 3>(0, 0).into_owned()
}

/// The geoms of one arm at their current poses, one batch per primitive.
pub(super) fn log_geoms(rec: &rerun::RecordingStream, sim: &Sim, path: &str, geoms: &[GeomInfo]) -> Result<()> {
    let quat = |q: &UnitQuaternion<f64>| rerun::Quaternion::from_xyzw([q.i as f32, q.j as f32, q.k as f32, q.w as f32]);
    let colour = |g: &GeomInfo| {
        let c = g.rgba.map(|v| (v.clamp(0.0, 1.0) * 255.0).round() as u8);
        rerun::Color::from_unmultiplied_rgba(c[0], c[1], c[2], c[3])
    };
    let (mut capsules, mut cylinders, mut boxes, mut spheres) = (Vec::new(), Vec::new(), Vec::new(), Vec::new());
    for g in geoms {
        let pose = sim.geom_pose(g.id)?;
        match g.shape {
            // rerun's capsule runs from its origin along +z: start at the lower cap's centre.
            GeomShape::Capsule { radius_m, half_length_m } => {
                let start = pose * nalgebra::Point3::new(0.0, 0.0, -half_length_m);
                capsules.push((v3(&start.coords), quat(&pose.rotation), (2.0 * half_length_m) as f32, radius_m as f32, colour(g)));
            }
            GeomShape::Cylinder { radius_m, half_length_m } => {
                cylinders.push((
                    v3(&pose.translation.vector),
                    quat(&pose.rotation),
                    (2.0 * half_length_m) as f32,
                    radius_m as f32,
                    colour(g),
                ));
            }
            GeomShape::Box { half_extents_m: h } => {
                boxes.push((v3(&pose.translation.vector), quat(&pose.rotation), [h[0] as f32, h[1] as f32, h[2] as f32], colour(g)));
            }
            GeomShape::Sphere { radius_m } => spheres.push((v3(&pose.translation.vector), radius_m as f32, colour(g))),
            GeomShape::Other => {}
        }
    }
    if !capsules.is_empty() {
        rec.log(
            format!("{path}/capsules"),
            &rerun::Capsules3D::from_lengths_and_radii(capsules.iter().map(|c| c.2), capsules.iter().map(|c| c.3))
                .with_translations(capsules.iter().map(|c| c.0))
                .with_quaternions(capsules.iter().map(|c| c.1))
                .with_colors(capsules.iter().map(|c| c.4)),
        )?;
    }
    if !cylinders.is_empty() {
        rec.log(
            format!("{path}/cylinders"),
            &rerun::Cylinders3D::from_lengths_and_radii(cylinders.iter().map(|c| c.2), cylinders.iter().map(|c| c.3))
                .with_centers(cylinders.iter().map(|c| c.0))
                .with_quaternions(cylinders.iter().map(|c| c.1))
                .with_colors(cylinders.iter().map(|c| c.4)),
        )?;
    }
    if !boxes.is_empty() {
        rec.log(
            format!("{path}/boxes"),
            &rerun::Boxes3D::from_centers_and_half_sizes(boxes.iter().map(|b| b.0), boxes.iter().map(|b| b.2))
                .with_quaternions(boxes.iter().map(|b| b.1))
                .with_colors(boxes.iter().map(|b| b.3))
                .with_fill_mode(rerun::FillMode::Solid),
        )?;
    }
    if !spheres.is_empty() {
        rec.log(
            format!("{path}/spheres"),
            &rerun::Ellipsoids3D::from_centers_and_radii(spheres.iter().map(|s| s.0), spheres.iter().map(|s| s.1))
                .with_colors(spheres.iter().map(|s| s.2))
                .with_fill_mode(rerun::FillMode::Solid),
        )?;
    }
    Ok(())
}

/// Grey at ĥ = 0 to yellow at ĥ = 1.
pub(super) fn weight_colour(h: f64) -> rerun::Color {
    let h = if h.is_finite() { h.clamp(0.0, 1.0) } else { 0.0 };
    let mix = |a: f64, b: f64| (a + (b - a) * h).round() as u8;
    rerun::Color::from_rgb(mix(140.0, 255.0), mix(140.0, 221.0), mix(140.0, 0.0))
}

pub(super) fn log_gaussians(
    rec: &rerun::RecordingStream,
    path: &str,
    gaussians: &[Gaussian],
    colour: rerun::Color,
    cap_m: f64,
    is_static: bool,
) -> Result<()> {
    let (mut centers, mut halves, mut rotations) = (Vec::new(), Vec::new(), Vec::new());
    for g in gaussians {
        let (h, q) = ellipsoid(&position_block(&g.cov), cap_m);
        centers.push(v3(&g.mean.position));
        halves.push(h);
        rotations.push(q);
    }
    let e = rerun::Ellipsoids3D::from_centers_and_half_sizes(centers, halves).with_quaternions(rotations).with_colors([colour]);
    if is_static {
        rec.log_static(path, &e)?;
    } else {
        rec.log(path, &e)?;
    }
    Ok(())
}

/// The GMM's components on R¹ × R³ × S³ (static): each component's mean position and the 3σ
/// ellipsoid of its position marginal (the [dp] block of its [dt; dp; r] covariance, capped at
/// 5 cm), labelled with its index (short: longer labels of overlapping components clutter the
/// view); the components' times t_k and priors π_k as a table in `…/components`.
pub(super) fn log_gmm(rec: &rerun::RecordingStream, path: &str, gmm: &Gmm, colour: rerun::Color) -> Result<()> {
    let rgb = colour.to_array();
    let (mut centers, mut halves, mut rotations, mut labels) = (Vec::new(), Vec::new(), Vec::new(), Vec::new());
    let mut table = String::from("| k | t_k | π_k | mean position (m) |\n|---|---:|---:|---|\n");
    for (k, c) in gmm.components.iter().enumerate() {
        let (h, q) = ellipsoid(&c.cov.fixed_view::<3, 3>(1, 1).into_owned(), 0.05);
        let p = c.pose.position;
        centers.push(v3(&p));
        halves.push(h);
        rotations.push(q);
        labels.push(format!("k{k}"));
        table.push_str(&format!("| {k} | {:.3} | {:.3} | ({:.4}, {:.4}, {:.4}) |\n", c.t, c.prior, p.x, p.y, p.z));
    }
    rec.log_static(
        path,
        &rerun::Ellipsoids3D::from_centers_and_half_sizes(centers, halves)
            .with_quaternions(rotations)
            .with_labels(labels)
            .with_colors([rerun::Color::from_unmultiplied_rgba(rgb[0], rgb[1], rgb[2], 110)]),
    )?;
    rec.log_static(format!("{path}/components"), &rerun::TextDocument::from_markdown(table))?;
    Ok(())
}

/// The force and gating series' names and colours (static).
pub(super) fn log_series_styles(rec: &rerun::RecordingStream) -> Result<()> {
    for (name, colour) in FORCE_SERIES {
        rec.log_static(
            format!("plots/force/{name}"),
            &rerun::SeriesLines::new().with_names([*name]).with_colors([rerun::Color::from_rgb(colour[0], colour[1], colour[2])]),
        )?;
    }
    rec.log_static(
        "plots/gating/init_expert",
        &rerun::SeriesLines::new().with_names(["initialization expert"]).with_colors([rerun::Color::from_rgb(127, 127, 127)]),
    )?;
    rec.log_static(
        "plots/gating/unseen_target",
        &rerun::SeriesLines::new().with_names(["unseen target"]).with_colors([rerun::Color::from_rgb(23, 190, 207)]),
    )?;
    Ok(())
}

/// The backplane and the socket housings (static), labelled A–F; returns each socket's label
/// and the position of its body.
pub(super) fn log_board(rec: &rerun::RecordingStream, sim: &Sim) -> Result<Vec<(char, Vector3<f64>)>> {
    let b = cubesat::BACKPLANE_POS_M;
    let h = cubesat::BOARD_HALF_M;
    rec.log_static(
        "world/board",
        &rerun::Boxes3D::from_centers_and_half_sizes(
            [[b[0] as f32, b[1] as f32, (cubesat::BOARD_TOP_Z_M - h[2]) as f32]],
            [[h[0] as f32, h[1] as f32, h[2] as f32]],
        )
        .with_colors([rerun::Color::from_rgb(13, 51, 28)]),
    )?;
    let (mut centers, mut halves, mut rotations, mut labels) = (Vec::new(), Vec::new(), Vec::new(), Vec::new());
    let mut sockets = Vec::new();
    let (x0, x1) = cubesat::housing_extent_x_m();
    let hw = cubesat::housing_half_width_m();
    let hz = cubesat::housing_height_m();
    for s in cubesat::SOCKETS.iter() {
        let body = sim.body(&format!("socket_{}", s.label))?;
        let pose = sim.body_pose(body)?;
        sockets.push((s.label, pose.translation.vector));
        let centre = pose * nalgebra::Point3::new(0.5 * (x0 + x1), 0.0, 0.5 * hz);
        centers.push(v3(&centre.coords));
        halves.push([(0.5 * (x1 - x0)) as f32, hw as f32, (0.5 * hz) as f32]);
        let q = pose.rotation;
        rotations.push(rerun::Quaternion::from_xyzw([q.i as f32, q.j as f32, q.k as f32, q.w as f32]));
        labels.push(s.label.to_string());
    }
    rec.log_static(
        "world/sockets",
        &rerun::Boxes3D::from_centers_and_half_sizes(centers, halves)
            .with_quaternions(rotations)
            .with_labels(labels)
            .with_colors([rerun::Color::from_rgb(219, 214, 199)]),
    )?;
    Ok(sockets)
}

/// The trajectory fixture (static): its GMM's components, or every tenth sample of a fixture
/// made from samples, and its samples' path.
pub(super) fn log_trajectory_fixture(rec: &rerun::RecordingStream, tf: &TrajectoryFixture) -> Result<()> {
    let orange = rerun::Color::from_rgb(255, 127, 14);
    match tf.gmm() {
        Some(gmm) => log_gmm(rec, "world/trajectory_fixture", gmm, orange)?,
        None => {
            let every_tenth: Vec<Gaussian> = tf.samples().iter().step_by(10).copied().collect();
            log_gaussians(rec, "world/trajectory_fixture", &every_tenth, orange, 0.02, true)?;
        }
    }
    let path: Vec<[f32; 3]> = tf.samples().iter().map(|g| v3(&g.mean.position)).collect();
    rec.log_static("world/trajectory_fixture/path", &rerun::LineStrips3D::new([path]).with_colors([orange]).with_radii([0.0008f32]))?;
    Ok(())
}
