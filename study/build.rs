//! Records the revision the binary is built from (`VFBENCH_BUILD_REVISION`), so that a result can
//! say which code computed it even when the repository has moved on since the build
//! (`provenance.rs`).

use std::path::Path;
use std::process::Command;

fn git(root: &Path, args: &[&str]) -> Option<String> {
    let out = Command::new("git").args(args).current_dir(root).output().ok()?;
    out.status.success().then(|| String::from_utf8_lossy(&out.stdout).trim().to_string())
}

fn main() {
    let manifest = std::env::var("CARGO_MANIFEST_DIR").unwrap_or_else(|_| ".".into());
    let root = Path::new(&manifest).join("..");
    // Rebuild the value when the checked-out commit moves or a source file changes.
    for path in [
        ".git/HEAD",
        ".git/refs/heads",
        ".git/packed-refs",
        "sim/src",
        "controller/src",
        "detector/src",
        "trial/src",
        "study/src",
        "report/src",
        "experiments/src",
        "cli/src",
    ] {
        let p = root.join(path);
        if p.exists() {
            println!("cargo:rerun-if-changed={}", p.display());
        }
    }
    let revision = git(&root, &["rev-parse", "HEAD"]).unwrap_or_else(|| "unknown".into());
    let dirty =
        git(&root, &["status", "--porcelain", "--untracked-files=no", "--", ".", ":(exclude)results"]).is_some_and(|s| !s.is_empty());
    println!("cargo:rustc-env=VFBENCH_BUILD_REVISION={revision}{}", if dirty { "+dirty" } else { "" });
}
