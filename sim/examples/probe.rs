use nalgebra::*;
use vfbench_sim::*;
fn main() {
    let mut sim = Sim::load(default_scene_path()).unwrap();
    let arm = sim.arm("remote_").unwrap();
    let target_rot = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), 90f64.to_radians())
        * UnitQuaternion::from_axis_angle(&Vector3::x_axis(), 180f64.to_radians());
    let target_p = Vector3::new(0.55, 0.0, models::cubesat::BOARD_TOP_Z_M + 0.12);
    let mut q = ArmVector::from_column_slice(&[0.0, 44.23f64.to_radians(), 0.0, -91.76f64.to_radians(), 0.0, 44.01f64.to_radians(), 1.5708]);
    for it in 0..50 {
        sim.set_arm_state(&arm, &q, &ArmVector::zeros()).unwrap();
        sim.refresh().unwrap();
        let s = sim.arm_state(&arm);
        let ep = target_p - s.world_from_ee.translation.vector;
        let er = (target_rot * s.world_from_ee.rotation.inverse()).scaled_axis();
        let e = Vector6::new(ep.x, ep.y, ep.z, er.x, er.y, er.z);
        if it % 10 == 0 || e.norm() < 1e-10 { println!("it {it} err {:e}", e.norm()); }
        if e.norm() < 1e-12 { break; }
        let j = s.jacobian_ee;
        let jjt = j * j.transpose() + Matrix6::identity() * 1e-6;
        let dq = j.transpose() * jjt.try_inverse().unwrap() * e;
        q += dq;
    }
    println!("q = {:?}", q.iter().map(|v| format!("{:.6}", v)).collect::<Vec<_>>());
    let s = sim.arm_state(&arm);
    println!("ee {:?}\nbias {:?}", s.world_from_ee, s.bias_torque.transpose());
    let cam = sim.camera("cam1").unwrap();
    println!("cam {:?}", vfbench_sim::render::optical_from_mujoco(sim.camera_pose_mujoco(cam)));
}
