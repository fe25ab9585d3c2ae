use vfbench_sim::*;
fn main() {
    let mut sim = Sim::load(default_scene_path()).unwrap();
    sim.reset_to_keyframe("home").unwrap();
    let mut r = Renderer::new(&sim, 640, 480).unwrap();
    for name in ["cam1", "cam2"] {
        let cam = sim.camera(name).unwrap();
        let t = std::time::Instant::now();
        let f = r.render(&mut sim, cam, Channels::RgbDepth).unwrap();
        println!("{name} {:?} depth centre {:?}", t.elapsed(), f.depth_at(320, 240));
        image::save_png_rgb(format!("/tmp/{name}.png"), f.width, f.height, &f.rgb).unwrap();
    }
}
