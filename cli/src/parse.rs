//! The command line's values parsed and its configuration files read: clear errors naming the
//! value or the file.

use anyhow::{bail, Context, Result};

/// "WIDTHxHEIGHT" → [width, height].
pub fn parse_size(s: &str) -> Result<[u32; 2], String> {
    let (w, h) = s.split_once('x').ok_or_else(|| format!("expected WIDTHxHEIGHT, got {s:?}"))?;
    let p = |v: &str| v.trim().parse::<u32>().map_err(|e| format!("{v:?}: {e}"));
    let [w, h] = [p(w)?, p(h)?];
    // The models' offscreen buffer bounds every camera image (refused here, not by a child).
    let [max_w, max_h] = vfbench_trial::config::MAX_CAMERA_SIZE_PX;
    if w == 0 || h == 0 || w > max_w || h > max_h {
        return Err(format!("{w}x{h}: must be within 1..={max_w} × 1..={max_h} px (the models' offscreen buffer)"));
    }
    Ok([w, h])
}

/// A finite, positive number of seconds.
pub fn parse_positive_s(s: &str) -> Result<f64, String> {
    match s.trim().parse::<f64>() {
        Ok(v) if v.is_finite() && v > 0.0 => Ok(v),
        Ok(v) => Err(format!("{v} s: expected a finite time above 0 s")),
        Err(e) => Err(format!("{s:?}: {e}")),
    }
}

/// A study configuration file: a JSON object of StudyConfig's fields.
pub fn read_study_config(path: &std::path::Path) -> Result<vfbench_study::study::StudyConfig> {
    let text = std::fs::read_to_string(path).with_context(|| format!("reading {}", path.display()))?;
    let value: serde_json::Value = serde_json::from_str(&text).with_context(|| format!("{}: not JSON", path.display()))?;
    if !value.is_object() {
        bail!("{}: a study configuration is a JSON object (fields of StudyConfig), not {value}", path.display());
    }
    serde_json::from_value::<vfbench_study::study::StudyConfig>(value)
        .with_context(|| format!("{}: not a study configuration", path.display()))
}

/// A named operator population.
pub fn parse_population(name: &str) -> Result<vfbench_trial::operator::Population, String> {
    vfbench_trial::operator::Population::named(name)
        .ok_or_else(|| format!("unknown population {name:?}; the named ones are {}", vfbench_trial::operator::population::NAMES.join(", ")))
}

/// A tuning configuration file (`vfbench tune --config`), or the default search.
pub fn read_tune_config(path: Option<&std::path::Path>) -> Result<vfbench_experiments::tune::TuneConfig> {
    let Some(path) = path else { return Ok(vfbench_experiments::tune::TuneConfig::default()) };
    let text = std::fs::read_to_string(path).with_context(|| format!("reading {}", path.display()))?;
    serde_json::from_str(&text).with_context(|| format!("{}: not a tuning configuration", path.display()))
}
