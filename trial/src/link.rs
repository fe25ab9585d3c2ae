//! The trial over a communication link (`TrialSettings::link`, issue 38): the input device and
//! the remote robot exchange packets through two channels (`vfbench_controller::link`), the
//! coupling (1)–(2) is split across them, and the operator's console shows the remote as the
//! downlink last delivered it (the views travel down with the telemetry). Where the fixtures
//! are computed is `fixture_side`: `remote` (the default: on the robot's side, against the
//! remote's own state; the remote robot feels them at once, the operator through the link) or
//! `operator` (on the operator's side, against the remote's pose and twist as the downlink last
//! delivered them, with the camera's detections a downlink delay older, as the images travel
//! down with the telemetry; the input device feels them at once, the remote through the link)
//! or `operator-input` (the same, but against the input device's own pose and twist mapped into
//! the remote's frame: the fixture senses where it acts).
//! Without `link` (the default) the trial is the undelayed one, unchanged.
//!
//! Settings (`trial.link`): `profile` (a name of `vfbench_controller::link::LinkProfile`) or
//! `round_trip_s`, split evenly into the two directions; `jitter_s` (each packet's delay plus a
//! uniform draw in [0, j], per direction); `loss_rate` and `mean_burst_packets` (Gilbert–Elliott
//! bursts, Bernoulli at 1); `packet_rate_hz`; `blackouts` ([start, end) in s, both directions);
//! `coupling`: `plain` (the unstable baseline), `tdpa` (the time delay power network) or `wave`
//! (wave variables at `wave_impedance_n_s_per_m`, a tick without a fresh wave filled by
//! `wave_reconstruction`: `energy-hold`, the default, or `zero`); `predictive_display` (the
//! console shows the remote tool where the hand's command puts it, ROTEX's predictive display,
//! and the person does not wait for the round trip; false by default); `predictive_contact`
//! (with it, the shown tool stops where the board would stop it, `predictor.rs`; false by
//! default).

use nalgebra::Vector6;
use serde::{Deserialize, Serialize};
use vfbench_controller::link::{
    BilateralLink, ChannelParams, GilbertElliott, LinkCoupling, LinkProfile, PassivityController, WaveParams, WaveReconstruction,
    MAX_BLACKOUTS,
};
use vfbench_controller::manifold::Pose;
use vfbench_controller::teleop::{CouplingWrenches, FrameMap, TeleopParams};

use crate::predictor::ContactPredictor;
use crate::ranges::ConfigError;

/// The rotational wave impedance per translational one (m²): 0.6 / 40, the coupling's dampers.
pub const WAVE_ROTATION_RATIO_M2: f64 = 0.015;

/// How the delayed coupling is kept stable, as a setting.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "kebab-case")]
pub enum CouplingSetting {
    /// Nothing: the coupling over the delayed link as it is.
    Plain,
    /// The time delay power network (`vfbench_controller::link::PassivityController`).
    #[default]
    Tdpa,
    /// Wave variables (`vfbench_controller::link::WaveParams`) at `wave_impedance_n_s_per_m`.
    Wave,
}

/// How wave variables fill a tick without a fresh wave, as a setting
/// (`vfbench_controller::link::WaveReconstruction`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "kebab-case")]
pub enum WaveReconstructionSetting {
    /// A missing wave is zero.
    Zero,
    /// The newest wave held while the energy of the waves arrived pays for it.
    #[default]
    EnergyHold,
}

/// Where the fixtures are computed over a link (module docs).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "kebab-case")]
pub enum FixtureSide {
    /// On the robot's side, against the remote's own state.
    #[default]
    Remote,
    /// On the operator's side, against the remote's state as the downlink delivered it.
    Operator,
    /// On the operator's side, against the input device's own pose and twist mapped into the
    /// remote's frame (collocated: it senses where it acts), the detections a downlink delay
    /// older.
    OperatorInput,
}

/// `trial.link` (module docs).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct LinkSettings {
    /// A named profile; or none, and `round_trip_s` says the delay.
    pub profile: Option<String>,
    /// The round trip (s), when no profile is named.
    pub round_trip_s: Option<f64>,
    /// The jitter's width per direction (s).
    pub jitter_s: f64,
    /// The mean packet loss rate per direction.
    pub loss_rate: f64,
    /// The mean length of a loss burst (packets); 1 is independent (Bernoulli) loss.
    pub mean_burst_packets: f64,
    /// Packets per second in each direction.
    pub packet_rate_hz: f64,
    /// Intervals [start, end) (s) in which both directions lose every packet (at most 4).
    pub blackouts: Vec<[f64; 2]>,
    /// The coupling.
    pub coupling: CouplingSetting,
    /// With `wave`, the wave impedance b for translation (N·s/m); rotation's is b × 0.015 m²
    /// (N·m·s/rad), the ratio of the coupling's own dampers (40 N·s/m, 0.6 N·m·s/rad).
    pub wave_impedance_n_s_per_m: f64,
    /// With `wave`, how a tick without a fresh wave is filled.
    pub wave_reconstruction: WaveReconstructionSetting,
    /// Where the fixtures are computed.
    pub fixture_side: FixtureSide,
    /// A predictive display (ROTEX's, Hirzinger et al. 1993): the console shows the remote tool
    /// where the hand's command puts it now (the input device's pose mapped into the remote's
    /// frame, a kinematic model of a remote that follows its command) instead of where the
    /// downlink last showed it, and the person does not wait for the round trip between
    /// corrections. The force felt still comes through the link. Written only when on; absent
    /// it is off, whatever the settings' default (the studies made before it have none).
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub predictive_display: bool,
    /// With `predictive_display`, a display that knows contact (ROTEX's simulated the contacts
    /// too): the tool is shown at the command, stopped where the board's housings, sockets and
    /// top would stop it (`predictor.rs`), so the person sees a jam when the command runs into
    /// the board. Written only when on.
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub predictive_contact: bool,
}

impl Default for LinkSettings {
    fn default() -> Self {
        LinkSettings {
            profile: None,
            round_trip_s: None,
            jitter_s: 0.0,
            loss_rate: 0.0,
            mean_burst_packets: 1.0,
            packet_rate_hz: 1000.0,
            blackouts: Vec::new(),
            coupling: CouplingSetting::Tdpa,
            wave_impedance_n_s_per_m: 40.0,
            wave_reconstruction: WaveReconstructionSetting::default(),
            fixture_side: FixtureSide::default(),
            predictive_display: false,
            predictive_contact: false,
        }
    }
}

impl LinkSettings {
    /// The round trip the settings name (s).
    pub fn round_trip(&self) -> Result<f64, ConfigError> {
        match (&self.profile, self.round_trip_s) {
            (Some(name), None) => LinkProfile::from_name(name).map(LinkProfile::round_trip_s).ok_or_else(|| {
                let names: Vec<&str> = LinkProfile::ALL.iter().map(|p| p.name()).collect();
                ConfigError::invalid("trial.link.profile", format!("unknown profile {name:?}; the named ones are {}", names.join(", ")))
            }),
            (None, Some(rtt)) => Ok(rtt),
            _ => Err(ConfigError::invalid("trial.link", "name either a profile or round_trip_s, not both or neither".to_string())),
        }
    }

    /// One direction's channel.
    pub fn channel(&self) -> Result<ChannelParams, ConfigError> {
        let bad = |key: &str, what: String| ConfigError::invalid(format!("trial.link.{key}"), what);
        if !(self.loss_rate.is_finite() && (0.0..1.0).contains(&self.loss_rate)) {
            return Err(bad("loss_rate", format!("must be within [0, 1), got {}", self.loss_rate)));
        }
        if !(self.mean_burst_packets.is_finite() && self.mean_burst_packets >= 1.0) {
            return Err(bad("mean_burst_packets", format!("must be at least 1 packet, got {}", self.mean_burst_packets)));
        }
        if !(self.packet_rate_hz.is_finite() && (1.0..=1000.0).contains(&self.packet_rate_hz)) {
            return Err(bad("packet_rate_hz", format!("must be within [1, 1000] Hz (the loop's rate), got {}", self.packet_rate_hz)));
        }
        if !(self.wave_impedance_n_s_per_m.is_finite() && (0.1..=10_000.0).contains(&self.wave_impedance_n_s_per_m)) {
            return Err(bad(
                "wave_impedance_n_s_per_m",
                format!("must be within [0.1, 10000] N·s/m, got {}", self.wave_impedance_n_s_per_m),
            ));
        }
        if self.blackouts.len() > MAX_BLACKOUTS {
            return Err(bad("blackouts", format!("at most {MAX_BLACKOUTS} intervals, got {}", self.blackouts.len())));
        }
        let loss = if self.mean_burst_packets == 1.0 {
            GilbertElliott::bernoulli(self.loss_rate)
        } else {
            GilbertElliott::bursts(self.loss_rate, self.mean_burst_packets)
        };
        let mut blackouts = [None; MAX_BLACKOUTS];
        for (slot, [a, b]) in blackouts.iter_mut().zip(&self.blackouts) {
            *slot = Some((*a, *b));
        }
        let params = ChannelParams {
            delay_s: self.round_trip()? / 2.0,
            jitter_s: self.jitter_s,
            packet_period_s: 1.0 / self.packet_rate_hz,
            loss,
            blackouts,
        };
        params.validate().map_err(|e| ConfigError::invalid("trial.link", e.to_string()))?;
        Ok(params)
    }

    /// Every setting in its range.
    pub fn validate(&self) -> Result<(), ConfigError> {
        self.display()?;
        self.channel().map(|_| ())
    }

    /// The console's display: the predictor that knows contact where one is asked for (it is a
    /// predictive display's, so it needs `predictive_display`).
    fn display(&self) -> Result<Option<ContactPredictor>, ConfigError> {
        match (self.predictive_display, self.predictive_contact) {
            (_, false) => Ok(None),
            (true, true) => Ok(Some(ContactPredictor::new())),
            (false, true) => Err(ConfigError::invalid(
                "trial.link.predictive_contact",
                "a display that knows contact is a predictive display: set predictive_display too".to_string(),
            )),
        }
    }
}

/// What a trial over the link measured (`Metrics::link`).
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LinkMetrics {
    /// The round trip (s).
    pub round_trip_s: f64,
    /// The coupling.
    pub coupling: CouplingSetting,
    /// Where the fixtures were computed.
    #[serde(default)]
    pub fixture_side: FixtureSide,
    /// Whether the console was a predictive display.
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub predictive_display: bool,
    /// … and whether it knew contact.
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub predictive_contact: bool,
    /// The energy that entered the network at the remote port and left it there (J).
    pub remote_port_in_j: f64,
    /// … left it at the remote port (J).
    pub remote_port_out_j: f64,
    /// The energy that entered the network at the input port (J).
    pub input_port_in_j: f64,
    /// … left it at the input port (J).
    pub input_port_out_j: f64,
    /// The least the network's energy (in − out over both ports) was over the trial (J): a
    /// passive run never goes below zero.
    pub min_network_energy_j: f64,
    /// Ticks in which a passivity controller acted.
    pub controller_activations: u64,
    /// The energy the passivity controllers dissipated (J).
    pub dissipated_j: f64,
    /// The distance between the pose the operator commands (the input device, mapped) and the
    /// remote's: mean over the trial and at its end (m).
    pub drift_mean_m: f64,
    /// … at the end (m).
    pub drift_final_m: f64,
    /// Packets lost up and down (the loss model and blackouts).
    pub packets_lost: [u64; 2],
}

/// The link's stage in a trial.
pub struct TrialLink {
    link: BilateralLink,
    round_trip_s: f64,
    coupling: CouplingSetting,
    fixture_side: FixtureSide,
    predictive_display: bool,
    predictor: Option<ContactPredictor>,
    one_way_down_s: f64,
    shown_remote: Pose,
    shown_twist: Vector6<f64>,
    drift_sum_m: f64,
    drift_last_m: f64,
    ticks: u64,
}

impl TrialLink {
    /// The link of `settings`, its draws seeded by `seed`; the operator's views start at
    /// `remote_start` until the first telemetry arrives.
    pub fn new(settings: &LinkSettings, seed: u64, remote_start: Pose) -> Result<TrialLink, ConfigError> {
        let predictor = settings.display()?;
        let channel = settings.channel()?;
        let coupling = match settings.coupling {
            CouplingSetting::Plain => LinkCoupling::Plain,
            CouplingSetting::Tdpa => LinkCoupling::Tdpa(PassivityController::default()),
            CouplingSetting::Wave => {
                let b = settings.wave_impedance_n_s_per_m;
                let rotation = b * WAVE_ROTATION_RATIO_M2;
                let reconstruction = match settings.wave_reconstruction {
                    WaveReconstructionSetting::Zero => WaveReconstruction::Zero,
                    WaveReconstructionSetting::EnergyHold => WaveReconstruction::EnergyHold,
                };
                LinkCoupling::Wave(WaveParams { impedance: Vector6::new(b, b, b, rotation, rotation, rotation), reconstruction })
            }
        };
        let link = BilateralLink::new(channel, channel, coupling, seed).map_err(|e| ConfigError::invalid("trial.link", e.to_string()))?;
        Ok(TrialLink {
            link,
            round_trip_s: settings.round_trip()?,
            coupling: settings.coupling,
            fixture_side: settings.fixture_side,
            predictive_display: settings.predictive_display,
            predictor,
            one_way_down_s: channel.delay_s,
            shown_remote: remote_start,
            shown_twist: Vector6::zeros(),
            drift_sum_m: 0.0,
            drift_last_m: 0.0,
            ticks: 0,
        })
    }

    /// One tick of (1)–(2) across the link: the input side sends, the remote side computes and
    /// sends down, the input side applies what it has.
    #[allow(clippy::too_many_arguments)]
    pub fn couple(
        &mut self,
        t_s: f64,
        dt_s: f64,
        params: &TeleopParams,
        frames: &FrameMap,
        (x_ee, v_ee): (&Pose, &Vector6<f64>),
        (x_in, v_in): (&Pose, &Vector6<f64>),
        w_vf: &Vector6<f64>,
    ) -> anyhow::Result<CouplingWrenches> {
        self.link.send_up(t_s, dt_s, frames, x_in, v_in);
        let (remote, coupling) = self.link.remote_side(t_s, dt_s, params, frames, x_ee, v_ee, w_vf)?;
        let (input, shown) = self.link.input_side(t_s, dt_s, params, frames, v_in);
        if let Some((pose, twist)) = shown {
            self.shown_remote = pose;
            self.shown_twist = twist;
        }
        self.drift_last_m = (frames.input_pose_in_remote(x_in).position - x_ee.position).norm();
        self.drift_sum_m += self.drift_last_m;
        self.ticks += 1;
        Ok(CouplingWrenches { remote, input, coupling })
    }

    /// The remote's pose as the operator's console shows it (delayed by the downlink).
    pub fn shown_remote(&self) -> &Pose {
        &self.shown_remote
    }

    /// The remote's pose as the operator's console shows it: as the downlink delivered it, or
    /// with a predictive display where the hand's command `x_in` (the input device's pose) puts
    /// it now.
    pub fn console_remote(&self, frames: &FrameMap, x_in: &Pose) -> Pose {
        if !self.predictive_display {
            return self.shown_remote;
        }
        let command = frames.input_pose_in_remote(x_in);
        match &self.predictor {
            Some(predictor) => predictor.shown(&command),
            None => command,
        }
    }

    /// The remote's twist as the downlink last delivered it (zero before the first packet).
    pub fn shown_twist(&self) -> &Vector6<f64> {
        &self.shown_twist
    }

    /// The channel's energy so far (J): in − out at both ports.
    pub fn network_energy_j(&self) -> f64 {
        let tally = self.link.tally();
        tally.remote_port.net_in_j() + tally.input_port.net_in_j()
    }

    /// Where the fixtures are computed.
    pub fn fixture_side(&self) -> FixtureSide {
        self.fixture_side
    }

    /// The downlink's constant delay (s): how much older the camera's detections are on the
    /// operator's side.
    pub fn one_way_down_s(&self) -> f64 {
        self.one_way_down_s
    }

    /// The trial's link metrics so far.
    pub fn metrics(&self) -> LinkMetrics {
        let tally = self.link.tally();
        let (up, down) = self.link.counts();
        LinkMetrics {
            round_trip_s: self.round_trip_s,
            coupling: self.coupling,
            fixture_side: self.fixture_side,
            predictive_display: self.predictive_display,
            predictive_contact: self.predictor.is_some(),
            remote_port_in_j: tally.remote_port.in_j,
            remote_port_out_j: tally.remote_port.out_j,
            input_port_in_j: tally.input_port.in_j,
            input_port_out_j: tally.input_port.out_j,
            min_network_energy_j: tally.min_network_energy_j,
            controller_activations: tally.controller_activations,
            dissipated_j: tally.dissipated_j,
            drift_mean_m: if self.ticks > 0 { self.drift_sum_m / self.ticks as f64 } else { 0.0 },
            drift_final_m: self.drift_last_m,
            packets_lost: [up.lost, down.lost],
        }
    }
}
