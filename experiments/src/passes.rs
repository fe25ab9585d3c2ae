//! Which runs made each study folder under a root (`vfbench passes results`): for every folder
//! with a study.json, the revision its manifest names, the runs its records name (revision,
//! binary, clean or not, how many trials each), the records that name no run (made before
//! records carried one), and the records reused from other folders with whether those folders
//! still exist. A reviewer reads from it which code made which number.

use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use anyhow::{Context, Result};
use serde::Serialize;
use vfbench_study::study::{read_records, MadeBy, StudyManifest};

/// One study folder's runs.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FolderPasses {
    /// Relative to the root's parent (e.g. `results/study`).
    pub folder: String,
    /// The manifest's repository revision.
    pub manifest_revision: String,
    /// Whether its tree was dirty.
    pub manifest_dirty: bool,
    /// The manifest's binary revision, if recorded.
    pub manifest_binary: Option<String>,
    /// Records in the folder.
    pub trials: usize,
    /// The runs the records name, with their trial counts (in order of revision).
    pub runs: Vec<(MadeBy, usize)>,
    /// Records that name no run.
    pub unnamed: usize,
    /// Reused records per source folder: (source, count, whether the source exists).
    pub reused: Vec<(String, usize, bool)>,
}

impl FolderPasses {
    /// Every trial made from committed code: clean runs only, and the unnamed ones under a clean
    /// manifest whose binary is its revision.
    pub fn is_clean(&self) -> bool {
        let manifest_clean = !self.manifest_dirty && self.manifest_binary.as_deref().is_some_and(|b| b == self.manifest_revision);
        self.runs.iter().all(|(m, _)| m.is_clean()) && (self.unnamed == 0 || manifest_clean)
    }
}

/// Every folder under `root` (recursively) that holds a study.json, sorted by path.
pub fn study_folders(root: &Path) -> Result<Vec<PathBuf>> {
    Ok(files_named(root, &["study.json"])?.into_iter().filter_map(|f| f.parent().map(Path::to_path_buf)).collect())
}

/// Every file under `root` (recursively) whose name is one of `names`, sorted by path.
pub fn files_named(root: &Path, names: &[&str]) -> Result<Vec<PathBuf>> {
    let mut found = Vec::new();
    let mut stack = vec![root.to_path_buf()];
    while let Some(dir) = stack.pop() {
        let entries = std::fs::read_dir(&dir).with_context(|| format!("reading {}", dir.display()))?;
        for entry in entries {
            let path = entry?.path();
            if path.is_dir() {
                stack.push(path);
            } else if path.file_name().and_then(|n| n.to_str()).is_some_and(|n| names.contains(&n)) {
                found.push(path);
            }
        }
    }
    found.sort();
    Ok(found)
}

/// The runs behind one study folder; `base` is where reused sources' paths are resolved (the
/// repository root: records name sources relative to it).
pub fn folder_passes(folder: &Path, base: &Path, name: String) -> Result<FolderPasses> {
    let manifest = StudyManifest::read(&folder.join("study.json"))?;
    let records = read_records(&folder.join("trials.jsonl"))?;
    let mut runs: BTreeMap<MadeBy, usize> = BTreeMap::new();
    let mut reused: BTreeMap<String, usize> = BTreeMap::new();
    let mut unnamed = 0;
    for r in records.values() {
        match &r.made_by {
            Some(m) => *runs.entry(m.clone()).or_default() += 1,
            None => unnamed += 1,
        }
        if let Some(source) = &r.reused_from {
            *reused.entry(source.clone()).or_default() += 1;
        }
    }
    Ok(FolderPasses {
        folder: name,
        manifest_revision: manifest.git_revision,
        manifest_dirty: manifest.git_dirty,
        manifest_binary: manifest.binary_revision,
        trials: records.len(),
        runs: runs.into_iter().collect(),
        unnamed,
        reused: reused.into_iter().map(|(source, n)| (source.clone(), n, base.join(&source).join("study.json").exists())).collect(),
    })
}

/// Every study folder under `root`, named relative to `base`.
pub fn collect(root: &Path, base: &Path) -> Result<Vec<FolderPasses>> {
    study_folders(root)?
        .into_iter()
        .map(|folder| {
            let name = folder.strip_prefix(base).unwrap_or(&folder).display().to_string();
            folder_passes(&folder, base, name)
        })
        .collect()
}

fn short(revision: &str) -> &str {
    revision.get(..7).unwrap_or(revision)
}

/// One run: its revision, its binary's where it differs, dirty, and its trial count.
fn run_text(m: &MadeBy, n: usize) -> String {
    let mut s = format!("`{}`", short(&m.git_revision));
    if m.binary_revision != m.git_revision {
        let _ = write!(s, " (binary `{}`)", short(&m.binary_revision));
    }
    if m.git_dirty {
        s.push_str(" dirty");
    }
    let _ = write!(s, " {}, {n}", m.date_utc.get(..10).unwrap_or(&m.date_utc));
    s
}

/// The table: one row per folder.
pub fn markdown(folders: &[FolderPasses]) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "| folder | trials | study.json | runs named by the records (revision, date, trials) | records naming no run | reused from | from committed code |\n|---|---:|---|---|---:|---|---|"
    );
    for f in folders {
        let manifest = format!(
            "`{}`{}{}",
            short(&f.manifest_revision),
            match &f.manifest_binary {
                Some(b) if b != &f.manifest_revision => format!(" (binary `{}`)", short(b)),
                Some(_) => String::new(),
                None => " (binary not recorded)".into(),
            },
            if f.manifest_dirty { " dirty" } else { "" }
        );
        let runs =
            if f.runs.is_empty() { "–".to_string() } else { f.runs.iter().map(|(m, n)| run_text(m, *n)).collect::<Vec<_>>().join("; ") };
        let reused = if f.reused.is_empty() {
            "–".to_string()
        } else {
            f.reused
                .iter()
                .map(|(source, n, exists)| format!("{n} from `{source}`{}", if *exists { "" } else { " (missing)" }))
                .collect::<Vec<_>>()
                .join("; ")
        };
        let _ = writeln!(
            s,
            "| `{}` | {} | {manifest} | {runs} | {} | {reused} | {} |",
            f.folder,
            f.trials,
            f.unnamed,
            if f.is_clean() { "yes" } else { "no" }
        );
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;
    use vfbench_study::study::{run_study, RunOptions, StudyConfig, TrialRecord};
    use vfbench_trial::Condition;

    /// A fake runner: every trial inserts at once (no simulator).
    fn instant(_: &vfbench_trial::TrialConfig, _: &vfbench_trial::Outputs) -> Result<vfbench_trial::TrialResult> {
        let participant = vfbench_trial::operator::Participant::sample(
            &mut vfbench_trial::seeds::rng(1, vfbench_trial::seeds::Stream::Participant),
            &vfbench_trial::operator::FittsLaw { a_s: 0.3, b_s_per_bit: 0.4 },
            &Default::default(),
        );
        let metrics = vfbench_trial::Metrics { success: true, ..Default::default() };
        Ok(vfbench_trial::TrialResult {
            metrics,
            participant,
            costs: Default::default(),
            wall_time_s: 0.0,
            path: Vec::new(),
            forces: Vec::new(),
        })
    }

    /// Two folders: one run here, one reusing it; then the source's records are rewritten as two
    /// older runs (one dirty) and one unnamed, and the source is deleted after the reuse: the
    /// table names every run with its count, the unnamed records, the missing source, and says
    /// which folder is not clean.
    #[test]
    fn the_table_names_every_run_unnamed_records_and_missing_sources() {
        let root = std::env::temp_dir().join(format!("vfbench-passes-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&root);
        let config = StudyConfig {
            participants: 3,
            trials_per_condition: 1,
            conditions: vec![Condition::ProbVisualServoing],
            floor: Vec::new(),
            ..StudyConfig::default()
        };
        let options = RunOptions { threads: 1, ..Default::default() };
        let source = root.join("results/source");
        let made = run_study(&config, &source, &options, &instant, "test").unwrap();
        let clean = MadeBy {
            git_revision: "a".repeat(40),
            binary_revision: "a".repeat(40),
            git_dirty: false,
            date_utc: "2026-01-01T00:00:00Z".into(),
        };
        let dirty = MadeBy {
            git_revision: "b".repeat(40),
            binary_revision: "c".repeat(40),
            git_dirty: true,
            date_utc: "2026-01-02T00:00:00Z".into(),
        };
        let rewritten = [
            TrialRecord { made_by: Some(clean.clone()), ..made[0].clone() },
            TrialRecord { made_by: Some(dirty.clone()), ..made[1].clone() },
            TrialRecord { made_by: None, ..made[2].clone() },
        ];
        let text: String = rewritten.iter().map(|r| serde_json::to_string(r).unwrap() + "\n").collect();
        std::fs::write(source.join("trials.jsonl"), text).unwrap();
        let wider = StudyConfig { conditions: vec![Condition::ProbVisualServoing, Condition::ProbMultiModal], ..config.clone() };
        // An absolute source, as reuse records it; a relative one resolves against `base`.
        let reusing = RunOptions { reuse: vec![source.clone()], ..options };
        run_study(&wider, &root.join("results/wider"), &reusing, &instant, "test").unwrap();
        let passes = collect(&root.join("results"), &root).unwrap();
        assert_eq!(passes.iter().map(|f| f.folder.as_str()).collect::<Vec<_>>(), ["results/source", "results/wider"]);
        let (src, wide) = (&passes[0], &passes[1]);
        assert_eq!((src.trials, src.unnamed, src.runs.len()), (3, 1, 2));
        assert!(!src.is_clean(), "a dirty run");
        let source_name = source.display().to_string();
        assert_eq!(wide.reused, vec![(source_name.clone(), 3, true)]);
        assert_eq!(wide.runs.iter().map(|(_, n)| n).sum::<usize>() + wide.unnamed, 6);
        std::fs::remove_dir_all(&source).unwrap();
        let passes = collect(&root.join("results"), &root).unwrap();
        let md = markdown(&passes);
        assert!(md.contains(&format!("3 from `{source_name}` (missing)")), "{md}");
        assert!(md.contains("`bbbbbbb` (binary `ccccccc`) dirty 2026-01-02, 1"), "{md}");
        assert!(md.contains("`aaaaaaa` 2026-01-01, 1"), "{md}");
        let _ = std::fs::remove_dir_all(&root);
    }
}
