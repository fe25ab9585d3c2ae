//! Off-screen rendering of a named camera through OSMesa (software GL, llvmpipe).
//!
//! Facts this follows (DESIGN.md): an OSMesa context is made current on a tiny buffer, MuJoCo then
//! renders into its own offscreen framebuffer of `<visual><global offwidth offheight>`; rows come
//! back bottom-up; depth is non-linear in [0, 1] and is linearised here as
//! z = n·f / (f − d·(f − n)), n = znear·extent, f = zfar·extent (distance along the optical axis).
//!
//! Every renderer owns its OSMesa context and makes it current on the calling thread for each
//! frame (a new renderer holds no current context, so it may move to the thread that draws with
//! it), so renderers on different threads draw at the same time (Mesa dispatches GL
//! calls through the thread's current context). Only creating and freeing a MuJoCo GL context
//! is serialised: `mjr_makeContext` loads MuJoCo's process-global GL function pointers. Frames
//! drawn concurrently equal those drawn alone, bit for bit (tested). Rendering only reads the
//! simulation state: the physics is unchanged (tested).

use std::os::raw::{c_int, c_uint, c_void};
use std::sync::Mutex;

use mujoco_sys as sys;
use nalgebra::{Isometry3, UnitQuaternion, Vector3};

use crate::error::RenderError;
use crate::sim::{install_handlers, last_mujoco_error, CameraId, Sim};

type OSMesaContext = *mut c_void;
const OSMESA_RGBA: c_uint = 0x1908;
const GL_UNSIGNED_BYTE: c_uint = 0x1401;

#[link(name = "OSMesa")]
extern "C" {
    fn OSMesaCreateContextExt(
        format: c_uint,
        depth_bits: c_int,
        stencil_bits: c_int,
        accum_bits: c_int,
        sharelist: OSMesaContext,
    ) -> OSMesaContext;
    fn OSMesaMakeCurrent(ctx: OSMesaContext, buffer: *mut c_void, gl_type: c_uint, width: c_int, height: c_int) -> u8;
    fn OSMesaDestroyContext(ctx: OSMesaContext);
}

/// Leaves the calling thread with no current context. A context left current on a thread and
/// destroyed on another is touched by that thread's next `OSMesaMakeCurrent` (a crash, seen when
/// a renderer made on the loop's thread drew in a render thread). So a new renderer releases its
/// context, and a renderer keeps it current only on the thread it draws on (releasing it after
/// every frame instead made frames slower with `LP_NUM_THREADS=0`).
fn release_current() {
    // SAFETY: a null context and buffer unbind the calling thread's context; always valid.
    unsafe { OSMesaMakeCurrent(std::ptr::null_mut(), std::ptr::null_mut(), 0, 0, 0) };
}

/// Held while a MuJoCo GL context is made or freed (MuJoCo's GL loader is process-global).
static GL_SETUP_LOCK: Mutex<()> = Mutex::new(());

/// Pinhole intrinsics in OpenCV's convention: pixel (u, v) with u to the right, v down, integer
/// coordinates at pixel centres; `fx = fy = (height / 2) / tan(fovy / 2)`, `cx = (width − 1) / 2`,
/// `cy = (height − 1) / 2` (MuJoCo's fovy is vertical and its pixels square).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PinholeIntrinsics {
    /// Image width (px).
    pub width: u32,
    /// Image height (px).
    pub height: u32,
    /// Focal length along u (px).
    pub fx_px: f64,
    /// Focal length along v (px).
    pub fy_px: f64,
    /// Principal point u (px).
    pub cx_px: f64,
    /// Principal point v (px).
    pub cy_px: f64,
}

impl PinholeIntrinsics {
    /// The intrinsics of a MuJoCo camera with vertical field of view `fovy_deg` at this size.
    pub fn from_fovy(fovy_deg: f64, width: u32, height: u32) -> Self {
        let f = 0.5 * height as f64 / (0.5 * fovy_deg.to_radians()).tan();
        PinholeIntrinsics { width, height, fx_px: f, fy_px: f, cx_px: (width as f64 - 1.0) / 2.0, cy_px: (height as f64 - 1.0) / 2.0 }
    }
    /// Projects a point given in the optical (OpenCV) camera frame; None behind the camera.
    pub fn project(&self, cam_from_point: &Vector3<f64>) -> Option<(f64, f64)> {
        if cam_from_point.z <= 0.0 {
            return None;
        }
        Some((self.fx_px * cam_from_point.x / cam_from_point.z + self.cx_px, self.fy_px * cam_from_point.y / cam_from_point.z + self.cy_px))
    }
}

/// One rendered frame, rows top-down.
#[derive(Debug, Clone, Default)]
pub struct Frame {
    /// Width (px).
    pub width: u32,
    /// Height (px).
    pub height: u32,
    /// 3 bytes per pixel, row-major, top row first.
    pub rgb: Vec<u8>,
    /// Linear depth along the optical axis (m), row-major, top row first. Empty if not requested.
    pub depth_m: Vec<f32>,
    /// The camera's intrinsics (None for a free view).
    pub intrinsics: Option<PinholeIntrinsics>,
    /// Pose of the optical camera frame (OpenCV: x right, y down, z forward) in the world.
    pub world_from_camera: Isometry3<f64>,
    /// Simulated time at which the frame was taken.
    pub time_s: f64,
}

impl Frame {
    /// Grayscale (ITU-R BT.601 luma, rounded) of the RGB image, row-major, top row first.
    pub fn gray(&self) -> Vec<u8> {
        let mut out = Vec::new();
        self.gray_into(&mut out);
        out
    }
    /// [`Frame::gray`] into a reused buffer.
    pub fn gray_into(&self, out: &mut Vec<u8>) {
        out.resize(self.rgb.len() / 3, 0);
        #[cfg(target_arch = "x86_64")]
        if std::arch::is_x86_feature_detected!("avx2") {
            // SAFETY: the CPU has AVX2 (checked just above), the only requirement of the call.
            unsafe { gray_avx2(&self.rgb, out) };
            return;
        }
        gray_portable(&self.rgb, out);
    }
    /// Depth (m) at pixel (u, v), None outside the image or without depth.
    pub fn depth_at(&self, u: u32, v: u32) -> Option<f32> {
        if u >= self.width || v >= self.height {
            return None;
        }
        self.depth_m.get((v * self.width + u) as usize).copied()
    }
}

/// Grey value of one RGB pixel: round(0.299 R + 0.587 G + 0.114 B) in integers (ITU-R BT.601).
#[inline(always)]
fn gray_of(p: &[u8]) -> u8 {
    ((299 * p[0] as u32 + 587 * p[1] as u32 + 114 * p[2] as u32 + 500) / 1000) as u8
}

#[inline(always)]
fn gray_portable(rgb: &[u8], out: &mut [u8]) {
    for (g, p) in out.iter_mut().zip(rgb.chunks_exact(3)) {
        *g = gray_of(p);
    }
}

/// The same loop inlined into a function compiled for AVX2 (the compiler vectorises it): the
/// same bytes, 3× faster on 640×480 (results/bench/camera.md).
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
fn gray_avx2(rgb: &[u8], out: &mut [u8]) {
    gray_portable(rgb, out)
}

/// What to read back.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Channels {
    /// Colour only.
    Rgb,
    /// Colour and linear depth.
    RgbDepth,
}

/// The abstract scene (MuJoCo's `mjvScene`) of one fixed camera at one instant, with what its
/// frame records of that instant: drawn later by a [`Renderer`] ([`Renderer::draw_into`]), on
/// this thread or another, it gives the frame of that instant whatever the simulation did
/// meanwhile (tested: `tests/render.rs`). It holds no reference to the model or the data.
pub struct Snapshot {
    scene: Box<sys::mjvScene>,
    option: Box<sys::mjvOption>,
    camera: Box<sys::mjvCamera>,
    model: crate::sim::ModelKey,
    /// Whether [`Snapshot::take`] has filled it.
    taken: bool,
    fovy_deg: f64,
    world_from_camera: Isometry3<f64>,
    time_s: f64,
}

// SAFETY: the scene's buffers are MuJoCo allocations owned by this value alone (freed in Drop),
// used through &mut self by one thread at a time; nothing in them points into the model or data.
unsafe impl Send for Snapshot {}

impl Snapshot {
    /// An empty snapshot for the model of `sim`.
    pub fn new(sim: &Sim) -> Snapshot {
        install_handlers();
        // The three C structs hold plain numbers and pointers, valid when zeroed; MuJoCo's
        // default functions initialise them next.
        // SAFETY: see above.
        let mut scene: Box<sys::mjvScene> = Box::new(unsafe { std::mem::zeroed() });
        // SAFETY: see above.
        let mut option: Box<sys::mjvOption> = Box::new(unsafe { std::mem::zeroed() });
        // SAFETY: see above.
        let mut camera: Box<sys::mjvCamera> = Box::new(unsafe { std::mem::zeroed() });
        // SAFETY: the structs are boxed (stable addresses) and the model is valid.
        unsafe {
            sys::mjv_defaultScene(scene.as_mut());
            sys::mjv_defaultOption(option.as_mut());
            sys::mjv_defaultCamera(camera.as_mut());
            sys::mjv_makeScene(sim.raw_model(), scene.as_mut(), 2000);
        }
        // No skybox, haze or reflections: CAM1 looks down at the board and table, and these
        // passes cost render time without changing what the detector sees.
        for flag in [sys::mjRND_SKYBOX, sys::mjRND_HAZE, sys::mjRND_REFLECTION] {
            scene.flags[flag as usize] = 0;
        }
        Snapshot {
            scene,
            option,
            camera,
            model: sim.model_key(),
            taken: false,
            fovy_deg: 0.0,
            world_from_camera: Isometry3::identity(),
            time_s: 0.0,
        }
    }

    /// The scene as fixed camera `cam` sees the simulation now (`mjv_updateScene`).
    pub fn take(&mut self, sim: &mut Sim, cam: CameraId) -> Result<(), RenderError> {
        if sim.model_key() != self.model {
            return Err(RenderError::ForeignModel);
        }
        sim.own(&cam)?;
        self.camera.type_ = sys::mjCAMERA_FIXED as i32;
        self.camera.fixedcamid = cam.0 as i32;
        self.taken = false;
        // SAFETY: model and data are valid; the scene was made for this model (checked above).
        let rc = unsafe {
            sys::guard::vf_update_scene(sim.raw_model(), sim.raw_data(), self.option.as_ref(), self.camera.as_mut(), self.scene.as_mut())
        };
        if rc != 0 {
            return Err(RenderError::MuJoCo(last_mujoco_error()));
        }
        self.fovy_deg = sim.camera_fovy_deg(cam)?;
        self.world_from_camera = optical_from_mujoco(sim.camera_pose_mujoco(cam)?);
        self.time_s = sim.time_s();
        self.taken = true;
        Ok(())
    }

    /// Simulated time of the instant taken.
    pub fn time_s(&self) -> f64 {
        self.time_s
    }
}

impl Drop for Snapshot {
    fn drop(&mut self) {
        // SAFETY: the scene was made in new() and is freed once, here.
        unsafe { sys::mjv_freeScene(self.scene.as_mut()) };
    }
}

/// An offscreen renderer with its own GL context, for one simulation's model.
pub struct Renderer {
    ctx: OSMesaContext,
    _tiny: Vec<u8>,
    /// The scene [`Renderer::render_into`] takes and draws.
    own: Option<Snapshot>,
    context: Box<sys::mjrContext>,
    /// The planes' grids and display lists (`mujoco-sys/shim/planes.c`), never null.
    planes: *mut sys::guard::vf_planes,
    /// Draw and read back with MuJoCo's own calls only (its plane lists, `mjr_readPixels`' RGB)
    /// instead of the faster paths that give the same image (the default: `false`).
    mujoco_reference: bool,
    width: u32,
    height: u32,
    raw_rgb: Vec<u8>,
    /// The colour as Mesa reads it fastest (RGBA), bottom row first.
    raw_rgba: Vec<u8>,
    raw_depth: Vec<f32>,
    /// The model's depth range: (extent, znear, zfar).
    depth_params: (f64, f64, f64),
    /// The thread the context was last made current on by a draw (it stays current there).
    drawn_on: Option<std::thread::ThreadId>,
    /// Whether draws made it current on more than one thread.
    drawn_on_several_threads: bool,
    /// The model whose meshes and textures the context holds.
    model: crate::sim::ModelKey,
}

// SAFETY: the context is owned by this value, used by one thread at a time (&mut self) and made
// current on that thread before each use.
unsafe impl Send for Renderer {}

impl Renderer {
    /// Creates a renderer of `width × height` for the model of `sim`. The size must fit the
    /// model's offscreen buffer.
    pub fn new(sim: &Sim, width: u32, height: u32) -> Result<Renderer, RenderError> {
        install_handlers();
        if width == 0 || height == 0 {
            return Err(RenderError::ZeroSize { width, height });
        }
        let (max_width, max_height) = sim.offscreen_size();
        if width > max_width || height > max_height {
            return Err(RenderError::TooLarge { width, height, max_width, max_height });
        }
        let _lock = GL_SETUP_LOCK.lock().unwrap_or_else(|p| p.into_inner());
        // SAFETY: plain OSMesa calls; the tiny buffer outlives the context.
        let ctx = unsafe { OSMesaCreateContextExt(OSMESA_RGBA, 24, 8, 0, std::ptr::null_mut()) };
        if ctx.is_null() {
            return Err(RenderError::NoContext);
        }
        let mut tiny = vec![0u8; 4 * 4 * 4];
        // SAFETY: ctx is a live context and tiny holds 4 × 4 RGBA bytes, kept in the Renderer.
        if unsafe { OSMesaMakeCurrent(ctx, tiny.as_mut_ptr() as *mut c_void, GL_UNSIGNED_BYTE, 4, 4) } == 0 {
            // SAFETY: ctx is live and destroyed once, here.
            unsafe { OSMesaDestroyContext(ctx) };
            return Err(RenderError::NoContext);
        }
        // The C struct holds plain numbers and pointers, valid when zeroed; MuJoCo's default
        // function initialises it next.
        // SAFETY: see above.
        let mut context: Box<sys::mjrContext> = Box::new(unsafe { std::mem::zeroed() });
        // SAFETY: the struct is boxed (stable address).
        unsafe { sys::mjr_defaultContext(context.as_mut()) };
        // SAFETY: the model is valid, the OSMesa context is current, context is initialised.
        let rc = unsafe { sys::guard::vf_make_context(sim.raw_model(), context.as_mut(), sys::mjFONTSCALE_100 as i32) };
        if rc != 0 {
            let msg = last_mujoco_error();
            release_current();
            // SAFETY: ctx is live and destroyed once, here.
            unsafe { OSMesaDestroyContext(ctx) };
            return Err(RenderError::MuJoCo(msg));
        }
        // SAFETY: the context is current and made for this model.
        let planes = unsafe { sys::guard::vf_make_planes(sim.raw_model(), context.as_ref()) };
        if planes.is_null() {
            // SAFETY: as above; each is freed once, here.
            unsafe {
                sys::mjr_freeContext(context.as_mut());
                release_current();
                OSMesaDestroyContext(ctx);
            }
            return Err(RenderError::MuJoCo("no memory or display lists for the planes' grids".into()));
        }
        release_current();
        let n = (width * height) as usize;
        Ok(Renderer {
            ctx,
            _tiny: tiny,
            own: Some(Snapshot::new(sim)),
            context,
            planes,
            mujoco_reference: false,
            width,
            height,
            raw_rgb: vec![0; 3 * n],
            raw_rgba: vec![0; 4 * n],
            raw_depth: vec![0.0; n],
            depth_params: sim.depth_params(),
            drawn_on: None,
            drawn_on_several_threads: false,
            model: sim.model_key(),
        })
    }

    /// (width, height) of its images (px).
    pub fn size(&self) -> (u32, u32) {
        (self.width, self.height)
    }

    /// Whether frames are drawn and read back by MuJoCo's own calls alone (`on`), or, the
    /// default, by two faster paths that give the same image, bit for bit (tested):
    /// - planes drawn only where the camera may see them (`mujoco-sys/shim/planes.c`), where
    ///   MuJoCo's display lists hold every quad of their grid, which the software rasteriser
    ///   transforms on every frame (half of a CAM1 frame over the study's table);
    /// - the model geoms whose bounding sphere lies outside the camera's frustum left out (the
    ///   input-device arm and most of the remote arm for CAM1: their capsules' triangles);
    /// - the colour read back as RGBA, which Mesa copies as it is, and its alpha dropped here,
    ///   where `mjr_readPixels` asks for RGB, which Mesa converts in a scalar loop.
    pub fn set_mujoco_reference(&mut self, on: bool) {
        self.mujoco_reference = on;
    }

    /// Model geoms left out of the last render as wholly out of view (0 with
    /// [`Renderer::set_mujoco_reference`] on).
    pub fn geoms_left_out(&self) -> u32 {
        if self.mujoco_reference {
            return 0;
        }
        // SAFETY: planes is live for the renderer's lifetime; the call reads one integer.
        unsafe { sys::guard::vf_geoms_left_out(self.planes) }.max(0) as u32
    }

    /// Plane quads drawn in the last render (0 with [`Renderer::set_mujoco_reference`] on,
    /// since MuJoCo's lists do not count).
    pub fn plane_quads_drawn(&self) -> u32 {
        if self.mujoco_reference {
            return 0;
        }
        // SAFETY: planes is live for the renderer's lifetime; the call reads one integer.
        unsafe { sys::guard::vf_planes_drawn_quads(self.planes) }.max(0) as u32
    }

    /// Renders a fixed camera into `frame` (buffers reused across calls).
    pub fn render_into(&mut self, sim: &mut Sim, cam: CameraId, channels: Channels, frame: &mut Frame) -> Result<(), RenderError> {
        if sim.model_key() != self.model {
            return Err(RenderError::ForeignModel);
        }
        let mut own = self.own.take().unwrap_or_else(|| Snapshot::new(sim));
        let drawn = own.take(sim, cam).and_then(|()| self.draw_into(&mut own, channels, frame));
        self.own = Some(own);
        drawn
    }

    /// Draws a snapshot taken of this renderer's model into `frame` (buffers reused across
    /// calls): the frame of the snapshot's instant.
    pub fn draw_into(&mut self, snapshot: &mut Snapshot, channels: Channels, frame: &mut Frame) -> Result<(), RenderError> {
        if snapshot.model != self.model {
            return Err(RenderError::ForeignModel);
        }
        if !snapshot.taken {
            return Err(RenderError::EmptySnapshot);
        }
        let (w, h) = (self.width, self.height);
        let want_depth = channels == Channels::RgbDepth;
        let mut rgba_read: std::os::raw::c_int = 0;
        {
            // SAFETY: the context and buffers belong to self; sizes match the viewport; the
            // scene was made and taken for this renderer's model (checked above).
            unsafe {
                if OSMesaMakeCurrent(self.ctx, self._tiny.as_mut_ptr() as *mut c_void, GL_UNSIGNED_BYTE, 4, 4) == 0 {
                    return Err(RenderError::NoContext);
                }
                let depth_ptr = if want_depth { self.raw_depth.as_mut_ptr() } else { std::ptr::null_mut() };
                let rc = sys::guard::vf_draw_scene(
                    snapshot.scene.as_mut(),
                    self.context.as_mut(),
                    if self.mujoco_reference { std::ptr::null_mut() } else { self.planes },
                    w as i32,
                    h as i32,
                    self.raw_rgb.as_mut_ptr(),
                    if self.mujoco_reference { std::ptr::null_mut() } else { self.raw_rgba.as_mut_ptr() },
                    &mut rgba_read,
                    depth_ptr,
                );
                let here = std::thread::current().id();
                self.drawn_on_several_threads |= self.drawn_on.is_some_and(|t| t != here);
                self.drawn_on = Some(here);
                if rc != 0 {
                    return Err(RenderError::MuJoCo(last_mujoco_error()));
                }
            }
        }
        let row = 3 * w as usize;
        frame.width = w;
        frame.height = h;
        frame.rgb.resize(row * h as usize, 0);
        if rgba_read != 0 {
            let row4 = 4 * w as usize;
            for (y, dst) in frame.rgb.chunks_exact_mut(row).enumerate() {
                let src = &self.raw_rgba[(h as usize - 1 - y) * row4..(h as usize - y) * row4];
                drop_alpha(src, dst);
            }
        } else {
            for y in 0..h as usize {
                let src = &self.raw_rgb[(h as usize - 1 - y) * row..(h as usize - y) * row];
                frame.rgb[y * row..(y + 1) * row].copy_from_slice(src);
            }
        }
        if want_depth {
            let (extent, znear, zfar) = self.depth_params;
            let (n, f) = (znear * extent, zfar * extent);
            frame.depth_m.resize((w * h) as usize, 0.0);
            for y in 0..h as usize {
                for x in 0..w as usize {
                    let d = self.raw_depth[(h as usize - 1 - y) * w as usize + x] as f64;
                    frame.depth_m[y * w as usize + x] = (n * f / (f - d * (f - n))) as f32;
                }
            }
        } else {
            frame.depth_m.clear();
        }
        frame.intrinsics = Some(PinholeIntrinsics::from_fovy(snapshot.fovy_deg, w, h));
        frame.world_from_camera = snapshot.world_from_camera;
        frame.time_s = snapshot.time_s;
        Ok(())
    }

    /// Renders a fixed camera into a new frame.
    pub fn render(&mut self, sim: &mut Sim, cam: CameraId, channels: Channels) -> Result<Frame, RenderError> {
        let mut frame = Frame::default();
        self.render_into(sim, cam, channels, &mut frame)?;
        Ok(frame)
    }
}

/// RGBA pixels to RGB: every fourth byte left out. Four pixels at a time as three
/// little-endian words (R0 G0 B0 R1 | G1 B1 R2 G2 | B2 R3 G3 B3), the rest one by one.
fn drop_alpha(rgba: &[u8], rgb: &mut [u8]) {
    let mut src = rgba.chunks_exact(16);
    let mut dst = rgb.chunks_exact_mut(12);
    for (d, s) in (&mut dst).zip(&mut src) {
        let p = |k: usize| u32::from_le_bytes([s[4 * k], s[4 * k + 1], s[4 * k + 2], s[4 * k + 3]]);
        let (p0, p1, p2, p3) = (p(0), p(1), p(2), p(3));
        d[0..4].copy_from_slice(&((p0 & 0x00FF_FFFF) | (p1 << 24)).to_le_bytes());
        d[4..8].copy_from_slice(&(((p1 >> 8) & 0xFFFF) | (p2 << 16)).to_le_bytes());
        d[8..12].copy_from_slice(&(((p2 >> 16) & 0xFF) | (p3 << 8)).to_le_bytes());
    }
    for (d, s) in dst.into_remainder().chunks_exact_mut(3).zip(src.remainder().chunks_exact(4)) {
        d.copy_from_slice(&s[..3]);
    }
}

/// MuJoCo cameras look along −z with y up; the optical frame looks along +z with y down: a
/// rotation by π about the camera's x axis.
pub fn optical_from_mujoco(world_from_mj_cam: Isometry3<f64>) -> Isometry3<f64> {
    let flip = UnitQuaternion::from_axis_angle(&Vector3::x_axis(), std::f64::consts::PI);
    Isometry3::from_parts(world_from_mj_cam.translation, world_from_mj_cam.rotation * flip)
}

impl Drop for Renderer {
    fn drop(&mut self) {
        let _lock = GL_SETUP_LOCK.lock().unwrap_or_else(|p| p.into_inner());
        // Another thread may still hold the context current (it drew there, then the renderer
        // moved): destroying it would crash that thread's next MakeCurrent, so it is left to
        // the process (a few megabytes; no use of this crate does it).
        let elsewhere = self.drawn_on_several_threads || self.drawn_on.is_some_and(|t| t != std::thread::current().id());
        // SAFETY: freeing what new() made, with our context current.
        unsafe {
            OSMesaMakeCurrent(self.ctx, self._tiny.as_mut_ptr() as *mut c_void, GL_UNSIGNED_BYTE, 4, 4);
            sys::guard::vf_free_planes(self.planes);
            sys::mjr_freeContext(self.context.as_mut());
            release_current();
            if !elsewhere {
                OSMesaDestroyContext(self.ctx);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    /// The word-wise alpha drop is the byte-wise one, for lengths that are and are not
    /// multiples of four pixels.
    #[test]
    fn dropping_alpha_keeps_every_colour_byte_in_order() {
        for pixels in [0usize, 1, 3, 4, 5, 17, 640] {
            let rgba: Vec<u8> = (0..4 * pixels).map(|i| (i * 37 % 251) as u8).collect();
            let mut rgb = vec![0u8; 3 * pixels];
            super::drop_alpha(&rgba, &mut rgb);
            let expected: Vec<u8> = rgba.chunks_exact(4).flat_map(|p| [p[0], p[1], p[2]]).collect();
            assert_eq!(rgb, expected, "{pixels} pixels");
        }
    }

    /// Every RGB triple: the AVX2 path gives the portable path's byte.
    #[test]
    #[cfg(target_arch = "x86_64")]
    fn grey_conversion_is_the_same_on_every_path() {
        if !std::arch::is_x86_feature_detected!("avx2") {
            return;
        }
        let rgb: Vec<u8> = (0u32..1 << 24).flat_map(|v| [(v >> 16) as u8, (v >> 8) as u8, v as u8]).collect();
        let (mut a, mut b) = (vec![0u8; 1 << 24], vec![0u8; 1 << 24]);
        super::gray_portable(&rgb, &mut a);
        // SAFETY: AVX2 is present (checked above).
        unsafe { super::gray_avx2(&rgb, &mut b) };
        assert!(a == b, "the paths differ");
        assert_eq!((a[0], a[(1 << 24) - 1]), (0, 255));
    }
}
