//! Raw FFI to the system MuJoCo 2.2.2 (Debian's `libmujoco-dev`).
//!
//! `bindings.rs` is bindgen output generated from `/usr/include/mujoco/mujoco.h` with the allowlist
//! `mj.*` and checked in; regenerate it with
//! `cargo build -p mujoco-sys --features regenerate` (needs clang and libclang-dev).
//! The layout tests bindgen writes run with `cargo test -p mujoco-sys`.
//!
//! [`guard`] declares the small C shim (`shim/guard.c`) that turns MuJoCo's fatal errors into
//! return codes. Nothing here is safe to call; the `vfbench-sim` crate is the safe layer.
#![deny(clippy::undocumented_unsafe_blocks)]

// bindgen's output carries MuJoCo's C names and no docs (mujoco.h is the reference).
#[allow(non_upper_case_globals, non_camel_case_types, non_snake_case, dead_code, unsafe_op_in_unsafe_fn, missing_docs)]
#[allow(clippy::all, clippy::undocumented_unsafe_blocks)]
mod bindings {
    include!("bindings.rs");
}
pub use bindings::*;

/// The C error guard (`shim/guard.c`). Every wrapper returns 0 on success and 1 when MuJoCo raised
/// an error, whose text [`guard::vf_last_error`] then holds (thread-local).
pub mod guard {
    use super::*;
    use std::os::raw::{c_char, c_int, c_uchar, c_ulong};

    /// Opaque: the planes' grids and display lists (`shim/planes.c`).
    #[repr(C)]
    pub struct vf_planes {
        _private: [u8; 0],
    }

    extern "C" {
        /// Installs the shim's error and warning handlers in MuJoCo (once per process).
        pub fn vf_install_handlers();
        /// The text of this thread's last MuJoCo error (NUL-terminated, owned by the shim).
        pub fn vf_last_error() -> *const c_char;
        /// The text of this thread's last MuJoCo warning.
        pub fn vf_last_warning() -> *const c_char;
        /// Warnings raised on this thread so far.
        pub fn vf_warning_counter() -> c_ulong;
        /// 0: loaded; 1: mju_error (see vf_last_error); 2: parser error written into `err`.
        pub fn vf_load_xml(file: *const c_char, err: *mut c_char, err_size: c_int, out: *mut *mut mjModel) -> c_int;
        /// `mj_makeData` under the guard.
        pub fn vf_make_data(m: *const mjModel, out: *mut *mut mjData) -> c_int;
        /// `mj_step1` under the guard.
        pub fn vf_step1(m: *const mjModel, d: *mut mjData) -> c_int;
        /// `mj_step2` under the guard.
        pub fn vf_step2(m: *const mjModel, d: *mut mjData) -> c_int;
        /// Planes drawn only where the camera may see them (`shim/planes.c`); the context that
        /// `con` belongs to must be current. Null when out of memory.
        pub fn vf_make_planes(m: *const mjModel, con: *const mjrContext) -> *mut vf_planes;
        /// Frees what [`vf_make_planes`] made, with its context current; null is ignored.
        pub fn vf_free_planes(p: *mut vf_planes);
        /// Quads drawn for the planes in the last render that was given `p`.
        pub fn vf_planes_drawn_quads(p: *const vf_planes) -> c_int;
        /// Model geoms left out of the last render that was given `p` (out of view).
        pub fn vf_geoms_left_out(p: *const vf_planes) -> c_int;
        /// `mjr_makeContext` under the guard.
        pub fn vf_make_context(m: *const mjModel, con: *mut mjrContext, font_scale: c_int) -> c_int;
        /// Guarded `mjv_updateScene` of every category.
        pub fn vf_update_scene(m: *const mjModel, d: *mut mjData, opt: *const mjvOption, cam: *mut mjvCamera, scn: *mut mjvScene) -> c_int;
        /// Guarded `mjr_render` of `scn` into the offscreen buffer and its readback (`shim/guard.c`):
        /// RGBA into `rgba` when not null and the context has no multisampling (`*rgba_read` = 1),
        /// else RGB into `rgb`; depth when not null. Reads neither the model nor the data.
        pub fn vf_draw_scene(
            scn: *mut mjvScene,
            con: *mut mjrContext,
            planes: *mut vf_planes,
            width: c_int,
            height: c_int,
            rgb: *mut c_uchar,
            rgba: *mut c_uchar,
            rgba_read: *mut c_int,
            depth: *mut f32,
        ) -> c_int;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn library_version_matches_header() {
        // mjVERSION_HEADER is 222 for MuJoCo 2.2.2; the shared library must agree with the header
        // the bindings were generated from.
        assert_eq!(mjVERSION_HEADER, 222);
        // SAFETY: mj_version reads a constant; it needs no model or data.
        let v = unsafe { mj_version() };
        assert_eq!(v, mjVERSION_HEADER as i32);
    }
}
