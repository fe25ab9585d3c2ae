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
    // Rebuild the value when the checked-out commit moves or a source file changes. The git
    // files are found through git itself: in a linked worktree `.git` is a file, HEAD lives in
    // the worktree's own git dir and the branches in the common one.
    let mut git_files = Vec::new();
    for (dir_arg, files) in [("--absolute-git-dir", &["HEAD"][..]), ("--git-common-dir", &["refs/heads", "packed-refs"][..])] {
        if let Some(dir) = git(&root, &["rev-parse", dir_arg]) {
            let dir = if Path::new(&dir).is_absolute() { Path::new(&dir).to_path_buf() } else { root.join(dir) };
            git_files.extend(files.iter().map(|f| dir.join(f)));
        }
    }
    for p in &git_files {
        if p.exists() {
            println!("cargo:rerun-if-changed={}", p.display());
        }
    }
    for path in ["sim/src", "controller/src", "detector/src", "trial/src", "study/src", "report/src", "experiments/src", "cli/src"] {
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
