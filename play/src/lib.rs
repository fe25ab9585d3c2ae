//! vfbench-play: the study played by a person in a web browser (`vfbench play`), on the same
//! scenes, conditions and records as the simulated participants.
//!
//! | what | module |
//! |---|---|
//! | the person's session: the participant's trials in order, practice, TLX and SUS, the records | [`session`] |
//! | the console's loop: trials in wall-clock time, the page's input, the views at the camera rate | [`console`] |
//! | the page's messages, parsed and bounded | [`message`] |
//! | the web server: the page and its WebSocket, loopback or a token | [`server`] |
//! | the page itself (views, felt force, clock, keyboard and gamepad, questionnaires) | `page/index.html` |
//!
//! The person's device and how it moves the hand are `vfbench_trial::person`; the
//! questionnaires' scoring is `vfbench_study::questionnaire`.

pub mod console;
pub mod message;
pub mod server;
pub mod session;

use std::net::SocketAddr;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::Arc;
use std::time::Duration;

use anyhow::{Context, Result};

/// How `vfbench play` runs.
#[derive(Debug, Clone)]
pub struct PlayOptions {
    /// The address to serve on (127.0.0.1 by default; another requires the printed token).
    pub bind: SocketAddr,
    /// Stop serving this long after the session is done (None: serve until interrupted).
    pub exit_when_done_after: Option<Duration>,
}

/// Serves the session until it is done (and `exit_when_done_after` has passed) or the process is
/// interrupted; returns the address served and the study folder's path.
pub fn play(config: session::SessionConfig, options: &PlayOptions, on_ready: impl FnOnce(&str)) -> Result<()> {
    let root = vfbench_sim::repo_root();
    let sets = vfbench_trial::fixture_sets::FixtureSets::load(&root)?;
    let session = session::Session::open(config)?;
    let (commands_tx, commands_rx) = std::sync::mpsc::channel();
    let (state_tx, state_rx) = tokio::sync::watch::channel(String::new());
    let (frames_tx, frames_rx) = tokio::sync::watch::channel(Arc::new(Vec::new()));
    let connected = Arc::new(AtomicUsize::new(0));
    let stop = Arc::new(AtomicBool::new(false));
    let outbox = console::Outbox { state: state_tx, frames: frames_tx, connected: connected.clone(), stop: stop.clone() };
    let runtime =
        tokio::runtime::Builder::new_multi_thread().worker_threads(1).enable_all().build().context("starting the server's runtime")?;
    let (listener, token) = runtime.block_on(server::bind(options.bind))?;
    let addr = listener.local_addr()?;
    let url = match &token {
        Some(t) => format!("http://{addr}/?token={t}"),
        None => format!("http://{addr}/"),
    };
    let shared = server::Shared { token, commands: commands_tx, state: state_rx.clone(), frames: frames_rx, connected };
    let app = server::router(shared);
    let wait = options.exit_when_done_after;
    let server = runtime.spawn(async move { axum::serve(listener, app).await });
    on_ready(&url);
    let watcher = stop.clone();
    let done_watch = runtime.spawn(async move {
        let mut state = state_rx;
        loop {
            if state.changed().await.is_err() {
                return;
            }
            let done = state.borrow_and_update().contains("\"step\":\"done\"");
            if let (true, Some(after)) = (done, wait) {
                tokio::time::sleep(after).await;
                watcher.store(true, Ordering::SeqCst);
                return;
            }
        }
    });
    let (sets, outbox) = (&sets, &outbox);
    let result = std::thread::scope(|scope| {
        let console = scope.spawn(move || console::run(session, sets, &commands_rx, outbox));
        let r = console.join();
        stop.store(true, Ordering::SeqCst);
        r
    });
    done_watch.abort();
    server.abort();
    match result {
        Ok(r) => r,
        Err(_) => anyhow::bail!("the console's loop panicked"),
    }
}
