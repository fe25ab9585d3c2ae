//! The `vfbench` command: parses the command line (`args.rs`) and calls the library function of
//! each subcommand (`vfbench_experiments::commands`), printing what it returns. The one place
//! that decides the process's exit status.

mod args;
mod parse;
mod play_args;
mod trial_args;

use std::io::Write as _;
use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::{bail, Context, Result};
use clap::Parser;
use vfbench_experiments::batch::Batch;
use vfbench_experiments::commands;
use vfbench_sim::{image, Channels, Renderer, Sim};

use args::{Cli, Command};
use parse::read_study_config;

fn main() -> ExitCode {
    let cli = Cli::parse();
    init_logging(matches!(&cli.command, Command::Trial(a) if a.trace));
    match run(cli) {
        Ok(code) => code,
        // A closed stdout (`vfbench trial | head -c 10`): what was to be written is written or on
        // disk already; end quietly.
        Err(e) if is_broken_pipe(&e) => ExitCode::SUCCESS,
        Err(e) => {
            // One clean chain; the backtrace only when asked for.
            eprintln!("error: {e:#}");
            if std::env::var_os("VFBENCH_BACKTRACE").is_some_and(|v| v == "1") {
                eprintln!("{}", e.backtrace());
            }
            ExitCode::FAILURE
        }
    }
}

/// Log lines on stderr: info and above by default (`RUST_LOG` overrides), the trace target at
/// debug when `--trace` asks for it.
fn init_logging(trace: bool) {
    let mut builder = env_logger::Builder::from_env(env_logger::Env::default().default_filter_or("info"));
    if trace {
        builder.filter_module(vfbench_trial::TRACE_TARGET, log::LevelFilter::Debug);
    }
    builder.format_timestamp(None).format_target(false).init();
}

fn is_broken_pipe(e: &anyhow::Error) -> bool {
    e.chain().any(|c| c.downcast_ref::<std::io::Error>().is_some_and(|io| io.kind() == std::io::ErrorKind::BrokenPipe))
}

/// Writes to stdout; an error (a closed pipe) is returned, not a panic.
fn print(text: &str) -> Result<()> {
    std::io::stdout().write_all(text.as_bytes())?;
    Ok(())
}

/// The command as typed, with the program's name only (no machine path).
/// `vfbench play`: serves the session, prints the page's address once it listens.
fn play(a: args::PlayArgs) -> Result<String> {
    let config = vfbench_play::session::SessionConfig {
        person_id: a.person,
        participant: a.participant,
        study: study_config_or_default(a.config.as_deref())?,
        practice: (!a.no_practice).then_some(a.practice),
        out: a.out,
        command: command_line(),
    };
    let wait = match a.exit_when_done_s {
        Some(s) if s.is_finite() && s >= 0.0 => Some(std::time::Duration::from_secs_f64(s)),
        Some(s) => anyhow::bail!("--exit-when-done-s {s}: a number of seconds ≥ 0"),
        None => None,
    };
    let out = config.out.clone();
    let options = vfbench_play::PlayOptions { bind: a.bind, exit_when_done_after: wait };
    vfbench_play::play(config, &options, |url| eprintln!("vfbench play: open {url}"))?;
    Ok(format!("the session's records: {}\n", out.display()))
}

fn command_line() -> String {
    std::iter::once("vfbench".to_string()).chain(std::env::args().skip(1)).collect::<Vec<_>>().join(" ")
}

/// `path` made absolute against the working directory (a root whose folders are then named from
/// the repository's root).
fn absolute(path: &std::path::Path) -> Result<PathBuf> {
    std::path::absolute(path).with_context(|| format!("resolving {}", path.display()))
}

fn scene_or_default(scene: Option<PathBuf>) -> PathBuf {
    scene.unwrap_or_else(vfbench_sim::default_scene_path)
}

/// bench-loop's limit round, measured by this binary in a child process started with the
/// rasteriser setting the user started with (`vfbench bench-limit-round`).
fn limit_round_in_child(camera_size_px: [u32; 2]) -> Result<vfbench_experiments::bench::LimitRound> {
    let exe = std::env::current_exe().context("finding this program to measure the limit")?;
    let mut cmd = std::process::Command::new(exe);
    cmd.args(["bench-limit-round", "--camera-size-px", &format!("{}x{}", camera_size_px[0], camera_size_px[1])]);
    vfbench_trial::rasteriser::with_mesa_default(&mut cmd);
    let out = cmd.stderr(std::process::Stdio::inherit()).output().context("starting `vfbench bench-limit-round`")?;
    if !out.status.success() {
        bail!("`vfbench bench-limit-round` failed ({})", out.status);
    }
    serde_json::from_slice(&out.stdout).context("reading `vfbench bench-limit-round`'s figures")
}

fn batch(threads: Option<u16>) -> Result<Batch> {
    Batch::new(threads, command_line())
}

/// Renders one camera of the scene in its home pose (`vfbench render`).
fn render(camera: &str, size_px: [u32; 2], out: &std::path::Path, depth_out: Option<PathBuf>, scene: PathBuf) -> Result<String> {
    // Both outputs checked before anything is rendered or written.
    for path in std::iter::once(out).chain(depth_out.as_deref()) {
        if path.is_dir() {
            bail!("{}: a folder, not an image file", path.display());
        }
    }
    let mut sim = Sim::load(&scene)?;
    sim.reset_to_keyframe("home").context("the scene needs a keyframe named 'home'")?;
    let cam = sim.camera(camera)?;
    let mut renderer = Renderer::new(&sim, size_px[0], size_px[1])?;
    let channels = if depth_out.is_some() { Channels::RgbDepth } else { Channels::Rgb };
    let frame = renderer.render(&mut sim, cam, channels)?;
    image::save_png_rgb(out, frame.width, frame.height, &frame.rgb)?;
    let mut text = format!("wrote {}\n", out.display());
    if let Some(path) = depth_out {
        image::save_png_depth(&path, frame.width, frame.height, &frame.depth_m)?;
        text += &format!("wrote {} (depth, 16-bit, 0.1 mm units)\n", path.display());
    }
    if let Some(k) = frame.intrinsics {
        text += &format!("intrinsics: fx = fy = {:.2} px, cx = {:.1}, cy = {:.1}\n", k.fx_px, k.cx_px, k.cy_px);
    }
    Ok(text)
}

/// Rewrites (or with `check`, checks) the MJCF files generated from sim/src/models.rs.
fn gen_models(check: bool) -> Result<String> {
    let root = vfbench_sim::repo_root();
    let (mut stale, mut text) = (Vec::new(), String::new());
    for (rel, content) in vfbench_sim::models::generated_files() {
        let path = root.join(rel);
        if std::fs::read_to_string(&path).is_ok_and(|current| current == content) {
            continue;
        }
        stale.push(rel);
        if !check {
            vfbench_trial::files::write_whole(&path, content)?;
            text += &format!("wrote {rel}\n");
        }
    }
    if check && !stale.is_empty() {
        bail!("stale generated files: {stale:?} (run `vfbench gen-models`)");
    }
    Ok(text)
}

fn run(cli: Cli) -> Result<ExitCode> {
    let text = match cli.command {
        Command::Render(a) => render(&a.camera, [a.width_px, a.height_px], &a.out, a.depth_out, scene_or_default(a.scene))?,
        Command::Bench(a) => commands::measure::bench(&scene_or_default(a.scene), a.quick, &a.out)?,
        Command::Study(a) => study(a)?,
        Command::Trial(a) => {
            let (config, outputs, with_costs) = a.config()?;
            format!("{}\n", serde_json::to_string(&commands::trial::execute(&config, &outputs, with_costs)?)?)
        }
        Command::TrainFixture(a) => train_fixture(&a)?,
        Command::EvalDetector(a) => commands::measure::eval_detector(&scene_or_default(a.scene), a.quick, &a.out)?,
        Command::BenchLoop(a) => commands::measure::bench_loop(a.condition, a.trials, a.camera_size_px, &a.out, &limit_round_in_child)?,
        Command::BenchLimitRound(a) => format!("{}\n", serde_json::to_string(&vfbench_experiments::bench::limit_round(a.camera_size_px)?)?),
        Command::Compare(a) => return compare(&a.reference, &a.new),
        Command::Play(a) => play(a)?,
        Command::People(a) => commands::people::execute(&a.people, &a.simulated, &a.out, &command_line())?,
        Command::Merge(a) => commands::study::merge(&a.out, &a.shards, !a.no_figures)?,
        Command::Calibrate(a) => {
            commands::calibrate::execute(&batch(a.threads)?, &a.out, &a.start, &study_config_or_default(a.config.as_deref())?)?
        }
        Command::Replication(a) => commands::replication::execute(&a.out, &a.studies, &command_line())?,
        Command::TrackOc(a) => commands::track_oc::execute(&a.out, &command_line())?,
        Command::Automation(a) => commands::automation::execute(&a.out, &command_line())?,
        Command::Sensitivity(a) => {
            let base = study_config_or_default(a.config.as_deref())?;
            commands::sensitivity::execute(&batch(a.threads)?, &a.out, &base, &a.populations, &a.default_study)?
        }
        Command::Flexibility(a) => flexibility(a)?,
        Command::Designs(a) => {
            let args = commands::designs::DesignsArgs {
                reuse_study: a.reuse_study,
                reuse_flexibility: a.reuse_flexibility,
                no_flexibility: a.no_flexibility,
                base: study_config_or_default(a.config.as_deref())?,
                family: a.family,
            };
            commands::designs::execute(&batch(a.threads)?, &a.out, args)?
        }
        Command::Sweep(a) => {
            let mut base = study_config_or_default(a.config.as_deref())?;
            a.size.apply(&mut base);
            let args = commands::sweep::SweepArgs {
                vary: a.vary,
                shard: a.shard,
                merge_shards: a.merge_shards,
                reuse: a.reuse,
                figures: !a.no_figures,
            };
            commands::sweep::execute(&batch(a.threads)?, &base, &a.out, args)?
        }
        Command::Link(a) => link(a)?,
        Command::LinkTrace(a) => link_trace(a)?,
        Command::Tune(a) => commands::tune::execute(&batch(a.threads)?, &a.out, &parse::read_tune_config(a.config.as_deref())?, a.reuse)?,
        Command::Passes(a) => {
            let root = absolute(&a.root)?;
            let table = vfbench_experiments::passes::markdown(&vfbench_experiments::passes::collect(&root, &vfbench_sim::repo_root())?);
            if let Some(out) = &a.out {
                vfbench_trial::files::write_whole(out, &table)?;
            }
            table
        }
        Command::Verify(a) => {
            // Folders are named, and reused sources found, from the repository's root.
            let root = absolute(&a.root)?;
            let findings = vfbench_experiments::verify::verify(&root, &vfbench_sim::repo_root())?;
            let folders = vfbench_experiments::passes::study_folders(&root)?.len();
            let text = vfbench_experiments::verify::markdown(&findings, folders);
            if !findings.is_empty() {
                bail!("{text}");
            }
            text
        }
        Command::GenModels(a) => gen_models(a.check)?,
    };
    print(&text)?;
    Ok(ExitCode::SUCCESS)
}

/// A study configuration file, or the default study.
fn study_config_or_default(path: Option<&std::path::Path>) -> Result<vfbench_study::study::StudyConfig> {
    match path {
        Some(path) => read_study_config(path),
        None => Ok(vfbench_study::study::StudyConfig::default()),
    }
}

/// `vfbench study`: the configuration (a file, the quick one or the default) with the command
/// line's overrides, run and reported.
fn study(a: args::StudyArgs) -> Result<String> {
    let mut study = match (&a.config, a.quick) {
        (Some(path), _) => read_study_config(path)?,
        (None, true) => vfbench_study::study::StudyConfig::quick(),
        (None, false) => vfbench_study::study::StudyConfig::default(),
    };
    a.size.apply(&mut study);
    study.seed = a.seed.unwrap_or(study.seed);
    if let Some(v) = a.population {
        study.trial.population = v;
    }
    let args =
        commands::study::StudyArgs { rrd: a.rrd, retry_failed: a.retry_failed, shard: a.shard, reuse: a.reuse, figures: !a.no_figures };
    commands::study::execute(&batch(a.threads)?, &study, &a.out, args)
}

/// `vfbench flexibility`: the experiment's design from the command line.
fn flexibility(a: args::FlexibilityArgs) -> Result<String> {
    use vfbench_experiments::flexibility::Design;
    let upper = |v: &[char]| v.iter().map(|c| c.to_ascii_uppercase()).collect::<Vec<char>>();
    let mut design = Design {
        participants: a.participants,
        to: upper(&a.to),
        variants: a.variants,
        literal_to: a.literal_to.as_deref().map(upper),
        base: study_config_or_default(a.config.as_deref())?,
        ..Design::default()
    };
    design.conditions = a.conditions.unwrap_or(design.conditions);
    commands::flexibility::execute(&batch(a.threads)?, &a.out, &design, a.reuse)
}

/// `vfbench train-fixture`: the trajectory fixtures towards E and F from new demonstrations.
fn train_fixture(a: &args::TrainFixtureArgs) -> Result<String> {
    let root = vfbench_sim::repo_root();
    let study = study_config_or_default(a.config.as_deref())?;
    let training = vfbench_trial::demos::Training {
        set: a.set,
        demos: a.demos.into(),
        components: a.components.into(),
        demonstrators: &study.trial,
        made_by: format!("binary revision {}", vfbench_study::provenance::Provenance::collect().binary_revision),
    };
    let mut text = String::new();
    if a.velocity_field {
        return Ok(vfbench_trial::demos::train_velocity_field(&root, 'E', &training)? + "\n");
    }
    for target in ['E', 'F'] {
        text += &vfbench_trial::demos::train(&root, target, &training)?;
        text.push('\n');
    }
    Ok(text)
}

/// `vfbench compare`: the report, and exit status 1 when any trial differs (with Table I's
/// shift against the reference's bootstrap spread).
fn compare(reference: &std::path::Path, new: &std::path::Path) -> Result<ExitCode> {
    let comparison = vfbench_report::compare::compare_studies(reference, new)?;
    print(&comparison.report(reference))?;
    if comparison.differences.is_empty() {
        print("\n")?;
        return Ok(ExitCode::SUCCESS);
    }
    let shifts = vfbench_report::compare::table_i_shifts(reference, new, 2000, 1)?;
    print(&format!("\nTable I, reference → new, with the reference's spread:\n\n{}", vfbench_report::compare::shifts_markdown(&shifts)))?;
    Ok(ExitCode::FAILURE)
}

/// `vfbench link`: the grid from the arguments, then the command.
fn link(a: args::LinkArgs) -> Result<String> {
    let mut base = study_config_or_default(a.config.as_deref())?;
    a.size.apply(&mut base);
    let grid = vfbench_experiments::link_sweep::LinkGrid {
        couplings: a.couplings.into_iter().map(Into::into).collect(),
        round_trips_s: a.round_trips_s,
        channels: a.channels,
        fixture_sides: a.fixture_sides.into_iter().map(Into::into).collect(),
    };
    let args = commands::link::LinkArgs { grid, reuse: a.reuse, figures: !a.no_figures };
    commands::link::execute(&batch(a.threads)?, &base, &a.out, args)
}

/// `vfbench link-trace`: one trial per coupling, the same seed.
fn link_trace(a: args::LinkTraceArgs) -> Result<String> {
    let config = vfbench_trial::TrialConfig::new(a.condition, a.seed);
    let couplings: Vec<vfbench_trial::link::CouplingSetting> = a.couplings.into_iter().map(Into::into).collect();
    commands::link::trace(&batch(Some(1))?, &config, a.round_trip_s, &couplings, &a.out)
}
