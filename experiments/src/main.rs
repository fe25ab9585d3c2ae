//! The `vfbench` command.

use std::path::PathBuf;

use anyhow::{bail, Context, Result};
use clap::{Parser, Subcommand};
use vfbench_sim::{image, Channels, Renderer, Sim};

#[derive(Parser)]
#[command(
    name = "vfbench",
    version,
    about = "Simulated reproduction of probabilistic multi-modal virtual fixtures (Mühlbauer et al., RA-L 2024)"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Render a camera of the scene in its home pose to PNG.
    Render {
        /// Camera name in the scene (cam1: in-hand, cam2: overview).
        #[arg(long, default_value = "cam1")]
        camera: String,
        /// Image width (pixels).
        #[arg(long = "width-px", visible_alias = "width", default_value_t = 640)]
        width_px: u32,
        /// Image height (pixels).
        #[arg(long = "height-px", visible_alias = "height", default_value_t = 480)]
        height_px: u32,
        /// Output RGB PNG.
        #[arg(long)]
        out: PathBuf,
        /// Optional depth PNG (16 bit, 0.1 mm per unit).
        #[arg(long)]
        depth_out: Option<PathBuf>,
        /// Scene file (default: scenes/cubesat_insertion.xml).
        #[arg(long)]
        scene: Option<PathBuf>,
    },
    /// Measure physics steps/s and render frames/s; write results/bench/sim.{json,md}.
    Bench {
        /// Output folder.
        #[arg(long, default_value = "results/bench")]
        out: PathBuf,
        /// Fewer repetitions (smoke run; figures are noisier).
        #[arg(long)]
        quick: bool,
        #[arg(long)]
        scene: Option<PathBuf>,
    },
    /// Run the simulated pilot study (Section VI-C): 15 participants × the conditions × 3 trials,
    /// counterbalanced, in parallel; writes results/study/ (trials.csv, summary.csv, report.md,
    /// figures). Interrupted studies resume where they stopped.
    Study {
        /// A JSON study configuration (fields of StudyConfig; missing ones take the defaults).
        #[arg(long, conflicts_with = "quick")]
        config: Option<PathBuf>,
        #[arg(long)]
        participants: Option<usize>,
        /// Trials per condition and participant.
        #[arg(long)]
        trials: Option<usize>,
        /// Comma-separated conditions (default: the three of Table I).
        #[arg(long, value_enum, value_delimiter = ',')]
        conditions: Option<Vec<vfbench::Condition>>,
        /// The study seed.
        #[arg(long)]
        seed: Option<u64>,
        /// Simulated seconds before a trial ends as a failure.
        #[arg(long = "time-limit-s", visible_alias = "time-limit")]
        time_limit_s: Option<f64>,
        /// Worker threads (default: all cores). The numbers do not depend on it.
        #[arg(long, value_parser = clap::value_parser!(u16).range(1..=256))]
        threads: Option<u16>,
        /// Smoke run: 3 participants, 1 trial per condition, 60 s limit.
        #[arg(long)]
        quick: bool,
        #[arg(long, default_value = "results/study")]
        out: PathBuf,
        /// Skip the figures.
        #[arg(long)]
        no_figures: bool,
        /// Record these trials (comma-separated ids such as p01-multi-modal-r1) for the rerun
        /// viewer into OUT/rrd/ID.rrd.
        #[arg(long, value_delimiter = ',')]
        rrd: Vec<String>,
        /// Run again the trials a previous pass recorded as failed (an error or a panic); by
        /// default they are kept with their reason.
        #[arg(long)]
        retry_failed: bool,
        /// Run only shard K of N of the plan (every N-th trial) into --out, e.g. one Slurm array
        /// task per shard (scripts/slurm/); `vfbench merge` combines the shards. No report is
        /// written for a shard.
        #[arg(long, value_name = "K/N")]
        shard: Option<vfbench::shard::Shard>,
        /// Study folders (comma-separated) whose records stand in for trials of this study with
        /// the same trial configuration and seeds, instead of running them again; each reused
        /// record names its source.
        #[arg(long, value_delimiter = ',')]
        reuse: Vec<PathBuf>,
        /// The operator population (default, novice, expert, high-tremor, long-delay;
        /// experiments/src/operator/population.rs); overrides the configuration's.
        #[arg(long, value_parser = parse_population)]
        population: Option<vfbench::operator::Population>,
    },
    /// Run one trial headlessly and print its metrics as one JSON line.
    Trial {
        #[arg(long, value_enum)]
        condition: vfbench::Condition,
        #[arg(long, default_value_t = 1)]
        seed: u64,
        /// Cover the lens (every frame black).
        #[arg(long)]
        lens_covered: bool,
        /// Switch the operator's target to this connector at --switch-at-s seconds.
        #[arg(long)]
        switch_to: Option<char>,
        #[arg(long = "switch-at-s", visible_alias = "switch-at", default_value_t = 8.0)]
        switch_at_s: f64,
        /// Log the state every 0.25 s of simulated time to stderr.
        #[arg(long)]
        trace: bool,
        /// End the trial after this many simulated seconds.
        #[arg(long = "time-limit-s", visible_alias = "time-limit", default_value_t = 90.0)]
        time_limit_s: f64,
        /// Also print the wall-clock costs (they vary between runs; the metrics do not).
        #[arg(long)]
        with_costs: bool,
        /// Override the operator calibration's Fitts slope (s/bit).
        #[arg(long = "fitts-b-s-per-bit", visible_alias = "fitts-b")]
        fitts_b_s_per_bit: Option<f64>,
        /// Record the trial for the rerun viewer (`rerun FILE`).
        #[arg(long)]
        rrd: Option<PathBuf>,
        /// End the recording at this simulated time (s; the trial runs on): the viewer, which
        /// follows the data's end, opens at this moment (e.g. for a screenshot).
        #[arg(long, requires = "rrd", value_parser = parse_positive_secs)]
        rrd_until_s: Option<f64>,
        /// The participant's seed (a study's trials.csv lists it; with --seed this reruns one
        /// trial of a study with default settings).
        #[arg(long)]
        participant_seed: Option<u64>,
        /// The operator population the participant is drawn from.
        #[arg(long, value_parser = parse_population)]
        population: Option<vfbench::operator::Population>,
        /// Switch when the operator first arrives above the target at or after --switch-at-s
        /// (a change of mind near the board) rather than at that time.
        #[arg(long)]
        switch_on_arrival: bool,
        /// How the operator perceives: error-model (operator v2, the default) or console-views
        /// (operator v3 in progress: readings of the console's views).
        #[arg(long, value_enum)]
        operator_perception: Option<vfbench::operator::PerceptionMode>,
    },
    /// Record demonstrations from simulated operators and fit the trajectory fixtures
    /// (models/fixtures/trajectory_towards_{E,F}.gmm).
    TrainFixture {
        /// Demonstrations per target (each a simulated approach).
        #[arg(long, default_value_t = 100, value_parser = clap::value_parser!(u16).range(1..=10_000))]
        demos: u16,
        /// GMM components (needs at least 2 samples per component).
        #[arg(long, default_value_t = vfbench_controller::gmm::DEFAULT_COMPONENTS as u16, value_parser = clap::value_parser!(u16).range(1..=64))]
        components: u16,
    },
    /// Evaluate the detector on CAM1 renders against ground truth; write results/detector/eval.{json,md}.
    EvalDetector {
        #[arg(long, default_value = "results/detector")]
        out: PathBuf,
        /// A smaller grid (smoke run).
        #[arg(long)]
        quick: bool,
        #[arg(long)]
        scene: Option<PathBuf>,
    },
    /// Real-time factor of closed-loop trials with its breakdown per stage; writes
    /// results/bench/closed_loop.{json,md}.
    BenchLoop {
        #[arg(long, value_enum, default_value = "prob-multi-modal")]
        condition: vfbench::Condition,
        /// Trials (seeds 1..=N).
        #[arg(long, default_value_t = 3, value_parser = clap::value_parser!(u64).range(1..=100))]
        trials: u64,
        #[arg(long, default_value = "results/bench")]
        out: PathBuf,
        /// CAM1 image size in pixels, e.g. 320x240 (at most 640x480).
        #[arg(long = "camera-size-px", visible_alias = "camera-size", default_value = "640x480", value_parser = parse_size)]
        camera_size_px: [u32; 2],
    },
    /// One round of bench-loop's limit (physics steps/s, CAM1 frames/s) as JSON on stdout;
    /// bench-loop runs it as a child process at Mesa's default rasteriser threads.
    #[command(hide = true)]
    BenchLimitRound {
        #[arg(long = "camera-size-px", default_value = "640x480", value_parser = parse_size)]
        camera_size_px: [u32; 2],
    },
    /// Compare the trials of two study folders metric by metric (wall-clock costs aside); exit 1
    /// if any differs.
    Compare {
        /// The reference study folder (e.g. results/study).
        reference: PathBuf,
        /// The study folder to check (e.g. results/latest).
        new: PathBuf,
    },
    /// Merge the shard folders of one study (`vfbench study --shard K/N`) into --out, the folder
    /// a single-machine run writes (records in plan order, report, figures). Refuses shards of
    /// different configurations, plans, revisions or shard counts; names missing or duplicated
    /// shards and trials.
    Merge {
        /// The merged study folder (new).
        #[arg(long)]
        out: PathBuf,
        /// Skip the figures.
        #[arg(long)]
        no_figures: bool,
        /// The shard folders (all N of them).
        #[arg(required = true)]
        shards: Vec<PathBuf>,
    },
    /// Fit the operator's calibrated parameter (the population's mean Fitts slope b) so that the
    /// Multi-Modal baseline's mean manipulation time on a calibration population (the study's
    /// design for that condition under its own seed, disjoint from the study's) equals the
    /// paper's 22.9 s; writes OUT/calibration.{json,md} and one resumable folder per b tried.
    Calibrate {
        #[arg(long, default_value = "results/calibration")]
        out: PathBuf,
        /// The first two values of b tried (s/bit).
        #[arg(long, num_args = 2, value_names = ["B0", "B1"], default_values_t = [1.2, 2.4])]
        start: Vec<f64>,
        /// Worker threads (default: all cores).
        #[arg(long, value_parser = clap::value_parser!(u16).range(1..=256))]
        threads: Option<u16>,
    },
    /// Run the default study design on each operator population and report which conclusions
    /// hold in all of them; writes OUT/sensitivity.{md,json} and one study folder per population
    /// (a population whose folder holds its complete study is read, not rerun).
    Sensitivity {
        #[arg(long, default_value = "results/sensitivity")]
        out: PathBuf,
        /// Comma-separated populations (experiments/src/operator/population.rs).
        #[arg(long, value_delimiter = ',', default_values_t = vfbench::operator::population::NAMES.map(String::from))]
        populations: Vec<String>,
        /// The default population's study folder (the committed default study by default).
        #[arg(long, default_value = "results/study")]
        default_study: PathBuf,
        #[arg(long, value_parser = clap::value_parser!(u16).range(1..=256))]
        threads: Option<u16>,
    },
    /// The flexibility experiment: every participant sets out for F and switches near the board
    /// to each of --to, under every condition, with the study's settings and the paper's read
    /// literally; writes OUT/flexibility.{md,json,csv} and one study folder per variant and
    /// target (complete ones are read, not rerun).
    Flexibility {
        #[arg(long, default_value = "results/flexibility")]
        out: PathBuf,
        #[arg(long, default_value_t = 15)]
        participants: usize,
        /// The connectors switched to (comma-separated).
        #[arg(long, value_delimiter = ',', default_values_t = ['A', 'B', 'D'])]
        to: Vec<char>,
        /// The settings variants.
        #[arg(long, value_enum, value_delimiter = ',', default_values_t = [vfbench::flexibility::Variant::Study, vfbench::flexibility::Variant::Literal])]
        variants: Vec<vfbench::flexibility::Variant>,
        /// Run the literal variant for these of the targets only (its trials mostly time out).
        #[arg(long, value_delimiter = ',')]
        literal_to: Option<Vec<char>>,
        /// The fixture conditions (comma-separated; default: the three of Table I). No fixture
        /// runs once, with the study's settings.
        #[arg(long, value_enum, value_delimiter = ',')]
        conditions: Option<Vec<vfbench::Condition>>,
        /// Study folders whose records stand in for trials with the same configuration and
        /// seeds (as `vfbench study --reuse`).
        #[arg(long, value_delimiter = ',')]
        reuse: Vec<PathBuf>,
        #[arg(long, value_parser = clap::value_parser!(u16).range(1..=256))]
        threads: Option<u16>,
    },
    /// Compare every registered fixture design on one simulated study: the default study design
    /// over all of them (OUT/study/, with its report) and the flexibility experiment
    /// (OUT/flexibility/); writes OUT/designs.{md,json}. Trials the reused folders already hold
    /// (same configuration and seeds) are taken from them.
    Designs {
        #[arg(long, default_value = "results/designs")]
        out: PathBuf,
        /// Study folders whose trials stand in for the study's (default: the committed study).
        #[arg(long, value_delimiter = ',', default_values_os_t = [PathBuf::from("results/study")])]
        reuse_study: Vec<PathBuf>,
        /// Study folders whose trials stand in for the flexibility experiment's (default: the
        /// committed experiment's, study settings).
        #[arg(long, value_delimiter = ',', default_values_os_t = ['A', 'B', 'D'].map(|t| PathBuf::from(format!("results/flexibility/study/to_{t}"))))]
        reuse_flexibility: Vec<PathBuf>,
        /// Skip the flexibility experiment.
        #[arg(long)]
        no_flexibility: bool,
        #[arg(long, value_parser = clap::value_parser!(u16).range(1..=256))]
        threads: Option<u16>,
    },
    /// Run a study design at every point of a grid over configuration parameters (each point a
    /// study in OUT/POINT/, resumable; points already complete are read); writes
    /// OUT/sweep.{md,json}, points.csv, trials.csv and one figure per varied parameter.
    Sweep {
        /// PATH=V1,V2,… (a dotted path into the study configuration; repeat for a grid), e.g.
        /// --vary trial.camera_latency_s=0.033,0.5,1.0 --vary trial.population=default,novice
        #[arg(long, required = true)]
        vary: Vec<vfbench::sweep::Vary>,
        /// The base study configuration (JSON; default: the default study).
        #[arg(long)]
        config: Option<PathBuf>,
        #[arg(long)]
        participants: Option<usize>,
        #[arg(long)]
        trials: Option<usize>,
        #[arg(long, value_enum, value_delimiter = ',')]
        conditions: Option<Vec<vfbench::Condition>>,
        #[arg(long = "time-limit-s", visible_alias = "time-limit")]
        time_limit_s: Option<f64>,
        #[arg(long)]
        out: PathBuf,
        #[arg(long, value_parser = clap::value_parser!(u16).range(1..=256))]
        threads: Option<u16>,
        /// Skip the figures.
        #[arg(long)]
        no_figures: bool,
        /// Run only shard K/N of every point (into --out, a folder of its own per shard); the
        /// table and figures come from the merge.
        #[arg(long)]
        shard: Option<vfbench::shard::Shard>,
        /// Shard folders of this sweep (`--shard K/N` runs) to merge into --out, point by point,
        /// before reading it.
        #[arg(long, value_delimiter = ',', conflicts_with = "shard")]
        merge_shards: Vec<PathBuf>,
        /// Study folders whose trials stand in for the points' trials with the same
        /// configuration and seeds (e.g. results/study for the nominal point).
        #[arg(long, value_delimiter = ',')]
        reuse: Vec<PathBuf>,
    },
    /// Tune named numeric parameters (by path, as a sweep names them) by CMA-ES on a training
    /// population, then run the best and the hand-set values on a held-out population; writes
    /// OUT/tune.{md,json}, history.csv, search.png, one resumable study per evaluation
    /// (OUT/evals/eNNN/) and the held-out studies (OUT/held_out/{hand_set,tuned}/).
    Tune {
        /// The tuning (JSON fields of TuneConfig: train, held_out, parameters, objective,
        /// search; missing fields take the defaults: the paper's l, κ, η for P = 2).
        #[arg(long)]
        config: Option<PathBuf>,
        #[arg(long, default_value = "results/tuning")]
        out: PathBuf,
        /// Study folders whose trials stand in for the held-out ones (default: the committed
        /// study, which holds the hand-set values' held-out trials).
        #[arg(long, value_delimiter = ',', default_value = "results/study")]
        reuse: Vec<PathBuf>,
        #[arg(long, value_parser = clap::value_parser!(u16).range(1..=256))]
        threads: Option<u16>,
    },
    /// Regenerate the MJCF files that sim/src/models.rs describes.
    GenModels {
        /// Only check that the committed files are up to date (exit 1 if not).
        #[arg(long)]
        check: bool,
    },
}

/// Writes to stdout; an error (a closed pipe) is returned, not a panic.
macro_rules! out {
    ($($arg:tt)*) => {{
        use std::io::Write as _;
        write!(std::io::stdout(), $($arg)*)?;
    }};
}
macro_rules! outln {
    ($($arg:tt)*) => {{
        use std::io::Write as _;
        writeln!(std::io::stdout(), $($arg)*)?;
    }};
}

/// "WIDTHxHEIGHT" → [width, height].
fn parse_size(s: &str) -> Result<[u32; 2], String> {
    let (w, h) = s.split_once('x').ok_or_else(|| format!("expected WIDTHxHEIGHT, got {s:?}"))?;
    let p = |v: &str| v.trim().parse::<u32>().map_err(|e| format!("{v:?}: {e}"));
    Ok([p(w)?, p(h)?])
}

/// A finite, positive number of seconds.
fn parse_positive_secs(s: &str) -> Result<f64, String> {
    match s.trim().parse::<f64>() {
        Ok(v) if v.is_finite() && v > 0.0 => Ok(v),
        Ok(v) => Err(format!("{v} s: expected a finite time above 0 s")),
        Err(e) => Err(format!("{s:?}: {e}")),
    }
}

/// The study-size options `study` and `sweep` share, applied over a configuration.
struct Overrides {
    participants: Option<usize>,
    trials: Option<usize>,
    conditions: Option<Vec<vfbench::Condition>>,
    time_limit_s: Option<f64>,
}

impl Overrides {
    fn apply(self, study: &mut vfbench::study::StudyConfig) {
        if let Some(v) = self.participants {
            study.participants = v;
        }
        if let Some(v) = self.trials {
            study.trials_per_condition = v;
        }
        if let Some(v) = self.conditions {
            study.conditions = v;
        }
        if let Some(v) = self.time_limit_s {
            study.trial.time_limit_s = v;
        }
    }
}

/// A study configuration file: a JSON object of StudyConfig's fields.
fn read_study_config(path: &std::path::Path) -> Result<vfbench::study::StudyConfig> {
    let text = std::fs::read_to_string(path).with_context(|| format!("reading {}", path.display()))?;
    let value: serde_json::Value = serde_json::from_str(&text).with_context(|| format!("{}: not JSON", path.display()))?;
    if !value.is_object() {
        bail!("{}: a study configuration is a JSON object (fields of StudyConfig), not {value}", path.display());
    }
    serde_json::from_value::<vfbench::study::StudyConfig>(value).with_context(|| format!("{}: not a study configuration", path.display()))
}

/// A named operator population.
fn parse_population(name: &str) -> Result<vfbench::operator::Population, String> {
    vfbench::operator::Population::named(name)
        .ok_or_else(|| format!("unknown population {name:?}; the named ones are {}", vfbench::operator::population::NAMES.join(", ")))
}

fn scene_or_default(scene: Option<PathBuf>) -> PathBuf {
    scene.unwrap_or_else(vfbench_sim::default_scene_path)
}

/// Prints a report and writes it as `{name}.md` and `{name}.json` into `out`.
fn write_report(out: &std::path::Path, name: &str, md: &str, report: &impl serde::Serialize) -> Result<()> {
    out!("{md}");
    std::fs::create_dir_all(out).with_context(|| format!("creating {}", out.display()))?;
    std::fs::write(out.join(format!("{name}.json")), serde_json::to_string_pretty(report)?)?;
    std::fs::write(out.join(format!("{name}.md")), md)?;
    outln!("\nwrote {}/{name}.{{json,md}}", out.display());
    Ok(())
}

/// Log lines on stderr: info and above by default (`RUST_LOG` overrides), the trace target at
/// debug when `--trace` asks for it.
fn init_logging(trace: bool) {
    let mut builder = env_logger::Builder::from_env(env_logger::Env::default().default_filter_or("info"));
    if trace {
        builder.filter_module(vfbench::TRACE_TARGET, log::LevelFilter::Debug);
    }
    builder.format_timestamp(None).format_target(false).init();
}

fn main() -> std::process::ExitCode {
    let cli = Cli::parse();
    init_logging(matches!(cli.command, Command::Trial { trace: true, .. }));
    match run(cli) {
        Ok(()) => std::process::ExitCode::SUCCESS,
        // A closed stdout (`vfbench trial | head -c 10`): what was to be written is written or on
        // disk already; end quietly.
        Err(e) if is_broken_pipe(&e) => std::process::ExitCode::SUCCESS,
        Err(e) => {
            // One clean chain; the backtrace only when asked for.
            eprintln!("error: {e:#}");
            if std::env::var_os("VFBENCH_BACKTRACE").is_some_and(|v| v == "1") {
                eprintln!("{}", e.backtrace());
            }
            std::process::ExitCode::FAILURE
        }
    }
}

fn is_broken_pipe(e: &anyhow::Error) -> bool {
    e.chain().any(|c| c.downcast_ref::<std::io::Error>().is_some_and(|io| io.kind() == std::io::ErrorKind::BrokenPipe))
}

/// Checks that `dir` can be written before any work: creates it and a probe file.
/// The number of study workers (default: all cores), with the rendering and OpenCV threads set
/// for them. Call before the first GL context.
fn workers(threads: Option<u16>) -> Result<usize> {
    let threads = threads.map(usize::from).unwrap_or_else(|| std::thread::available_parallelism().map(|n| n.get()).unwrap_or(1));
    // With a worker per core, llvmpipe's own rasteriser threads only contend with the
    // workers: rasterise in the calling thread (measured: 12 trials on 2 workers 81 s →
    // 69 s; frames identical); one worker's render and detection threads likewise
    // (vfbench::rasteriser). Set before the first GL context; the user's value wins.
    let user_set_rasteriser = !vfbench::rasteriser::rasterise_in_drawing_thread();
    if threads > 1 && !user_set_rasteriser {
        // Likewise OpenCV's parallel loops (the camera model's blur): one per worker.
        vfbench_detector::optics::set_threads(1)?;
    }
    // And each trial's render and detection in the loop's thread (camera_pipeline): the same
    // numbers.
    if threads > 1 {
        vfbench::camera_pipeline::set_threaded(false);
    }
    Ok(threads)
}

/// bench-loop's limit round, measured by this binary in a child process started with the
/// rasteriser setting the user started with (`vfbench bench-limit-round`).
fn limit_round_in_child(camera_size_px: [u32; 2]) -> Result<vfbench::bench::LimitRound> {
    let exe = std::env::current_exe().context("finding this program to measure the limit")?;
    let mut cmd = std::process::Command::new(exe);
    cmd.args(["bench-limit-round", "--camera-size-px", &format!("{}x{}", camera_size_px[0], camera_size_px[1])]);
    vfbench::rasteriser::with_mesa_default(&mut cmd);
    let out = cmd.stderr(std::process::Stdio::inherit()).output().context("starting `vfbench bench-limit-round`")?;
    if !out.status.success() {
        anyhow::bail!("`vfbench bench-limit-round` failed ({})", out.status);
    }
    serde_json::from_slice(&out.stdout).context("reading `vfbench bench-limit-round`'s figures")
}

/// The command as typed, with the program's name only (no machine path).
fn command_line() -> String {
    std::iter::once("vfbench".to_string()).chain(std::env::args().skip(1)).collect::<Vec<_>>().join(" ")
}

fn ensure_writable(dir: &std::path::Path) -> Result<()> {
    std::fs::create_dir_all(dir).with_context(|| format!("cannot create the output folder {}", dir.display()))?;
    let probe = dir.join(".vfbench-write-probe");
    std::fs::write(&probe, b"").with_context(|| format!("cannot write into the output folder {}", dir.display()))?;
    std::fs::remove_file(&probe).with_context(|| format!("cannot remove {}", probe.display()))?;
    Ok(())
}

/// What every batch command sets up, in this order: the output folder checked (before any
/// work), the worker count, the command line the records keep, the trained fixtures, the clock.
struct Batch {
    threads: usize,
    command: String,
    fixtures: vfbench::Fixtures,
    started: std::time::Instant,
}

impl Batch {
    fn new(out: &std::path::Path, threads: Option<u16>) -> Result<Batch> {
        ensure_writable(out)?;
        let threads = workers(threads)?;
        let command = command_line();
        let fixtures = vfbench::demos::load_fixtures(&vfbench_sim::repo_root())?;
        Ok(Batch { threads, command, fixtures, started: std::time::Instant::now() })
    }
}

fn run(cli: Cli) -> Result<()> {
    match cli.command {
        Command::Render { camera, width_px, height_px, out, depth_out, scene } => {
            let scene = scene_or_default(scene);
            let mut sim = Sim::load(&scene)?;
            sim.reset_to_keyframe("home").context("the scene needs a keyframe named 'home'")?;
            let cam = sim.camera(&camera)?;
            let mut renderer = Renderer::new(&sim, width_px, height_px)?;
            let channels = if depth_out.is_some() { Channels::RgbDepth } else { Channels::Rgb };
            let frame = renderer.render(&mut sim, cam, channels)?;
            image::save_png_rgb(&out, frame.width, frame.height, &frame.rgb)?;
            outln!("wrote {}", out.display());
            if let Some(path) = depth_out {
                image::save_png_depth(&path, frame.width, frame.height, &frame.depth_m)?;
                outln!("wrote {} (depth, 16-bit, 0.1 mm units)", path.display());
            }
            if let Some(k) = frame.intrinsics {
                outln!("intrinsics: fx = fy = {:.2} px, cx = {:.1}, cy = {:.1}", k.fx_px, k.cx_px, k.cy_px);
            }
        }
        Command::Bench { out, quick, scene } => {
            ensure_writable(&out)?;
            let scene = scene_or_default(scene);
            let report = vfbench::bench::run(&scene, quick)?;
            write_report(&out, "sim", &vfbench::bench::markdown(&report), &report)?;
        }
        Command::Study {
            config,
            participants,
            trials,
            conditions,
            seed,
            time_limit_s,
            threads,
            quick,
            out,
            no_figures,
            rrd,
            retry_failed,
            shard,
            population,
            reuse,
        } => {
            let mut study = match (&config, quick) {
                (Some(path), _) => read_study_config(path)?,
                (None, true) => vfbench::study::StudyConfig::quick(),
                (None, false) => vfbench::study::StudyConfig::default(),
            };
            Overrides { participants, trials, conditions, time_limit_s }.apply(&mut study);
            if let Some(v) = seed {
                study.seed = v;
            }
            if let Some(v) = population {
                study.trial.population = v;
            }
            study.validate().context("bad study configuration")?;
            ensure_writable(&out)?;
            let fixtures = vfbench::demos::load_fixtures(&vfbench_sim::repo_root())?;
            let threads = workers(threads)?;
            let command = command_line();
            let started = std::time::Instant::now();
            log::info!("{} trials on {threads} threads into {}", study.plan().len(), out.display());
            // The forces figure's trials are known only once all have run: every trial keeps its forces
            // until the report (which draws the figure) removes the others; none without figures.
            let options = vfbench::study::RunOptions { threads, rrd, progress: true, retry_failed, shard, reuse, keep_forces: !no_figures };
            let records = vfbench::study::run_study(&study, &out, &options, &vfbench::study::trial_runner(&fixtures), &command)?;
            let trials_wall = started.elapsed().as_secs_f64();
            if let Some(shard) = shard {
                let failed = records.iter().filter(|r| r.failure.is_some()).count();
                outln!(
                    "shard {shard}: {} trials in {} ({failed} failed) in {:.1} min; merge the shards with `vfbench merge --out RUN SHARD_FOLDERS...`",
                    records.len(),
                    out.display(),
                    trials_wall / 60.0
                );
                return Ok(());
            }
            let manifest: vfbench::study::StudyManifest = serde_json::from_str(&std::fs::read_to_string(out.join("study.json"))?)?;
            let summary = vfbench::report::write_outputs(&out, &manifest, &records, trials_wall, !no_figures)?;
            for s in &summary {
                let f = vfbench::report::fmt;
                outln!(
                    "{:<22} inserted {:>3}/{:<3} time mean {:>6} s (SD {:>5}) median {:>6} s  effort {:>6} N·s",
                    s.condition.name(),
                    s.inserted,
                    s.trials,
                    f(s.time_mean_s, 1),
                    f(s.time_sd_s, 1),
                    f(s.time_median_s, 1),
                    f(s.effort_mean_n_s, 1)
                );
            }
            outln!("wrote {}/report.md ({:.1} min)", out.display(), started.elapsed().as_secs_f64() / 60.0);
        }
        Command::Trial {
            condition,
            seed,
            lens_covered,
            switch_to,
            switch_at_s,
            trace,
            time_limit_s,
            with_costs,
            fitts_b_s_per_bit,
            rrd,
            rrd_until_s,
            participant_seed,
            population,
            switch_on_arrival,
            operator_perception,
        } => {
            let mut config = vfbench::TrialConfig::new(condition, seed);
            config.participant_seed = participant_seed;
            let s = &mut config.settings;
            if let Some(v) = fitts_b_s_per_bit {
                s.calibration.fitts_b_s_per_bit = v;
            }
            s.lens_covered = lens_covered;
            s.time_limit_s = time_limit_s;
            s.switch_to = switch_to.map(|c| (switch_at_s, c.to_ascii_uppercase()));
            if switch_on_arrival {
                s.switch_trigger = vfbench::config::SwitchTrigger::Arrival;
            }
            if let Some(v) = population {
                s.population = v;
            }
            if let Some(v) = operator_perception {
                s.operator_perception = v;
            }
            s.validate().map_err(anyhow::Error::msg).context("bad trial settings")?;
            vfbench::rasteriser::rasterise_in_drawing_thread();
            let outputs = vfbench::Outputs { trace, rrd_path: rrd, rrd_until_s, ..Default::default() };
            let fixtures = vfbench::demos::load_fixtures(&vfbench_sim::repo_root())?;
            let result = vfbench::run_trial(&config, &fixtures, &outputs)?;
            let mut value = serde_json::to_value(&result)?;
            if let Some(map) = value.as_object_mut() {
                if !with_costs {
                    map.remove("costs");
                    map.remove("wall_time_s");
                }
                // Provenance next to the result: the resolved configuration and the revision.
                map.insert("config".into(), serde_json::to_value(&config)?);
                let prov = vfbench::provenance::Provenance::collect();
                map.insert("git_revision".into(), serde_json::Value::String(prov.git_revision));
                map.insert("git_dirty".into(), serde_json::Value::Bool(prov.git_dirty));
                map.insert("binary_revision".into(), serde_json::Value::String(prov.binary_revision.into()));
            }
            outln!("{}", serde_json::to_string(&value)?);
        }
        Command::TrainFixture { demos, components } => {
            let root = vfbench_sim::repo_root();
            for (target, seed_base) in [('E', 10_000u64), ('F', 20_000u64)] {
                let line = vfbench::demos::train(&root, target, demos.into(), components.into(), seed_base)?;
                outln!("{line}");
            }
        }
        Command::EvalDetector { out, quick, scene } => {
            ensure_writable(&out)?;
            let scene = scene_or_default(scene);
            let report = vfbench::detector_eval::run(&scene, quick)?;
            let caption = vfbench::detector_eval::figures(&report, &out)?;
            let md =
                format!("{}\n![detector_accuracy.png](detector_accuracy.png)\n\n*{caption}*\n", vfbench::detector_eval::markdown(&report));
            write_report(&out, "eval", &md, &report)?;
        }
        Command::BenchLoop { condition, trials, out, camera_size_px } => {
            ensure_writable(&out)?;
            vfbench::rasteriser::rasterise_in_drawing_thread();
            let seeds: Vec<u64> = (1..=trials).collect();
            let report = vfbench::bench::run_loop(condition, &seeds, camera_size_px, &limit_round_in_child)?;
            let name = if camera_size_px == [640, 480] {
                "closed_loop".to_string()
            } else {
                format!("closed_loop_{}x{}", camera_size_px[0], camera_size_px[1])
            };
            write_report(&out, &name, &vfbench::bench::loop_markdown(&report), &report)?;
        }
        Command::BenchLimitRound { camera_size_px } => {
            outln!("{}", serde_json::to_string(&vfbench::bench::limit_round(camera_size_px)?)?);
        }
        Command::Compare { reference, new } => {
            let comparison = vfbench::compare::compare_studies(&reference, &new)?;
            out!("{}", comparison.report(&reference));
            if !comparison.differences.is_empty() {
                // Whether the trials' differences move Table I beyond the seed-to-seed spread.
                let shifts = vfbench::compare::table_i_shifts(&reference, &new, 2000, 1)?;
                out!("\nTable I, reference → new, with the reference's spread:\n\n{}", vfbench::compare::shifts_markdown(&shifts));
                std::process::exit(1);
            }
            outln!("");
        }
        Command::Merge { out, no_figures, shards } => {
            let merged = vfbench::merge::collect(&shards)?;
            ensure_writable(&out)?;
            vfbench::merge::write_merged(&out, &shards, &merged)?;
            let summary = vfbench::report::write_outputs(&out, &merged.manifest, &merged.records, merged.trials_wall_s, !no_figures)?;
            outln!(
                "merged {} shards, {} trials, into {} ({} conditions)",
                shards.len(),
                merged.records.len(),
                out.display(),
                summary.len()
            );
        }
        Command::Calibrate { out, start, threads } => {
            use vfbench::calibrate;
            let (b0, b1) = match start[..] {
                [b0, b1] if b0 > 0.0 && b1 > 0.0 && b0 != b1 && b0.is_finite() && b1.is_finite() => (b0, b1),
                _ => bail!("--start takes two different positive slopes (s/bit), got {start:?}"),
            };
            let study = vfbench::study::StudyConfig::default();
            let batch = Batch::new(&out, threads)?;
            let (threads, command, started) = (batch.threads, batch.command.clone(), batch.started);
            let runner = vfbench::study::trial_runner(&batch.fixtures);
            let target = calibrate::Target::paper();
            // The seeds do not depend on b: checked once.
            let shared = calibrate::shared_seeds(&study, &calibrate::population(&study, b0));
            if !shared.is_empty() {
                bail!("the calibration population shares {} seeds with the default study", shared.len());
            }
            let fit = calibrate::fit(target, b0, b1, |b| {
                let population = calibrate::population(&study, b);
                let folder = out.join(format!("b_{b:.3}"));
                let options = vfbench::study::RunOptions { threads, progress: true, ..Default::default() };
                let records = vfbench::study::run_study(&population, &folder, &options, &runner, &command)?;
                let e = calibrate::Evaluation::of(target, b, &vfbench::report::summarise(&population.conditions, &records)[0]);
                outln!(
                    "b {b:.3} s/bit: {}/{} inserted, time mean {:.2} s (SD {:.2}), residual {:+.2} s",
                    e.inserted,
                    e.trials,
                    e.time_mean_s,
                    e.time_sd_s,
                    e.residual_s
                );
                Ok(e)
            })?;
            let wall_s = started.elapsed().as_secs_f64();
            let provenance = vfbench::provenance::Provenance::collect();
            let md = calibrate::markdown(&fit, &provenance, wall_s);
            std::fs::write(out.join("calibration.md"), &md)?;
            let json = serde_json::json!({ "provenance": provenance, "population_seed": study.trial.calibration.population_seed, "wall_time_s": wall_s, "fit": fit });
            std::fs::write(out.join("calibration.json"), serde_json::to_string_pretty(&json)? + "\n")?;
            outln!("{md}");
            outln!("wrote {}/calibration.{{json,md}}", out.display());
        }
        Command::Sensitivity { out, populations, default_study, threads } => {
            let mut chosen = Vec::new();
            for name in &populations {
                let population = parse_population(name).map_err(anyhow::Error::msg)?;
                let mut study = vfbench::study::StudyConfig::default();
                study.trial.population = population;
                study.validate().with_context(|| format!("population {name}"))?;
                let folder = if *name == "default" { default_study.clone() } else { out.join(name) };
                chosen.push((name.clone(), study, folder));
            }
            if chosen.is_empty() {
                bail!("--populations: name at least one");
            }
            let batch = Batch::new(&out, threads)?;
            let (threads, command, started) = (batch.threads, batch.command.clone(), batch.started);
            let runner = vfbench::study::trial_runner(&batch.fixtures);
            let mut results = Vec::new();
            for (name, study, folder) in &chosen {
                log::info!("population {name}: {}", folder.display());
                let options = vfbench::study::RunOptions { threads, progress: true, ..Default::default() };
                let (manifest, records) = vfbench::study::run_or_read(study, folder, &options, &runner, &command)?;
                results.push(vfbench::sensitivity::analyse(
                    name,
                    &folder.display().to_string(),
                    &manifest.git_revision,
                    &manifest.config,
                    &records,
                ));
            }
            let wall_s = started.elapsed().as_secs_f64();
            let md = vfbench::sensitivity::markdown(&results, &command, wall_s);
            let json = serde_json::json!({
                "command": command,
                "provenance": vfbench::provenance::Provenance::collect(),
                "wall_time_s": wall_s,
                "populations": results,
                "consistency": vfbench::sensitivity::consistency(&results),
                "claims": vfbench::sensitivity::claims(&results),
            });
            std::fs::write(out.join("sensitivity.json"), serde_json::to_string_pretty(&json)? + "\n")?;
            std::fs::write(out.join("sensitivity.md"), &md)?;
            if let Err(e) = vfbench::sensitivity::figure(&out.join("sensitivity.png"), &results) {
                log::warn!("sensitivity figure skipped: {e:#}");
            }
            outln!("{md}");
            outln!("wrote {}/sensitivity.{{json,md}}", out.display());
        }
        Command::Flexibility { out, participants, to, variants, literal_to, conditions, reuse, threads } => {
            use vfbench::flexibility::Design;
            let upper = |v: &[char]| v.iter().map(|c| c.to_ascii_uppercase()).collect::<Vec<char>>();
            let mut design =
                Design { participants, to: upper(&to), variants, literal_to: literal_to.as_deref().map(upper), ..Design::default() };
            if let Some(c) = conditions {
                design.conditions = c;
            }
            design.validate().context("bad flexibility design")?;
            let batch = Batch::new(&out, threads)?;
            let (threads, command, started) = (batch.threads, batch.command.clone(), batch.started);
            let runner = vfbench::study::trial_runner(&batch.fixtures);
            let options = vfbench::study::RunOptions { threads, progress: true, reuse, ..Default::default() };
            let run = vfbench::flexibility::run(&design, &out, &options, &runner, &command)?;
            let md = vfbench::flexibility::write_outputs(&out, &design, &run, &command, started.elapsed().as_secs_f64())?;
            outln!("{md}");
            outln!("wrote {}/flexibility.{{json,md}}", out.display());
        }
        Command::Designs { out, reuse_study, reuse_flexibility, no_flexibility, threads } => {
            let batch = Batch::new(&out, threads)?;
            let (threads, command, started) = (batch.threads, batch.command.clone(), batch.started);
            let runner = vfbench::study::trial_runner(&batch.fixtures);
            let study = vfbench::comparison::study();
            let folder = out.join("study");
            let existing = |dirs: Vec<PathBuf>| dirs.into_iter().filter(|d| d.join("study.json").exists()).collect::<Vec<_>>();
            let options = vfbench::study::RunOptions {
                threads,
                progress: true,
                reuse: existing(reuse_study),
                keep_forces: true,
                ..Default::default()
            };
            log::info!("{} trials of every design into {}", study.plan().len(), folder.display());
            let (manifest, records) = vfbench::study::run_or_read(&study, &folder, &options, &runner, &command)?;
            vfbench::report::write_outputs(&folder, &manifest, &records, started.elapsed().as_secs_f64(), true)?;
            let flexibility = if no_flexibility {
                Vec::new()
            } else {
                let design = vfbench::comparison::flexibility_design();
                let flex_out = out.join("flexibility");
                let options =
                    vfbench::study::RunOptions { threads, progress: true, reuse: existing(reuse_flexibility), ..Default::default() };
                let run = vfbench::flexibility::run(&design, &flex_out, &options, &runner, &command)?;
                vfbench::flexibility::write_outputs(&flex_out, &design, &run, &command, started.elapsed().as_secs_f64())?;
                run.rows
            };
            let revision = format!("{}{}", manifest.git_revision, if manifest.git_dirty { " (dirty)" } else { "" });
            let comparison = vfbench::comparison::Comparison {
                study: vfbench::sensitivity::analyse("designs", &folder.display().to_string(), &revision, &study, &records),
                flexibility,
            };
            let wall_s = started.elapsed().as_secs_f64();
            let md = vfbench::comparison::markdown(&comparison, &command, wall_s);
            std::fs::write(out.join("designs.md"), &md)?;
            let json = serde_json::json!({ "command": command, "wall_time_s": wall_s, "comparison": comparison });
            std::fs::write(out.join("designs.json"), serde_json::to_string_pretty(&json)? + "\n")?;
            outln!("{md}");
            outln!("wrote {}/designs.{{md,json}} ({:.1} min)", out.display(), wall_s / 60.0);
        }
        Command::Sweep {
            vary,
            config,
            participants,
            trials,
            conditions,
            time_limit_s,
            out,
            threads,
            no_figures,
            shard,
            merge_shards,
            reuse,
        } => {
            let mut base = match &config {
                Some(path) => read_study_config(path)?,
                None => vfbench::study::StudyConfig::default(),
            };
            Overrides { participants, trials, conditions, time_limit_s }.apply(&mut base);
            base.validate().context("bad base configuration")?;
            // Every point is checked before any runs.
            let grid = vfbench::sweep::points(&base, &vary)?;
            let batch = Batch::new(&out, threads)?;
            let (threads, command, started) = (batch.threads, batch.command.clone(), batch.started);
            let runner = vfbench::study::trial_runner(&batch.fixtures);
            log::info!("{} points × {} trials into {}", grid.len(), base.plan().len(), out.display());
            if !merge_shards.is_empty() {
                let merged = vfbench::sweep::merge_shards(&base, &vary, &out, &merge_shards)?;
                log::info!("merged the shards of {merged} points into {}", out.display());
            }
            let reuse = reuse.into_iter().filter(|d| d.join("study.json").exists()).collect();
            let options = vfbench::study::RunOptions { threads, progress: true, shard, reuse, ..Default::default() };
            let done = vfbench::sweep::run(&base, &vary, &out, &options, &runner, &command)?;
            if let Some(shard) = shard {
                let trials: usize = done.iter().map(|(_, r)| r.len()).sum();
                outln!(
                    "shard {}/{} of {} points ({trials} trials) in {}; merge with --merge-shards",
                    shard.index,
                    shard.count,
                    done.len(),
                    out.display()
                );
                return Ok(());
            }
            let rows: Vec<vfbench::sweep::PointRow> = done.iter().flat_map(|(p, r)| vfbench::sweep::analyse(p, r)).collect();
            let wall_s = started.elapsed().as_secs_f64();
            let mut md = vfbench::sweep::markdown(&vary, &rows, &command, wall_s);
            if let (Some(breakdowns), [one]) = (vfbench::sweep::breakdowns(&vary, &rows), vary.as_slice()) {
                md.push_str(&vfbench::sweep::breakdown_markdown(one, &breakdowns));
            }
            if !no_figures {
                match vfbench::sweep::figures(&out, &vary, &rows) {
                    Ok(files) => {
                        for f in files {
                            md.push_str(&format!("\n![{f}]({f})\n\n*Each measure against the varied parameter (other parameters at their first value), one series per condition, 95 % bootstrap intervals over participants.*\n"));
                        }
                    }
                    Err(e) => log::warn!("figures skipped: {e:#}"),
                }
            }
            std::fs::write(out.join("sweep.md"), &md)?;
            vfbench::sweep::write_points_csv(&out.join("points.csv"), &rows)?;
            vfbench::sweep::write_trials_csv(&out.join("trials.csv"), &done)?;
            outln!("{md}");
            outln!("wrote {}/sweep.{{md,json}}, points.csv, trials.csv ({:.1} min)", out.display(), wall_s / 60.0);
        }
        Command::Tune { config, out, reuse, threads } => {
            use vfbench::tune;
            let tuning: tune::TuneConfig = match &config {
                Some(path) => {
                    let text = std::fs::read_to_string(path).with_context(|| format!("reading {}", path.display()))?;
                    serde_json::from_str(&text).with_context(|| format!("{}: not a tuning configuration", path.display()))?
                }
                None => tune::TuneConfig::default(),
            };
            tuning.validate().context("bad tuning configuration")?;
            let batch = Batch::new(&out, threads)?;
            let (threads, command, started) = (batch.threads, batch.command.clone(), batch.started);
            let runner = vfbench::study::trial_runner(&batch.fixtures);
            std::fs::create_dir_all(&out).with_context(|| format!("creating {}", out.display()))?;
            std::fs::write(out.join("config.json"), serde_json::to_string_pretty(&tuning)? + "\n")?;
            let options = vfbench::study::RunOptions { threads, progress: true, ..Default::default() };
            let history = tune::search(&tuning, |index, study| {
                let folder = out.join("evals").join(format!("e{index:03}"));
                std::fs::create_dir_all(&folder).with_context(|| format!("creating {}", folder.display()))?;
                std::fs::write(folder.join("config.json"), serde_json::to_string_pretty(study)? + "\n")?;
                let (_, records) = vfbench::study::run_or_read(study, &folder, &options, &runner, &command)?;
                let objective = tuning.objective.of(&records);
                outln!(
                    "evaluation {index}: objective {objective:.2} ({}/{} inserted)",
                    records.iter().filter(|r| r.success()).count(),
                    records.len()
                );
                Ok(records)
            })?;
            let best = tune::best(&history).context("no evaluation")?.clone();
            // The held-out population: the hand-set values (reused from the committed study) and
            // the best.
            let existing: Vec<PathBuf> = reuse.into_iter().filter(|d| d.join("study.json").exists()).collect();
            let held_options = vfbench::study::RunOptions { threads, progress: true, reuse: existing, ..Default::default() };
            let hand_study = tuning.at(&history[0].values, &tuning.held_out)?;
            let (_, hand_records) =
                vfbench::study::run_or_read(&hand_study, &out.join("held_out/hand_set"), &held_options, &runner, &command)?;
            let tuned_records = if best.index == 0 {
                hand_records.clone()
            } else {
                let tuned_study = tuning.at(&best.values, &tuning.held_out)?;
                vfbench::study::run_or_read(&tuned_study, &out.join("held_out/tuned"), &held_options, &runner, &command)?.1
            };
            for (dir, records) in [("held_out/hand_set", &hand_records), ("held_out/tuned", &tuned_records)] {
                if out.join(dir).exists() {
                    vfbench::study::write_trials_csv(records, &out.join(dir).join("trials.csv"))?;
                }
            }
            let rows = tune::held_out(&tuning.held_out, &hand_records, &tuned_records);
            let wall_s = started.elapsed().as_secs_f64();
            let mut md = tune::markdown(&tuning, &history, &rows, &command, wall_s);
            match vfbench::figures::search_history(&out.join("search.png"), &history.iter().map(|e| e.objective + e.penalty).collect::<Vec<_>>()) {
                Ok(()) => md.push_str(
                    "\n![search](search.png)\n\n*The objective of every evaluation on the training population (red: the hand-set values), and the best so far.*\n",
                ),
                Err(e) => log::warn!("figure skipped: {e:#}"),
            }
            std::fs::write(out.join("tune.md"), &md)?;
            tune::write_history_csv(&out.join("history.csv"), &tuning, &history)?;
            let provenance = vfbench::provenance::Provenance::collect();
            let json = serde_json::json!({
                "command": command, "provenance": provenance, "wall_time_s": wall_s, "config": tuning,
                "history": history, "best": best, "held_out": rows,
            });
            std::fs::write(out.join("tune.json"), serde_json::to_string_pretty(&json)? + "\n")?;
            outln!("{md}");
            outln!("wrote {}/tune.{{md,json}}, history.csv ({:.1} min)", out.display(), wall_s / 60.0);
        }
        Command::GenModels { check } => {
            let root = vfbench_sim::repo_root();
            let mut stale = Vec::new();
            for (rel, text) in vfbench_sim::models::generated_files() {
                let path = root.join(rel);
                let current = std::fs::read_to_string(&path).unwrap_or_default();
                if current == text {
                    continue;
                }
                stale.push(rel);
                if !check {
                    std::fs::write(&path, text).with_context(|| format!("writing {}", path.display()))?;
                    outln!("wrote {rel}");
                }
            }
            if check && !stale.is_empty() {
                bail!("stale generated files: {stale:?} (run `vfbench gen-models`)");
            }
            if stale.is_empty() {
                outln!("all generated models are up to date");
            }
        }
    }
    Ok(())
}
