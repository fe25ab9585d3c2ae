use vfbench_sim::*;
fn main() {
    let mut sim = Sim::load(default_scene_path()).unwrap();
    sim.reset_to_keyframe("home").unwrap();
    let mut r = Renderer::new(&sim, 640, 480).unwrap();
    let cam = sim.camera("cam1").unwrap();
    let f = r.render(&mut sim, cam, Channels::RgbDepth).unwrap();
    let g = f.gray();
    image::save_png_gray("/tmp/cam1_gray.png", f.width, f.height, &g).unwrap();
    let k = f.intrinsics.unwrap();
    let inv = f.world_from_camera.inverse();
    for l in ['A','B','C','D','E','F'] {
        let p = sim.site_pose(sim.site(&format!("socket_{l}")).unwrap()).translation.vector;
        let (u, v) = k.project(&(inv * nalgebra::Point3::from(p)).coords).unwrap();
        // sample gray at housing wall: offset 4 mm towards -x world (across)
        let pw = p + nalgebra::Vector3::new(0.0035, 0.0, 0.006);
        let (uw, vw) = k.project(&(inv * nalgebra::Point3::from(pw)).coords).unwrap();
        println!("{l}: centre ({u:.1},{v:.1}) gray {} wall ({uw:.0},{vw:.0}) gray {}", g[(v as usize)*640 + u as usize], g[(vw as usize)*640 + uw as usize]);
    }
    let mut hist = [0usize; 8];
    for &x in &g { hist[(x / 32) as usize] += 1; }
    println!("hist {:?}", hist);
}
