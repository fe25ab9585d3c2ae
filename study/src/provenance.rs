//! What is written next to every result: the git revision (of the repository the binary was
//! built from, whatever the working directory), the command line, the machine.

use serde::Serialize;

/// Where a result came from: the repository, the binary, the command, the machine.
#[derive(Debug, Clone, Serialize)]
pub struct Provenance {
    /// The repository's revision at the run.
    pub git_revision: String,
    /// Whether its code differed from that revision (results/ aside).
    pub git_dirty: bool,
    /// The revision the running binary was built from ("+dirty" if its sources differed from
    /// it). Differs from `git_revision` when the repository moved on after the build: then the
    /// numbers are this revision's.
    pub binary_revision: &'static str,
    /// The command line (the program's name only).
    pub command: String,
    /// The run's start (UTC, ISO 8601).
    pub date_utc: String,
    /// The CPU's model name.
    pub cpu: String,
    /// Logical cores.
    pub cores: usize,
    /// vfbench's version (Cargo.toml).
    pub vfbench_version: &'static str,
}

/// The revision this binary was built from ("+dirty" if its sources differed from it).
pub const BINARY_REVISION: &str = env!("VFBENCH_BUILD_REVISION");

fn run(cmd: &str, args: &[&str]) -> Option<String> {
    let out = std::process::Command::new(cmd).args(args).current_dir(vfbench_sim::repo_root()).output().ok()?;
    out.status.success().then(|| String::from_utf8_lossy(&out.stdout).trim().to_string())
}

impl Provenance {
    /// The provenance of this run.
    pub fn collect() -> Provenance {
        let git_revision = run("git", &["rev-parse", "HEAD"]).unwrap_or_else(|| "unknown".into());
        // Dirty: the code differs from the revision. Outputs under results/ do not count (a
        // study regenerating its committed results deletes them first).
        let git_dirty = run("git", &["status", "--porcelain", "--untracked-files=no", "--", ".", ":(exclude)results"])
            .map(|s| !s.is_empty())
            .unwrap_or(false);
        let args: Vec<String> = std::env::args().skip(1).collect();
        let cpu = std::fs::read_to_string("/proc/cpuinfo")
            .ok()
            .and_then(|s| s.lines().find(|l| l.starts_with("model name")).map(|l| l.split(':').nth(1).unwrap_or("").trim().to_string()))
            .unwrap_or_else(|| "unknown".into());
        let binary_revision = BINARY_REVISION;
        let now = format!("{git_revision}{}", if git_dirty { "+dirty" } else { "" });
        if binary_revision != now {
            log::warn!("this vfbench binary was built from {binary_revision}; the repository is at {now}: rebuild, or read the results as the binary's");
        }
        Provenance {
            git_revision,
            git_dirty,
            binary_revision,
            command: format!("vfbench {}", args.join(" ")),
            date_utc: run("date", &["-u", "+%Y-%m-%dT%H:%M:%SZ"]).unwrap_or_default(),
            cpu,
            cores: std::thread::available_parallelism().map(|n| n.get()).unwrap_or(1),
            vfbench_version: env!("CARGO_PKG_VERSION"),
        }
    }
}
