//! What the page may send, parsed and bounded before anything acts on it. Every message is one
//! JSON object of at most [`MAX_MESSAGE_BYTES`] with a `type`:
//!
//! | type | fields | bounds |
//! |---|---|---|
//! | `input` | `axes`: six numbers, `fine`: bool (optional) | each axis in [−1, 1] (`vfbench_trial::person`) |
//! | `start` | – | the session must be at a trial |
//! | `give_up` | – | a trial must be running |
//! | `end_practice` | – | the session must be at its practice |
//! | `tlx` | `marks`: six integers | 0–20 each (`vfbench_study::questionnaire`) |
//! | `sus` | `answers`: ten integers | 1–5 each |
//!
//! Anything else (another type, an unknown field, a number where none may be, NaN, which JSON
//! cannot carry, a binary frame, a longer message) is refused with a [`MessageError`] that the
//! server logs and sends back; the trial goes on unchanged.

use serde::Deserialize;
use thiserror::Error;
use vfbench_study::questionnaire::{AnswerError, Sus, Tlx};
use vfbench_trial::person::DeviceInput;
use vfbench_trial::ranges::ConfigError;

/// The longest message the page may send (bytes): an input message is about 80.
pub const MAX_MESSAGE_BYTES: usize = 4096;

/// A message from the page, checked.
#[derive(Debug, Clone, PartialEq)]
pub enum Command {
    /// The device's input from now on.
    Input(DeviceInput),
    /// Start the session's next trial.
    Start,
    /// Give the running trial up.
    GiveUp,
    /// End the practice: the study's trials come next.
    EndPractice,
    /// The TLX after the last trial.
    Tlx(Tlx),
    /// The SUS after the last block.
    Sus(Sus),
}

/// Why a message was refused.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum MessageError {
    /// Longer than [`MAX_MESSAGE_BYTES`].
    #[error("a message of {bytes} bytes: at most {MAX_MESSAGE_BYTES}")]
    TooLarge {
        /// Its length.
        bytes: usize,
    },
    /// Not a message of the protocol (the parser's reason).
    #[error("not a message of the page's protocol: {0}")]
    Malformed(String),
    /// A binary frame (the page sends text).
    #[error("a binary message: the page sends JSON text")]
    Binary,
    /// An axis out of its range.
    #[error("{0}")]
    Axis(#[from] ConfigError),
    /// An answer out of its scale.
    #[error("{0}")]
    Answer(#[from] AnswerError),
}

#[derive(Deserialize)]
#[serde(tag = "type", rename_all = "snake_case", deny_unknown_fields)]
enum Wire {
    Input {
        axes: [f64; 6],
        #[serde(default)]
        fine: bool,
    },
    Start,
    GiveUp,
    EndPractice,
    Tlx {
        marks: [u8; 6],
    },
    Sus {
        answers: [u8; 10],
    },
}

/// The command a text message carries, or why it carries none.
pub fn parse(text: &str) -> Result<Command, MessageError> {
    if text.len() > MAX_MESSAGE_BYTES {
        return Err(MessageError::TooLarge { bytes: text.len() });
    }
    let wire: Wire = serde_json::from_str(text).map_err(|e| MessageError::Malformed(e.to_string()))?;
    Ok(match wire {
        Wire::Input { axes, fine } => Command::Input(DeviceInput::new(axes, fine)?),
        Wire::Start => Command::Start,
        Wire::GiveUp => Command::GiveUp,
        Wire::EndPractice => Command::EndPractice,
        Wire::Tlx { marks } => Command::Tlx(Tlx::new(marks, None)?),
        Wire::Sus { answers } => Command::Sus(Sus::new(answers)?),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_protocols_messages_parse() {
        let input = parse(r#"{"type":"input","axes":[0.5,0,-1,0,0,1],"fine":true}"#).unwrap();
        assert_eq!(input, Command::Input(DeviceInput::new([0.5, 0.0, -1.0, 0.0, 0.0, 1.0], true).unwrap()));
        assert_eq!(parse(r#"{"type":"start"}"#).unwrap(), Command::Start);
        assert_eq!(parse(r#"{"type":"give_up"}"#).unwrap(), Command::GiveUp);
        assert_eq!(parse(r#"{"type":"end_practice"}"#).unwrap(), Command::EndPractice);
        assert!(matches!(parse(r#"{"type":"tlx","marks":[1,2,3,4,5,20]}"#).unwrap(), Command::Tlx(_)));
        assert!(matches!(parse(r#"{"type":"sus","answers":[1,2,3,4,5,1,2,3,4,5]}"#).unwrap(), Command::Sus(_)));
    }

    #[test]
    fn bad_messages_are_refused_with_why() {
        let refused = |text: &str| parse(text).unwrap_err().to_string();
        assert!(refused(r#"{"type":"teleport","to":[0,0,0]}"#).contains("unknown variant `teleport`"));
        assert!(refused(r#"{"type":"input","axes":[0,0,0,0,0,0],"path":"/etc"}"#).contains("unknown field `path`"));
        assert!(refused(r#"{"type":"input","axes":[0,0,0]}"#).contains("protocol"));
        assert!(refused(r#"{"type":"input","axes":[NaN,0,0,0,0,0]}"#).contains("protocol"));
        assert!(refused(r#"{"type":"input","axes":[1e999,0,0,0,0,0]}"#).contains("protocol"));
        assert!(refused(r#"{"type":"input","axes":[0,2,0,0,0,0]}"#).contains("axes[1] must be within [-1, 1]"));
        assert!(refused(r#"{"type":"tlx","marks":[0,0,0,0,0,21]}"#).contains("tlx[5] (frustration) is 21"));
        assert!(refused(r#"{"type":"tlx","marks":[0,0,0,0,0,-1]}"#).contains("protocol"));
        assert!(refused(r#"{"type":"sus","answers":[0,1,1,1,1,1,1,1,1,1]}"#).contains("sus[0] is 0"));
        assert!(refused("not json").contains("protocol"));
        let huge = format!(r#"{{"type":"start","pad":"{}"}}"#, "x".repeat(MAX_MESSAGE_BYTES));
        assert_eq!(parse(&huge), Err(MessageError::TooLarge { bytes: huge.len() }));
    }
}
