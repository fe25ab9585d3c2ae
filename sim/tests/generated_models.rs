//! The committed MJCF files equal what `vfbench_sim::models` generates.
//! Regenerate with `VFBENCH_BLESS=1 cargo test -p vfbench-sim --test generated_models`
//! (or `vfbench gen-models`).

// A test or benchmark: its failure is its panic.
#![allow(clippy::unwrap_used, clippy::expect_used)]

#[test]
fn committed_models_match_the_generator() {
    let root = vfbench_sim::repo_root();
    let bless = std::env::var("VFBENCH_BLESS").map(|v| v == "1").unwrap_or(false);
    let mut stale = Vec::new();
    for (rel, text) in vfbench_sim::models::generated_files() {
        let path = root.join(rel);
        if bless {
            std::fs::write(&path, &text).expect("write generated model");
            continue;
        }
        match std::fs::read_to_string(&path) {
            Ok(on_disk) if on_disk == text => {}
            _ => stale.push(rel),
        }
    }
    assert!(stale.is_empty(), "stale generated files (run `vfbench gen-models`): {stale:?}");
}
