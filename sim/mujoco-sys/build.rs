//! Links the system MuJoCo 2.2.2 and compiles the shim: the error guard (`shim/guard.c`) and the
//! planes drawn where the camera looks (`shim/planes.c`).
//!
//! With the `regenerate` feature, also runs bindgen over the system headers and overwrites
//! `src/bindings.rs` (a deliberate developer action; the file is checked in).

#[cfg(feature = "regenerate")]
const HEADER_DIR: &str = "/usr/include/mujoco";

fn main() {
    for file in ["shim/guard.c", "shim/planes.c", "shim/planes.h"] {
        println!("cargo:rerun-if-changed={file}");
    }
    println!("cargo:rerun-if-changed=build.rs");
    cc::Build::new()
        .file("shim/guard.c")
        .file("shim/planes.c")
        .include("/usr/include")
        .flag_if_supported("-std=c11")
        .warnings(true)
        .compile("vfbench_mujoco_guard");
    println!("cargo:rustc-link-lib=dylib=mujoco");
    // OSMesa provides the GL context MuJoCo renders into (DESIGN.md: never link EGL or libGL).
    println!("cargo:rustc-link-lib=dylib=OSMesa");

    #[cfg(feature = "regenerate")]
    regenerate();
}

#[cfg(feature = "regenerate")]
fn regenerate() {
    use std::path::PathBuf;
    let out = PathBuf::from(std::env::var("CARGO_MANIFEST_DIR").expect("cargo sets CARGO_MANIFEST_DIR")).join("src").join("bindings.rs");
    let bindings = bindgen::Builder::default()
        .header(format!("{HEADER_DIR}/mujoco.h"))
        .clang_arg("-I/usr/include")
        // Without an allowlist math.h and stdlib.h collide with Rust names (DESIGN.md).
        .allowlist_function("mj.*")
        .allowlist_type("mj.*")
        .allowlist_var("mj.*")
        .layout_tests(true)
        .derive_default(true)
        .prepend_enum_name(false)
        .generate()
        .expect("bindgen failed on /usr/include/mujoco/mujoco.h");
    bindings.write_to_file(&out).expect("cannot write src/bindings.rs");
    println!("cargo:warning=regenerated {}", out.display());
}
