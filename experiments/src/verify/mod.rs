//! `vfbench verify [ROOT]`: what the study folders under a root say follows from their records.
//! For every folder with a study.json it checks, and names the file and the item on any
//! difference:
//!
//! | check | finding |
//! |---|---|
//! | the manifest reads (record format 2 or 3) and every planned trial has its record | `incomplete` |
//! | `trials.csv`, `summary.csv`, `report.json` are what the records give, byte for byte | `derived` |
//! | `report.md` is what the records give, from Table I to the figures (its header names the pass) | `derived` |
//! | the header names the manifest's command and revision; every figure it shows is there | `derived` |
//! | every `reused_from` names a study folder that exists | `source` |
//! | no command names a path outside the repository (an absolute path or one through `..`) | `path` |
//! | a folder not made from committed code (`passes::FolderPasses::is_clean`), or with records reused from a folder that no longer exists, is listed with why in ROOT/provenance-exceptions.md, and every folder listed there exists and is such a folder | `provenance` |
//!
//! | every `sensitivity.md`, `flexibility.md`, `replication.md` and `designs.md` is what the studies its JSON names give (the page written again from their records with the command, wall time and provenance the JSON keeps) | `derived` |
//! | every sweep's `points.csv` and `trials.csv` byte for byte, and its `sweep.md` from the varied values on (its header's pass time is not kept), are what its points' studies give | `derived` |
//! | every link sweep's `points.csv` and `trials.csv` byte for byte, and its `link.md` from the design to the figures, are what its points' studies give | `derived` |
//!
//! | every calibration's evaluations are what their folders' studies give, and `calibration.md` is what the fit gives | `derived` |
//! | every tuning's search replayed on its evaluations' records (the same proposals, objectives, best), `history.csv` byte for byte and `tune.md` from them and the held-out studies | `derived` |
//!
//! | a product page whose JSON names the pass that wrote it (`provenance`) came from a clean tree and binary, or its folder is listed with why in ROOT/provenance-exceptions.md | `provenance` |
//! | ROOT/passes.md, where there is one, is what `vfbench passes ROOT` gives | `derived` |
//! | every `track_oc.md`'s tables are what its seeded streams give again | `derived` |
//! | every `automation.md`'s tables are what the runs beside it (`runs.jsonl`) give | `derived` |
//! | every figure a README.md quotes as a link to its source (`[41/45](summary.csv "= P2/inserted")`, [`crate::quoted`]) is what that source gives, to the decimals shown | `quoted` |
//!
//! A README's figures written as plain text are not checked: the READMEs converted to quoted
//! figures are listed in results/README.md.

mod sweeps;
mod text;
use std::collections::BTreeSet;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use sweeps::{check_link, check_sweep};
use text::{first_differing_line, json_f64, json_str, read, read_json};

use anyhow::{Context, Result};
use vfbench_study::study::{read_complete, read_records, StudyManifest};

/// The file listing the folders whose records cannot show that committed code made them (a
/// dirty tree, a binary of another revision or none recorded, a reused source since removed),
/// one table row each: `| `folder` | why |`, the folder as `passes` names it.
pub const EXCEPTIONS_FILE: &str = "provenance-exceptions.md";

/// One thing that does not follow from the data.
#[derive(Debug, Clone, PartialEq, Eq, PartialOrd, Ord)]
pub struct Finding {
    /// The file (or folder) it is about, relative to the root's parent.
    pub file: String,
    /// Which check: incomplete, derived, source, path, provenance, quoted.
    pub check: &'static str,
    /// What does not follow.
    pub what: String,
}

/// Every finding under `root` (relative names from `base`, where reused sources resolve).
pub fn verify(root: &Path, base: &Path) -> Result<Vec<Finding>> {
    let mut findings = Vec::new();
    let excepted = read_exceptions(root)?;
    let mut unverifiable = BTreeSet::new();
    // One scratch folder per call: two verifications in one process (tests run in threads) must
    // not remove each other's files.
    static CALLS: std::sync::atomic::AtomicUsize = std::sync::atomic::AtomicUsize::new(0);
    let call = CALLS.fetch_add(1, std::sync::atomic::Ordering::SeqCst);
    let scratch = std::env::temp_dir().join(format!("vfbench-verify-{}-{call}", std::process::id()));
    for folder in crate::passes::study_folders(root)? {
        let name = folder.strip_prefix(base).unwrap_or(&folder).display().to_string();
        if !check_folder(&folder, &name, &scratch, &mut findings)? {
            continue;
        }
        let passes = crate::passes::folder_passes(&folder, base, name.clone())?;
        let missing: Vec<&str> = passes.reused.iter().filter(|(_, _, exists)| !exists).map(|(source, _, _)| source.as_str()).collect();
        if passes.is_clean() && missing.is_empty() {
            continue;
        }
        unverifiable.insert(name.clone());
        if excepted.contains(&name) {
            continue;
        }
        for source in missing {
            findings.push(Finding {
                file: format!("{name}/trials.jsonl"),
                check: "source",
                what: format!("records reused from `{source}`, which holds no study (and {EXCEPTIONS_FILE} does not say why)"),
            });
        }
        if !passes.is_clean() {
            findings.push(Finding {
                file: name.clone(),
                check: "provenance",
                what: format!("not made from committed code (`vfbench passes`), and not listed in {EXCEPTIONS_FILE} with why"),
            });
        }
    }
    unverifiable.extend(check_product_provenance(root, base, &excepted, &mut findings)?);
    for listed in excepted.difference(&unverifiable) {
        findings.push(Finding {
            file: root.join(EXCEPTIONS_FILE).strip_prefix(base).unwrap_or(&root.join(EXCEPTIONS_FILE)).display().to_string(),
            check: "provenance",
            what: format!("lists `{listed}`, which is no study folder whose provenance its records cannot show"),
        });
    }
    let _ = std::fs::remove_dir_all(&scratch);
    // The products' pages, only over complete folders (reading an incomplete one is a finding
    // already, and the product's own code is not run on it).
    if !findings.iter().any(|f| f.check == "incomplete") {
        check_product_pages(root, base, &scratch, &mut findings)?;
    }
    let _ = std::fs::remove_dir_all(&scratch);
    let passes_page = root.join("passes.md");
    if passes_page.is_file() {
        let derived = crate::passes::markdown(&crate::passes::collect(root, base)?);
        if let Some(what) = first_differing_line(&read(&passes_page)?, &derived, "`vfbench passes` gives") {
            findings.push(Finding {
                file: passes_page.strip_prefix(base).unwrap_or(&passes_page).display().to_string(),
                check: "derived",
                what,
            });
        }
    }
    for page in crate::passes::files_named(root, &["README.md"])? {
        let file = page.strip_prefix(base).unwrap_or(&page).display().to_string();
        for what in crate::quoted::check(&page)? {
            findings.push(Finding { file: file.clone(), check: "quoted", what });
        }
    }
    findings.sort();
    Ok(findings)
}

/// Every product page under `root` written again from the studies it names, each difference a
/// finding.
fn check_product_pages(root: &Path, base: &Path, scratch: &Path, findings: &mut Vec<Finding>) -> Result<()> {
    for page in crate::passes::files_named(root, &PRODUCT_PAGES)? {
        let name = page.strip_prefix(base).unwrap_or(&page).display().to_string();
        let found = match page.file_name().and_then(|n| n.to_str()) {
            Some("sensitivity.json") => check_sensitivity(&page, base),
            Some("replication.json") => check_replication(&page, base),
            Some("designs.json") => check_designs(&page, base),
            Some("sweep.json") => check_sweep(&page, scratch),
            Some("link.json") => check_link(&page, scratch),
            Some("calibration.json") => check_calibration(&page),
            Some("tune.json") => check_tune(&page, scratch),
            Some("flexibility.json") => check_flexibility(&page),
            Some("track_oc.json") => check_track_oc(&page),
            Some("automation.json") => check_automation(&page),
            other => anyhow::bail!("{}: no check for {other:?}", page.display()),
        };
        match found {
            Ok(Some(what)) => findings.push(Finding { file: name.replace(".json", ".md"), check: "derived", what }),
            Ok(None) => {}
            Err(e) => findings.push(Finding { file: name, check: "derived", what: format!("{e:#}") }),
        }
    }
    Ok(())
}

/// A product page whose JSON names the pass that wrote it (its `provenance`) must come from a
/// clean tree and a clean binary, unless the exceptions list its folder with why. Pages written
/// before the pass was kept name none; their studies' records still name their runs.
/// Returns the folders of such pages.
fn check_product_provenance(
    root: &Path,
    base: &Path,
    excepted: &BTreeSet<String>,
    findings: &mut Vec<Finding>,
) -> Result<BTreeSet<String>> {
    let mut dirty = BTreeSet::new();
    for page in crate::passes::files_named(root, &PRODUCT_PAGES)? {
        let Some(provenance) = read_json(&page)?.get("provenance").cloned() else { continue };
        let dirty_tree = provenance.get("git_dirty").and_then(|d| d.as_bool()).unwrap_or(false);
        let binary = provenance.get("binary_revision").and_then(|b| b.as_str()).unwrap_or("");
        if !dirty_tree && !binary.ends_with("dirty") {
            continue;
        }
        let folder = page.parent().unwrap_or(&page);
        let folder_name = folder.strip_prefix(base).unwrap_or(folder).display().to_string();
        dirty.insert(folder_name.clone());
        if excepted.contains(&folder_name) {
            continue;
        }
        findings.push(Finding {
            file: page.strip_prefix(base).unwrap_or(&page).display().to_string(),
            check: "provenance",
            what: format!(
                "written from {} (binary `{binary}`), and {EXCEPTIONS_FILE} does not list `{folder_name}` with why",
                if dirty_tree { "a dirty tree" } else { "a dirty binary" }
            ),
        });
    }
    Ok(dirty)
}

/// The product pages' JSON files, each written beside its page (the page's name with .md).
const PRODUCT_PAGES: [&str; 10] = [
    "sensitivity.json",
    "link.json",
    "flexibility.json",
    "replication.json",
    "designs.json",
    "sweep.json",
    "calibration.json",
    "tune.json",
    "track_oc.json",
    "automation.json",
];

/// track_oc.md computed again (its streams are seeded: the same tables to the digit), up to its
/// provenance line.
fn check_track_oc(json_path: &Path) -> Result<Option<String>> {
    use crate::commands::track_oc::{FRAMES, PHANTOM_RATES, P_DETECTS, STREAMS};
    let json = read_json(json_path)?;
    let command = json_str(&json, "command", json_path)?;
    let (trues, falses) = crate::track_oc::characteristic(&P_DETECTS, &PHANTOM_RATES, STREAMS, FRAMES);
    let derived = crate::track_oc::markdown(&trues, &falses, command);
    let committed = read(&json_path.with_file_name("track_oc.md"))?;
    let tables = committed.split("\nComputed by").next().unwrap_or_default();
    Ok(first_differing_line(tables.trim_end(), derived.trim_end(), "the streams give"))
}

/// automation.md written again from the runs beside it (runs.jsonl), up to its provenance line
/// (the runs themselves: `experiments/tests/automation.rs` runs two again).
fn check_automation(json_path: &Path) -> Result<Option<String>> {
    let json = read_json(json_path)?;
    let command = json_str(&json, "command", json_path)?;
    let runs = crate::automation::read_runs(json_path.parent().unwrap_or(json_path))?;
    let derived = crate::automation::markdown(&runs, command);
    let committed = read(&json_path.with_file_name("automation.md"))?;
    let tables = committed.split("\nComputed by").next().unwrap_or_default();
    Ok(first_differing_line(tables.trim_end(), derived.trim_end(), "its runs give"))
}

/// sensitivity.md written again from the population folders sensitivity.json names.
fn check_sensitivity(json_path: &Path, base: &Path) -> Result<Option<String>> {
    let json = read_json(json_path)?;
    let (command, wall_s) = (json_str(&json, "command", json_path)?, json_f64(&json, "wall_time_s", json_path)?);
    let mut results = Vec::new();
    for p in json.get("populations").and_then(|p| p.as_array()).with_context(|| format!("{}: no populations", json_path.display()))? {
        let (name, folder) = (json_str(p, "population", json_path)?, json_str(p, "folder", json_path)?);
        let (manifest, records) = read_complete(&base.join(folder))?;
        results.push(crate::sensitivity::analyse(name, folder, &manifest.git_revision, &manifest.config, &records));
    }
    let derived = crate::sensitivity::markdown(&results, command, wall_s);
    Ok(first_differing_line(&read(&json_path.with_file_name("sensitivity.md"))?, &derived, "its studies give"))
}

/// replication.md written again from the study folders replication.json names.
fn check_replication(json_path: &Path, base: &Path) -> Result<Option<String>> {
    use crate::replication::{markdown, powers, read_replication};
    let json = read_json(json_path)?;
    let command = json_str(&json, "command", json_path)?;
    let mut replications = Vec::new();
    for r in json.get("replications").and_then(|r| r.as_array()).with_context(|| format!("{}: no replications", json_path.display()))? {
        let folder = json_str(r, "folder", json_path)?;
        let (_, mut replication) = read_replication(&base.join(folder))?;
        replication.folder = folder.to_string();
        replications.push(replication);
    }
    let powers = powers(&replications);
    let page = markdown(command, &replications, &powers);
    // Pages written before replications named their reader end with the tables.
    let derived = match json.get("binary_revision") {
        None => page,
        Some(_) => format!(
            "{page}\nRead by binary revision `{}` at repository revision `{}`{} on {}.\n",
            json_str(&json, "binary_revision", json_path)?,
            json_str(&json, "git_revision", json_path)?,
            if json.get("git_dirty").and_then(|v| v.as_bool()).unwrap_or(false) { " (uncommitted changes)" } else { "" },
            json_str(&json, "date_utc", json_path)?
        ),
    };
    Ok(first_differing_line(&read(&json_path.with_file_name("replication.md"))?, &derived, "its studies give"))
}

/// The flexibility experiment's design (from its JSON) and its rows and revisions, read again
/// from the study folders beside the JSON, as `flexibility::run` reads them.
fn flexibility_rows(
    json_path: &Path,
    json: &serde_json::Value,
) -> Result<(crate::flexibility::Design, Vec<crate::flexibility::Row>, String)> {
    use crate::flexibility::{analyse, Design};
    let design: Design = serde_json::from_value(json.get("design").cloned().unwrap_or_default())
        .with_context(|| format!("{}: not a flexibility design", json_path.display()))?;
    let out = json_path.parent().unwrap_or(Path::new(""));
    let (mut rows, mut revisions) = (Vec::new(), BTreeSet::new());
    for &variant in &design.variants {
        let mut by_target = Vec::new();
        for &t in design.targets(variant) {
            let (manifest, records) = read_complete(&Design::folder(out, variant, t))?;
            revisions.insert(format!("{}{}", manifest.git_revision, if manifest.git_dirty { " (dirty)" } else { "" }));
            by_target.push((t, records));
        }
        rows.extend(analyse(variant, design.participants, &by_target));
    }
    Ok((design, rows, revisions.into_iter().collect::<Vec<_>>().join(", ")))
}

/// A tuning's search replayed on the records of its evaluations (each proposal must find its
/// folder), then history.csv and tune.md written again with the held-out studies.
fn check_tune(json_path: &Path, scratch: &Path) -> Result<Option<String>> {
    use crate::tune::{best, held_out, markdown, search, write_history_csv, TuneConfig};
    let json = read_json(json_path)?;
    let (command, wall_s) = (json_str(&json, "command", json_path)?, json_f64(&json, "wall_time_s", json_path)?);
    let tuning: TuneConfig = serde_json::from_value(json.get("config").cloned().unwrap_or_default())
        .with_context(|| format!("{}: not a tuning configuration", json_path.display()))?;
    let out = json_path.parent().unwrap_or(Path::new(""));
    let history = search(&tuning, |index, _| Ok(read_complete(&out.join("evals").join(format!("e{index:03}")))?.1))?;
    let best = best(&history).context("no evaluation")?;
    let (_, hand) = read_complete(&out.join("held_out/hand_set"))?;
    let tuned = if best.index == 0 { hand.clone() } else { read_complete(&out.join("held_out/tuned"))?.1 };
    let rows = held_out(&tuning.held_out, &hand, &tuned);
    let mut derived = markdown(&tuning, &history, &rows, command, wall_s);
    if out.join("search.png").exists() {
        derived.push_str(crate::tune::SEARCH_FIGURE_MD);
    }
    let _ = std::fs::remove_dir_all(scratch);
    vfbench_trial::files::create_dir_all(scratch)?;
    write_history_csv(&scratch.join("history.csv"), &tuning, &history)?;
    if let Some(what) = first_differing_line(&read(&out.join("history.csv"))?, &read(&scratch.join("history.csv"))?, "its studies give") {
        return Ok(Some(format!("history.csv {what}")));
    }
    Ok(first_differing_line(&read(&json_path.with_file_name("tune.md"))?, &derived, "its studies give"))
}

/// A calibration's evaluations read again from their folders, and calibration.md from the fit.
fn check_calibration(json_path: &Path) -> Result<Option<String>> {
    use crate::calibrate::{markdown, Evaluation, Fit};
    let json = read_json(json_path)?;
    let fit: Fit = serde_json::from_value(json.get("fit").cloned().unwrap_or_default())
        .with_context(|| format!("{}: not a calibration fit", json_path.display()))?;
    let out = json_path.parent().unwrap_or(Path::new(""));
    for e in &fit.evaluations {
        let (_, records) = read_complete(&out.join(fit.parameter.folder(e.value)))?;
        let summary = vfbench_report::report::summarise(&[fit.target.condition], &records);
        let row = summary.first().with_context(|| format!("{}: no {} trials", json_path.display(), fit.target.condition.name()))?;
        let derived = Evaluation::of(fit.target, e.value, row);
        if derived != *e {
            return Ok(Some(format!("the evaluation at {} is not what its folder gives ({derived:?})", e.value)));
        }
    }
    let p = json.get("provenance").with_context(|| format!("{}: no provenance", json_path.display()))?;
    let provenance = vfbench_study::provenance::Provenance {
        git_revision: json_str(p, "git_revision", json_path)?.to_string(),
        git_dirty: p.get("git_dirty").and_then(|v| v.as_bool()).unwrap_or(false),
        binary_revision: "",
        command: json_str(p, "command", json_path)?.to_string(),
        date_utc: json_str(p, "date_utc", json_path)?.to_string(),
        cpu: json_str(p, "cpu", json_path)?.to_string(),
        cores: p.get("cores").and_then(|v| v.as_u64()).unwrap_or(0) as usize,
        vfbench_version: "",
    };
    let derived = markdown(&fit, &provenance, json_f64(&json, "wall_time_s", json_path)?);
    Ok(first_differing_line(&read(&json_path.with_file_name("calibration.md"))?, &derived, "its studies give"))
}

/// designs.md written again from the designs study and the flexibility experiment beside it.
fn check_designs(json_path: &Path, base: &Path) -> Result<Option<String>> {
    let json = read_json(json_path)?;
    let (command, wall_s) = (json_str(&json, "command", json_path)?, json_f64(&json, "wall_time_s", json_path)?);
    let comparison = json.get("comparison").with_context(|| format!("{}: no comparison", json_path.display()))?;
    let study = comparison.get("study").with_context(|| format!("{}: no study", json_path.display()))?;
    let folder = json_str(study, "folder", json_path)?;
    let (manifest, records) = read_complete(&base.join(folder))?;
    let revision = format!("{}{}", manifest.git_revision, if manifest.git_dirty { " (dirty)" } else { "" });
    let has_flexibility = comparison.get("flexibility").and_then(|f| f.as_array()).is_some_and(|f| !f.is_empty());
    let flexibility = if has_flexibility {
        let flex_json_path = json_path.with_file_name("flexibility").join("flexibility.json");
        let flex_json = read_json(&flex_json_path)?;
        flexibility_rows(&flex_json_path, &flex_json)?.1
    } else {
        Vec::new()
    };
    let comparison = crate::comparison::Comparison {
        study: crate::sensitivity::analyse("designs", folder, &revision, &manifest.config, &records),
        flexibility,
    };
    let family: crate::comparison::Family = match json.get("family") {
        Some(f) => serde_json::from_value(f.clone()).with_context(|| format!("{}: family", json_path.display()))?,
        None => crate::comparison::Family::Paper,
    };
    let derived = crate::comparison::markdown(&comparison, family, command, wall_s);
    Ok(first_differing_line(&read(&json_path.with_file_name("designs.md"))?, &derived, "its studies give"))
}

/// flexibility.md written again from the study folders beside flexibility.json.
fn check_flexibility(json_path: &Path) -> Result<Option<String>> {
    use crate::flexibility::markdown;
    let json = read_json(json_path)?;
    let (command, wall_s) = (json_str(&json, "command", json_path)?, json_f64(&json, "wall_time_s", json_path)?);
    let (design, rows, revision) = flexibility_rows(json_path, &json)?;
    let derived = markdown(&design, &rows, command, &revision, wall_s);
    Ok(first_differing_line(&read(&json_path.with_file_name("flexibility.md"))?, &derived, "its studies give"))
}

/// The folders named in the first column of ROOT/provenance-exceptions.md's table (none without the file).
fn read_exceptions(root: &Path) -> Result<BTreeSet<String>> {
    let path = root.join(EXCEPTIONS_FILE);
    let text = match std::fs::read_to_string(&path) {
        Ok(t) => t,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(BTreeSet::new()),
        Err(e) => return Err(e).with_context(|| format!("reading {}", path.display())),
    };
    Ok(text.lines().filter_map(|l| l.strip_prefix("| `")).filter_map(|l| l.split_once('`').map(|(folder, _)| folder.to_string())).collect())
}

/// A path a command names that is not inside the repository: absolute, home-relative, or
/// climbing out through `..`.
pub fn outside_paths(command: &str) -> Vec<String> {
    command
        .split(|c: char| c.is_whitespace() || c == ',' || c == '=')
        .filter(|t| t.starts_with('/') || t.starts_with('~') || t.split('/').any(|part| part == ".."))
        .map(str::to_string)
        .collect()
}

/// The part of a report that the records determine: from Table I up to the figures.
fn report_body(text: &str) -> &str {
    let start = text.find("\n## Table I").unwrap_or(text.len());
    let end = text.find("\n## Figures").unwrap_or(text.len()).max(start);
    &text[start..end]
}

/// The study folder's own checks; false when its manifest does not read (nothing else of it is
/// checked then).
fn check_folder(folder: &Path, name: &str, scratch: &Path, findings: &mut Vec<Finding>) -> Result<bool> {
    let mut push = |file: &str, check: &'static str, what: String| {
        findings.push(Finding { file: if file.is_empty() { name.to_string() } else { format!("{name}/{file}") }, check, what })
    };
    let manifest = match StudyManifest::read(&folder.join("study.json")) {
        Ok(m) => m,
        Err(e) => {
            push("study.json", "incomplete", format!("{e:#}"));
            return Ok(false);
        }
    };
    for path in outside_paths(&manifest.command) {
        push("study.json", "path", format!("the command names `{path}`, outside the repository"));
    }
    if manifest.shard.is_some() {
        return Ok(true);
    }
    let done = read_records(&folder.join("trials.jsonl"))?;
    let mut records = Vec::with_capacity(manifest.plan.len());
    for p in &manifest.plan {
        match done.get(&p.id) {
            Some(r) if r.plan == *p => records.push(r.clone()),
            Some(_) => push("trials.jsonl", "incomplete", format!("the record of {} has another plan entry than study.json", p.id)),
            None => push("trials.jsonl", "incomplete", format!("no record of the planned trial {}", p.id)),
        }
    }
    if records.len() < manifest.plan.len() || !folder.join("report.md").exists() {
        return Ok(true);
    }
    // The outputs written again from the records into a scratch folder, then compared.
    let _ = std::fs::remove_dir_all(scratch);
    vfbench_trial::files::create_dir_all(scratch)?;
    vfbench_report::report::write_outputs(scratch, &manifest, &records, 0.0, false)?;
    for file in ["trials.csv", "summary.csv", "report.json"] {
        let committed = folder.join(file);
        if !committed.exists() {
            continue;
        }
        if let Some(what) = first_differing_line(&read(&committed)?, &read(&scratch.join(file))?, "the records give") {
            push(file, "derived", what);
        }
    }
    let (committed, derived) = (read(&folder.join("report.md"))?, read(&scratch.join("report.md"))?);
    if let Some(what) = first_differing_line(report_body(&committed), report_body(&derived), "the records give") {
        push("report.md", "derived", format!("from Table I on, {what}"));
    }
    let header = format!("Command: `{}` — revision `{}`", manifest.command, manifest.git_revision);
    if !committed.contains(&header) {
        push("report.md", "derived", "its header does not name the manifest's command and revision".into());
    }
    for figure in figures_shown(&committed) {
        if !folder.join(&figure).is_file() {
            push("report.md", "derived", format!("shows {}, which is not there", figure.display()));
        }
    }
    Ok(true)
}

/// The files a report's figure section shows (`![name](file)`).
fn figures_shown(report: &str) -> Vec<PathBuf> {
    report
        .lines()
        .filter_map(|l| l.strip_prefix("!["))
        .filter_map(|l| l.split_once("](").and_then(|(_, rest)| rest.split_once(')')).map(|(file, _)| PathBuf::from(file)))
        .collect()
}

/// The findings as Markdown: a line per finding, or that there is none.
pub fn markdown(findings: &[Finding], folders: usize) -> String {
    let mut s = String::new();
    if findings.is_empty() {
        let _ = writeln!(s, "{folders} study folders: every check holds.");
    } else {
        let _ = writeln!(s, "{} finding(s) in {folders} study folders:\n", findings.len());
        for f in findings {
            let _ = writeln!(s, "- `{}` ({}): {}", f.file, f.check, f.what);
        }
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn paths_outside_the_repository_are_found() {
        assert_eq!(outside_paths("vfbench tune --config /tmp/t.json --out results/tuning"), vec!["/tmp/t.json"]);
        assert_eq!(outside_paths("vfbench study --reuse results/a,../elsewhere/b --out=~/x"), vec!["../elsewhere/b", "~/x"]);
        assert!(outside_paths("vfbench study --config results/operator-v2.json --out results/v2").is_empty());
    }

    #[test]
    fn the_exceptions_list_reads_its_first_column() {
        let dir = std::env::temp_dir().join(format!("vfbench-exceptions-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        std::fs::write(
            dir.join(EXCEPTIONS_FILE),
            "# x\n\n| folder | why |\n|---|---|\n| `results/a` | a test file differed |\n| `results/b/c` | why |\n",
        )
        .unwrap();
        let listed = read_exceptions(&dir).unwrap();
        assert_eq!(listed.into_iter().collect::<Vec<_>>(), vec!["results/a".to_string(), "results/b/c".to_string()]);
        let _ = std::fs::remove_dir_all(&dir);
    }

    #[test]
    fn the_report_body_runs_from_table_i_to_the_figures() {
        let page = "# T\n\nCommand: `x` took 3 min\n\n## Table I\n\n| a |\n\n## Figures\n\n![f.png](f.png)\n";
        assert_eq!(report_body(page), "\n## Table I\n\n| a |\n");
        assert_eq!(figures_shown(page), vec![PathBuf::from("f.png")]);
    }
}
