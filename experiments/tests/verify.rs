//! `vfbench verify`: it passes on the committed results, and names the file and the item when a
//! copy of a committed study is edited (a record's value, a figure of the report, a reused
//! source removed, a command naming a path outside the repository, a dirty run).

// A test or benchmark: its failure is its panic.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use std::path::{Path, PathBuf};

use vfbench_experiments::verify::{verify, Finding, EXCEPTIONS_FILE};

fn copy_dir(from: &Path, to: &Path) {
    std::fs::create_dir_all(to).unwrap();
    for entry in std::fs::read_dir(from).unwrap() {
        let entry = entry.unwrap();
        let target = to.join(entry.file_name());
        if entry.file_type().unwrap().is_dir() {
            copy_dir(&entry.path(), &target);
        } else {
            std::fs::copy(entry.path(), &target).unwrap();
        }
    }
}

fn edit(path: &Path, from: &str, to: &str) {
    let text = std::fs::read_to_string(path).unwrap();
    assert!(text.contains(from), "{} holds no {from:?}", path.display());
    std::fs::write(path, text.replacen(from, to, 1)).unwrap();
}

/// An empty folder of this test under the temporary folder: the base a copied results/ lies in.
fn fresh_base(test: &str) -> PathBuf {
    let base = std::env::temp_dir().join(format!("vfbench-verify-{test}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&base);
    base
}

/// The folders, relative to results/, of the files a README in results/study quotes from
/// outside its own folder (`../operator-v3/sets/seed-2/summary.csv` → `operator-v3/sets/seed-2`).
fn folders_quoted_beside(readme: &Path) -> Vec<PathBuf> {
    let markdown = std::fs::read_to_string(readme).unwrap();
    let mut folders: Vec<PathBuf> = vfbench_experiments::quoted::quotes(&markdown)
        .iter()
        .flat_map(|q| q.target.split('+').map(str::to_string).collect::<Vec<_>>())
        .filter_map(|target| target.strip_prefix("../").map(|t| Path::new(t).parent().unwrap().to_path_buf()))
        .collect();
    folders.sort();
    folders.dedup();
    folders
}

fn checks(findings: &[Finding]) -> Vec<(String, &'static str)> {
    findings.iter().map(|f| (f.file.clone(), f.check)).collect()
}

#[test]
fn the_committed_results_verify() {
    let root = vfbench_sim::repo_root();
    let findings = verify(&root.join("results"), &root).unwrap();
    assert!(findings.is_empty(), "{}", vfbench_experiments::verify::markdown(&findings, 0));
}

#[test]
fn an_edited_copy_is_refused_naming_the_file() {
    let repo = vfbench_sim::repo_root();
    let base = fresh_base("test");
    let root = base.join("results");
    // Two copies of the default study (complete, clean); the second is edited into one that
    // reuses a record of the first.
    copy_dir(&repo.join("results/study"), &root.join("study"));
    copy_dir(&repo.join("results/study"), &root.join("reuser"));
    // The folders its README quotes from beside it (`../operator-v3/…`), each whole, so that its
    // quotes resolve in the copy as in results/.
    for beside in folders_quoted_beside(&repo.join("results/study/README.md")) {
        copy_dir(&repo.join("results").join(&beside), &root.join(&beside));
    }
    assert_eq!(verify(&root, &base).unwrap(), Vec::new(), "an untouched copy verifies");
    // The root's passes.md is what `vfbench passes` gives: written so, it verifies; edited, it is named.
    let passes_page = root.join("passes.md");
    let passes = vfbench_experiments::passes::markdown(&vfbench_experiments::passes::collect(&root, &base).unwrap());
    std::fs::write(&passes_page, &passes).unwrap();
    assert_eq!(verify(&root, &base).unwrap(), Vec::new());
    std::fs::write(&passes_page, passes.replacen("| 180 |", "| 179 |", 1)).unwrap();
    assert_eq!(checks(&verify(&root, &base).unwrap()), vec![("results/passes.md".to_string(), "derived")]);
    std::fs::remove_file(&passes_page).unwrap();

    // A record's value: trials.csv, summary.csv and report.* no longer follow from it … the
    // record is the data, so what is derived from it is named.
    let records = root.join("study/trials.jsonl");
    let text = std::fs::read_to_string(&records).unwrap();
    let effort = text.split("\"effort_n_s\":").nth(1).unwrap().split([',', '}']).next().unwrap().to_string();
    edit(&records, &format!("\"effort_n_s\":{effort}"), "\"effort_n_s\":999.0");
    // … and a figure of the report itself, in the copy that reuses.
    let page = root.join("reuser/report.md");
    edit(&page, "| prob-multi-modal | high | 41/45 |", "| prob-multi-modal | high | 42/45 |");
    // … and a figure its README quotes from summary.csv.
    let readme = root.join("reuser/README.md");
    edit(&readme, "[11.1](summary.csv \"= prob-multi-modal/time_mean_s\")", "[11.2](summary.csv \"= prob-multi-modal/time_mean_s\")");
    let all = verify(&root, &base).unwrap();
    let found = checks(&all);
    for file in ["trials.csv", "summary.csv", "report.json", "report.md"] {
        assert!(found.contains(&(format!("results/study/{file}"), "derived")), "{file} not named: {found:?}");
    }
    assert!(found.contains(&("results/reuser/report.md".into(), "derived")), "{found:?}");
    let quoted: Vec<&Finding> = all.iter().filter(|f| f.check == "quoted").collect();
    assert_eq!(quoted.len(), 1, "{quoted:?}");
    assert_eq!(quoted[0].file, "results/reuser/README.md");
    assert!(quoted[0].what.contains("`11.2`") && quoted[0].what.contains("the source gives 11.062"), "{}", quoted[0].what);
    std::fs::copy(repo.join("results/study/README.md"), &readme).unwrap();

    // A reused source that is gone, a command outside the repository, a dirty run.
    let _ = std::fs::remove_dir_all(root.join("study"));
    let reuser_records = root.join("reuser/trials.jsonl");
    let line = std::fs::read_to_string(&reuser_records).unwrap();
    std::fs::write(&reuser_records, line.replacen("\"wall_time_s\"", "\"reused_from\":\"results/study\",\"wall_time_s\"", 1)).unwrap();
    std::fs::copy(repo.join("results/study/report.md"), &page).unwrap();
    edit(&root.join("reuser/study.json"), "--config results/operator-v3/config-sets.json", "--config /somewhere/else.json");
    let found = checks(&verify(&root, &base).unwrap());
    assert!(found.contains(&("results/reuser/study.json".into(), "path")), "{found:?}");
    // The header no longer names the manifest's command either.
    assert!(found.contains(&("results/reuser/report.md".into(), "derived")), "{found:?}");
    edit(&page, "--config results/operator-v3/config-sets.json", "--config /somewhere/else.json");
    // A run from a dirty tree (these records name no run of their own: the manifest's counts).
    edit(&root.join("reuser/study.json"), "\"git_dirty\": false", "\"git_dirty\": true");
    let found = checks(&verify(&root, &base).unwrap());
    assert!(found.contains(&("results/reuser/trials.jsonl".into(), "source")), "{found:?}");
    assert!(found.contains(&("results/reuser".into(), "provenance")), "{found:?}");
    // Listed with why, the missing source is accepted; a stale entry is not.
    std::fs::write(
        root.join(EXCEPTIONS_FILE),
        "| folder | why |\n|---|---|\n| `results/reuser` | a test |\n| `results/gone` | a folder that is not there |\n",
    )
    .unwrap();
    let found = checks(&verify(&root, &base).unwrap());
    assert!(!found.iter().any(|(f, c)| f.starts_with("results/reuser") && (*c == "source" || *c == "provenance")), "{found:?}");
    // The exception covers why, not what the records give: the command and the CSV stay named.
    assert!(found.contains(&("results/reuser/study.json".into(), "path")), "{found:?}");
    assert!(found.contains(&(format!("results/{EXCEPTIONS_FILE}"), "provenance")), "{found:?}");
    let _ = std::fs::remove_dir_all(&base);
}

#[test]
fn an_edited_product_page_or_record_is_named() {
    let repo = vfbench_sim::repo_root();
    let base = fresh_base("products");
    let root = base.join("results");
    copy_dir(&repo.join("results/operator-v3/flexibility"), &root.join("flexibility"));
    let derived = |found: &[Finding]| found.iter().any(|f| f.file == "results/flexibility/flexibility.md" && f.check == "derived");
    assert!(!derived(&verify(&root, &base).unwrap()), "an untouched copy's page verifies");
    // A figure of the page …
    let page = root.join("flexibility/flexibility.md");
    let committed = std::fs::read_to_string(&page).unwrap();
    edit(&page, "| study | prob-visual-servoing | 40/45 |", "| study | prob-visual-servoing | 41/45 |");
    assert!(derived(&verify(&root, &base).unwrap()));
    // … and, with the page restored, one record of a study it reads: an insertion made a failure.
    std::fs::write(&page, committed).unwrap();
    let records = root.join("flexibility/study/to_A/trials.jsonl");
    edit(&records, "\"success\":true,\"reason\":\"inserted\"", "\"success\":false,\"reason\":\"timeout\"");
    assert!(derived(&verify(&root, &base).unwrap()));
    // A sweep's points.csv, row by row from its points' studies.
    copy_dir(&repo.join("results/operator-v3/sweeps/latency"), &root.join("latency"));
    let sweep = |found: &[Finding]| found.iter().any(|f| f.file == "results/latency/sweep.md" && f.check == "derived");
    assert!(!sweep(&verify(&root, &base).unwrap()), "an untouched sweep verifies");
    edit(
        &root.join("latency/points.csv"),
        "\ntrial.camera_latency_s=0.033,prob-visual-servoing,5,",
        "\ntrial.camera_latency_s=0.033,prob-visual-servoing,4,",
    );
    assert!(sweep(&verify(&root, &base).unwrap()));
    // A product page written from a dirty tree (its JSON names the pass that wrote it) is named,
    // until the exceptions list its folder with why.
    let json = root.join("flexibility/flexibility.json");
    edit(&json, "\"git_dirty\": false", "\"git_dirty\": true");
    let dirty = |found: &[Finding]| found.iter().any(|f| f.file == "results/flexibility/flexibility.json" && f.check == "provenance");
    assert!(dirty(&verify(&root, &base).unwrap()));
    std::fs::write(root.join(EXCEPTIONS_FILE), "| folder | why |\n|---|---|\n| `results/flexibility` | a test |\n").unwrap();
    assert!(!dirty(&verify(&root, &base).unwrap()));
    let _ = std::fs::remove_dir_all(&base);
}

/// Every other product page (replication, designs, calibration, tuning) in a copy laid out as
/// the repository is (their JSON names folders from the repository root): untouched, none is
/// named; one cell edited in each, each is.
#[test]
fn every_product_page_is_written_again_from_its_studies() {
    let repo = vfbench_sim::repo_root();
    let base = fresh_base("pages");
    for folder in [
        "results/study",
        "results/operator-v3/sets",
        "results/operator-v3/designs",
        "results/operator-v3/tuning",
        "results/operator-v3/calibration-sets",
    ] {
        copy_dir(&repo.join(folder), &base.join(folder));
    }
    let root = base.join("results");
    let pages = [
        ("results/operator-v3/sets/replication.md", "| 2 | `206a0f6` | 40/45, 11.0 s |", "| 2 | `206a0f6` | 41/45, 11.0 s |"),
        ("results/operator-v3/designs/designs.md", "| constant-stiffness | the MoE", "| constant-stiffness | a MoE"),
        ("results/operator-v3/calibration-sets/calibration.md", "| 3.000 | 40/45 |", "| 3.000 | 39/45 |"),
        (
            "results/operator-v3/tuning/tune.md",
            "| `trial.designs.paper.kappa` | [1e2, 1e5] log |",
            "| `trial.designs.paper.kappa` | [1e2, 1e6] log |",
        ),
    ];
    let named = |file: &str| verify(&root, &base).unwrap().iter().any(|f| f.file == file && f.check == "derived");
    for (page, _, _) in pages {
        assert!(!named(page), "{page} untouched is named");
    }
    for (page, from, to) in pages {
        let path = base.join(page);
        let committed = std::fs::read_to_string(&path).unwrap();
        edit(&path, from, to);
        assert!(named(page), "{page} edited is not named");
        std::fs::write(&path, committed).unwrap();
    }
    let _ = std::fs::remove_dir_all(&base);
}
