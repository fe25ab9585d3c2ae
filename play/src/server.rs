//! The local web server: one page (`page/index.html`) and its WebSocket, `/ws`.
//!
//! Safety: bound to 127.0.0.1 unless told otherwise; bound to any other address it requires a
//! random token in the URL (`/?token=…`, `/ws?token=…`), printed once at the start. The socket
//! takes text messages of at most [`MAX_MESSAGE_BYTES`] (a longer frame closes it, the trial
//! paused, not lost); each is parsed and bounded by [`crate::message::parse`], and a refused
//! message is logged and answered with its reason, the trial unchanged. Nothing the page sends
//! names a file: the session writes only into its own study folder.

use std::net::SocketAddr;
use std::sync::atomic::Ordering;
use std::sync::mpsc::Sender;
use std::sync::Arc;

use anyhow::{Context, Result};
use axum::extract::ws::{Message, WebSocket, WebSocketUpgrade};
use axum::extract::{Query, State};
use axum::http::StatusCode;
use axum::response::{Html, IntoResponse, Response};
use axum::routing::get;
use axum::Router;
use serde::Deserialize;
use tokio::sync::watch;

use crate::message::{parse, Command, MAX_MESSAGE_BYTES};

/// The page, served as it is.
pub const PAGE: &str = include_str!("../page/index.html");

/// What the server's handlers share.
#[derive(Clone)]
pub struct Shared {
    /// The token the URL must carry, if any.
    pub token: Option<String>,
    /// Commands to the console's loop.
    pub commands: Sender<Command>,
    /// The console's latest state and frames.
    pub state: watch::Receiver<String>,
    /// …
    pub frames: watch::Receiver<Arc<Vec<u8>>>,
    /// Pages connected now.
    pub connected: Arc<std::sync::atomic::AtomicUsize>,
}

#[derive(Deserialize)]
struct Access {
    token: Option<String>,
}

impl Shared {
    fn admits(&self, access: &Access) -> bool {
        match &self.token {
            None => true,
            Some(t) => access.token.as_deref() == Some(t.as_str()),
        }
    }
}

/// The router: `/` the page, `/ws` its socket.
pub fn router(shared: Shared) -> Router {
    Router::new().route("/", get(page)).route("/ws", get(socket)).with_state(shared)
}

async fn page(State(shared): State<Shared>, Query(access): Query<Access>) -> Response {
    if !shared.admits(&access) {
        return (StatusCode::FORBIDDEN, "a token is required: use the URL vfbench play printed").into_response();
    }
    Html(PAGE).into_response()
}

async fn socket(State(shared): State<Shared>, Query(access): Query<Access>, upgrade: WebSocketUpgrade) -> Response {
    if !shared.admits(&access) {
        return (StatusCode::FORBIDDEN, "a token is required").into_response();
    }
    upgrade.max_message_size(MAX_MESSAGE_BYTES).max_frame_size(MAX_MESSAGE_BYTES).on_upgrade(move |ws| serve(ws, shared)).into_response()
}

/// One page's socket: the state and frames out as they change, the page's messages in.
async fn serve(mut ws: WebSocket, shared: Shared) {
    shared.connected.fetch_add(1, Ordering::SeqCst);
    let (mut state, mut frames) = (shared.state.clone(), shared.frames.clone());
    state.mark_changed();
    loop {
        let sent = tokio::select! {
            changed = state.changed() => match changed {
                // The empty text is the channel's start, before the console's first state.
                Ok(()) => {
                    let text = state.borrow_and_update().clone();
                    if text.is_empty() { Ok(()) } else { ws.send(Message::Text(text.into())).await }
                }
                Err(_) => break,
            },
            changed = frames.changed() => match changed {
                Ok(()) => {
                    let bytes = frames.borrow_and_update().as_ref().clone();
                    if bytes.is_empty() { Ok(()) } else { ws.send(Message::Binary(bytes.into())).await }
                }
                Err(_) => break,
            },
            received = ws.recv() => match received {
                Some(Ok(Message::Text(text))) => { receive(&shared, parse(text.as_str()), &mut ws).await }
                Some(Ok(Message::Binary(_))) => { receive(&shared, Err(crate::message::MessageError::Binary), &mut ws).await }
                Some(Ok(_)) => Ok(()),
                Some(Err(e)) => { log::warn!("page socket: {e}"); break }
                None => break,
            },
        };
        if sent.is_err() {
            break;
        }
    }
    shared.connected.fetch_sub(1, Ordering::SeqCst);
}

async fn receive(shared: &Shared, parsed: Result<Command, crate::message::MessageError>, ws: &mut WebSocket) -> Result<(), axum::Error> {
    match parsed {
        Ok(command) => {
            if shared.commands.send(command).is_err() {
                log::warn!("the console has stopped");
            }
            Ok(())
        }
        Err(e) => {
            log::warn!("refused a message from the page: {e}");
            let reply = serde_json::json!({ "type": "refused", "why": e.to_string() });
            ws.send(Message::Text(reply.to_string().into())).await
        }
    }
}

/// A token of 128 random bits, in hex.
pub fn new_token() -> String {
    let bits: u128 = rand::random();
    format!("{bits:032x}")
}

/// Binds `addr` (a token is required unless it is a loopback address).
pub async fn bind(addr: SocketAddr) -> Result<(tokio::net::TcpListener, Option<String>)> {
    let listener = tokio::net::TcpListener::bind(addr).await.with_context(|| format!("binding {addr}"))?;
    let token = (!addr.ip().is_loopback()).then(new_token);
    Ok((listener, token))
}
