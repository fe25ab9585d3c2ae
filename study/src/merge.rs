//! Shards of one study (`shard.rs`) merged into the folder a single-machine run writes
//! (`vfbench merge --out RUN RUN/shards/*`). The merge refuses shards of different
//! configurations, plans, revisions or shard counts, and reports missing or duplicated shards and
//! trials by id.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use anyhow::{bail, Context, Result};

use crate::shard::Shard;
use crate::study::{read_records, StudyManifest, TrialRecord};

/// The manifest and records of merged shards, ready for `report::write_outputs`.
pub struct Merged {
    /// The merged study's manifest (the shards' common one, without a shard).
    pub manifest: StudyManifest,
    /// Every shard's records, in plan order.
    pub records: Vec<TrialRecord>,
    /// Sum of the trials' own wall times (s).
    pub trials_wall_s: f64,
}

/// What a merge found wrong, every problem at once.
fn refuse(problems: &[String]) -> Result<()> {
    if problems.is_empty() {
        return Ok(());
    }
    bail!("the shards cannot be merged:\n  {}", problems.join("\n  "))
}

/// Reads shard folders and checks that together they are one whole study: same format,
/// configuration, plan, revision and shard count; every shard once; every trial of the plan in
/// its own shard exactly once.
pub fn collect(shard_dirs: &[PathBuf]) -> Result<Merged> {
    if shard_dirs.is_empty() {
        bail!("no shard folders given");
    }
    let mut shards = read_shards(shard_dirs)?;
    shards.sort_by_key(|s| s.2.index);
    let (first, first_shard) = (&shards[0].1, shards[0].2);
    refuse(&manifest_differences(&shards))?;
    refuse(&shard_set_problems(&shards, first_shard.count))?;
    let plan = &first.plan;
    let mut problems = Vec::new();
    let mut merged = merge_records(&shards, plan, &mut problems);
    let missing: Vec<&str> = plan.iter().filter(|p| !merged.contains_key(&p.id)).map(|p| p.id.as_str()).collect();
    if !missing.is_empty() {
        problems.push(format!("{} trials missing (resume their shards): {}", missing.len(), missing.join(", ")));
    }
    refuse(&problems)?;
    let records: Vec<TrialRecord> = plan.iter().filter_map(|p| merged.remove(&p.id)).collect();
    let trials_wall_s = records.iter().map(|r| r.wall_time_s).filter(|v| v.is_finite()).sum();
    let manifest = StudyManifest { shard: None, ..first.clone() };
    Ok(Merged { manifest, records, trials_wall_s })
}

/// One shard folder as read: its path, manifest, shard and records.
type ShardFolder = (PathBuf, StudyManifest, Shard, BTreeMap<String, TrialRecord>);

/// Reads each folder's manifest (of this record format, and a shard's) and records.
fn read_shards(shard_dirs: &[PathBuf]) -> Result<Vec<ShardFolder>> {
    let mut shards: Vec<ShardFolder> = Vec::new();
    for dir in shard_dirs {
        let manifest = StudyManifest::read(&dir.join("study.json"))?;
        let Some(shard) = manifest.shard else {
            bail!("{}: not a shard (a whole study; nothing to merge)", dir.display());
        };
        let records = read_records(&dir.join("trials.jsonl"))?;
        shards.push((dir.clone(), manifest, shard, records));
    }
    Ok(shards)
}

/// What differs between the first shard's manifest and the others': configuration, plan,
/// revisions, shard count.
fn manifest_differences(shards: &[ShardFolder]) -> Vec<String> {
    let (first_dir, first, first_shard) = (&shards[0].0, &shards[0].1, shards[0].2);
    let mut problems = Vec::new();
    for (dir, m, shard, _) in &shards[1..] {
        let what = |field: &str| format!("{} differs from {} in its {field}", dir.display(), first_dir.display());
        if m.config != first.config {
            problems.push(what("configuration"));
        }
        if m.plan != first.plan {
            problems.push(what("plan"));
        }
        if (&m.git_revision, m.git_dirty) != (&first.git_revision, first.git_dirty) {
            problems.push(format!(
                "{} was run at revision {}{}, {} at {}{}",
                dir.display(),
                m.git_revision,
                if m.git_dirty { " (uncommitted changes)" } else { "" },
                first_dir.display(),
                first.git_revision,
                if first.git_dirty { " (uncommitted changes)" } else { "" }
            ));
        }
        if m.binary_revision != first.binary_revision {
            problems.push(format!(
                "{} was run by a binary built from {}, {} by one built from {}",
                dir.display(),
                m.binary_revision.as_deref().unwrap_or("an unrecorded revision"),
                first_dir.display(),
                first.binary_revision.as_deref().unwrap_or("an unrecorded revision")
            ));
        }
        if shard.count != first_shard.count {
            problems.push(format!(
                "{} is shard {shard}, {} is shard {first_shard}: different shard counts",
                dir.display(),
                first_dir.display()
            ));
        }
    }
    problems
}

/// Every shard of `n` given once.
fn shard_set_problems(shards: &[ShardFolder], n: usize) -> Vec<String> {
    let mut problems = Vec::new();
    let mut seen: BTreeMap<usize, Vec<&Path>> = BTreeMap::new();
    for (dir, _, shard, _) in shards {
        seen.entry(shard.index).or_default().push(dir);
    }
    for (k, dirs) in &seen {
        if dirs.len() > 1 {
            problems.push(format!(
                "shard {k}/{n} given {} times: {}",
                dirs.len(),
                dirs.iter().map(|d| d.display().to_string()).collect::<Vec<_>>().join(", ")
            ));
        }
    }
    let absent: Vec<String> = (1..=n).filter(|k| !seen.contains_key(k)).map(|k| format!("{k}/{n}")).collect();
    if !absent.is_empty() {
        problems.push(format!("missing shards: {}", absent.join(", ")));
    }
    problems
}

/// The shards' records in one map; a trial outside its shard or the plan, or in two shards, is a
/// problem.
fn merge_records(shards: &[ShardFolder], plan: &[crate::study::PlannedTrial], problems: &mut Vec<String>) -> BTreeMap<String, TrialRecord> {
    let mut merged: BTreeMap<String, TrialRecord> = BTreeMap::new();
    let mut duplicated = Vec::new();
    for (dir, _, shard, records) in shards {
        for (id, r) in records {
            let position = plan.iter().position(|p| &p.id == id);
            match position {
                Some(i) if shard.holds(i) => {}
                Some(_) => problems.push(format!("{}: trial {id} does not belong to shard {shard}", dir.display())),
                None => problems.push(format!("{}: trial {id} is not in the plan", dir.display())),
            }
            if merged.insert(id.clone(), r.clone()).is_some() {
                duplicated.push(id.clone());
            }
        }
    }
    if !duplicated.is_empty() {
        problems.push(format!("trials in more than one shard: {}", duplicated.join(", ")));
    }
    merged
}

/// Writes the merged study into `out` as a single-machine run would: study.json, trials.jsonl
/// in plan order and the kept force series; the caller then writes the report.
pub fn write_merged(out: &Path, shard_dirs: &[PathBuf], merged: &Merged) -> Result<()> {
    if out.join("trials.jsonl").exists() {
        bail!("{} already holds a study; merge into a new folder", out.display());
    }
    vfbench_trial::files::create_dir_all(out)?;
    vfbench_trial::files::write_whole(&out.join("study.json"), serde_json::to_string_pretty(&merged.manifest)?)?;
    crate::record::write_records(&out.join("trials.jsonl"), &merged.records)?;
    for dir in shard_dirs {
        for sub in ["forces", "rrd"] {
            let from = dir.join(sub);
            let Ok(entries) = std::fs::read_dir(&from) else { continue };
            vfbench_trial::files::create_dir_all(&out.join(sub))?;
            for e in entries {
                let e = e.with_context(|| format!("listing {}", from.display()))?;
                std::fs::copy(e.path(), out.join(sub).join(e.file_name())).with_context(|| format!("copying {}", e.path().display()))?;
            }
        }
    }
    Ok(())
}
