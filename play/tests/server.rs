//! `vfbench play`'s server end to end, with a WebSocket client in place of the page: the views
//! and the state stream; bad messages (unknown type, NaN, out-of-range axes, a binary frame, a
//! huge message) are refused and the trial goes on; a disconnect in the middle of a trial pauses
//! it and a reconnect resumes it where it stopped; the questionnaires follow the trials, and the
//! study folder then holds every record with the person's answers.

// A test or benchmark: its failure is its panic.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use std::time::{Duration, Instant};

use futures_util::{SinkExt, StreamExt};
use serde_json::Value;
use tokio_tungstenite::tungstenite::Message;
use vfbench_play::session::SessionConfig;
use vfbench_play::PlayOptions;
use vfbench_study::study::{read_records, StudyConfig};
use vfbench_trial::Condition;

type Socket = tokio_tungstenite::WebSocketStream<tokio_tungstenite::MaybeTlsStream<tokio::net::TcpStream>>;

/// A study of one participant, two conditions, one trial each, 20 s limit.
fn small_study() -> StudyConfig {
    let mut s = StudyConfig {
        participants: 1,
        trials_per_condition: 1,
        conditions: vec![Condition::ProbMultiModal, Condition::NoFixture],
        ..StudyConfig::default()
    };
    s.floor.clear();
    s.trial.time_limit_s = 20.0;
    s
}

/// The next state message, skipping frames (counted in `frames`) and replies (kept in `replies`).
async fn next_state(ws: &mut Socket, frames: &mut usize, replies: &mut Vec<String>) -> Value {
    loop {
        let message =
            tokio::time::timeout(Duration::from_secs(20), ws.next()).await.expect("a message within 20 s").expect("open").expect("ok");
        match message {
            Message::Text(text) => {
                let v: Value = serde_json::from_str(&text).unwrap();
                if v["type"] == "state" {
                    return v;
                }
                replies.push(v["why"].as_str().unwrap_or_default().to_string());
            }
            Message::Binary(bytes) => {
                assert!(bytes[0] <= 1, "a view index");
                let (w, h) = (u16::from_le_bytes([bytes[1], bytes[2]]) as usize, u16::from_le_bytes([bytes[3], bytes[4]]) as usize);
                assert_eq!((w, h), (320, 240));
                assert_eq!(bytes.len(), 5 + w * h * 3);
                *frames += 1;
            }
            _ => {}
        }
    }
}

/// States until `pred` holds.
async fn until(ws: &mut Socket, frames: &mut usize, replies: &mut Vec<String>, pred: impl Fn(&Value) -> bool) -> Value {
    let start = Instant::now();
    loop {
        let v = next_state(ws, frames, replies).await;
        if pred(&v) {
            return v;
        }
        assert!(start.elapsed() < Duration::from_secs(30), "waited 30 s for a state; last {v}");
    }
}

async fn send(ws: &mut Socket, text: &str) {
    ws.send(Message::Text(text.into())).await.unwrap();
}

#[test]
fn a_session_over_the_socket_keeps_every_trial_and_answer() {
    let out = std::env::temp_dir().join(format!("vfbench-play-test-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&out);
    let config = SessionConfig {
        person_id: "tester-1".into(),
        participant: 1,
        study: small_study(),
        practice: None,
        out: out.clone(),
        command: "vfbench play (test)".into(),
    };
    let (url_tx, url_rx) = std::sync::mpsc::channel();
    let options = PlayOptions { bind: "127.0.0.1:0".parse().unwrap(), exit_when_done_after: Some(Duration::from_millis(200)) };
    let server = std::thread::spawn(move || vfbench_play::play(config, &options, |url| url_tx.send(url.to_string()).unwrap()));
    let url = url_rx.recv_timeout(Duration::from_secs(60)).unwrap();
    let ws_url = url.replace("http://", "ws://").trim_end_matches('/').to_string() + "/ws";
    let runtime = tokio::runtime::Builder::new_current_thread().enable_all().build().unwrap();
    runtime.block_on(async {
        let (mut frames, mut replies) = (0, Vec::new());
        let (mut ws, _) = tokio_tungstenite::connect_async(&ws_url).await.unwrap();
        let v = next_state(&mut ws, &mut frames, &mut replies).await;
        assert_eq!((v["step"].as_str(), v["trial"].as_u64(), v["trials"].as_u64()), (Some("trial"), Some(1), Some(2)));
        assert_eq!(v["target"], "F", "the paper's target, told to the person");
        send(&mut ws, r#"{"type":"start"}"#).await;
        until(&mut ws, &mut frames, &mut replies, |v| v["running"] == true && v["t_s"].as_f64().unwrap() > 0.5).await;
        // Bad messages: each refused with its reason, the trial running on.
        for bad in [r#"{"type":"teleport"}"#, r#"{"type":"input","axes":[NaN,0,0,0,0,0]}"#, r#"{"type":"input","axes":[0,0,3,0,0,0]}"#] {
            send(&mut ws, bad).await;
        }
        ws.send(Message::Binary(vec![1, 2, 3].into())).await.unwrap();
        send(&mut ws, r#"{"type":"input","axes":[0,0,-0.5,0,0,0]}"#).await;
        let v = until(&mut ws, &mut frames, &mut replies, |v| v["t_s"].as_f64().unwrap() > 1.5).await;
        assert_eq!(v["running"], true);
        assert_eq!(replies.len(), 4, "{replies:?}");
        assert!(replies[0].contains("unknown variant `teleport`") && replies[2].contains("axes[2] must be within [-1, 1]"), "{replies:?}");
        assert!(replies[3].contains("binary"), "{replies:?}");
        assert!(frames >= 10, "{frames} frames");
        // A disconnect pauses the trial; a reconnect resumes it where it stopped.
        let before = next_state(&mut ws, &mut frames, &mut replies).await["t_s"].as_f64().unwrap();
        drop(ws);
        tokio::time::sleep(Duration::from_millis(800)).await;
        let (mut ws, _) = tokio_tungstenite::connect_async(&ws_url).await.unwrap();
        let after = next_state(&mut ws, &mut frames, &mut replies).await;
        let gap = after["t_s"].as_f64().unwrap() - before;
        assert!((0.0..0.3).contains(&gap), "the clock moved {gap} s while no page was connected");
        until(&mut ws, &mut frames, &mut replies, |v| v["t_s"].as_f64().unwrap() > before + 0.5 && v["paused"] == false).await;
        // A huge message closes that socket; the trial is kept and a new page goes on.
        let huge = format!(r#"{{"type":"start","pad":"{}"}}"#, "x".repeat(10_000));
        let _ = ws.send(Message::Text(huge.into())).await;
        drop(ws);
        let (mut ws, _) = tokio_tungstenite::connect_async(&ws_url).await.unwrap();
        let v = next_state(&mut ws, &mut frames, &mut replies).await;
        assert_eq!((v["step"].as_str(), v["running"].as_bool()), (Some("trial"), Some(true)));
        send(&mut ws, r#"{"type":"give_up"}"#).await;
        until(&mut ws, &mut frames, &mut replies, |v| v["step"] == "tlx").await;
        send(&mut ws, r#"{"type":"sus","answers":[3,3,3,3,3,3,3,3,3,3]}"#).await;
        send(&mut ws, r#"{"type":"tlx","marks":[10,2,8,4,6,0]}"#).await;
        let v = until(&mut ws, &mut frames, &mut replies, |v| v["step"] == "sus").await;
        assert!(v["refused"].as_str().unwrap().contains("no SUS is asked now"), "{v}");
        send(&mut ws, r#"{"type":"sus","answers":[4,2,5,1,4,2,3,1,4,3]}"#).await;
        until(&mut ws, &mut frames, &mut replies, |v| v["step"] == "trial" && v["trial"] == 2).await;
        send(&mut ws, r#"{"type":"start"}"#).await;
        until(&mut ws, &mut frames, &mut replies, |v| v["running"] == true).await;
        send(&mut ws, r#"{"type":"give_up"}"#).await;
        until(&mut ws, &mut frames, &mut replies, |v| v["step"] == "tlx").await;
        send(&mut ws, r#"{"type":"tlx","marks":[0,0,0,0,0,0]}"#).await;
        until(&mut ws, &mut frames, &mut replies, |v| v["step"] == "sus").await;
        send(&mut ws, r#"{"type":"sus","answers":[3,3,3,3,3,3,3,3,3,3]}"#).await;
        until(&mut ws, &mut frames, &mut replies, |v| v["step"] == "done").await;
    });
    server.join().unwrap().unwrap();
    let records = read_records(&out.join("trials.jsonl")).unwrap();
    assert_eq!(records.len(), 2);
    let first = records.values().find(|r| r.plan.block == 1).unwrap();
    let person = first.person.as_ref().unwrap();
    assert_eq!((person.operator.as_str(), person.person_id.as_str()), ("person", "tester-1"));
    assert_eq!(person.tlx.as_ref().unwrap().marks, [10, 2, 8, 4, 6, 0]);
    assert_eq!(person.sus.as_ref().unwrap().score(), 77.5);
    let metrics = first.metrics.as_ref().unwrap();
    assert!(metrics.reason.starts_with("gave up"), "{}", metrics.reason);
    assert!(first.made_by.is_some());
    assert!(out.join("study.json").exists());
    let _ = std::fs::remove_dir_all(&out);
}

/// A raw HTTP/1.1 GET of `path`; the status line's code.
fn get_status(addr: &str, path: &str) -> u16 {
    use std::io::{Read, Write};
    let mut s = std::net::TcpStream::connect(addr).unwrap();
    write!(s, "GET {path} HTTP/1.1\r\nHost: {addr}\r\nConnection: close\r\n\r\n").unwrap();
    let mut text = String::new();
    let _ = s.read_to_string(&mut text);
    text.split_whitespace().nth(1).unwrap().parse().unwrap()
}

#[test]
fn on_another_address_than_loopback_the_page_and_socket_need_the_token() {
    let out = std::env::temp_dir().join(format!("vfbench-play-token-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&out);
    let config = SessionConfig {
        person_id: "t".into(),
        participant: 1,
        study: small_study(),
        practice: None,
        out: out.clone(),
        command: "test".into(),
    };
    let (url_tx, url_rx) = std::sync::mpsc::channel();
    let options = PlayOptions { bind: "0.0.0.0:0".parse().unwrap(), exit_when_done_after: None };
    std::thread::spawn(move || vfbench_play::play(config, &options, |url| url_tx.send(url.to_string()).unwrap()));
    let url = url_rx.recv_timeout(Duration::from_secs(60)).unwrap();
    let (base, token) = url.split_once("/?token=").expect("a token in the URL");
    assert_eq!(token.len(), 32);
    let port = base.rsplit(':').next().unwrap();
    let addr = format!("127.0.0.1:{port}");
    assert_eq!(get_status(&addr, "/"), 403);
    assert_eq!(get_status(&addr, "/?token=0123"), 403);
    assert_eq!(get_status(&addr, &format!("/?token={token}")), 200);
    let runtime = tokio::runtime::Builder::new_current_thread().enable_all().build().unwrap();
    runtime.block_on(async {
        assert!(tokio_tungstenite::connect_async(format!("ws://{addr}/ws")).await.is_err(), "the socket without the token");
        let (mut ws, _) = tokio_tungstenite::connect_async(format!("ws://{addr}/ws?token={token}")).await.unwrap();
        let (mut frames, mut replies) = (0, Vec::new());
        assert_eq!(next_state(&mut ws, &mut frames, &mut replies).await["step"], "trial");
    });
    let _ = std::fs::remove_dir_all(&out);
}
