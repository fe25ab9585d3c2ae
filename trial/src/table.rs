//! CSV tables whose columns come from the row type's serde form, never from a hand-kept list.
//!
//! A row is serialised to JSON and flattened: a nested object's fields become columns named by
//! their path joined with `_` (`costs.physics.mean_us` → `costs_physics_mean_us`), except the
//! fields of a key listed as transparent, which keep their own names (a record's `metrics`);
//! arrays are written as compact JSON in one cell, null as an empty cell. The header is that of
//! a template row, so a row without some fields (a failed trial's missing metrics) still lines
//! up, its cells left empty.

use std::path::Path;

use anyhow::Result;
use serde::{Deserialize, Serialize};
use serde_json::{Map, Value};

/// The flattened (column, cell) pairs of one row, in field order.
pub fn flatten(row: &impl Serialize, transparent: &[&str]) -> Result<Vec<(String, String)>> {
    fn walk(prefix: &str, value: &Value, transparent: &[&str], out: &mut Vec<(String, String)>) {
        match value {
            Value::Object(map) => {
                for (key, v) in map {
                    let name = if transparent.contains(&key.as_str()) {
                        prefix.to_string()
                    } else if prefix.is_empty() {
                        key.clone()
                    } else {
                        format!("{prefix}_{key}")
                    };
                    match v {
                        Value::Object(_) => walk(&name, v, transparent, out),
                        // A transparent field that is absent (null) contributes no column.
                        _ if transparent.contains(&key.as_str()) => {}
                        _ => out.push((name, cell(v))),
                    }
                }
            }
            _ => out.push((prefix.to_string(), cell(value))),
        }
    }
    let value = serde_json::to_value(row)?;
    let mut out = Vec::new();
    walk("", &value, transparent, &mut out);
    Ok(out)
}

fn cell(v: &Value) -> String {
    match v {
        Value::Null => String::new(),
        Value::String(s) => s.clone(),
        Value::Bool(b) => b.to_string(),
        Value::Number(n) => n.to_string(),
        Value::Array(_) | Value::Object(_) => serde_json::to_string(v).unwrap_or_default(),
    }
}

/// Writes `rows` as CSV with the columns of `template`.
pub fn write_csv<T: Serialize>(path: &Path, template: &T, rows: &[T], transparent: &[&str]) -> Result<()> {
    let columns: Vec<String> = flatten(template, transparent)?.into_iter().map(|(c, _)| c).collect();
    let mut w = csv::Writer::from_writer(Vec::new());
    w.write_record(&columns)?;
    for row in rows {
        let cells: Map<String, Value> = flatten(row, transparent)?.into_iter().map(|(c, v)| (c, Value::String(v))).collect();
        // An absent (null) object in the row is one empty cell under its own name: its
        // template columns stay empty. Anything else unknown is a template that lacks a field.
        let unknown: Vec<&String> = cells.iter().filter(|(c, v)| !columns.contains(c) && v.as_str() != Some("")).map(|(c, _)| c).collect();
        if !unknown.is_empty() {
            anyhow::bail!("{}: a row has fields the template lacks: {unknown:?}", path.display());
        }
        w.write_record(columns.iter().map(|c| cells.get(c).and_then(Value::as_str).unwrap_or("")))?;
    }
    Ok(crate::files::write_whole(path, w.into_inner()?)?)
}

/// A number written with three decimals (`27.370`): the per-trial CSVs' cells for seconds,
/// N·s and the like, a millisecond or a thousandth being far below what a trial resolves.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Decimals3(pub f64);

impl Serialize for Decimals3 {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_str(&format!("{:.3}", self.0))
    }
}

/// Deserialises an f64 that serde_json wrote as null because it was NaN (or ±∞): JSON has no
/// such numbers, so a NaN mean of no values must read back as NaN, not fail.
pub fn f64_or_nan<'de, D: serde::Deserializer<'de>>(d: D) -> Result<f64, D::Error> {
    Ok(Option::<f64>::deserialize(d)?.unwrap_or(f64::NAN))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[derive(Serialize)]
    struct Inner {
        a: f64,
        b: Option<u32>,
    }
    #[derive(Serialize)]
    struct Row {
        id: String,
        metrics: Option<Inner>,
        costs: Inner,
        xy: [f64; 2],
    }

    #[test]
    fn nested_fields_become_columns_and_missing_ones_stay_empty() {
        let full = Row { id: "x".into(), metrics: Some(Inner { a: 0.1, b: Some(3) }), costs: Inner { a: 2.5, b: None }, xy: [1.0, -2.0] };
        let cols = flatten(&full, &["metrics"]).unwrap();
        let names: Vec<&str> = cols.iter().map(|(c, _)| c.as_str()).collect();
        assert_eq!(names, ["id", "a", "b", "costs_a", "costs_b", "xy"]);
        assert_eq!(cols[1].1, "0.1");
        assert_eq!(cols[4].1, "");
        assert_eq!(cols[5].1, "[1.0,-2.0]");

        let dir = std::env::temp_dir().join(format!("vfbench-table-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("t.csv");
        let failed = Row { id: "y".into(), metrics: None, costs: Inner { a: 1.0, b: None }, xy: [0.0, 0.0] };
        write_csv(&path, &full, &[full_clone(&full), failed], &["metrics"]).unwrap();
        let text = std::fs::read_to_string(&path).unwrap();
        let lines: Vec<&str> = text.lines().collect();
        assert_eq!(lines[0], "id,a,b,costs_a,costs_b,xy");
        assert_eq!(lines[1], "x,0.1,3,2.5,,\"[1.0,-2.0]\"");
        assert_eq!(lines[2], "y,,,1.0,,\"[0.0,0.0]\"");
        // A template without the metrics cannot hold a row that has them.
        let bare = Row { id: "t".into(), metrics: None, costs: Inner { a: 0.0, b: None }, xy: [0.0, 0.0] };
        let err = write_csv(&path, &bare, &[full_clone(&full)], &["metrics"]).unwrap_err().to_string();
        let _ = std::fs::remove_dir_all(&dir);
        assert!(err.contains("template lacks"), "{err}");
    }

    fn full_clone(r: &Row) -> Row {
        let m = r.metrics.as_ref().map(|m| Inner { a: m.a, b: m.b });
        Row { id: r.id.clone(), metrics: m, costs: Inner { a: r.costs.a, b: r.costs.b }, xy: r.xy }
    }
}
