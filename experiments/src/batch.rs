//! What every batch command sets up once: the worker count (with the rendering and OpenCV
//! threads set for it), the command line the records keep, the trained trajectory fixtures and
//! the clock. Every study kind takes a [`Batch`], checks its own input, then the output folder
//! ([`ensure_writable`]), before any work; a test builds a batch with [`Batch::with`].

use std::path::Path;
use std::time::Instant;

use anyhow::{Context, Result};
use vfbench_study::study::{trial_runner, RunOptions};
use vfbench_trial::fixture_sets::FixtureSets;
use vfbench_trial::{Outputs, TrialConfig, TrialResult};

/// How a batch of studies runs: the worker threads, the trial runner, the start time.
pub struct Batch {
    /// Worker threads (at least 1).
    pub threads: usize,
    /// The command as typed (`vfbench …`), kept by every record and report.
    pub command: String,
    /// Every trained trajectory fixture set (a trial takes the one its settings name).
    pub fixtures: FixtureSets,
    /// When the batch started (for wall times).
    pub started: Instant,
}

impl Batch {
    /// The set-up of a command: `threads` workers (default: every core) and the committed
    /// fixtures (models/fixtures/, every set).
    pub fn new(threads: Option<u16>, command: String) -> Result<Batch> {
        let threads = workers(threads)?;
        let fixtures = FixtureSets::load(&vfbench_sim::repo_root())?;
        Ok(Batch::with(fixtures, threads, command))
    }

    /// A batch from parts (tests): nothing is checked or set.
    pub fn with(fixtures: impl Into<FixtureSets>, threads: usize, command: String) -> Batch {
        Batch { threads: threads.max(1), command, fixtures: fixtures.into(), started: Instant::now() }
    }

    /// The function that runs one trial of a study.
    pub fn runner(&self) -> impl Fn(&TrialConfig, &Outputs) -> Result<TrialResult> + Sync + '_ {
        trial_runner(&self.fixtures)
    }

    /// Refuses, before any trial runs, a study whose participants need a trajectory fixture set
    /// that is not on disk (each of its trials would fail alike).
    pub fn check_fixture_sets(&self, study: &vfbench_study::study::StudyConfig) -> Result<()> {
        for p in 1..=study.participants {
            self.fixtures.get(study.fixture_set_of(p))?;
        }
        Ok(())
    }

    /// The study runner's options for this batch: its workers, a progress bar, nothing else.
    pub fn options(&self) -> RunOptions {
        RunOptions { threads: self.threads, progress: true, ..Default::default() }
    }

    /// Wall time since the batch was set up (s).
    pub fn wall_s(&self) -> f64 {
        self.started.elapsed().as_secs_f64()
    }
}

/// The number of study workers (default: all cores), with the rendering and OpenCV threads set
/// for them. Call before the first GL context.
pub fn workers(threads: Option<u16>) -> Result<usize> {
    let threads = threads.map(usize::from).unwrap_or_else(|| std::thread::available_parallelism().map(|n| n.get()).unwrap_or(1));
    // With a worker per core, llvmpipe's own rasteriser threads only contend with the workers:
    // rasterise in the calling thread (measured: 12 trials on 2 workers 81 s → 69 s; frames
    // identical); one worker's render and detection threads likewise
    // (vfbench_trial::rasteriser). Set before the first GL context; the user's value wins.
    let user_set_rasteriser = !vfbench_trial::rasteriser::rasterise_in_drawing_thread();
    if threads > 1 && !user_set_rasteriser {
        // Likewise OpenCV's parallel loops (the camera model's blur): one per worker.
        vfbench_detector::optics::set_threads(1)?;
    }
    // And each trial's render and detection in the loop's thread (camera_pipeline): the same
    // numbers.
    if threads > 1 {
        vfbench_trial::camera_pipeline::set_threaded(false);
    }
    Ok(threads)
}

/// Checks that `dir` can be written before any work: creates it and a probe file.
pub fn ensure_writable(dir: &Path) -> Result<()> {
    vfbench_trial::files::create_dir_all(dir)?;
    // One probe per process: two commands started into one folder at once meet at the
    // study's lock (which names its holder), not at each other's probe.
    let probe = dir.join(format!(".vfbench-write-probe-{}", std::process::id()));
    std::fs::write(&probe, b"").with_context(|| format!("cannot write into the output folder {}", dir.display()))?;
    std::fs::remove_file(&probe).with_context(|| format!("cannot remove {}", probe.display()))?;
    Ok(())
}

/// Checks that every `--reuse` folder holds a study (its `study.json`), before any file is
/// written: a folder that names nothing is refused, never skipped in silence.
pub fn check_reuse(folders: &[std::path::PathBuf]) -> Result<()> {
    for folder in folders {
        if !folder.join("study.json").is_file() {
            anyhow::bail!("--reuse {}: not a study folder (no study.json there)", folder.display());
        }
    }
    Ok(())
}

/// Writes a report as `{name}.md` and `{name}.json` into `out`.
pub fn write_report(out: &Path, name: &str, md: &str, report: &impl serde::Serialize) -> Result<()> {
    vfbench_trial::files::create_dir_all(out)?;
    vfbench_trial::files::write_whole(&out.join(format!("{name}.json")), serde_json::to_string_pretty(report)?)?;
    vfbench_trial::files::write_whole(&out.join(format!("{name}.md")), md)?;
    Ok(())
}

#[cfg(test)]
mod tests {
    #[test]
    fn a_reuse_folder_that_holds_no_study_is_refused_by_name() {
        let empty = std::env::temp_dir().join(format!("vfbench-reuse-{}", std::process::id()));
        std::fs::create_dir_all(&empty).unwrap();
        let committed = vfbench_sim::repo_root().join("results/study");
        assert!(super::check_reuse(std::slice::from_ref(&committed)).is_ok());
        for bad in [empty.clone(), empty.join("missing")] {
            let e = super::check_reuse(&[committed.clone(), bad.clone()]).unwrap_err().to_string();
            assert!(e.contains(&bad.display().to_string()) && e.contains("not a study folder"), "{e}");
        }
        let _ = std::fs::remove_dir_all(&empty);
    }
}
