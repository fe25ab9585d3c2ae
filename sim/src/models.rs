//! The generator of the MJCF files in `models/` and the dimensions other crates need.
//!
//! MuJoCo 2.2.2 has no `<replicate>`, `<frame>` or attach-with-prefix, so two identical arms with
//! different names and six identical sockets would be hand-copied XML. Instead their numbers live
//! here, once, with their sources, and [`generated_files`] writes them out (`vfbench gen-models`).
//! A test fails when a committed file differs from what this module generates.
//!
//! Units: metres, kilograms, degrees in MJCF (compiler default), radians in Rust.

use std::fmt::Write as _;

/// Kinematics of the KUKA LWR 4+ in its zero configuration (arm straight up): standard DH with
/// alternating ±π/2 twists, d1 = 0.3105, d3 = 0.40, d5 = 0.39, d7 = 0.078 m
/// [CentroEPiaggio/kuka-lwr URDF; Corke's Robotics Toolbox `mdl_LWR`].
pub mod lwr {
    /// Height of the A2 axis above the base (d1).
    pub const D1_M: f64 = 0.3105;
    /// A2 to A4 (d3).
    pub const D3_M: f64 = 0.40;
    /// A4 to A6 (d5).
    pub const D5_M: f64 = 0.39;
    /// A6 to the flange (d7).
    pub const D7_M: f64 = 0.078;
    /// Joint limits A1…A7 (deg) [KUKA LWR 4+ specification, via RTB].
    pub const LIMITS_DEG: [f64; 7] = [170.0, 120.0, 170.0, 120.0, 170.0, 120.0, 170.0];
    /// Maximum joint torques A1…A7 (Nm) [KUKA LWR 4+ specification].
    pub const TORQUE_LIMITS_NM: [f64; 7] = [176.0, 176.0, 100.0, 100.0, 100.0, 38.0, 38.0];
    /// Link masses 1…7 (kg) [Gaz, Flacco, De Luca, ICRA 2014, via RTB `mdl_LWR`].
    pub const MASSES_KG: [f64; 7] = [4.0, 4.0, 3.0, 2.7, 1.7, 1.8, 0.3];
    /// Link radii (m) for the cylinder inertia approximation and the capsule collision geometry.
    /// Assumption: KUKA published no inertia tensors; a solid cylinder of the link's length and
    /// this radius is used (models/lwr/README.md).
    pub const RADII_M: [f64; 7] = [0.06, 0.06, 0.06, 0.06, 0.05, 0.05, 0.04];
    /// Joint axes in the zero configuration (KUKA convention: A2 and A6 about +y, A4 about −y).
    pub const AXES: [[f64; 3]; 7] = [[0., 0., 1.], [0., 1., 0.], [0., 0., 1.], [0., -1., 0.], [0., 0., 1.], [0., 1., 0.], [0., 0., 1.]];
}

/// The CubeSat backplane and its sockets, and the plug on the subsystem board.
pub mod cubesat {
    /// Board of PC/104 size, ≈ 90 × 96 mm [PC/104 specification; CubeSat Kit], 1.6 mm FR-4.
    pub const BOARD_HALF_M: [f64; 3] = [0.045, 0.048, 0.0008];
    /// The board sits on a 20 mm mounting block on the table.
    pub const MOUNT_HEIGHT_M: f64 = 0.02;
    /// Backplane position on the table (board centre, table surface z = 0): in reach of the
    /// remote arm based at the origin.
    pub const BACKPLANE_POS_M: [f64; 3] = [0.55, 0.0, MOUNT_HEIGHT_M];
    /// Height of the board's top surface in the world.
    pub const BOARD_TOP_Z_M: f64 = MOUNT_HEIGHT_M + 2.0 * BOARD_HALF_M[2];

    /// Plug body: a 2×10 header of 2.54 mm pitch (Harwin M20 family): 25.4 × 5.0 mm, 7 mm tall.
    pub const PLUG_HALF_M: [f64; 3] = [0.0127, 0.0025, 0.0035];
    /// Clearance per side between plug and cavity (DESIGN.md contact probe).
    pub const CLEARANCE_M: f64 = 0.0001;
    /// Width of the 45° lead-in chamfer on the cavity's top inner edges. Lateral capture range is
    /// clearance + chamfer = 0.7 mm, the paper's position tolerance (Section VI-C).
    pub const CHAMFER_M: f64 = 0.0006;
    /// Cavity depth above its floor (the plug goes this deep at full insertion).
    pub const CAVITY_DEPTH_M: f64 = 0.006;
    /// Socket floor thickness (cavity floor above the board surface).
    pub const FLOOR_M: f64 = 0.001;
    /// Housing wall thickness, and the thicker wall at the polarity end (pin 1 side, local +x):
    /// the slot sits off-centre in the light housing, which shows 0° from 180° in an image.
    pub const WALL_M: f64 = 0.0015;
    /// … the polarity end's thicker wall (m).
    pub const KEY_WALL_M: f64 = 0.0045;
    /// Half-size of the cavity.
    pub const CAVITY_HALF_M: [f64; 2] = [PLUG_HALF_M[0] + CLEARANCE_M, PLUG_HALF_M[1] + CLEARANCE_M];

    /// One socket of the backplane.
    #[derive(Debug, Clone, Copy, PartialEq)]
    pub struct Socket {
        /// A–F.
        pub label: char,
        /// Cavity centre on the board surface, board frame (m).
        pub x_m: f64,
        /// … and y (m).
        pub y_m: f64,
        /// Direction of the polarity end (local +x) about the board normal (deg): 90 = +y.
        pub yaw_deg: f64,
        /// Damaged (E, Section VI-C): the trajectory fixture leads to it; it is never a target.
        pub damaged: bool,
    }

    /// Six sockets in two rows of three. Back row A B C, front row F E D (left to right as the
    /// operator looks along +y). B and D are turned by 180°; E is damaged (Section VI-C: the
    /// trajectory fixture leads to the damaged middle connector E, the target is front-left F).
    pub const SOCKETS: [Socket; 6] = [
        Socket { label: 'A', x_m: -0.030, y_m: 0.024, yaw_deg: 90.0, damaged: false },
        Socket { label: 'B', x_m: 0.000, y_m: 0.024, yaw_deg: -90.0, damaged: false },
        Socket { label: 'C', x_m: 0.030, y_m: 0.024, yaw_deg: 90.0, damaged: false },
        Socket { label: 'D', x_m: 0.030, y_m: -0.024, yaw_deg: -90.0, damaged: false },
        Socket { label: 'E', x_m: 0.000, y_m: -0.024, yaw_deg: 90.0, damaged: true },
        Socket { label: 'F', x_m: -0.030, y_m: -0.024, yaw_deg: 90.0, damaged: false },
    ];

    /// The socket with this label.
    pub fn socket(label: char) -> Option<Socket> {
        SOCKETS.iter().copied().find(|s| s.label == label.to_ascii_uppercase())
    }

    /// Outer half-length of a housing along its long axis is not symmetric: from the cavity centre
    /// it spans −(a + wall) … a + key wall.
    pub fn housing_extent_x_m() -> (f64, f64) {
        (-(CAVITY_HALF_M[0] + WALL_M), CAVITY_HALF_M[0] + KEY_WALL_M)
    }
    /// Outer half-width of a housing (m).
    pub fn housing_half_width_m() -> f64 {
        CAVITY_HALF_M[1] + WALL_M
    }
    /// Housing height above the board: floor and cavity (m).
    pub fn housing_height_m() -> f64 {
        FLOOR_M + CAVITY_DEPTH_M
    }
}

/// The remote arm's tool: gripper block, vertical subsystem board, plug at its lower edge, and the
/// in-hand camera CAM1. Tool frame = flange frame (z out of the flange, the insertion direction).
pub mod tool {
    /// Half sizes of the gripper block (m).
    pub const GRIPPER_HALF_M: [f64; 3] = [0.02, 0.03, 0.02];
    /// Subsystem board (vertical, in the tool's xz plane) [PC/104-like, shortened].
    pub const SUBSYSTEM_HALF_M: [f64; 3] = [0.03, 0.0008, 0.025];
    /// z of the subsystem board's lower edge.
    pub const BOARD_EDGE_Z_M: f64 = 2.0 * GRIPPER_HALF_M[2] + 2.0 * SUBSYSTEM_HALF_M[2];
    /// The end-effector site: centre of the plug's lower face.
    pub const EE_Z_M: f64 = BOARD_EDGE_Z_M + 2.0 * super::cubesat::PLUG_HALF_M[2];
    /// Mass of tool, board and plug together (kg), centre of mass at z = 0.05 m (assumption).
    pub const MASS_KG: f64 = 0.6;
    /// CAM1 position in the tool frame: past the board's end (+x) and beside it (+y).
    pub const CAM1_POS_M: [f64; 3] = [0.045, 0.03, 0.04];
    /// CAM1 tilts towards the plug: by this angle towards −x, and towards −y. The target is in
    /// view from 20 cm down to about 2 cm above the socket; closer, the plug hides it and the
    /// tracker keeps its last estimate (experiments: a hidden connector is not a missed one).
    pub const CAM1_TILT_X_DEG: f64 = 20.0;
    /// … and by this angle towards −y.
    pub const CAM1_TILT_Y_DEG: f64 = 12.0;
    /// CAM1 vertical field of view (deg): a common 640×480 board camera (≈ 70° diagonal).
    pub const CAM1_FOVY_DEG: f64 = 58.0;
}

fn fmt_num(v: f64) -> String {
    let s = format!("{:.6}", v);
    let s = s.trim_end_matches('0').trim_end_matches('.').to_string();
    if s == "-0" {
        "0".to_string()
    } else {
        s
    }
}

fn v3(v: [f64; 3]) -> String {
    format!("{} {} {}", fmt_num(v[0]), fmt_num(v[1]), fmt_num(v[2]))
}

const HEADER: &str = "<!-- GENERATED by `vfbench gen-models` from sim/src/models.rs: edit that file, not this one. -->";

/// What is attached to an arm's flange.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Attachment {
    /// The subsystem board with the plug and CAM1 (remote robot).
    SubsystemTool,
    /// A handle for the operator's hand (haptic input device).
    Handle,
}

/// One LWR with its name prefix, base placement and flange attachment.
pub fn lwr_mjcf(prefix: &str, base_pos_m: [f64; 3], attachment: Attachment) -> String {
    let mut x = String::new();
    let _ = writeln!(x, "<mujoco model=\"{prefix}lwr\">\n  {HEADER}");
    let _ = writeln!(x, "  <worldbody>");
    let _ = writeln!(x, "    <body name=\"{prefix}base\" pos=\"{}\" childclass=\"lwr\">", v3(base_pos_m));
    let _ = writeln!(x, "      <geom class=\"lwr_link\" type=\"cylinder\" size=\"0.07 0.055\" pos=\"0 0 0.055\"/>");
    // Joint origins along z in the zero configuration, relative to the previous link's origin.
    let a1_height = 0.1105;
    let offsets = [a1_height, lwr::D1_M - a1_height, 0.5 * lwr::D3_M, 0.5 * lwr::D3_M, 0.5 * lwr::D5_M, 0.5 * lwr::D5_M, 0.0];
    // Length of each link's segment (to the next joint, or to the flange for link 7).
    let lengths = [lwr::D1_M - a1_height, 0.5 * lwr::D3_M, 0.5 * lwr::D3_M, 0.5 * lwr::D5_M, 0.5 * lwr::D5_M, 0.0, lwr::D7_M];
    let mut indent = String::from("      ");
    for i in 0..7 {
        let (m, r, l) = (lwr::MASSES_KG[i], lwr::RADII_M[i], lengths[i].max(0.06));
        let com = 0.5 * lengths[i];
        let ixx = m * (3.0 * r * r + l * l) / 12.0;
        let izz = 0.5 * m * r * r;
        let class = if i < 4 { "lwr_proximal" } else { "lwr_distal" };
        let _ = writeln!(x, "{indent}<body name=\"{prefix}link{}\" pos=\"0 0 {}\">", i + 1, fmt_num(offsets[i]));
        indent.push_str("  ");
        let _ = writeln!(
            x,
            "{indent}<inertial pos=\"0 0 {}\" mass=\"{}\" diaginertia=\"{} {} {}\"/>",
            fmt_num(com),
            fmt_num(m),
            fmt_num(ixx),
            fmt_num(ixx),
            fmt_num(izz)
        );
        let lim = lwr::LIMITS_DEG[i];
        let _ = writeln!(
            x,
            "{indent}<joint name=\"{prefix}a{}\" class=\"{class}\" axis=\"{}\" range=\"{} {}\"/>",
            i + 1,
            v3(lwr::AXES[i]),
            fmt_num(-lim),
            fmt_num(lim)
        );
        if lengths[i] > 0.0 {
            let _ = writeln!(
                x,
                "{indent}<geom class=\"lwr_link\" type=\"capsule\" fromto=\"0 0 0 0 0 {}\" size=\"{}\"/>",
                fmt_num(lengths[i]),
                fmt_num(r)
            );
        } else {
            let _ = writeln!(x, "{indent}<geom class=\"lwr_link\" type=\"sphere\" size=\"{}\"/>", fmt_num(r));
        }
    }
    let _ = writeln!(x, "{indent}<site name=\"{prefix}flange\" class=\"lwr_marker\" pos=\"0 0 {}\"/>", fmt_num(lwr::D7_M));
    let _ = writeln!(x, "{indent}<body name=\"{prefix}tool\" pos=\"0 0 {}\">", fmt_num(lwr::D7_M));
    match attachment {
        Attachment::SubsystemTool => write_subsystem_tool(&mut x, prefix, &format!("{indent}  ")),
        Attachment::Handle => write_handle(&mut x, prefix, &format!("{indent}  ")),
    }
    let _ = writeln!(x, "{indent}</body>");
    for _ in 0..7 {
        indent.truncate(indent.len() - 2);
        let _ = writeln!(x, "{indent}</body>");
    }
    let _ = writeln!(x, "    </body>\n  </worldbody>\n  <actuator>");
    for i in 0..7 {
        let t = lwr::TORQUE_LIMITS_NM[i];
        let _ = writeln!(
            x,
            "    <motor name=\"{prefix}a{}_motor\" class=\"lwr\" joint=\"{prefix}a{}\" ctrlrange=\"{} {}\"/>",
            i + 1,
            i + 1,
            fmt_num(-t),
            fmt_num(t)
        );
    }
    let _ = writeln!(x, "  </actuator>\n</mujoco>");
    x
}

/// Camera `xyaxes` for a camera looking along `dir` (tool frame) with image-up close to `up`.
fn camera_xyaxes(dir: [f64; 3], up: [f64; 3]) -> String {
    let n = |v: [f64; 3]| {
        let l = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
        [v[0] / l, v[1] / l, v[2] / l]
    };
    let d = n(dir);
    let dot = up[0] * d[0] + up[1] * d[1] + up[2] * d[2];
    let y = n([up[0] - dot * d[0], up[1] - dot * d[1], up[2] - dot * d[2]]);
    let z = [-d[0], -d[1], -d[2]];
    // x = y × z, so that x × y = z (MuJoCo cameras look along −z).
    let xa = n([y[1] * z[2] - y[2] * z[1], y[2] * z[0] - y[0] * z[2], y[0] * z[1] - y[1] * z[0]]);
    format!("{} {}", v3(xa), v3(y))
}

fn write_subsystem_tool(x: &mut String, prefix: &str, ind: &str) {
    use cubesat::PLUG_HALF_M;
    use tool::*;
    let _ = writeln!(x, "{ind}<inertial pos=\"0 0 0.05\" mass=\"{}\" diaginertia=\"0.0008 0.0008 0.0004\"/>", fmt_num(MASS_KG));
    let _ = writeln!(
        x,
        "{ind}<geom name=\"{prefix}gripper\" class=\"tool_body\" type=\"box\" size=\"{}\" pos=\"0 0 {}\"/>",
        v3(GRIPPER_HALF_M),
        fmt_num(GRIPPER_HALF_M[2])
    );
    let _ = writeln!(
        x,
        "{ind}<geom name=\"{prefix}subsystem\" class=\"subsystem_board\" type=\"box\" size=\"{}\" pos=\"0 0 {}\"/>",
        v3(SUBSYSTEM_HALF_M),
        fmt_num(2.0 * GRIPPER_HALF_M[2] + SUBSYSTEM_HALF_M[2])
    );
    let _ = writeln!(x, "{ind}<body name=\"{prefix}plug\" pos=\"0 0 {}\">", fmt_num(BOARD_EDGE_Z_M + PLUG_HALF_M[2]));
    let _ = writeln!(x, "{ind}  <geom name=\"{prefix}plug\" class=\"plug\" type=\"box\" size=\"{}\"/>", v3(PLUG_HALF_M));
    let _ = writeln!(x, "{ind}</body>");
    let _ = writeln!(x, "{ind}<site name=\"{prefix}ee\" class=\"lwr_marker\" pos=\"0 0 {}\"/>", fmt_num(EE_Z_M));
    let dir = [-CAM1_TILT_X_DEG.to_radians().tan(), -CAM1_TILT_Y_DEG.to_radians().tan(), 1.0];
    let _ = writeln!(
        x,
        "{ind}<camera name=\"cam1\" pos=\"{}\" xyaxes=\"{}\" fovy=\"{}\"/>",
        v3(CAM1_POS_M),
        camera_xyaxes(dir, [1.0, 0.0, 0.0]),
        fmt_num(CAM1_FOVY_DEG)
    );
    let _ = writeln!(
        x,
        "{ind}<geom class=\"tool_body\" type=\"box\" size=\"0.012 0.008 0.01\" pos=\"{} {} {}\"/>",
        fmt_num(CAM1_POS_M[0]),
        fmt_num(CAM1_POS_M[1]),
        fmt_num(CAM1_POS_M[2] - 0.011)
    );
}

fn write_handle(x: &mut String, prefix: &str, ind: &str) {
    let _ = writeln!(x, "{ind}<inertial pos=\"0 0 0.05\" mass=\"0.3\" diaginertia=\"0.0003 0.0003 0.0001\"/>");
    let _ = writeln!(x, "{ind}<geom name=\"{prefix}handle\" class=\"tool_body\" type=\"cylinder\" size=\"0.018 0.045\" pos=\"0 0 0.05\"/>");
    let _ = writeln!(x, "{ind}<site name=\"{prefix}ee\" class=\"lwr_marker\" pos=\"0 0 {}\"/>", fmt_num(tool::EE_Z_M));
}

/// The backplane: mounting block, board, and the six sockets with walls, chamfers and floors.
pub fn backplane_mjcf() -> String {
    use cubesat::*;
    let mut x = String::new();
    let _ = writeln!(x, "<mujoco model=\"backplane\">\n  {HEADER}\n  <worldbody>");
    let _ = writeln!(x, "    <body name=\"backplane\" pos=\"{}\" childclass=\"backplane\">", v3(BACKPLANE_POS_M));
    let _ = writeln!(
        x,
        "      <geom name=\"mount\" class=\"mount\" type=\"box\" size=\"0.04 0.04 {}\" pos=\"0 0 {}\"/>",
        fmt_num(0.5 * MOUNT_HEIGHT_M),
        fmt_num(-0.5 * MOUNT_HEIGHT_M)
    );
    let _ = writeln!(
        x,
        "      <geom name=\"board\" class=\"board\" type=\"box\" size=\"{}\" pos=\"0 0 {}\"/>",
        v3(BOARD_HALF_M),
        fmt_num(BOARD_HALF_M[2])
    );
    let top = 2.0 * BOARD_HALF_M[2];
    for s in SOCKETS {
        let cls = if s.damaged { "housing_damaged" } else { "housing" };
        let _ = writeln!(
            x,
            "      <body name=\"socket_{}\" pos=\"{} {} {}\" euler=\"0 0 {}\">",
            s.label,
            fmt_num(s.x_m),
            fmt_num(s.y_m),
            fmt_num(top),
            fmt_num(s.yaw_deg)
        );
        write_socket_geoms(&mut x, cls, "        ");
        let _ = writeln!(
            x,
            "        <site name=\"socket_{}\" class=\"socket_site\" pos=\"0 0 {}\" euler=\"180 0 0\"/>",
            s.label,
            fmt_num(FLOOR_M)
        );
        let _ = writeln!(x, "      </body>");
    }
    let _ = writeln!(x, "    </body>\n  </worldbody>\n</mujoco>");
    x
}

/// Box geoms of one socket in its own frame (origin: cavity centre on the board surface, +x the
/// polarity end). Each wall is three boxes: a lower part up to the chamfer, an upper part behind
/// it, and a box turned by 45° whose face is the chamfer. All boxes reach 1 mm into the floor or
/// beyond the plug face they can touch (DESIGN.md: MuJoCo 2.2.2's box–box false contacts).
fn write_socket_geoms(x: &mut String, cls: &str, ind: &str) {
    use cubesat::*;
    let (a, b) = (CAVITY_HALF_M[0], CAVITY_HALF_M[1]);
    let (c, t, tk, h) = (CHAMFER_M, WALL_M, KEY_WALL_M, housing_height_m());
    let th = c / (2.0 * std::f64::consts::SQRT_2);
    let slant_half = c / std::f64::consts::SQRT_2;
    let back = th / std::f64::consts::SQRT_2;
    let mut geom = |size: [f64; 3], pos: [f64; 3], euler: Option<[f64; 3]>, class: &str| {
        let e = euler.map(|e| format!(" euler=\"{}\"", v3(e))).unwrap_or_default();
        let _ = writeln!(x, "{ind}<geom class=\"{class}\" type=\"box\" size=\"{}\" pos=\"{}\"{e}/>", v3(size), v3(pos));
    };
    // Floor of the cavity, reaching 1 mm under the walls.
    geom([a + 0.001, b + 0.001, 0.5 * FLOOR_M], [0.0, 0.0, 0.5 * FLOOR_M], None, "cavity_floor");
    let x_lo = -(a + t);
    let x_hi = a + tk;
    let len_half = 0.5 * (x_hi - x_lo);
    let x_mid = 0.5 * (x_hi + x_lo);
    // Long walls at ±y.
    for sy in [1.0, -1.0] {
        geom([len_half, 0.5 * t, 0.5 * (h - c)], [x_mid, sy * (b + 0.5 * t), 0.5 * (h - c)], None, cls);
        geom([len_half, 0.5 * (t - c), 0.5 * c], [x_mid, sy * (b + c + 0.5 * (t - c)), h - 0.5 * c], None, cls);
        geom([a, slant_half, th], [0.0, sy * (b + 0.5 * c + back), h - 0.5 * c - back], Some([sy * 45.0, 0.0, 0.0]), cls);
    }
    // Short walls at −x (thickness t) and +x (the polarity end, thickness tk).
    for (sx, thick) in [(-1.0, t), (1.0, tk)] {
        let w = b + t;
        geom([0.5 * thick, w, 0.5 * (h - c)], [sx * (a + 0.5 * thick), 0.0, 0.5 * (h - c)], None, cls);
        geom([0.5 * (thick - c), w, 0.5 * c], [sx * (a + c + 0.5 * (thick - c)), 0.0, h - 0.5 * c], None, cls);
        geom([slant_half, b, th], [sx * (a + 0.5 * c + back), 0.0, h - 0.5 * c - back], Some([0.0, -sx * 45.0, 0.0]), cls);
    }
}

/// A probe scene for the contact physics: the backplane and a free plug above socket F, held
/// laterally and in yaw by position servos (a stand-in for the arm's impedance) and pushed down by
/// a motor. Joint values are relative to the socket's insertion pose (z = 0: full depth).
pub fn plug_probe_scene_mjcf() -> String {
    use cubesat::*;
    let f = socket('F').unwrap_or(SOCKETS[5]);
    let pos = [BACKPLANE_POS_M[0] + f.x_m, BACKPLANE_POS_M[1] + f.y_m, BOARD_TOP_Z_M + FLOOR_M];
    let mut x = String::new();
    let _ = writeln!(x, "<mujoco model=\"plug_socket_probe\">\n  {HEADER}");
    let _ = writeln!(x, "  <include file=\"../models/common/options.xml\"/>\n  <include file=\"../models/cubesat/defaults.xml\"/>\n  <include file=\"../models/cubesat/backplane.xml\"/>");
    let _ = writeln!(x, "  <worldbody>\n    <light directional=\"true\" pos=\"0 0 2\" dir=\"0 0 -1\" castshadow=\"false\"/>");
    let _ = writeln!(x, "    <geom name=\"table\" class=\"table\" type=\"plane\" size=\"1 1 0.01\"/>");
    let _ = writeln!(x, "    <body name=\"probe_mount\" pos=\"{}\" euler=\"0 0 {}\">", v3(pos), fmt_num(f.yaw_deg));
    let _ = writeln!(x, "      <body name=\"probe_plug\">");
    let _ = writeln!(x, "        <inertial pos=\"0 0 {}\" mass=\"0.05\" diaginertia=\"2e-5 2e-5 2e-5\"/>", fmt_num(PLUG_HALF_M[2]));
    // Lateral damping near critical for 2000 N/m; vertical damping limits the approach to
    // 50 mm/s under the 5 N push (DESIGN.md: approach at most 100 mm/s).
    for (j, axis, damping) in [("probe_x", "1 0 0", 20), ("probe_y", "0 1 0", 20), ("probe_z", "0 0 1", 100)] {
        let _ = writeln!(x, "        <joint name=\"{j}\" type=\"slide\" axis=\"{axis}\" damping=\"{damping}\" armature=\"0.05\"/>");
    }
    let _ = writeln!(x, "        <joint name=\"probe_yaw\" type=\"hinge\" axis=\"0 0 1\" damping=\"0.02\" armature=\"1e-4\"/>");
    let _ = writeln!(
        x,
        "        <geom name=\"probe_plug\" class=\"plug\" type=\"box\" size=\"{}\" pos=\"0 0 {}\"/>",
        v3(PLUG_HALF_M),
        fmt_num(PLUG_HALF_M[2])
    );
    let _ = writeln!(x, "        <site name=\"probe_tip\" pos=\"0 0 0\" euler=\"180 0 0\"/>");
    let _ = writeln!(x, "      </body>\n    </body>\n  </worldbody>\n  <actuator>");
    let _ = writeln!(x, "    <position name=\"probe_x_servo\" joint=\"probe_x\" kp=\"2000\"/>\n    <position name=\"probe_y_servo\" joint=\"probe_y\" kp=\"2000\"/>\n    <position name=\"probe_yaw_servo\" joint=\"probe_yaw\" kp=\"0.5\"/>");
    let _ = writeln!(x, "    <motor name=\"probe_push\" joint=\"probe_z\" ctrlrange=\"-20 20\"/>\n  </actuator>\n</mujoco>");
    x
}

/// Base of the input-device arm (operator station), 1.5 m from the remote arm, same orientation.
pub const INPUT_BASE_POS_M: [f64; 3] = [0.0, 1.5, 0.0];
/// Base of the remote arm.
pub const REMOTE_BASE_POS_M: [f64; 3] = [0.0, 0.0, 0.0];

/// Every generated file: (path relative to the repository root, contents), sorted by path.
pub fn generated_files() -> Vec<(&'static str, String)> {
    let mut files = vec![
        ("models/cubesat/backplane.xml", backplane_mjcf()),
        ("models/lwr/lwr_input.xml", lwr_mjcf("input_", INPUT_BASE_POS_M, Attachment::Handle)),
        ("models/lwr/lwr_remote.xml", lwr_mjcf("remote_", REMOTE_BASE_POS_M, Attachment::SubsystemTool)),
        ("scenes/plug_socket_probe.xml", plug_probe_scene_mjcf()),
    ];
    files.sort_by(|a, b| a.0.cmp(b.0));
    files
}
