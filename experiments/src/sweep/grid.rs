//! A sweep's grid: the varied parameters as the command line gives them (`--vary PATH=V1,V2`)
//! and a value set at its path in a configuration's JSON.

use anyhow::{bail, Result};
use serde::Serialize;
use serde_json::Value;

/// One varied parameter: its path and its values, in the order given.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Vary {
    /// The setting's dotted path.
    pub path: String,
    /// Its values, in the order given.
    pub values: Vec<Value>,
}

impl std::str::FromStr for Vary {
    type Err = String;
    /// "PATH=V1,V2,…".
    fn from_str(s: &str) -> Result<Vary, String> {
        let (path, values) = s.split_once('=').ok_or_else(|| format!("expected PATH=V1,V2,…, got {s:?}"))?;
        let path = path.trim();
        if path.is_empty() || path.split('.').any(|k| k.is_empty()) {
            return Err(format!("{s:?}: the path must be dotted keys of the study configuration, e.g. trial.camera_latency_s"));
        }
        let values: Vec<Value> = split_top_level(values)
            .into_iter()
            .map(str::trim)
            .filter(|v| !v.is_empty())
            .map(|v| serde_json::from_str(v).unwrap_or_else(|_| Value::String(v.to_string())))
            .collect();
        if values.is_empty() {
            return Err(format!("{s:?}: no values"));
        }
        Ok(Vary { path: path.to_string(), values })
    }
}

/// Splits at the commas outside brackets and braces, so that a value may be a JSON array
/// (`trial.camera_calibration_error.camera_rotation_deg=[0,0,0],[0,1,0]`).
fn split_top_level(s: &str) -> Vec<&str> {
    let (mut parts, mut depth, mut start) = (Vec::new(), 0i32, 0);
    for (i, c) in s.char_indices() {
        match c {
            '[' | '{' => depth += 1,
            ']' | '}' => depth -= 1,
            ',' if depth == 0 => {
                parts.push(&s[start..i]);
                start = i + 1;
            }
            _ => {}
        }
    }
    parts.push(&s[start..]);
    parts
}

pub(super) fn value_text(v: &Value) -> String {
    match v {
        Value::String(s) => s.clone(),
        other => other.to_string(),
    }
}

/// Sets `path` in a configuration's JSON to `value`; `trial.population` by name.
pub fn set(config: &mut Value, path: &str, value: &Value) -> Result<()> {
    let value = if path == "trial.population" {
        let name = value.as_str().unwrap_or_default();
        let population = vfbench_trial::operator::Population::named(name).ok_or_else(|| {
            anyhow::anyhow!(
                "trial.population={value}: unknown population; the named ones are {}",
                vfbench_trial::operator::population::NAMES.join(", ")
            )
        })?;
        serde_json::to_value(population)?
    } else {
        value.clone()
    };
    let keys: Vec<&str> = path.split('.').collect();
    let mut node = config;
    for (i, key) in keys.iter().enumerate() {
        let Some(map) = node.as_object_mut() else {
            bail!("{path}: {} is not an object in the study configuration", keys[..i].join("."));
        };
        // An optional setting that is off is absent from the configuration; setting it adds it.
        let optional = i + 1 == keys.len() && vfbench_trial::ranges::OPTIONAL.iter().any(|r| r.path == path);
        if !map.contains_key(*key) && !optional {
            let known: Vec<&String> = map.keys().collect();
            bail!("{path}: the study configuration has no {key:?} here (its keys: {known:?})");
        }
        if i + 1 == keys.len() {
            map.insert(key.to_string(), value.clone());
            return Ok(());
        }
        node = map.get_mut(*key).ok_or_else(|| anyhow::anyhow!("{path}: {key:?} vanished from the configuration"))?;
    }
    Ok(())
}
