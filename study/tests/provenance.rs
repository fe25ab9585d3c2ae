//! Provenance comes from vfbench's own source tree, never from the working directory: run from
//! another git repository (or from none), the recorded revision is vfbench's.
//! (One test in its own binary: it changes the process's working directory.)

// A test or benchmark: its failure is its panic.
#![allow(clippy::unwrap_used, clippy::expect_used)]

#[test]
fn the_revision_is_vfbenchs_whatever_the_working_directory() {
    let root = vfbench_sim::repo_root();
    let git = |dir: &std::path::Path, args: &[&str]| {
        let out = std::process::Command::new("git").args(args).current_dir(dir).output().expect("git runs");
        String::from_utf8_lossy(&out.stdout).trim().to_string()
    };
    let ours = git(&root, &["rev-parse", "HEAD"]);
    // A foreign repository with a commit of its own, as the working directory.
    let other = std::env::temp_dir().join(format!("vfbench-provenance-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&other);
    std::fs::create_dir_all(&other).unwrap();
    git(&other, &["init", "-q"]);
    std::fs::write(other.join("f"), "x").unwrap();
    git(&other, &["add", "f"]);
    git(&other, &["-c", "user.name=t", "-c", "user.email=t@t", "commit", "-qm", "other"]);
    let theirs = git(&other, &["rev-parse", "HEAD"]);
    assert_ne!(theirs, ours);
    std::env::set_current_dir(&other).unwrap();
    let p = vfbench_study::provenance::Provenance::collect();
    assert_eq!(p.git_revision, ours, "the revision of the working directory's repository was recorded");
    std::env::set_current_dir(std::env::temp_dir()).unwrap();
    let _ = std::fs::remove_dir_all(&other);
}
