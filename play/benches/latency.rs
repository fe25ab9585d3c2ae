//! `vfbench play`'s latency and real-time error, measured through its WebSocket as a page sees
//! them (`cargo bench -p vfbench-play --bench latency -- [OUT]`, OUT default results/play):
//!
//! - **key to frame**: from sending an input message (a key pressed, x at full deflection) with
//!   the tool at rest (two consecutive CAM1 frames alike) to the first streamed CAM1 frame that
//!   differs from the last one before it (more than 0.5 % of its pixels by more than 8 levels in
//!   a channel), 20 times, alternating directions, each press at another phase of the frame
//!   period; the no-fixture condition, so that nothing but the key moves the tool;
//! - **real-time error**: over a 60 s trial, the console's wall time of the trial against the
//!   trial's clock in every state the page receives (both from the server: the page's own
//!   queueing is not in it), and the console's count of lag it dropped.
//!
//! Writes OUT/latency.md and OUT/latency.json.

// A test or benchmark: its failure is its panic.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use std::fmt::Write as _;
use std::time::{Duration, Instant};

use futures_util::{SinkExt, StreamExt};
use serde_json::{json, Value};

use tokio_tungstenite::tungstenite::Message;
use vfbench_play::session::SessionConfig;
use vfbench_play::PlayOptions;
use vfbench_study::study::StudyConfig;
use vfbench_trial::Condition;

type Socket = tokio_tungstenite::WebSocketStream<tokio_tungstenite::MaybeTlsStream<tokio::net::TcpStream>>;

const PRESSES: usize = 20;
const TRIAL_S: f64 = 60.0;

enum Seen {
    State(Value),
    Cam1(Vec<u8>),
}

async fn next(ws: &mut Socket) -> Seen {
    loop {
        match tokio::time::timeout(Duration::from_secs(20), ws.next()).await.unwrap().unwrap().unwrap() {
            Message::Text(t) => {
                let v: Value = serde_json::from_str(&t).unwrap();
                if v["type"] == "state" {
                    return Seen::State(v);
                }
            }
            Message::Binary(b) if b[0] == 0 => return Seen::Cam1(b[5..].to_vec()),
            _ => {}
        }
    }
}

async fn next_frame(ws: &mut Socket) -> Vec<u8> {
    loop {
        if let Seen::Cam1(f) = next(ws).await {
            return f;
        }
    }
}

/// Whether more than 0.5 % of the pixels differ by more than 8 levels in a channel.
fn differs(a: &[u8], b: &[u8]) -> bool {
    let changed = a.chunks(3).zip(b.chunks(3)).filter(|(p, q)| p.iter().zip(q.iter()).any(|(x, y)| x.abs_diff(*y) > 8)).count();
    changed * 200 > a.len() / 3
}

async fn input(ws: &mut Socket, x: f64) {
    let text = json!({"type": "input", "axes": [x, 0, 0, 0, 0, 0]}).to_string();
    ws.send(Message::Text(text.into())).await.unwrap();
}

/// Reads messages for `d`, keeping the states' real-time error (wall − clock, from the console).
async fn read_for(ws: &mut Socket, d: Duration, errors: &mut Vec<f64>) {
    let until = tokio::time::Instant::now() + d;
    while let Ok(seen) = tokio::time::timeout_at(until, next(ws)).await {
        if let Seen::State(v) = seen {
            errors.push(v["wall_s"].as_f64().unwrap() - v["t_s"].as_f64().unwrap());
        }
    }
}

/// The tool at rest: two consecutive CAM1 frames alike; returns the second.
async fn at_rest(ws: &mut Socket, errors: &mut Vec<f64>) -> Vec<u8> {
    let mut last = next_frame(ws).await;
    loop {
        match next(ws).await {
            Seen::Cam1(f) if !differs(&f, &last) => return f,
            Seen::Cam1(f) => last = f,
            Seen::State(v) => errors.push(v["wall_s"].as_f64().unwrap() - v["t_s"].as_f64().unwrap()),
        }
    }
}

async fn measure(url: &str) -> (Vec<f64>, Vec<f64>, f64) {
    let (mut ws, _) = tokio_tungstenite::connect_async(url).await.unwrap();
    ws.send(Message::Text(r#"{"type":"start"}"#.into())).await.unwrap();
    let mut errors = Vec::new();
    read_for(&mut ws, Duration::from_secs(2), &mut errors).await;
    let mut latencies = Vec::new();
    for k in 0..PRESSES {
        let rest = at_rest(&mut ws, &mut errors).await;
        // The press at a phase of the frame period spread over the presses (k/20 of 33 ms after
        // a frame arrived), as a person's key press falls anywhere between two frames.
        read_for(&mut ws, Duration::from_secs_f64(k as f64 / PRESSES as f64 / 30.0), &mut errors).await;
        let pressed = Instant::now();
        input(&mut ws, if k % 2 == 0 { 1.0 } else { -1.0 }).await;
        loop {
            match next(&mut ws).await {
                Seen::Cam1(f) if differs(&f, &rest) => break,
                Seen::State(v) => errors.push(v["wall_s"].as_f64().unwrap() - v["t_s"].as_f64().unwrap()),
                Seen::Cam1(_) => {}
            }
            assert!(pressed.elapsed() < Duration::from_secs(2), "no frame showed the key press within 2 s");
        }
        latencies.push(pressed.elapsed().as_secs_f64());
        read_for(&mut ws, Duration::from_millis(200), &mut errors).await;
        input(&mut ws, 0.0).await;
        read_for(&mut ws, Duration::from_millis(300), &mut errors).await;
    }
    let mut dropped = 0.0;
    loop {
        if let Seen::State(v) = next(&mut ws).await {
            if v["running"] == false {
                break;
            }
            errors.push(v["wall_s"].as_f64().unwrap() - v["t_s"].as_f64().unwrap());
            dropped = v["dropped_lag_s"].as_f64().unwrap();
        }
    }
    (latencies, errors, dropped)
}

fn quantile(sorted: &[f64], q: f64) -> f64 {
    sorted[((sorted.len() - 1) as f64 * q).round() as usize]
}

fn main() {
    let out =
        std::env::args().skip(1).find(|a| !a.starts_with('-')).map_or_else(|| vfbench_sim::repo_root().join("results/play"), Into::into);
    let folder = std::env::temp_dir().join(format!("vfbench-play-latency-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&folder);
    let mut study =
        StudyConfig { participants: 1, trials_per_condition: 1, conditions: vec![Condition::NoFixture], ..StudyConfig::default() };
    study.floor.clear();
    study.trial.time_limit_s = TRIAL_S;
    let config = SessionConfig {
        person_id: "bench".into(),
        participant: 1,
        study,
        practice: None,
        out: folder.clone(),
        command: "latency bench".into(),
    };
    let (tx, rx) = std::sync::mpsc::channel();
    let options = PlayOptions { bind: "127.0.0.1:0".parse().unwrap(), exit_when_done_after: None };
    std::thread::spawn(move || vfbench_play::play(config, &options, |url| tx.send(url.to_string()).unwrap()));
    let url = rx.recv_timeout(Duration::from_secs(60)).unwrap().replace("http://", "ws://") + "ws";
    let runtime = tokio::runtime::Builder::new_current_thread().enable_all().build().unwrap();
    let (mut latencies, errors, dropped) = runtime.block_on(measure(&url));
    latencies.sort_by(f64::total_cmp);
    let worst = errors.iter().fold(0.0_f64, |a, e| a.max(e.abs()));
    let last = *errors.last().unwrap();
    let rev = vfbench_study::provenance::Provenance::collect();
    let ms = |s: f64| s * 1e3;
    let mut md = String::new();
    writeln!(md, "# `vfbench play`: key-to-frame latency and real-time error\n").unwrap();
    writeln!(
        md,
        "Command: `cargo bench -p vfbench-play --bench latency` — revision `{}`{} — {} — this machine (2 cores). Through the WebSocket, as the page sees it (play/benches/latency.rs).\n",
        rev.git_revision,
        if rev.git_dirty { " (dirty)" } else { "" },
        rev.date_utc
    )
    .unwrap();
    writeln!(md, "| measure | value |\n|---|---:|").unwrap();
    writeln!(md, "| key to the first CAM1 frame that shows it, median of {PRESSES} (ms) | {:.1} |", ms(quantile(&latencies, 0.5))).unwrap();
    writeln!(md, "| … 10th and 90th percentile (ms) | {:.1}, {:.1} |", ms(quantile(&latencies, 0.1)), ms(quantile(&latencies, 0.9)))
        .unwrap();
    writeln!(md, "| … largest (ms) | {:.1} |", ms(*latencies.last().unwrap())).unwrap();
    writeln!(md, "| the trial's wall time − its clock, largest over {TRIAL_S:.0} s, {} states (ms) | {:.1} |", errors.len(), ms(worst))
        .unwrap();
    writeln!(md, "| … at the trial's end (ms) | {:.1} |", ms(last)).unwrap();
    writeln!(md, "| lag the console dropped (more than 200 ms behind at once; s) | {dropped:.3} |").unwrap();
    writeln!(
        md,
        "\nThe views are streamed at 30 Hz of the trial's clock, so a key press waits up to 33 ms for the next frame, and the first frames after it may not yet show the tool moved by the threshold: the hand's spring sets the handle in motion from rest (its set-point moves at 40 mm/s). The message's way in and the frame's way out are a small part."
    )
    .unwrap();
    let json = json!({
        "revision": rev.git_revision, "dirty": rev.git_dirty, "date_utc": rev.date_utc,
        "key_to_frame_s": latencies, "realtime_error_worst_s": worst, "realtime_error_end_s": last,
        "states": errors.len(), "dropped_lag_s": dropped, "trial_s": TRIAL_S,
    });
    std::fs::create_dir_all(&out).unwrap();
    std::fs::write(out.join("latency.md"), &md).unwrap();
    std::fs::write(out.join("latency.json"), serde_json::to_string_pretty(&json).unwrap() + "\n").unwrap();
    print!("{md}");
    let _ = std::fs::remove_dir_all(&folder);
}
