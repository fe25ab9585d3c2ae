//! `vfbench trial`'s arguments: one trial with the command line's settings, or one trial of a
//! study again with the study's.

use std::path::PathBuf;

use anyhow::Result;

use crate::parse::{parse_population, parse_positive_s};

#[derive(clap::Args)]
pub struct TrialArgs {
    #[arg(long, value_enum, required_unless_present = "from_study")]
    pub condition: Option<vfbench_trial::Condition>,
    /// Run trial --id of this study folder again, with the study's settings and seeds (its
    /// study.json): the record's metrics again, now traceable or recorded. Only --id, --trace,
    /// --rrd, --rrd-until-s and --with-costs go with it.
    #[arg(long, requires = "id", conflicts_with_all = [
        "condition", "seed", "lens_covered", "switch_to", "switch_at_s", "time_limit_s", "fitts_b_s_per_bit",
        "participant_seed", "population", "switch_on_arrival", "operator_perception", "operator_motor",
        "start_spread_m", "trajectory_fixture_set", "link"
    ])]
    pub from_study: Option<PathBuf>,
    /// The trial's id in the study (its trials.csv's `id`, e.g. p02-prob-multi-modal-r1).
    #[arg(long, requires = "from_study")]
    pub id: Option<String>,
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Cover the lens (every frame black).
    #[arg(long)]
    pub lens_covered: bool,
    /// Switch the operator's target to this connector at --switch-at-s seconds.
    #[arg(long)]
    pub switch_to: Option<char>,
    #[arg(long = "switch-at-s", visible_alias = "switch-at", default_value_t = 8.0)]
    pub switch_at_s: f64,
    /// Log the state every 0.25 s of simulated time to stderr.
    #[arg(long)]
    pub trace: bool,
    /// End the trial after this many simulated seconds.
    #[arg(long = "time-limit-s", visible_alias = "time-limit", default_value_t = 90.0)]
    pub time_limit_s: f64,
    /// Also print the wall-clock costs (they vary between runs; the metrics do not).
    #[arg(long)]
    pub with_costs: bool,
    /// Override the operator calibration's Fitts slope (s/bit).
    #[arg(long = "fitts-b-s-per-bit", visible_alias = "fitts-b")]
    pub fitts_b_s_per_bit: Option<f64>,
    /// Record the trial for the rerun viewer (`rerun FILE`).
    #[arg(long)]
    pub rrd: Option<PathBuf>,
    /// End the recording at this simulated time (s; the trial runs on): the viewer, which
    /// follows the data's end, opens at this moment (e.g. for a screenshot).
    #[arg(long, requires = "rrd", value_parser = parse_positive_s)]
    pub rrd_until_s: Option<f64>,
    /// The participant's seed (a study's trials.csv lists it; with --seed this reruns one
    /// trial of a study with default settings).
    #[arg(long)]
    pub participant_seed: Option<u64>,
    /// The operator population the participant is drawn from.
    #[arg(long, value_parser = parse_population)]
    pub population: Option<vfbench_trial::operator::Population>,
    /// Switch when the operator first arrives above the target at or after --switch-at-s
    /// (a change of mind near the board) rather than at that time.
    #[arg(long)]
    pub switch_on_arrival: bool,
    /// How the operator perceives: console-views (operator v3, the default: readings of the
    /// console's views) or error-model (operator v2, retired).
    #[arg(long, value_enum)]
    pub operator_perception: Option<vfbench_trial::operator::PerceptionMode>,
    /// Which Fitts' law the operator moves by: literature (operator v3, the default: MacKenzie &
    /// Ware 1993 with the console's lag) or fitted-fitts (operator v2: the calibrated slope).
    #[arg(long, value_enum)]
    pub operator_motor: Option<vfbench_trial::operator::MotorModel>,
    /// Randomised start: the start moved by a point drawn uniformly in a disc of this radius
    /// (m; from the trial seed).
    #[arg(long)]
    pub start_spread_m: Option<f64>,
    /// The trained trajectory fixture set the design uses (0: models/fixtures/, k:
    /// models/fixtures/sets/k/; `vfbench train-fixture --set k`).
    #[arg(long)]
    pub trajectory_fixture_set: Option<u32>,
    /// Run the trial over a communication link (`trial.link`, trial/src/link.rs): a JSON object
    /// such as '{"profile": "geo-relay", "coupling": "tdpa"}' or '{"round_trip_s": 0.3,
    /// "jitter_s": 0.01, "loss_rate": 0.02, "coupling": "plain"}'.
    #[arg(long, value_parser = parse_link)]
    pub link: Option<vfbench_trial::link::LinkSettings>,
}

fn parse_link(text: &str) -> Result<vfbench_trial::link::LinkSettings, String> {
    let link: vfbench_trial::link::LinkSettings = serde_json::from_str(text).map_err(|e| format!("--link: {e}"))?;
    link.validate().map_err(|e| e.to_string())?;
    Ok(link)
}

impl TrialArgs {
    /// The trial's configuration, what is kept of it, and whether the record shows the stage
    /// costs.
    pub fn config(self) -> Result<(vfbench_trial::TrialConfig, vfbench_trial::Outputs, bool)> {
        let outputs = vfbench_trial::Outputs { trace: self.trace, rrd_path: self.rrd, rrd_until_s: self.rrd_until_s, ..Default::default() };
        let condition = match (&self.from_study, &self.id, self.condition) {
            (Some(folder), Some(id), _) => return Ok((vfbench_study::study::trial_of_study(folder, id)?, outputs, self.with_costs)),
            (_, _, Some(condition)) => condition,
            // clap requires one or the other.
            _ => anyhow::bail!("--condition or --from-study with --id is needed"),
        };
        let mut config = vfbench_trial::TrialConfig::new(condition, self.seed);
        config.participant_seed = self.participant_seed;
        let s = &mut config.settings;
        if let Some(v) = self.fitts_b_s_per_bit {
            s.calibration.fitts_b_s_per_bit = v;
        }
        s.lens_covered = self.lens_covered;
        s.time_limit_s = self.time_limit_s;
        s.switch_to = self.switch_to.map(|c| (self.switch_at_s, c.to_ascii_uppercase()));
        if self.switch_on_arrival {
            s.switch_trigger = vfbench_trial::config::SwitchTrigger::Arrival;
        }
        if let Some(v) = self.population {
            s.population = v;
        }
        s.operator_perception = self.operator_perception.unwrap_or(s.operator_perception);
        s.operator_motor = self.operator_motor.unwrap_or(s.operator_motor);
        s.start_spread_m = self.start_spread_m.unwrap_or(s.start_spread_m);
        s.trajectory_fixture_set = self.trajectory_fixture_set.unwrap_or(s.trajectory_fixture_set);
        s.link = self.link;
        Ok((config, outputs, self.with_costs))
    }
}
