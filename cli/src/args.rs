//! The command line: every subcommand and its options (clap), the parsers of option values, and
//! the reading of configuration files. Nothing here runs a trial.

use std::path::PathBuf;

use vfbench_trial::files::in_repository;

use clap::{Parser, Subcommand};

use crate::parse::{parse_population, parse_size};
pub use crate::play_args::{PeopleArgs, PlayArgs};
pub use crate::trial_args::TrialArgs;

#[derive(Parser)]
#[command(
    name = "vfbench",
    version,
    about = "Simulated reproduction of probabilistic multi-modal virtual fixtures (Mühlbauer et al., RA-L 2024)"
)]
pub struct Cli {
    #[command(subcommand)]
    pub command: Command,
}

#[derive(Subcommand)]
pub enum Command {
    /// Render a camera of the scene in its home pose to PNG.
    Render(RenderArgs),
    /// Measure physics steps/s and render frames/s; write results/bench/sim.{json,md}.
    Bench(BenchArgs),
    /// Run the simulated pilot study (Section VI-C): 15 participants × the conditions × 3 trials,
    /// counterbalanced, in parallel; writes results/study/ (trials.csv, summary.csv, report.md,
    /// figures). Interrupted studies resume where they stopped.
    Study(StudyArgs),
    /// Run one trial headlessly and print its metrics as one JSON line.
    Trial(TrialArgs),
    /// Record demonstrations from simulated operators and fit the trajectory fixtures
    /// (models/fixtures/trajectory_towards_{E,F}.gmm).
    TrainFixture(TrainFixtureArgs),
    /// Evaluate the detector on CAM1 renders against ground truth; write results/detector/eval.{json,md}.
    EvalDetector(EvalDetectorArgs),
    /// Real-time factor of closed-loop trials with its breakdown per stage; writes
    /// results/bench/closed_loop.{json,md}.
    BenchLoop(BenchLoopArgs),
    /// One round of bench-loop's limit (physics steps/s, CAM1 frames/s) as JSON on stdout;
    /// bench-loop runs it as a child process at Mesa's default rasteriser threads.
    #[command(hide = true)]
    BenchLimitRound(BenchLimitRoundArgs),
    /// Compare the trials of two study folders metric by metric (wall-clock costs aside); exit 1
    /// if any differs.
    Compare(CompareArgs),
    /// Merge the shard folders of one study (`vfbench study --shard K/N`) into --out, the folder
    /// a single-machine run writes (records in plan order, report, figures). Refuses shards of
    /// different configurations, plans, revisions or shard counts; names missing or duplicated
    /// shards and trials.
    Merge(MergeArgs),
    /// Fit the operator's calibrated parameter (operator v2: the population's mean Fitts slope b;
    /// operator v3: the look dwell) so that the
    /// Multi-Modal baseline's mean manipulation time on a calibration population (the study's
    /// design for that condition under its own seed, disjoint from the study's) equals the
    /// paper's 22.9 s; writes OUT/calibration.{json,md} and one resumable folder per value tried.
    Calibrate(CalibrateArgs),
    /// Run the default study design on each operator population and report which conclusions
    /// hold in all of them; writes OUT/sensitivity.{md,json} and one study folder per population
    /// (a population whose folder holds its complete study is read, not rerun).
    Sensitivity(SensitivityArgs),
    /// Read complete study folders of one design under different study seeds (nothing is run)
    /// and report, per seed, the inserted trials, mean times and the tests of Table II, and how
    /// often each test rejected (its power at the study's size); writes OUT/replication.{md,json}.
    Replication(ReplicationArgs),
    /// The tracker's operating characteristic: per confirmation rule (the paper's first
    /// detection, M of N, a track score), the measured probability of confirming a connector
    /// against the binomial formula, the delay, and the false tracks uniform phantoms confirm;
    /// writes OUT/track_oc.{md,json} (synthetic streams, no trial is run).
    TrackOc(TrackOcArgs),
    /// The follow-up's automated trajectory fixture with nobody's hand (arXiv 2506.10239,
    /// VIII-D): its deviation from the attractor on every fixture set at three speeds; writes
    /// OUT/automation.{md,json}.
    Automation(AutomationArgs),
    /// The flexibility experiment: every participant sets out for F and switches near the board
    /// to each of --to, under every condition, with the study's settings and the paper's read
    /// literally; writes OUT/flexibility.{md,json,csv} and one study folder per variant and
    /// target (complete ones are read, not rerun).
    Flexibility(FlexibilityArgs),
    /// Compare every registered fixture design on one simulated study: the default study design
    /// over all of them (OUT/study/, with its report) and the flexibility experiment
    /// (OUT/flexibility/); writes OUT/designs.{md,json}. Trials the reused folders already hold
    /// (same configuration and seeds) are taken from them.
    Designs(DesignsArgs),
    /// Run a study design at every point of a grid over configuration parameters (each point a
    /// study in OUT/POINT/, resumable; points already complete are read); writes
    /// OUT/sweep.{md,json}, points.csv, trials.csv and one figure per varied parameter.
    Sweep(SweepArgs),
    /// Run a study design over a communication link at every point of a grid: couplings ×
    /// round trips × channel conditions (× where the fixtures live), beside the design without a
    /// link (each point a study in OUT/POINT/, resumable; complete ones are read); writes
    /// OUT/link.{md,json}, points.csv, trials.csv and the figures (inserted fraction, generated
    /// energy and drift against the round trip per coupling).
    Link(LinkArgs),
    /// One trial (a condition and seed, default settings) over a link of one round trip with
    /// each coupling, the same seed every time: writes OUT/link_trace.{md,csv,png} (the
    /// channel's energy and the contact force over time per coupling).
    LinkTrace(LinkTraceArgs),
    /// Tune named numeric parameters (by path, as a sweep names them) by CMA-ES on a training
    /// population, then run the best and the hand-set values on a held-out population; writes
    /// OUT/tune.{md,json}, history.csv, search.png, one resumable study per evaluation
    /// (OUT/evals/eNNN/) and the held-out studies (OUT/held_out/{hand_set,tuned}/).
    Tune(TuneArgs),
    /// List which runs made every study folder under a root (revision, binary, clean or not,
    /// trials per run, records naming no run, reused sources and whether they exist) as a
    /// Markdown table; nothing is run.
    Passes(PassesArgs),
    /// Check that the study folders under a root follow from their records (complete records,
    /// trials.csv, summary.csv, report.{json,md} derived again, reused sources present, no
    /// command naming a path outside the repository, every folder not made from committed code
    /// listed with why in ROOT/provenance-exceptions.md); nothing is run. Fails naming every finding.
    Verify(VerifyArgs),
    /// Regenerate the MJCF files that sim/src/models.rs describes.
    GenModels(GenModelsArgs),
    /// Serve the study to a person in a web browser (play/): the console's views, the felt force,
    /// keyboard, mouse and gamepad input, a practice repeated until the person ends it, one participant's trials in the study's
    /// counterbalanced order, the NASA-TLX after every trial and the SUS after every block. The
    /// records go into OUT as a study folder's, written as they are made (opened again, OUT resumes).
    Play(PlayArgs),
    /// Put the trials people played (`vfbench play` folders) beside a simulated study's: Table I
    /// with the NASA-TLX and SUS filled and each metric's difference with a 95 % bootstrap
    /// interval over participants; writes OUT/people.{md,json}; nothing is run.
    People(PeopleArgs),
}

#[derive(clap::Args)]
pub struct VerifyArgs {
    /// The folder searched for study folders (recursively), from the repository root.
    #[arg(default_value_os_t = in_repository("results"))]
    pub root: PathBuf,
}

#[derive(clap::Args)]
pub struct PassesArgs {
    /// The folder searched for study folders (recursively).
    #[arg(default_value_os_t = in_repository("results"))]
    pub root: PathBuf,
    /// Also write the table to this file.
    #[arg(long)]
    pub out: Option<PathBuf>,
}

#[derive(clap::Args)]
pub struct RenderArgs {
    /// Camera name in the scene (cam1: in-hand, cam2: overview).
    #[arg(long, default_value = "cam1")]
    pub camera: String,
    /// Image width (pixels).
    #[arg(long = "width-px", visible_alias = "width", default_value_t = 640)]
    pub width_px: u32,
    /// Image height (pixels).
    #[arg(long = "height-px", visible_alias = "height", default_value_t = 480)]
    pub height_px: u32,
    /// Output RGB PNG.
    #[arg(long)]
    pub out: PathBuf,
    /// Optional depth PNG (16 bit, 0.1 mm per unit).
    #[arg(long)]
    pub depth_out: Option<PathBuf>,
    /// Scene file (default: scenes/cubesat_insertion.xml).
    #[arg(long)]
    pub scene: Option<PathBuf>,
}

#[derive(clap::Args)]
pub struct BenchArgs {
    /// Output folder.
    #[arg(long, default_value_os_t = in_repository("results/bench"))]
    pub out: PathBuf,
    /// Fewer repetitions (smoke run; figures are noisier).
    #[arg(long)]
    pub quick: bool,
    #[arg(long)]
    pub scene: Option<PathBuf>,
}

#[derive(clap::Args)]
pub struct StudyArgs {
    /// A JSON study configuration (fields of StudyConfig; missing ones take the defaults).
    #[arg(long, conflicts_with = "quick")]
    pub config: Option<PathBuf>,
    #[command(flatten)]
    pub size: StudySize,
    /// The study seed.
    #[arg(long)]
    pub seed: Option<u64>,
    /// Worker threads (default: all cores). The numbers do not depend on it.
    #[arg(long, value_parser = clap::value_parser!(u16).range(1..=256))]
    pub threads: Option<u16>,
    /// Smoke run: 3 participants, 1 trial per condition, 60 s limit.
    #[arg(long)]
    pub quick: bool,
    #[arg(long, default_value_os_t = in_repository("results/study"))]
    pub out: PathBuf,
    /// Skip the figures.
    #[arg(long)]
    pub no_figures: bool,
    /// Record these trials (comma-separated ids such as p01-multi-modal-r1) for the rerun
    /// viewer into OUT/rrd/ID.rrd.
    #[arg(long, value_delimiter = ',')]
    pub rrd: Vec<String>,
    /// Run again the trials a previous pass recorded as failed (an error or a panic); by
    /// default they are kept with their reason.
    #[arg(long)]
    pub retry_failed: bool,
    /// Run only shard K of N of the plan (every N-th trial) into --out, e.g. one Slurm array
    /// task per shard (scripts/slurm/); `vfbench merge` combines the shards. No report is
    /// written for a shard.
    #[arg(long, value_name = "K/N")]
    pub shard: Option<vfbench_study::shard::Shard>,
    /// Study folders (comma-separated) whose records stand in for trials of this study with
    /// the same trial configuration and seeds, instead of running them again; each reused
    /// record names its source.
    #[arg(long, value_delimiter = ',')]
    pub reuse: Vec<PathBuf>,
    /// The operator population (default, novice, expert, high-tremor, long-delay;
    /// trial/src/operator/population.rs); overrides the configuration's.
    #[arg(long, value_parser = parse_population)]
    pub population: Option<vfbench_trial::operator::Population>,
}

#[derive(clap::Args)]
pub struct TrainFixtureArgs {
    /// Demonstrations per target (each a simulated approach; a set's seeds span 1000).
    #[arg(long, default_value_t = 100, value_parser = clap::value_parser!(u16).range(1..=1000))]
    pub demos: u16,
    /// GMM components (needs at least 2 samples per component).
    #[arg(long, default_value_t = vfbench_controller::gmm::DEFAULT_COMPONENTS as u16, value_parser = clap::value_parser!(u16).range(1..=64))]
    pub components: u16,
    /// Which set to train (`vfbench_trial::fixture_sets`): 0 writes models/fixtures/ (the
    /// committed pair), k models/fixtures/sets/k/, from demonstrations of its own seeds.
    #[arg(long, default_value_t = 0, value_parser = clap::value_parser!(u32).range(0..=i64::from(vfbench_trial::fixture_sets::MAX_FIXTURE_SETS)))]
    pub set: u32,
    /// A study configuration file (`vfbench study --config`) whose trial settings the
    /// demonstrators take (their perception and motor law); default: the default settings.
    #[arg(long)]
    pub config: Option<PathBuf>,
    /// Train the dynamical-system fixture towards E instead (the follow-up's, arXiv
    /// 2506.10239; `vfbench_trial::velocity_fields`), from the same demonstrations as the set's
    /// trajectory fixture towards E: writes ds_towards_E.txt beside it.
    #[arg(long)]
    pub velocity_field: bool,
}

#[derive(clap::Args)]
pub struct EvalDetectorArgs {
    #[arg(long, default_value_os_t = in_repository("results/detector"))]
    pub out: PathBuf,
    /// A smaller grid (smoke run).
    #[arg(long)]
    pub quick: bool,
    #[arg(long)]
    pub scene: Option<PathBuf>,
}

#[derive(clap::Args)]
pub struct BenchLoopArgs {
    #[arg(long, value_enum, default_value = "prob-multi-modal")]
    pub condition: vfbench_trial::Condition,
    /// Trials (seeds 1..=N).
    #[arg(long, default_value_t = 3, value_parser = clap::value_parser!(u64).range(1..=100))]
    pub trials: u64,
    #[arg(long, default_value_os_t = in_repository("results/bench"))]
    pub out: PathBuf,
    /// CAM1 image size in pixels, e.g. 320x240 (at most 640x480).
    #[arg(long = "camera-size-px", visible_alias = "camera-size", default_value = "640x480", value_parser = parse_size)]
    pub camera_size_px: [u32; 2],
}

#[derive(clap::Args)]
pub struct BenchLimitRoundArgs {
    #[arg(long = "camera-size-px", default_value = "640x480", value_parser = parse_size)]
    pub camera_size_px: [u32; 2],
}

#[derive(clap::Args)]
pub struct CompareArgs {
    /// The reference study folder (e.g. results/study).
    pub reference: PathBuf,
    /// The study folder to check (e.g. results/latest).
    pub new: PathBuf,
}

#[derive(clap::Args)]
pub struct MergeArgs {
    /// The merged study folder (new).
    #[arg(long)]
    pub out: PathBuf,
    /// Skip the figures.
    #[arg(long)]
    pub no_figures: bool,
    /// The shard folders (all N of them).
    #[arg(required = true)]
    pub shards: Vec<PathBuf>,
}

#[derive(clap::Args)]
pub struct CalibrateArgs {
    /// Default: the default study's calibration (operator v3 with the five fixture sets).
    #[arg(long, default_value_os_t = in_repository("results/operator-v3/calibration-sets"))]
    pub out: PathBuf,
    /// The first two values tried of the parameter (b in s/bit, or the look dwell in s).
    /// Default: around the look dwell fitted with the committed fixture pair (3.664 s,
    /// results/operator-v3/calibration).
    #[arg(long, num_args = 2, value_names = ["X0", "X1"], default_values_t = [3.0, 4.0])]
    pub start: Vec<f64>,
    /// The study configuration whose operator is calibrated (default: the default study). Its
    /// operator's motor law names the parameter: Fitts' b for `fitted-fitts` (operator v2), the
    /// look dwell for `literature` (operator v3).
    #[arg(long)]
    pub config: Option<PathBuf>,
    /// Worker threads (default: all cores).
    #[arg(long, value_parser = clap::value_parser!(u16).range(1..=256))]
    pub threads: Option<u16>,
}

#[derive(clap::Args)]
pub struct TrackOcArgs {
    #[arg(long, default_value_os_t = in_repository("results/perception"))]
    pub out: PathBuf,
}

#[derive(clap::Args)]
pub struct AutomationArgs {
    #[arg(long, default_value_os_t = in_repository("results/framework/automation"))]
    pub out: PathBuf,
}

#[derive(clap::Args)]
pub struct ReplicationArgs {
    #[arg(long)]
    pub out: PathBuf,
    /// The study folders (each complete, one design, different seeds).
    #[arg(required = true, num_args = 2..)]
    pub studies: Vec<PathBuf>,
}

#[derive(clap::Args)]
pub struct SensitivityArgs {
    #[arg(long, default_value_os_t = in_repository("results/operator-v3/sensitivity"))]
    pub out: PathBuf,
    /// Comma-separated populations (trial/src/operator/population.rs).
    #[arg(long, value_delimiter = ',', default_values_t = vfbench_trial::operator::population::NAMES.map(String::from))]
    pub populations: Vec<String>,
    /// The default population's study folder (the committed default study by default); it
    /// must hold --config's study.
    #[arg(long, default_value_os_t = in_repository("results/study"))]
    pub default_study: PathBuf,
    /// The study run under each population (a `vfbench study --config` file; default: the
    /// default study); each population replaces its operator population.
    #[arg(long)]
    pub config: Option<PathBuf>,
    #[arg(long, value_parser = clap::value_parser!(u16).range(1..=256))]
    pub threads: Option<u16>,
}

#[derive(clap::Args)]
pub struct FlexibilityArgs {
    #[arg(long, default_value_os_t = in_repository("results/operator-v3/flexibility"))]
    pub out: PathBuf,
    #[arg(long, default_value_t = 15)]
    pub participants: usize,
    /// The connectors switched to (comma-separated).
    #[arg(long, value_delimiter = ',', default_values_t = ['A', 'B', 'D'])]
    pub to: Vec<char>,
    /// The settings variants.
    #[arg(long, value_enum, value_delimiter = ',', default_values_t = [vfbench_experiments::flexibility::Variant::Study, vfbench_experiments::flexibility::Variant::Literal])]
    pub variants: Vec<vfbench_experiments::flexibility::Variant>,
    /// Run the literal variant for these of the targets only (its trials mostly time out).
    #[arg(long, value_delimiter = ',')]
    pub literal_to: Option<Vec<char>>,
    /// The fixture conditions (comma-separated; default: the three of Table I). No fixture
    /// runs once, with the study's settings.
    #[arg(long, value_enum, value_delimiter = ',')]
    pub conditions: Option<Vec<vfbench_trial::Condition>>,
    /// Study folders whose records stand in for trials with the same configuration and
    /// seeds (as `vfbench study --reuse`).
    #[arg(long, value_delimiter = ',')]
    pub reuse: Vec<PathBuf>,
    /// The study whose trial settings (operator, fixture sets) every variant starts from (a
    /// `vfbench study --config` file; default: the default study); the experiment sets its
    /// participants, conditions, seed, target and switch.
    #[arg(long)]
    pub config: Option<PathBuf>,
    #[arg(long, value_parser = clap::value_parser!(u16).range(1..=256))]
    pub threads: Option<u16>,
}

#[derive(clap::Args)]
pub struct DesignsArgs {
    #[arg(long, default_value_os_t = in_repository("results/operator-v3/designs"))]
    pub out: PathBuf,
    /// Study folders whose trials stand in for the study's (default: the committed study).
    #[arg(long, value_delimiter = ',', default_values_os_t = [in_repository("results/study")])]
    pub reuse_study: Vec<PathBuf>,
    /// Study folders whose trials stand in for the flexibility experiment's (default: the
    /// committed experiment's, study settings).
    #[arg(long, value_delimiter = ',', default_values_os_t = ['A', 'B', 'D'].map(|t| in_repository(format!("results/operator-v3/flexibility/study/to_{t}"))))]
    pub reuse_flexibility: Vec<PathBuf>,
    /// Skip the flexibility experiment.
    #[arg(long)]
    pub no_flexibility: bool,
    /// Which designs: the RA-L paper's family (every registered design but the follow-up's) or
    /// the follow-up's (arXiv 2506.10239) beside the paper's P = 2 and P = 1 (written, by
    /// convention, to results/framework: pass --out).
    #[arg(long, value_enum, default_value_t = vfbench_experiments::comparison::Family::Paper)]
    pub family: vfbench_experiments::comparison::Family,
    /// The study the designs are compared under (a `vfbench study --config` file: its
    /// settings, size and seed; its conditions are replaced by every design; default: the
    /// default study).
    #[arg(long)]
    pub config: Option<PathBuf>,
    #[arg(long, value_parser = clap::value_parser!(u16).range(1..=256))]
    pub threads: Option<u16>,
}

#[derive(clap::Args)]
pub struct SweepArgs {
    /// PATH=V1,V2,… (a dotted path into the study configuration; repeat for a grid), e.g.
    /// --vary trial.camera_latency_s=0.033,0.5,1.0 --vary trial.population=default,novice
    #[arg(long, required = true)]
    pub vary: Vec<vfbench_experiments::sweep::Vary>,
    /// The base study configuration (JSON; default: the default study).
    #[arg(long)]
    pub config: Option<PathBuf>,
    #[command(flatten)]
    pub size: StudySize,
    #[arg(long)]
    pub out: PathBuf,
    #[arg(long, value_parser = clap::value_parser!(u16).range(1..=256))]
    pub threads: Option<u16>,
    /// Skip the figures.
    #[arg(long)]
    pub no_figures: bool,
    /// Run only shard K/N of every point (into --out, a folder of its own per shard); the
    /// table and figures come from the merge.
    #[arg(long)]
    pub shard: Option<vfbench_study::shard::Shard>,
    /// Shard folders of this sweep (`--shard K/N` runs) to merge into --out, point by point,
    /// before reading it.
    #[arg(long, value_delimiter = ',', conflicts_with = "shard")]
    pub merge_shards: Vec<PathBuf>,
    /// Study folders whose trials stand in for the points' trials with the same
    /// configuration and seeds (e.g. results/study for the nominal point).
    #[arg(long, value_delimiter = ',')]
    pub reuse: Vec<PathBuf>,
}

#[derive(clap::Args)]
pub struct LinkArgs {
    /// The base study configuration (JSON, without trial.link; default: the default study).
    #[arg(long)]
    pub config: Option<PathBuf>,
    #[command(flatten)]
    pub size: StudySize,
    #[arg(long)]
    pub out: PathBuf,
    #[arg(long, value_parser = clap::value_parser!(u16).range(1..=256))]
    pub threads: Option<u16>,
    /// The couplings.
    #[arg(long, value_delimiter = ',', default_value = "plain,tdpa,wave")]
    pub couplings: Vec<CouplingArg>,
    /// The round trips (s).
    #[arg(long = "round-trips-s", value_delimiter = ',', default_value = "0,0.1,0.3,0.8,1.0,2.0")]
    pub round_trips_s: Vec<f64>,
    /// The channel conditions, each NAME:JITTER_S,LOSS_RATE,MEAN_BURST_PACKETS (repeat the
    /// flag for more than one).
    #[arg(long = "channel", default_values = ["clean:0,0,1", "impaired:0.02,0.05,10"])]
    pub channels: Vec<vfbench_experiments::link_sweep::ChannelCase>,
    /// Where the fixtures are computed.
    #[arg(long = "fixture-sides", value_delimiter = ',', default_value = "remote")]
    pub fixture_sides: Vec<FixtureSideArg>,
    /// Skip the figures.
    #[arg(long)]
    pub no_figures: bool,
    /// Study folders whose trials stand in for the points' trials with the same
    /// configuration and seeds.
    #[arg(long, value_delimiter = ',')]
    pub reuse: Vec<PathBuf>,
}

#[derive(clap::Args)]
pub struct LinkTraceArgs {
    #[arg(long, value_enum, default_value = "prob-multi-modal")]
    pub condition: vfbench_trial::Condition,
    /// The trial's seed.
    #[arg(long, default_value_t = 3)]
    pub seed: u64,
    /// The round trip (s).
    #[arg(long = "round-trip-s", default_value_t = 0.5)]
    pub round_trip_s: f64,
    /// The couplings.
    #[arg(long, value_delimiter = ',', default_value = "plain,tdpa,wave")]
    pub couplings: Vec<CouplingArg>,
    #[arg(long)]
    pub out: PathBuf,
}

/// A coupling, as `trial.link.coupling` spells it.
#[derive(Clone, Copy, clap::ValueEnum)]
pub enum CouplingArg {
    Plain,
    Tdpa,
    Wave,
}

impl From<CouplingArg> for vfbench_trial::link::CouplingSetting {
    fn from(c: CouplingArg) -> Self {
        match c {
            CouplingArg::Plain => Self::Plain,
            CouplingArg::Tdpa => Self::Tdpa,
            CouplingArg::Wave => Self::Wave,
        }
    }
}

/// A fixture side, as `trial.link.fixture_side` spells it.
#[derive(Clone, Copy, clap::ValueEnum)]
pub enum FixtureSideArg {
    Remote,
    Operator,
    OperatorInput,
}

impl From<FixtureSideArg> for vfbench_trial::link::FixtureSide {
    fn from(s: FixtureSideArg) -> Self {
        match s {
            FixtureSideArg::Remote => Self::Remote,
            FixtureSideArg::Operator => Self::Operator,
            FixtureSideArg::OperatorInput => Self::OperatorInput,
        }
    }
}

#[derive(clap::Args)]
pub struct TuneArgs {
    /// The tuning (JSON fields of TuneConfig: train, held_out, parameters, objective,
    /// search; missing fields take the defaults: the paper's l, κ, η for P = 2).
    #[arg(long)]
    pub config: Option<PathBuf>,
    #[arg(long, default_value_os_t = in_repository("results/operator-v3/tuning"))]
    pub out: PathBuf,
    /// Study folders whose trials stand in for the held-out ones (default: the committed
    /// study, which holds the hand-set values' held-out trials).
    #[arg(long, value_delimiter = ',', default_values_os_t = [in_repository("results/study")])]
    pub reuse: Vec<PathBuf>,
    #[arg(long, value_parser = clap::value_parser!(u16).range(1..=256))]
    pub threads: Option<u16>,
}

#[derive(clap::Args)]
pub struct GenModelsArgs {
    /// Only check that the committed files are up to date (exit 1 if not).
    #[arg(long)]
    pub check: bool,
}

/// The study-size options `study` and `sweep` share, applied over a configuration.
#[derive(clap::Args)]
pub struct StudySize {
    #[arg(long)]
    pub participants: Option<usize>,
    /// Trials per condition and participant.
    #[arg(long)]
    pub trials: Option<usize>,
    /// Comma-separated conditions (default: the three of Table I).
    #[arg(long, value_enum, value_delimiter = ',')]
    pub conditions: Option<Vec<vfbench_trial::Condition>>,
    /// Simulated seconds before a trial ends as a failure.
    #[arg(long = "time-limit-s", visible_alias = "time-limit")]
    pub time_limit_s: Option<f64>,
}

impl StudySize {
    pub fn apply(self, study: &mut vfbench_study::study::StudyConfig) {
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
