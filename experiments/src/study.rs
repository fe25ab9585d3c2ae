//! The pilot study of Section VI-C on simulated participants: every participant performs
//! `trials_per_condition` trials with each condition in one block, the order of the blocks
//! counterbalanced across participants (all orders in turn), every trial seeded.
//!
//! Determinism: a trial is its configuration plus two seeds (the participant's and its own),
//! derived from the study seed by SplitMix64, so the numbers do not depend on the thread count
//! or on the order in which workers pick trials. Resume: finished trials are appended to
//! `trials.jsonl` as they end; a restarted study skips the ids found there.

use std::collections::BTreeMap;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::Instant;

use anyhow::{bail, Context, Result};
use serde::{Deserialize, Serialize};

use crate::episode::{run_trial, Condition, Fixtures, TrialConfig, TrialResult};

/// What a study is: its design and the template of every trial.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(default, deny_unknown_fields)]
pub struct StudyConfig {
    pub participants: usize,
    pub trials_per_condition: usize,
    /// The conditions, in the order that counterbalancing permutes.
    pub conditions: Vec<Condition>,
    /// The study seed: every participant's and trial's seed derives from it.
    pub seed: u64,
    /// The template of every trial (its condition and seeds are set per trial).
    pub trial: TrialTemplate,
}

/// The trial settings a study may change (the rest of [`TrialConfig`] is per trial).
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(default, deny_unknown_fields)]
pub struct TrialTemplate {
    pub time_limit_s: f64,
    pub camera_rate_hz: f64,
    pub camera_latency_s: f64,
    pub camera_size_px: [u32; 2],
    pub gating_length_xy_m: f64,
    pub calibration: crate::operator::Calibration,
    pub camera: crate::camera::CameraModel,
    pub target: char,
}

impl Default for TrialTemplate {
    fn default() -> Self {
        let t = TrialConfig::default();
        TrialTemplate {
            time_limit_s: t.time_limit_s,
            camera_rate_hz: t.camera_rate_hz,
            camera_latency_s: t.camera_latency_s,
            camera_size_px: t.camera_size_px,
            gating_length_xy_m: t.gating_length_xy_m,
            calibration: t.calibration,
            camera: t.camera,
            target: t.target,
        }
    }
}

/// The paper's three conditions of Table I.
pub const TABLE_I: [Condition; 3] = [Condition::ProbMultiModal, Condition::ProbVisualServoing, Condition::MultiModal];

impl Default for StudyConfig {
    /// The paper's design: 15 participants, 3 trials per condition, the three conditions.
    fn default() -> Self {
        StudyConfig { participants: 15, trials_per_condition: 3, conditions: TABLE_I.to_vec(), seed: 1, trial: TrialTemplate::default() }
    }
}

impl StudyConfig {
    /// A smoke run: 3 participants, 1 trial each, 60 s limit.
    pub fn quick() -> Self {
        let mut c = StudyConfig { participants: 3, trials_per_condition: 1, ..Default::default() };
        c.trial.time_limit_s = 60.0;
        c
    }

    pub fn validate(&self) -> Result<()> {
        if self.participants == 0 {
            bail!("the study needs at least one participant");
        }
        if self.trials_per_condition == 0 {
            bail!("the study needs at least one trial per condition");
        }
        if self.conditions.is_empty() {
            bail!("the study needs at least one condition");
        }
        for (i, c) in self.conditions.iter().enumerate() {
            if self.conditions[..i].contains(c) {
                bail!("condition {} is listed twice", c.name());
            }
        }
        if self.conditions.len() > 6 {
            bail!("at most 6 conditions (counterbalancing enumerates their orders)");
        }
        self.trial_config(Condition::ProbMultiModal, 0, 0).validate().map_err(|e| anyhow::anyhow!("trial settings: {e}"))
    }

    pub fn trial_config(&self, condition: Condition, participant_seed: u64, seed: u64) -> TrialConfig {
        let t = &self.trial;
        TrialConfig {
            condition,
            seed,
            participant_seed: Some(participant_seed),
            time_limit_s: t.time_limit_s,
            camera_rate_hz: t.camera_rate_hz,
            camera_latency_s: t.camera_latency_s,
            camera_size_px: t.camera_size_px,
            gating_length_xy_m: t.gating_length_xy_m,
            calibration: t.calibration,
            camera: t.camera,
            target: t.target,
            ..TrialConfig::new(condition, seed)
        }
    }

    /// Every trial of the study in the order the participants perform them.
    pub fn plan(&self) -> Vec<PlannedTrial> {
        let orders = permutations(self.conditions.len());
        let mut plan = Vec::new();
        for p in 1..=self.participants {
            let order = &orders[(p - 1) % orders.len()];
            let participant_seed = derive_seed(self.seed, &[p as u64]);
            for (block, &ci) in order.iter().enumerate() {
                let condition = self.conditions[ci];
                for run in 1..=self.trials_per_condition {
                    let seed = derive_seed(self.seed, &[p as u64, condition_code(condition), run as u64]);
                    plan.push(PlannedTrial {
                        id: format!("p{p:02}-{}-r{run}", condition.name()),
                        participant: p,
                        condition,
                        block: block + 1,
                        run,
                        participant_seed,
                        seed,
                    });
                }
            }
        }
        plan
    }
}

/// A condition's fixed code for seeding (independent of its position in the config).
fn condition_code(c: Condition) -> u64 {
    match c {
        Condition::ProbMultiModal => 1,
        Condition::ProbVisualServoing => 2,
        Condition::MultiModal => 3,
        Condition::NoFixture => 4,
    }
}

/// SplitMix64 (Steele, Lea & Flood 2014) over the study seed and the path of indices.
pub fn derive_seed(seed: u64, path: &[u64]) -> u64 {
    let mix = |mut z: u64| {
        z = z.wrapping_add(0x9E37_79B9_7F4A_7C15);
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    };
    path.iter().fold(mix(seed), |h, &v| mix(h ^ mix(v)))
}

/// All orders of 0..k in lexicographic order.
pub fn permutations(k: usize) -> Vec<Vec<usize>> {
    fn rec(prefix: &mut Vec<usize>, rest: &mut Vec<usize>, out: &mut Vec<Vec<usize>>) {
        if rest.is_empty() {
            out.push(prefix.clone());
            return;
        }
        for i in 0..rest.len() {
            let v = rest.remove(i);
            prefix.push(v);
            rec(prefix, rest, out);
            prefix.pop();
            rest.insert(i, v);
        }
    }
    let mut out = Vec::new();
    rec(&mut Vec::new(), &mut (0..k).collect(), &mut out);
    out
}

#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
pub struct PlannedTrial {
    pub id: String,
    pub participant: usize,
    pub condition: Condition,
    /// Position of the condition's block in this participant's order (1-based).
    pub block: usize,
    /// Trial number within the block (the "Run" factor of Table II).
    pub run: usize,
    pub participant_seed: u64,
    pub seed: u64,
}

/// One finished trial: the plan entry and the metrics (or why it failed).
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct TrialRecord {
    #[serde(flatten)]
    pub plan: PlannedTrial,
    pub success: bool,
    pub reason: String,
    pub manipulation_time_s: Option<f64>,
    pub sim_time_s: f64,
    pub final_position_error_mm: f64,
    pub final_angle_error_deg: f64,
    pub peak_contact_force_n: f64,
    pub mean_contact_force_n: f64,
    pub effort_n_s: f64,
    pub jams: u32,
    pub trajectory_force_at_target_n: Option<f64>,
    pub time_to_first_detection_s: Option<f64>,
    /// Wall-clock costs (µs; they vary between runs and machines, the metrics above do not).
    pub costs: Option<serde_json::Value>,
    pub wall_time_s: f64,
}

impl TrialRecord {
    fn from_result(plan: PlannedTrial, r: &TrialResult) -> TrialRecord {
        TrialRecord {
            plan,
            success: r.success,
            reason: r.reason.clone(),
            manipulation_time_s: r.manipulation_time_s,
            sim_time_s: r.sim_time_s,
            final_position_error_mm: r.final_position_error_m * 1e3,
            final_angle_error_deg: r.final_angle_error_deg,
            peak_contact_force_n: r.peak_contact_force_n,
            mean_contact_force_n: r.mean_contact_force_n,
            effort_n_s: r.effort_n_s,
            jams: r.jams,
            trajectory_force_at_target_n: r.trajectory_force_at_target_n,
            time_to_first_detection_s: r.time_to_first_detection_s,
            costs: serde_json::to_value(&r.costs).ok(),
            wall_time_s: r.wall_time_s,
        }
    }

    fn failed(plan: PlannedTrial, reason: String, wall_time_s: f64) -> TrialRecord {
        TrialRecord {
            plan,
            success: false,
            reason,
            manipulation_time_s: None,
            sim_time_s: f64::NAN,
            final_position_error_mm: f64::NAN,
            final_angle_error_deg: f64::NAN,
            peak_contact_force_n: f64::NAN,
            mean_contact_force_n: f64::NAN,
            effort_n_s: f64::NAN,
            jams: 0,
            trajectory_force_at_target_n: None,
            time_to_first_detection_s: None,
            costs: None,
            wall_time_s,
        }
    }
}

/// What `study.json` holds: enough to reproduce the run and to refuse resuming a different one.
#[derive(Debug, Serialize, Deserialize)]
pub struct StudyManifest {
    pub config: StudyConfig,
    pub git_revision: String,
    pub git_dirty: bool,
    pub started_utc: String,
    pub command: String,
    pub plan: Vec<PlannedTrial>,
}

/// What runs one trial: [`run_trial`] with the trained fixtures in a study; tests substitute it.
pub type Runner<'a> = dyn Fn(&TrialConfig) -> Result<TrialResult> + Sync + 'a;

/// The study's runner: the closed-loop trial with the trained fixtures.
pub fn trial_runner(fixtures: &Fixtures) -> impl Fn(&TrialConfig) -> Result<TrialResult> + Sync + '_ {
    move |t| run_trial(t, fixtures)
}

/// Runs a trial, turning an error or a panic into a failed record.
pub fn run_planned(config: &StudyConfig, plan: &PlannedTrial, runner: &Runner) -> TrialRecord {
    let wall = Instant::now();
    let trial = config.trial_config(plan.condition, plan.participant_seed, plan.seed);
    let outcome = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| runner(&trial)));
    match outcome {
        Ok(Ok(r)) => TrialRecord::from_result(plan.clone(), &r),
        Ok(Err(e)) => TrialRecord::failed(plan.clone(), format!("error: {e:#}"), wall.elapsed().as_secs_f64()),
        Err(panic) => {
            let msg =
                panic.downcast_ref::<String>().cloned().or_else(|| panic.downcast_ref::<&str>().map(|s| s.to_string())).unwrap_or_default();
            TrialRecord::failed(plan.clone(), format!("panic: {msg}"), wall.elapsed().as_secs_f64())
        }
    }
}

/// Reads the finished trials of `trials.jsonl` (a torn last line from an interruption is
/// skipped and its trial run again).
pub fn read_records(path: &Path) -> Result<BTreeMap<String, TrialRecord>> {
    let mut done = BTreeMap::new();
    let Ok(text) = std::fs::read_to_string(path) else { return Ok(done) };
    for line in text.lines() {
        if let Ok(r) = serde_json::from_str::<TrialRecord>(line) {
            done.insert(r.plan.id.clone(), r);
        }
    }
    Ok(done)
}

/// Progress on stderr: a bar with the ETA, redrawn in place on a terminal, a line every 5%
/// otherwise.
struct Progress {
    total: usize,
    start: Instant,
    tty: bool,
    last_pct: usize,
}

impl Progress {
    fn show(&mut self, done: usize, fresh: usize, fresh_total: usize, last: &str) {
        let elapsed = self.start.elapsed().as_secs_f64();
        let eta = if fresh > 0 { elapsed / fresh as f64 * (fresh_total - fresh) as f64 } else { f64::NAN };
        let width = 30;
        let filled = width * done / self.total.max(1);
        let bar: String = "#".repeat(filled) + &"-".repeat(width - filled);
        let line = format!("[{bar}] {done}/{} trials  elapsed {}  ETA {}  last: {last}", self.total, clock(elapsed), clock(eta));
        let pct = 100 * done / self.total.max(1);
        if self.tty {
            eprint!("\r{line:<120}");
            if done == self.total {
                eprintln!();
            }
        } else if pct >= self.last_pct + 5 || done == self.total {
            self.last_pct = pct;
            eprintln!("{line}");
        }
    }
}

fn clock(s: f64) -> String {
    if !s.is_finite() {
        return "--:--".into();
    }
    let s = s.round() as u64;
    format!("{}:{:02}:{:02}", s / 3600, (s / 60) % 60, s % 60)
}

/// Runs (or resumes) a study into `out` with `threads` workers; returns every record in plan
/// order.
pub fn run_study(config: &StudyConfig, out: &Path, threads: usize, runner: &Runner, command: &str) -> Result<Vec<TrialRecord>> {
    config.validate()?;
    let plan = config.plan();
    std::fs::create_dir_all(out).with_context(|| format!("creating {}", out.display()))?;
    let manifest_path = out.join("study.json");
    if let Ok(text) = std::fs::read_to_string(&manifest_path) {
        let old: StudyManifest = serde_json::from_str(&text).with_context(|| format!("reading {}", manifest_path.display()))?;
        if old.config != *config {
            bail!(
                "{} holds a study with another configuration; choose another --out or delete it (old: {}, new: {})",
                out.display(),
                serde_json::to_string(&old.config)?,
                serde_json::to_string(config)?
            );
        }
    } else {
        let prov = crate::provenance::Provenance::collect();
        let manifest = StudyManifest {
            config: config.clone(),
            git_revision: prov.git_revision,
            git_dirty: prov.git_dirty,
            started_utc: prov.date_utc,
            command: command.into(),
            plan: plan.clone(),
        };
        std::fs::write(&manifest_path, serde_json::to_string_pretty(&manifest)?)?;
    }
    let records_path = out.join("trials.jsonl");
    let mut done = read_records(&records_path)?;
    done.retain(|id, _| plan.iter().any(|p| &p.id == id));
    // Rewrite the file without torn lines before appending.
    {
        let mut f = std::fs::File::create(&records_path)?;
        for p in &plan {
            if let Some(r) = done.get(&p.id) {
                writeln!(f, "{}", serde_json::to_string(r)?)?;
            }
        }
    }
    let todo: Vec<&PlannedTrial> = plan.iter().filter(|p| !done.contains_key(&p.id)).collect();
    if !done.is_empty() {
        eprintln!("vfbench study: resuming, {} of {} trials already done", done.len(), plan.len());
    }
    let mut progress =
        Progress { total: plan.len(), start: Instant::now(), tty: std::io::IsTerminal::is_terminal(&std::io::stderr()), last_pct: 0 };
    let next = AtomicUsize::new(0);
    let (tx, rx) = std::sync::mpsc::channel::<TrialRecord>();
    let mut file = std::fs::OpenOptions::new().append(true).open(&records_path)?;
    let already = done.len();
    let threads = threads.max(1).min(todo.len().max(1));
    std::thread::scope(|scope| -> Result<()> {
        for _ in 0..threads {
            let tx = tx.clone();
            let (next, todo) = (&next, &todo);
            scope.spawn(move || loop {
                let i = next.fetch_add(1, Ordering::SeqCst);
                let Some(p) = todo.get(i) else { break };
                if tx.send(run_planned(config, p, runner)).is_err() {
                    break;
                }
            });
        }
        drop(tx);
        let mut fresh = 0;
        for r in rx {
            writeln!(file, "{}", serde_json::to_string(&r)?)?;
            file.flush()?;
            fresh += 1;
            let last = format!("{} {}", r.plan.id, if r.success { "inserted" } else { r.reason.as_str() });
            done.insert(r.plan.id.clone(), r);
            progress.show(already + fresh, fresh, todo.len(), &last);
        }
        Ok(())
    })?;
    Ok(plan.iter().filter_map(|p| done.get(&p.id).cloned()).collect())
}

/// The per-trial CSV: one row per trial in plan order, every metric.
pub fn write_trials_csv(records: &[TrialRecord], path: &Path) -> Result<()> {
    let mut w = csv::Writer::from_path(path).with_context(|| format!("writing {}", path.display()))?;
    w.write_record([
        "id",
        "participant",
        "condition",
        "block",
        "run",
        "participant_seed",
        "seed",
        "success",
        "reason",
        "manipulation_time_s",
        "sim_time_s",
        "final_position_error_mm",
        "final_angle_error_deg",
        "peak_contact_force_n",
        "mean_contact_force_n",
        "effort_n_s",
        "jams",
        "trajectory_force_at_target_n",
        "time_to_first_detection_s",
        "cost_physics_mean_us",
        "cost_physics_max_us",
        "cost_render_mean_us",
        "cost_render_max_us",
        "cost_detection_mean_us",
        "cost_detection_max_us",
        "cost_controller_mean_us",
        "cost_controller_max_us",
        "wall_time_s",
    ])?;
    let opt = |v: Option<f64>| v.map(|v| format!("{v}")).unwrap_or_default();
    for r in records {
        let cost =
            |stage: &str, what: &str| r.costs.as_ref().and_then(|c| c[stage][what].as_f64()).map(|v| format!("{v:.1}")).unwrap_or_default();
        let p = &r.plan;
        w.write_record([
            p.id.clone(),
            p.participant.to_string(),
            p.condition.name().to_string(),
            p.block.to_string(),
            p.run.to_string(),
            p.participant_seed.to_string(),
            p.seed.to_string(),
            r.success.to_string(),
            r.reason.clone(),
            opt(r.manipulation_time_s),
            format!("{}", r.sim_time_s),
            format!("{}", r.final_position_error_mm),
            format!("{}", r.final_angle_error_deg),
            format!("{}", r.peak_contact_force_n),
            format!("{}", r.mean_contact_force_n),
            format!("{}", r.effort_n_s),
            r.jams.to_string(),
            opt(r.trajectory_force_at_target_n),
            opt(r.time_to_first_detection_s),
            cost("physics", "mean_us"),
            cost("physics", "max_us"),
            cost("render", "mean_us"),
            cost("render", "max_us"),
            cost("detection", "mean_us"),
            cost("detection", "max_us"),
            cost("controller", "mean_us"),
            cost("controller", "max_us"),
            format!("{:.2}", r.wall_time_s),
        ])?;
    }
    w.flush()?;
    Ok(())
}

/// The output folder of a study by default: results/study.
pub fn default_out() -> PathBuf {
    PathBuf::from("results/study")
}
