//! Quoted figures computed from trial records (`trials.jsonl`, one JSON record per line): a
//! count, an extreme or an average over the records a filter keeps ([`crate::quoted`]).
//!
//! The selector is `FILTERS | AGGREGATE [FIELD]`:
//!
//! | part | spelling | e.g. |
//! |---|---|---|
//! | a filter | `PATH=VALUE`, `PATH!=VALUE`, or a number's `PATH<V`, `PATH<=V`, `PATH>V`, `PATH>=V`; comma-separated, a record kept when all hold; none keeps every record | `condition=no-fixture,metrics.jams<=2` |
//! | a path | the record's fields, nested ones joined by `.` (the plan's fields are at the top), an array's entries by their index | `metrics.jams`, `participant`, `deviation.sd_mm.2` |
//! | a value | a string without its quotes, a number or `true`/`false` as JSON writes it, `null` | `prob-multi-modal`, `3`, `null` |
//! | any of several values | `PATH=V1;V2;…` keeps a record whose value is one of them, `PATH!=V1;V2;…` one whose value is none | `participant=1;6;11` |
//! | the aggregate | `count`; `min`, `max`, `mean`, `median`, `sum` of FIELD over the kept records where FIELD is a number (a path, or `A - B`, the difference of two paths' numbers); `share`, `wilson_low`, `wilson_high` of FIELD over the kept records where FIELD is true or false: the share that is true and its Wilson 95 % interval (`vfbench_report::stats::proportion::wilson_interval`, as Table I's) | `max metrics.jams`, `wilson_low metrics.success` |
//!
//! ```text
//! [8](study/trials.jsonl "= condition=no-fixture,metrics.success=false | count")
//! [16](study/trials.jsonl "= condition=no-fixture,metrics.success=false | max metrics.jams")
//! ```

use anyhow::{bail, Context, Result};
use serde_json::Value;

/// The value at a dotted `path` of `record` (None where a step is missing); a step into an
/// array is its index.
fn at<'a>(record: &'a Value, path: &str) -> Option<&'a Value> {
    path.split('.').try_fold(record, |v, key| match (v, key.parse::<usize>()) {
        (Value::Array(items), Ok(i)) => items.get(i),
        _ => v.get(key),
    })
}

/// Whether `value` is what a filter spells as `wanted`.
fn matches(value: Option<&Value>, wanted: &str) -> bool {
    match value {
        None | Some(Value::Null) => wanted == "null",
        Some(Value::String(s)) => s == wanted,
        // A number or a bool as JSON writes it (a Value equals a &str only as a string).
        Some(v) => {
            let written = v.to_string();
            written == wanted
        }
    }
}

/// How a filter compares.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Compare {
    Equal,
    Differ,
    Below,
    AtMost,
    Above,
    AtLeast,
}

/// One filter: the path, the comparison, the value.
fn parse_filter(filter: &str) -> Result<(&str, Compare, &str)> {
    // Two-character operators first, so that `<=` is not read as `<` and `=`.
    const OPERATORS: [(&str, Compare); 6] = [
        ("!=", Compare::Differ),
        ("<=", Compare::AtMost),
        (">=", Compare::AtLeast),
        ("=", Compare::Equal),
        ("<", Compare::Below),
        (">", Compare::Above),
    ];
    for (op, how) in OPERATORS {
        if let Some((path, value)) = filter.split_once(op) {
            if how != Compare::Equal && how != Compare::Differ && value.trim().parse::<f64>().is_err() {
                bail!("`{filter}`: `{op}` compares with a number");
            }
            return Ok((path.trim(), how, value.trim()));
        }
    }
    bail!("`{filter}`: a filter is PATH=VALUE, PATH!=VALUE or PATH<V, <=, >, >= a number")
}

/// Whether `value` passes the filter `how`/`wanted`.
fn passes(value: Option<&Value>, how: Compare, wanted: &str) -> bool {
    let number = || value.and_then(Value::as_f64).zip(wanted.parse::<f64>().ok());
    match how {
        Compare::Equal => wanted.split(';').any(|w| matches(value, w)),
        Compare::Differ => !wanted.split(';').any(|w| matches(value, w)),
        Compare::Below => number().is_some_and(|(v, w)| v < w),
        Compare::AtMost => number().is_some_and(|(v, w)| v <= w),
        Compare::Above => number().is_some_and(|(v, w)| v > w),
        Compare::AtLeast => number().is_some_and(|(v, w)| v >= w),
    }
}

/// The figure a records selector picks from the JSON lines `text` (`\|` stands for `|`, as a
/// Markdown table cell must write it).
pub fn records_value(text: &str, selector: &str) -> Result<f64> {
    let mut records = Vec::new();
    for (i, line) in text.lines().enumerate().filter(|(_, l)| !l.trim().is_empty()) {
        records.push(serde_json::from_str(line).with_context(|| format!("line {}: not a JSON record", i + 1))?);
    }
    aggregate(records, selector)
}

/// The figure a records selector picks from `records`, however they were read: the lines of a
/// `.jsonl`, the rows of a CSV, the entries of a JSON array ([`crate::quoted`]).
pub fn aggregate(records: Vec<Value>, selector: &str) -> Result<f64> {
    let selector = selector.replace("\\|", "|");
    let selector = selector.as_str();
    let (filters, aggregate) =
        selector.split_once('|').with_context(|| format!("`{selector}`: a records selector is FILTERS | AGGREGATE [FIELD]"))?;
    let filters: Vec<(&str, Compare, &str)> =
        filters.split(',').map(str::trim).filter(|f| !f.is_empty()).map(parse_filter).collect::<Result<_>>()?;
    let records: Vec<Value> =
        records.into_iter().filter(|record| filters.iter().all(|(path, how, value)| passes(at(record, path), *how, value))).collect();
    let aggregate = aggregate.trim();
    let (how, field) = aggregate.split_once(char::is_whitespace).unwrap_or((aggregate, ""));
    if how.is_empty() {
        bail!("`{selector}`: no aggregate after `|`");
    }
    if how == "count" {
        return Ok(records.len() as f64);
    }
    let field = field.trim();
    if field.is_empty() {
        bail!("`{how}` needs a FIELD");
    }
    if let Some(bound) = ["share", "wilson_low", "wilson_high"].iter().position(|a| *a == how) {
        return share(&records, field, bound);
    }
    let mut values: Vec<f64> = records.iter().filter_map(|r| number_at(r, field)).collect();
    if values.is_empty() {
        bail!("no kept record has a number at `{field}` ({} kept)", records.len());
    }
    values.sort_by(f64::total_cmp);
    let n = values.len();
    Ok(match how {
        "min" => values[0],
        "max" => values[n - 1],
        "sum" => values.iter().sum(),
        "mean" => values.iter().sum::<f64>() / n as f64,
        "median" if n % 2 == 1 => values[n / 2],
        "median" => (values[n / 2 - 1] + values[n / 2]) / 2.0,
        other => bail!("`{other}`: the aggregate is count, min, max, mean, median, sum, share, wilson_low or wilson_high"),
    })
}

/// The number at `field` of `record`: a path, or the difference `A - B` of the numbers at two
/// paths (None where either is missing or not a number).
fn number_at(record: &Value, field: &str) -> Option<f64> {
    match field.split_once(" - ") {
        Some((a, b)) => Some(at(record, a.trim())?.as_f64()? - at(record, b.trim())?.as_f64()?),
        None => at(record, field).and_then(Value::as_f64),
    }
}

/// The share of `records` whose `field` is true (`bound` 0), or its Wilson 95 % interval's
/// lower (1) or upper (2) bound; every kept record must have true or false there.
fn share(records: &[Value], field: &str, bound: usize) -> Result<f64> {
    let flags: Vec<bool> = records.iter().filter_map(|r| at(r, field).and_then(Value::as_bool)).collect();
    if flags.len() != records.len() || flags.is_empty() {
        bail!(
            "`{field}`: {} of the {} kept records have true or false there (a share needs all, and at least one)",
            flags.len(),
            records.len()
        );
    }
    let (k, n) = (flags.iter().filter(|f| **f).count(), flags.len());
    let (low, high) = vfbench_report::stats::proportion::wilson_interval(k, n, vfbench_report::stats::proportion::Z_95)
        .context("a share of no records")?;
    Ok([k as f64 / n as f64, low, high][bound])
}

#[cfg(test)]
mod tests {
    use super::*;

    const RECORDS: &str = r#"{"id":"a","condition":"no-fixture","participant":1,"metrics":{"success":false,"jams":12,"t":null}}
{"id":"b","condition":"no-fixture","participant":2,"metrics":{"success":false,"jams":16,"t":null}}
{"id":"c","condition":"no-fixture","participant":3,"metrics":{"success":true,"jams":1,"t":7.5}}
{"id":"d","condition":"prob-multi-modal","participant":1,"metrics":{"success":true,"jams":0,"t":4.5}}
"#;

    #[test]
    fn counts_extremes_and_averages_over_the_kept_records() {
        let v = |s: &str| records_value(RECORDS, s).unwrap();
        assert_eq!(v("condition=no-fixture,metrics.success=false | count"), 2.0);
        assert_eq!(v("condition=no-fixture,metrics.success=false | min metrics.jams"), 12.0);
        assert_eq!(v("condition=no-fixture,metrics.success=false | max metrics.jams"), 16.0);
        assert_eq!(v("condition!=prob-multi-modal | mean metrics.jams"), 29.0 / 3.0);
        assert_eq!(v(" | median metrics.jams"), 6.5);
        assert_eq!(v("condition=no-fixture \\| count"), 3.0, "a table cell's escaped bar");
        assert_eq!(v("participant=1 | sum metrics.t"), 4.5);
        assert_eq!(v("metrics.t=null | count"), 2.0);
        assert_eq!(v("metrics.success=true | median metrics.t"), 6.0);
        assert_eq!(v("metrics.jams<=12 | count"), 3.0);
        assert_eq!(v("metrics.jams<12 | max metrics.jams"), 1.0);
        assert_eq!(v("metrics.jams>1,metrics.jams>=16 | count"), 1.0);
        // A difference of two fields: t − jams where t is a number (records c and d).
        assert_eq!(v("metrics.success=true | mean metrics.t - metrics.jams"), (6.5 + 4.5) / 2.0);
        assert_eq!(v(" | max metrics.t - participant"), 4.5, "records whose t is null are left out");
        // Any of several values, or none of them.
        assert_eq!(v("participant=1;3 | count"), 3.0);
        assert_eq!(v("participant=1;3,condition=no-fixture | sum metrics.jams"), 13.0);
        assert_eq!(v("participant!=1;3 | count"), 1.0);
        assert_eq!(v("condition=prob-multi-modal;nothing | count"), 1.0);
        assert_eq!(v("metrics.t>5 | min metrics.t"), 7.5, "a null is no number: not kept");
        // An array's entry by its index, and an index past its end is no value.
        let arrays = "{\"sd\":[1.0,2.0,3.0]}\n{\"sd\":[4.0,5.0,0.5]}\n";
        assert_eq!(records_value(arrays, " | max sd.2").unwrap(), 3.0);
        assert_eq!(records_value(arrays, "sd.0>2 | min sd.1").unwrap(), 5.0);
        assert!(records_value(arrays, " | max sd.3").is_err());
        // Shares of a boolean and their Wilson bounds: 2 of the 4 records succeeded; 2 of 4 by
        // hand with z = 1.96: centre 0.5, half-width 1.96 √(1/16 + 0.9604/64) / 1.9604 ≈ 0.3503.
        assert_eq!(v(" | share metrics.success"), 0.5);
        let half = vfbench_report::stats::proportion::Z_95 * (1.0 / 16.0 + vfbench_report::stats::proportion::Z_95.powi(2) / 64.0).sqrt()
            / (1.0 + vfbench_report::stats::proportion::Z_95.powi(2) / 4.0);
        assert!((v(" | wilson_low metrics.success") - (0.5 - half)).abs() < 1e-12 && (half - 0.3503).abs() < 1e-3);
        assert!((v(" | wilson_high metrics.success") - (0.5 + half)).abs() < 1e-12);
        // A field that is not true or false in every kept record is refused.
        assert!(records_value(RECORDS, " | share metrics.jams").is_err());
    }

    #[test]
    fn selectors_that_select_nothing_or_are_misspelt_are_refused() {
        let e = |s: &str| records_value(RECORDS, s).unwrap_err().to_string();
        assert!(e("condition=nothing | max metrics.jams").contains("no kept record"), "{}", e("condition=nothing | max metrics.jams"));
        assert!(e("condition=no-fixture").contains("FILTERS | AGGREGATE"));
        assert!(e("condition | count").contains("PATH=VALUE"));
        assert!(e("condition<abc | count").contains("compares with a number"));
        assert!(e(" | mode metrics.jams").contains("count, min, max"));
        assert!(e(" | max").contains("needs a FIELD"));
        assert_eq!(records_value(RECORDS, "condition=nothing | count").unwrap(), 0.0);
    }
}
