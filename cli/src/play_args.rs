//! `vfbench play`'s and `vfbench people`'s arguments: a person's session in a web browser, and
//! people's trials beside a simulated study.

use std::path::PathBuf;

use vfbench_trial::files::in_repository;

#[derive(clap::Args)]
pub struct PeopleArgs {
    /// A folder `vfbench play` wrote (repeat for every person).
    #[arg(long = "person", required = true)]
    pub people: Vec<PathBuf>,
    /// The simulated study to compare with (default: the committed default study).
    #[arg(long, default_value_os_t = in_repository("results/study"))]
    pub simulated: PathBuf,
    /// Where people.{md,json} go.
    #[arg(long)]
    pub out: PathBuf,
}

#[derive(clap::Args)]
pub struct PlayArgs {
    /// The person's id (1–40 letters, digits, - or _).
    #[arg(long)]
    pub person: String,
    /// Whose trials of the study the person plays (1-based: that participant's counterbalanced
    /// order and seeds).
    #[arg(long, default_value_t = 1)]
    pub participant: usize,
    /// The study folder.
    #[arg(long)]
    pub out: PathBuf,
    /// A study configuration file (`vfbench study --config`); default: the default study.
    #[arg(long)]
    pub config: Option<PathBuf>,
    /// The practice trial's condition (the paper's participants practised with the visual
    /// servoing fixture alone).
    #[arg(long, value_enum, default_value = "prob-visual-servoing")]
    pub practice: vfbench_trial::Condition,
    /// No practice trial.
    #[arg(long)]
    pub no_practice: bool,
    /// The address served; any but a loopback address requires the random token printed in the URL.
    #[arg(long, default_value = "127.0.0.1:8080")]
    pub bind: std::net::SocketAddr,
    /// Stop serving this many seconds after the session is done (default: serve until interrupted).
    #[arg(long)]
    pub exit_when_done_s: Option<f64>,
}
