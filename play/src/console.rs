//! The console's loop: the session's trials run in wall-clock time, one tick per simulated
//! millisecond, the page's input applied as it arrives, the views and the state published at
//! the camera rate.
//!
//! Pacing: each pass adds the wall time since the last to a budget and runs as many ticks as the
//! budget holds (at most [`MAX_CATCH_UP_TICKS`]; a longer lag is dropped and counted in the
//! real-time error). While no page is connected the budget does not grow: a closed tab pauses
//! the trial and a reconnect resumes it where it stopped.

use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::mpsc::Receiver;
use std::sync::Arc;
use std::time::{Duration, Instant};

use anyhow::Result;
use serde::Serialize;
use tokio::sync::watch;
use vfbench_trial::episode::Episode;
use vfbench_trial::fixture_sets::FixtureSets;
use vfbench_trial::judge::End;
use vfbench_trial::Outputs;

use crate::message::Command;
use crate::session::{Session, Step};

/// The views' size (px).
pub const VIEW_SIZE_PX: (u32, u32) = (320, 240);
/// The views the page shows: CAM1 (in the hand) and CAM2 (the scene, the paper's Fig. 7).
pub const VIEWS: [&str; 2] = ["cam1", "cam2"];
/// The state is published at most this often (50 Hz), and at once when the step changes.
pub const STATE_PERIOD: Duration = Duration::from_millis(20);
/// One tick of the trial's clock (s): the scene's MuJoCo timestep, the loop's 1 kHz.
pub const TICK_S: f64 = 1e-3;
/// The most ticks one pass catches up (200 ms of simulated time).
pub const MAX_CATCH_UP_TICKS: u64 = 200;

/// What the console publishes for the page.
pub struct Outbox {
    /// The state, as JSON text (the latest wins: a slow page skips states, never lags).
    pub state: watch::Sender<String>,
    /// The latest frame of each view: [view index, width (u16 LE), height (u16 LE), RGB…].
    pub frames: watch::Sender<Arc<Vec<u8>>>,
    /// Pages connected now; none pauses the trial.
    pub connected: Arc<AtomicUsize>,
    /// Set to stop the loop.
    pub stop: Arc<AtomicBool>,
}

/// The state the page shows.
#[derive(Debug, Clone, Serialize, Default)]
pub struct State {
    /// `state` (the page tells it from a `refused` reply).
    #[serde(rename = "type")]
    pub kind: &'static str,
    /// `practice`, `trial`, `tlx`, `sus` or `done`.
    pub step: &'static str,
    /// Practice trials played so far.
    pub practices: usize,
    /// The planned trial's number (1-based) and the plan's length.
    pub trial: usize,
    /// …
    pub trials: usize,
    /// The condition played (its report name), or empty.
    pub condition: String,
    /// The connector to insert into (the paper's F, front left; a timed switch of the trial's
    /// settings changes it while the trial runs), or empty.
    pub target: String,
    /// Whether a trial runs now (else the page offers to start one, or the questionnaire).
    pub running: bool,
    /// Whether it is paused (no page connected).
    pub paused: bool,
    /// The trial's clock and limit (s).
    pub t_s: f64,
    /// …
    pub time_limit_s: f64,
    /// The force and torque the handle renders (N, N·m): what the person would feel.
    pub felt_force_n: [f64; 3],
    /// …
    pub felt_torque_n_m: [f64; 3],
    /// The fixture force on the remote (N): the fixture state the paper's users saw.
    pub fixture_force_n: [f64; 3],
    /// The contact force between plug and board (N).
    pub contact_force_n: f64,
    /// How the last trial ended (`inserted`, `timeout`, …), or empty.
    pub last_end: String,
    /// The wall time the trial has run while a page was connected (s): against `t_s`, the
    /// loop's real-time error.
    pub wall_s: f64,
    /// The lag of simulated behind wall time the loop dropped in this trial, summed (what was
    /// more than [`MAX_CATCH_UP_TICKS`] behind at once; s).
    pub dropped_lag_s: f64,
    /// Why the last message was refused, or empty.
    pub refused: String,
}

/// A trial running now.
struct Live<'f> {
    episode: Episode<'f>,
    step: Step,
    budget_s: f64,
    wall_s: f64,
    next_frame_s: f64,
    dropped_lag_s: f64,
}

/// Runs the session until it is done and the loop is told to stop.
pub fn run(mut session: Session, sets: &FixtureSets, commands: &Receiver<Command>, out: &Outbox) -> Result<()> {
    let mut live: Option<Live<'_>> = None;
    let mut state = State { kind: "state", ..State::default() };
    let mut last = Instant::now();
    let (mut last_key, mut last_sent) = (("", 0, false, false, 0, 0), last);
    while !out.stop.load(Ordering::SeqCst) {
        for command in commands.try_iter() {
            apply(command, &mut session, &mut live, sets, &mut state)?;
        }
        let now = Instant::now();
        let wall_s = now.duration_since(last).as_secs_f64();
        last = now;
        state.paused = out.connected.load(Ordering::SeqCst) == 0;
        if let Some(l) = live.as_mut() {
            if !state.paused {
                l.budget_s += wall_s;
                l.wall_s += wall_s;
            }
            if let Some(end) = advance(l, out, &mut state)? {
                if let Some(done) = live.take() {
                    state.last_end = end.to_string();
                    let step = done.step;
                    session.finish_trial(step, done.episode.finish(end)?)?;
                }
            }
        }
        describe(&session, live.as_ref(), &mut state);
        // The state at most every STATE_PERIOD, at once when the step changes.
        let key = (state.step, state.trial, state.running, state.paused, state.practices, state.refused.len());
        if key != last_key || now.duration_since(last_sent) >= STATE_PERIOD {
            out.state.send_replace(serde_json::to_string(&state)?);
            (last_key, last_sent) = (key, now);
        }
        std::thread::sleep(Duration::from_millis(1));
    }
    Ok(())
}

/// Runs the ticks the budget holds; renders the views at the camera rate.
fn advance(l: &mut Live<'_>, out: &Outbox, state: &mut State) -> Result<Option<End>> {
    let mut ticks = (l.budget_s / TICK_S).floor() as u64;
    if ticks > MAX_CATCH_UP_TICKS {
        l.dropped_lag_s += l.budget_s - MAX_CATCH_UP_TICKS as f64 * TICK_S;
        ticks = MAX_CATCH_UP_TICKS;
        l.budget_s = ticks as f64 * TICK_S;
    }
    l.budget_s -= ticks as f64 * TICK_S;
    let end = l.episode.advance(ticks)?;
    let view = l.episode.view();
    state.t_s = view.t_s;
    state.target = l.episode.target().to_string();
    state.felt_force_n = view.felt_force_n;
    state.felt_torque_n_m = view.felt_torque_n_m;
    state.fixture_force_n = view.fixture_force_n;
    state.contact_force_n = view.contact_force_n;
    state.dropped_lag_s = l.dropped_lag_s;
    state.wall_s = l.wall_s;
    if end.is_none() && view.t_s >= l.next_frame_s {
        l.next_frame_s = view.t_s + 1.0 / FRAME_RATE_HZ;
        for (index, camera) in VIEWS.iter().enumerate() {
            let image = l.episode.render(camera, VIEW_SIZE_PX.0, VIEW_SIZE_PX.1)?;
            out.frames.send_replace(Arc::new(frame_message(index as u8, &image)));
        }
    }
    Ok(end)
}

/// The views' frame rate (Hz): CAM1's rate in the study (`trial.camera_rate_hz`' default).
pub const FRAME_RATE_HZ: f64 = 30.0;

/// A view's binary message: its index, width and height (u16, little-endian), the RGB pixels.
pub fn frame_message(view: u8, image: &vfbench_trial::steering::RgbImage) -> Vec<u8> {
    let mut bytes = Vec::with_capacity(5 + image.rgb.len());
    bytes.push(view);
    bytes.extend_from_slice(&(image.width as u16).to_le_bytes());
    bytes.extend_from_slice(&(image.height as u16).to_le_bytes());
    bytes.extend_from_slice(&image.rgb);
    bytes
}

/// Acts on one command of the page; one that does not fit the step is refused in the state.
fn apply<'f>(command: Command, session: &mut Session, live: &mut Option<Live<'f>>, sets: &'f FixtureSets, state: &mut State) -> Result<()> {
    let refuse = |state: &mut State, why: &str| {
        log::warn!("refused: {why}");
        state.refused = why.to_string();
    };
    match command {
        Command::Input(input) => match live.as_mut() {
            Some(l) => l.episode.set_device_input(input),
            None => refuse(state, "input while no trial runs"),
        },
        Command::Start if live.is_none() => {
            let step = session.step();
            match session.trial_at(step) {
                Some(config) => {
                    let fixtures = sets.get(config.settings.trajectory_fixture_set)?;
                    let mut episode = Episode::new(&config, fixtures, &Outputs::default())?;
                    episode.drive_by_person();
                    *live = Some(Live { episode, step, budget_s: 0.0, wall_s: 0.0, next_frame_s: 0.0, dropped_lag_s: 0.0 });
                    state.last_end.clear();
                }
                None => refuse(state, "no trial to start now"),
            }
        }
        Command::Start => refuse(state, "a trial runs already"),
        Command::GiveUp => match live.take() {
            Some(l) => {
                state.last_end = End::PersonGaveUp.to_string();
                session.finish_trial(l.step, l.episode.finish(End::PersonGaveUp)?)?;
            }
            None => refuse(state, "no trial to give up"),
        },
        Command::EndPractice if live.is_none() => {
            if let Err(e) = session.end_practice() {
                refuse(state, &e.to_string());
            }
        }
        Command::EndPractice => refuse(state, "a trial runs"),
        Command::Tlx(tlx) => {
            if let Err(e) = session.answer_tlx(tlx) {
                refuse(state, &e.to_string());
            }
        }
        Command::Sus(sus) => {
            if let Err(e) = session.answer_sus(sus) {
                refuse(state, &e.to_string());
            }
        }
    }
    Ok(())
}

/// The step, trial and condition in the state.
fn describe(session: &Session, live: Option<&Live<'_>>, state: &mut State) {
    let step = live.map_or_else(|| session.step(), |l| l.step);
    state.running = live.is_some();
    state.trials = session.plan().len();
    state.practices = session.practices();
    let (name, index) = match step {
        Step::Practice => ("practice", None),
        Step::Trial(i) => ("trial", Some(i)),
        Step::Tlx(i) => ("tlx", Some(i)),
        Step::Sus(i) => ("sus", Some(i)),
        Step::Done => ("done", None),
    };
    state.step = name;
    state.trial = index.map_or(0, |i| i + 1);
    let config = session.trial_at(step);
    state.condition = config.as_ref().map_or_else(String::new, |c| c.condition.name().to_string());
    state.time_limit_s = config.as_ref().map_or(0.0, |c| c.settings.time_limit_s);
    if live.is_none() {
        state.target = config.map_or_else(String::new, |c| c.settings.target.to_string());
    }
}
