//! Figures quoted in hand-written pages (the READMEs of results/), each checked against the
//! file it comes from by `vfbench verify`.
//!
//! A quoted figure is a Markdown link whose title starts with `=`:
//!
//! ```text
//! [41/45](summary.csv "= prob-multi-modal/inserted")
//! ```
//!
//! It renders as the figure, linked to its source, with the selector as its tooltip, so a reader
//! sees where each number comes from and the check sees what to compare.
//!
//! | source | selector | the value |
//! |---|---|---|
//! | `.csv` | `ROW/COLUMN`: the first row whose first cells are ROW's `&`-separated keys | the cell |
//! | `.csv` | `FILTERS \| AGGREGATE [FIELD]` over its rows, each a record of its columns (a cell that reads as a number or `true`/`false` is one) | the aggregate |
//! | `.json` | a JSON pointer, `/inferences/0/anova/0/p_gg` | the number there |
//! | `.json` | a pointer to an array, then `FILTERS \| AGGREGATE [FIELD]` over its entries: `/history inserted=8 \| count` | the aggregate |
//! | `.jsonl` (trial records) | `FILTERS \| AGGREGATE [FIELD]`: a count, min, max, mean, median or sum over the records the filters keep ([`crate::quoted_records`]) | the aggregate |
//! | several `.jsonl` joined by `+` (`a/trials.jsonl+b/trials.jsonl`) | as one `.jsonl`: the records of all pooled | the aggregate over them |
//! | `.txt`, `.md` (tool output, a generated page) | `after TEXT`: TEXT occurs once in the file | the first number after it |
//! | `.txt`, `.md` | `line TEXT #K`: one line of the file contains TEXT | that line's K-th number (from 1) |
//! | `.gmm` (a trajectory fixture, models/fixtures/) | `last mean K` or `last sd K`: the component whose mean time is latest | its mean's K-th entry (t, x, y, z, qw, qx, qy, qz), or the square root of its covariance's K-th diagonal entry (t, x, y, z, then the rotation's tangent) |
//! | any | the selector then ` * K` | the value times K (a fraction as a percentage: `* 100`) |
//!
//! The figure is the first number in the link's text (its minus `-` or `−`); it must equal the
//! value rounded to as many decimals as the figure shows. The source path is relative to the
//! page, as the link is.

use std::path::Path;

use anyhow::{bail, Context, Result};

/// One quoted figure: the link's text, its target file and selector, and its line (from 1).
#[derive(Debug, Clone, PartialEq)]
pub struct Quote {
    /// The link's text (its first number is the figure).
    pub text: String,
    /// The linked file, relative to the page.
    pub target: String,
    /// The selector after `= `.
    pub selector: String,
    /// The line (1-based).
    pub line: usize,
}

/// Every quoted figure of a Markdown page, in order (code, in backticks or fenced, is text
/// about the syntax, not a quote).
pub fn quotes(markdown: &str) -> Vec<Quote> {
    let mut found = Vec::new();
    let mut fenced = false;
    for (i, line) in markdown.lines().enumerate() {
        if line.trim_start().starts_with("```") {
            fenced = !fenced;
            continue;
        }
        if fenced {
            continue;
        }
        let prose = without_code_spans(line);
        let mut rest = prose.as_str();
        while let Some(close) = rest.find("](") {
            let (before, after) = rest.split_at(close);
            let after = &after[2..];
            let Some(open) = before.rfind('[') else {
                rest = after;
                continue;
            };
            let Some(mut end) = after.find(')') else { break };
            // A selector's title may hold parentheses of its own (`line opencv (lib) #1`): the
            // link then ends at the `")` that closes the title.
            if let Some(title) = after[..end].find(" \"= ") {
                if let Some(close) = after[title..].find("\")") {
                    end = title + close + 1;
                }
            }
            let inside = &after[..end];
            if let Some((target, title)) = inside.split_once(" \"= ") {
                // A title that does not close where the link does is kept as it is, so that
                // the check names it instead of passing over a figure that looks quoted.
                let selector = title.strip_suffix('"').unwrap_or(title);
                found.push(Quote {
                    text: before[open + 1..].to_string(),
                    target: target.trim().to_string(),
                    selector: selector.trim().to_string(),
                    line: i + 1,
                });
            }
            rest = &after[end + 1..];
        }
    }
    found
}

/// `line` with every inline code span (between a pair of backticks) blanked.
fn without_code_spans(line: &str) -> String {
    let mut inside = false;
    line.chars()
        .map(|c| {
            if c == '`' {
                inside = !inside;
                ' '
            } else if inside {
                ' '
            } else {
                c
            }
        })
        .collect()
}

/// The first number in `text` and its decimals: `"11.1 [9.9] s"` → (11.1, 1), `"−0.1"` → (−0.1, 1),
/// and a p value without its leading zero, as APA style writes it: `"p = .13"` → (0.13, 2).
pub fn first_number(text: &str) -> Option<(f64, usize)> {
    let text = text.replace('−', "-");
    let first_digit = text.find(|c: char| c.is_ascii_digit())?;
    let bare_fraction = text[..first_digit].ends_with('.');
    let start = if bare_fraction { first_digit - 1 } else { first_digit };
    let negative = text[..start].ends_with('-');
    let digits: String = text[start..].chars().take_while(|c| c.is_ascii_digit() || *c == '.').collect();
    let digits = digits.trim_end_matches('.');
    let digits = if bare_fraction { format!("0{digits}") } else { digits.to_string() };
    let decimals = digits.split_once('.').map_or(0, |(_, d)| d.len());
    let value: f64 = digits.parse().ok()?;
    Some((if negative { -value } else { value }, decimals))
}

/// A selector without its scale ` * K`, and K (1 without one).
fn scaled(selector: &str) -> Result<(&str, f64)> {
    Ok(match selector.split_once(" * ") {
        Some((s, k)) => (s.trim(), k.trim().parse::<f64>().with_context(|| format!("` * {k}`: not a number"))?),
        None => (selector, 1.0),
    })
}

/// The value a selector picks from `target` relative to `folder`: one file, or several
/// `.jsonl` joined by `+`, whose records are pooled.
pub fn value_in(folder: &Path, target: &str, selector: &str) -> Result<f64> {
    if !target.contains('+') {
        return value_of(&folder.join(target), selector);
    }
    let (selector, scale) = scaled(selector)?;
    let mut pooled = String::new();
    for part in target.split('+') {
        let source = folder.join(part);
        if source.extension().and_then(|e| e.to_str()) != Some("jsonl") {
            bail!("`{part}`: only .jsonl sources can be pooled with `+`");
        }
        pooled += &std::fs::read_to_string(&source).with_context(|| format!("reading {}", source.display()))?;
        pooled.push('\n');
    }
    Ok(crate::quoted_records::records_value(&pooled, selector)? * scale)
}

/// The value a selector picks from the file at `source`.
pub fn value_of(source: &Path, selector: &str) -> Result<f64> {
    let (selector, scale) = scaled(selector)?;
    let text = std::fs::read_to_string(source).with_context(|| format!("reading {}", source.display()))?;
    let value = match source.extension().and_then(|e| e.to_str()) {
        Some("csv") if selector.contains('|') => crate::quoted_records::aggregate(csv_records(&text)?, selector)?,
        Some("csv") => csv_value(&text, selector)?,
        Some("json") => {
            let json: serde_json::Value = serde_json::from_str(&text).with_context(|| format!("{}: not JSON", source.display()))?;
            if selector.contains('|') {
                // `POINTER FILTERS | AGGREGATE`: the records are the array's entries.
                let end = selector.find([' ', '|']).unwrap_or(selector.len());
                let (pointer, rest) = selector.split_at(end);
                let array = json.pointer(pointer).and_then(|v| v.as_array()).with_context(|| format!("`{pointer}` is no array in it"))?;
                crate::quoted_records::aggregate(array.clone(), rest)?
            } else {
                let at = json.pointer(selector).with_context(|| format!("no `{selector}` in it"))?;
                at.as_f64().with_context(|| format!("`{selector}` is {at}, not a number"))?
            }
        }
        Some("jsonl") => crate::quoted_records::records_value(&text, selector)?,
        Some("txt" | "md") => text_value(&text, selector)?,
        Some("gmm") => gmm_value(&text, selector)?,
        other => bail!("a source must be .csv, .json, .jsonl, .txt, .md or .gmm, not {other:?}"),
    };
    Ok(value * scale)
}

/// `after TEXT`: the first number after TEXT, which must occur exactly once in `text` (so the
/// figure it names cannot be another's); `line TEXT #K`: the K-th number of the one line that
/// contains TEXT.
fn text_value(text: &str, selector: &str) -> Result<f64> {
    if let Some(rest) = selector.strip_prefix("line ") {
        let (anchor, k) = rest.rsplit_once(" #").with_context(|| format!("`{selector}`: a line selector is `line TEXT #K`"))?;
        let k: usize = k.parse().ok().filter(|k| *k >= 1).with_context(|| format!("`#{k}`: K counts from 1"))?;
        let lines: Vec<&str> = text.lines().filter(|l| l.contains(anchor)).collect();
        let [line] = lines[..] else {
            bail!("`{anchor}` is on {} lines, not one", lines.len());
        };
        let numbers = numbers_in(line);
        return numbers.get(k - 1).copied().with_context(|| format!("the line of `{anchor}` has {} numbers, not {k}", numbers.len()));
    }
    let anchor =
        selector.strip_prefix("after ").with_context(|| format!("`{selector}`: a text selector is `after TEXT` or `line TEXT #K`"))?;
    let occurrences = text.matches(anchor).count();
    if occurrences != 1 {
        bail!("`{anchor}` occurs {occurrences} times, not once");
    }
    let start = text.find(anchor).map_or(0, |at| at + anchor.len());
    let (value, _) = first_number(&text[start..]).with_context(|| format!("no number after `{anchor}`"))?;
    Ok(value)
}

/// `last mean K` or `last sd K` of a GMM file, read by the controller's own reader
/// (`Gmm::from_text`): of the component whose mean time is latest.
fn gmm_value(text: &str, selector: &str) -> Result<f64> {
    const MEAN: usize = 8;
    const TANGENT: usize = 7;
    let gmm = vfbench_controller::gmm::Gmm::from_text(text)?;
    let last = gmm.components.iter().max_by(|a, b| a.t.total_cmp(&b.t)).context("no component in it")?;
    let parts: Vec<&str> = selector.split_whitespace().collect();
    let (what, k) = match parts[..] {
        ["last", what, k] => (what, k.parse::<usize>().with_context(|| format!("`{k}`: not an index"))?),
        _ => bail!("`{selector}`: a GMM selector is `last mean K` or `last sd K`"),
    };
    let (p, q) = (last.pose.position, last.pose.rotation);
    let mean = [last.t, p.x, p.y, p.z, q.w, q.x, q.y, q.z];
    match what {
        "mean" if k < MEAN => Ok(mean[k]),
        "sd" if k < TANGENT => Ok(last.cov[(k, k)].sqrt()),
        _ => bail!("`{selector}`: K is below {MEAN} for a mean, below {TANGENT} for an SD"),
    }
}

/// Every number in `line`, in order (as [`first_number`] reads one).
fn numbers_in(line: &str) -> Vec<f64> {
    let mut numbers = Vec::new();
    let mut rest = line;
    while let Some(start) = rest.find(|c: char| c.is_ascii_digit()) {
        let end = rest[start..].find(|c: char| !(c.is_ascii_digit() || c == '.')).map_or(rest.len(), |n| start + n);
        // The sign and a bare leading '.' sit just before the digits: read from one character back.
        let from = rest[..start].char_indices().next_back().map_or(start, |(i, _)| i);
        if let Some((value, _)) = first_number(&rest[from..end]) {
            numbers.push(value);
        }
        rest = &rest[end..];
    }
    numbers
}

/// A CSV's rows as records keyed by its header: a cell that reads as an integer, a number or
/// `true`/`false` is that JSON value, any other a string.
fn csv_records(text: &str) -> Result<Vec<serde_json::Value>> {
    let mut reader = csv::Reader::from_reader(text.as_bytes());
    let header = reader.headers()?.clone();
    let mut records = Vec::new();
    for row in reader.records() {
        let row = row?;
        let record: serde_json::Map<String, serde_json::Value> = header
            .iter()
            .zip(row.iter())
            .map(|(column, cell)| {
                let value = if let Ok(i) = cell.parse::<i64>() {
                    serde_json::Value::from(i)
                } else if let Some(x) = cell.parse::<f64>().ok().and_then(serde_json::Number::from_f64) {
                    serde_json::Value::Number(x)
                } else if let Ok(b) = cell.parse::<bool>() {
                    serde_json::Value::Bool(b)
                } else {
                    serde_json::Value::String(cell.to_string())
                };
                (column.to_string(), value)
            })
            .collect();
        records.push(serde_json::Value::Object(record));
    }
    Ok(records)
}

fn csv_value(text: &str, selector: &str) -> Result<f64> {
    let (row, column) = selector.rsplit_once('/').with_context(|| format!("`{selector}`: a CSV selector is ROW/COLUMN"))?;
    let keys: Vec<&str> = row.split('&').collect();
    let mut reader = csv::Reader::from_reader(text.as_bytes());
    let header = reader.headers()?.clone();
    let index = header.iter().position(|h| h == column).with_context(|| format!("no column `{column}`"))?;
    for record in reader.records() {
        let record = record?;
        if keys.iter().enumerate().all(|(i, k)| record.get(i) == Some(*k)) {
            let cell = record.get(index).unwrap_or("");
            return cell.parse().with_context(|| format!("`{row}/{column}` is `{cell}`, not a number"));
        }
    }
    bail!("no row `{row}`")
}

/// What is wrong with each quoted figure of the page at `page` (empty: every one holds).
pub fn check(page: &Path) -> Result<Vec<String>> {
    let markdown = std::fs::read_to_string(page).with_context(|| format!("reading {}", page.display()))?;
    let folder = page.parent().unwrap_or(Path::new(""));
    let mut problems = Vec::new();
    for q in quotes(&markdown) {
        let at = format!("line {}: `{}` (from {} \"= {}\")", q.line, q.text, q.target, q.selector);
        let Some((figure, decimals)) = first_number(&q.text) else {
            problems.push(format!("{at} shows no number"));
            continue;
        };
        match value_in(folder, &q.target, &q.selector) {
            Err(e) => problems.push(format!("{at}: {e:#}")),
            Ok(value) => {
                // The value as the figure would show it (−0.0 equals 0.0).
                let rounded = format!("{value:.decimals$}").parse::<f64>().unwrap_or(f64::NAN);
                if (rounded - figure).abs() > 1e-9 || !rounded.is_finite() {
                    problems.push(format!("{at}: the source gives {value:.prec$}", prec = decimals + 2));
                }
            }
        }
    }
    Ok(problems)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn links_with_a_selector_title_are_quotes_and_other_links_are_not() {
        let md = "| P = 2 | [41/45](summary.csv \"= prob-multi-modal/inserted\") | [11.1 [9.9]](x.csv \"= a/b\") |\n\
                  see [report.md](report.md) and [the p](report.json \"= /inferences/0/anova/0/p_gg\").";
        let q = quotes(md);
        assert_eq!(q.len(), 3, "{q:?}");
        assert_eq!(
            (q[0].text.as_str(), q[0].target.as_str(), q[0].selector.as_str(), q[0].line),
            ("41/45", "summary.csv", "prob-multi-modal/inserted", 1)
        );
        assert_eq!(q[2].selector, "/inferences/0/anova/0/p_gg");
        assert_eq!(q[2].line, 2);
        // A title with parentheses of its own ends at the `")` that closes it.
        let md = "the library ([43 s](t.txt \"= line vfbench 0.1.0 (lib) #1\")) and [2](s.csv \"= a/b\")";
        let found = quotes(md);
        assert_eq!(found.len(), 2, "{found:?}");
        assert_eq!((found[0].text.as_str(), found[0].selector.as_str()), ("43 s", "line vfbench 0.1.0 (lib) #1"));
        assert_eq!(found[1].selector, "a/b");
        // Syntax shown as code is no quote.
        assert!(quotes("write `[41/45](summary.csv \"= a/b\")` for a figure\n```\n[1](x.csv \"= a/b\")\n```").is_empty());
    }

    #[test]
    fn a_text_source_gives_the_number_after_its_anchor() {
        let text = "565 units; wall 471 s; CPU 892 s; CPU / wall 1.89\nstart  316.8    85.9 s  opencv\n";
        assert_eq!(text_value(text, "after units; wall").unwrap(), 471.0);
        assert_eq!(text_value(text, "after CPU / wall").unwrap(), 1.89);
        assert_eq!(text_value(text, "after 316.8").unwrap(), 85.9);
        // An anchor found twice or not at all names no figure.
        assert!(text_value(text, "after CPU").unwrap_err().to_string().contains("2 times"));
        assert!(text_value(text, "after GPU").unwrap_err().to_string().contains("0 times"));
        assert!(text_value(text, "wall").is_err());
        assert!(text_value(text, "after opencv").is_err());
        let families = "     618  37.9 %  other\n     411  25.2 %  rerun SDK (re_*)\n";
        assert_eq!(text_value(families, "line rerun SDK #1").unwrap(), 411.0);
        assert_eq!(text_value(families, "line rerun SDK #2").unwrap(), 25.2);
        assert_eq!(text_value(text, "line units; wall #4").unwrap(), 1.89);
        assert!(text_value(families, "line %  #1").unwrap_err().to_string().contains("2 lines"));
        assert!(text_value(families, "line other #3").unwrap_err().to_string().contains("2 numbers"));
        assert!(text_value(families, "line other #0").is_err());
        assert_eq!(numbers_in("2 × 471 −892 = .5"), vec![2.0, 471.0, -892.0, 0.5]);
    }

    #[test]
    fn rows_of_a_csv_and_entries_of_a_json_array_are_records() {
        let dir = std::env::temp_dir().join(format!("vfbench-quoted-rows-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let csv = dir.join("h.csv");
        std::fs::write(&csv, "index,inserted,time_mean_s,ok\n0,7,22.7,false\n1,8,22.2,true\n2,8,22.4,true\n3,0,,false\n").unwrap();
        assert_eq!(value_of(&csv, "inserted=8 | count").unwrap(), 2.0);
        assert_eq!(value_of(&csv, "inserted>=7 | max time_mean_s").unwrap(), 22.7);
        assert_eq!(value_of(&csv, "| share ok").unwrap(), 0.5);
        // ROW/COLUMN still reads one cell.
        assert_eq!(value_of(&csv, "2/time_mean_s").unwrap(), 22.4);
        let json = dir.join("t.json");
        std::fs::write(&json, r#"{"history": [{"inserted": 7}, {"inserted": 8}, {"inserted": 8}], "n": 3}"#).unwrap();
        assert_eq!(value_of(&json, "/history inserted=8 | count").unwrap(), 2.0);
        assert_eq!(value_of(&json, "/history | min inserted").unwrap(), 7.0);
        assert!(value_of(&json, "/n | count").unwrap_err().to_string().contains("no array"));
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn a_gmm_gives_its_latest_components_mean_and_sd() {
        let dir = std::env::temp_dir().join(format!("vfbench-quoted-gmm-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        // Two components: the first is later (t = 0.9); its covariance's z entry is 4e-4 (SD 0.02).
        let component = |t: f64, y: f64, zz: f64| {
            // A valid covariance (the reader refuses one that is not positive definite): 1e-4 on
            // the diagonal, zz for z.
            let mut cov = vec![0.0; 49];
            for i in 0..7 {
                cov[i * 7 + i] = 1e-4;
            }
            cov[3 * 7 + 3] = zz;
            let numbers: Vec<String> = [0.5, t, 0.1, y, 0.3, 1.0, 0.0, 0.0, 0.0].iter().chain(&cov).map(|x| format!("{x:e}")).collect();
            numbers.join(" ")
        };
        let gmm = dir.join("f.gmm");
        std::fs::write(&gmm, format!("# a comment\n{}\n{}\n", component(0.9, -0.022, 4e-4), component(0.2, 0.5, 1.0))).unwrap();
        assert_eq!(value_of(&gmm, "last mean 2").unwrap(), -0.022);
        assert!((value_of(&gmm, "last sd 3 * 1000").unwrap() - 20.0).abs() < 1e-9);
        assert!(value_of(&gmm, "last sd 7").is_err());
        assert!(value_of(&gmm, "first mean 0").is_err());
        std::fs::write(&gmm, "1 2 3\n").unwrap();
        assert!(value_of(&gmm, "last mean 0").unwrap_err().to_string().contains("found 3"));
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn the_first_number_and_its_decimals() {
        assert_eq!(first_number("41/45"), Some((41.0, 0)));
        assert_eq!(first_number("11.1 [9.9] s"), Some((11.1, 1)));
        assert_eq!(first_number("−0.10 ± 0.18"), Some((-0.1, 2)));
        assert_eq!(first_number("p = 0.322."), Some((0.322, 3)));
        assert_eq!(first_number("p = .13"), Some((0.13, 2)));
        assert_eq!(first_number("GG p = .015,"), Some((0.015, 3)));
        assert_eq!(first_number("none"), None);
    }

    #[test]
    fn a_figure_is_checked_against_its_source_to_its_decimals() {
        let dir = std::env::temp_dir().join(format!("vfbench-quoted-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        std::fs::write(dir.join("s.csv"), "condition,set,time_mean_s,rate\nP2,1,11.0616,0.9111\nP2,2,-0.104,0.5\n").unwrap();
        std::fs::write(dir.join("r.json"), r#"{"a": [{"p": 0.32201}]}"#).unwrap();
        let page = dir.join("README.md");
        let write = |md: &str| std::fs::write(&page, md).unwrap();
        write(
            "[11.1 s](s.csv \"= P2/time_mean_s\"), [91 %](s.csv \"= P2/rate * 100\"), [−0.10](s.csv \"= P2&2/time_mean_s\"), \
             [p = 0.322](r.json \"= /a/0/p\")",
        );
        assert_eq!(check(&page).unwrap(), Vec::<String>::new());
        // One figure changed, one selector that selects nothing, one source that is missing.
        write("[11.2 s](s.csv \"= P2/time_mean_s\") [1](s.csv \"= P3/rate\") [2](gone.csv \"= P2/rate\") [−0.11](s.csv \"= P2&2/time_mean_s\")");
        let problems = check(&page).unwrap();
        assert_eq!(problems.len(), 4, "{problems:?}");
        assert!(problems[0].contains("`11.2 s`") && problems[0].contains("the source gives 11.062"), "{}", problems[0]);
        assert!(problems[1].contains("no row `P3`"), "{}", problems[1]);
        assert!(problems[2].contains("gone.csv"), "{}", problems[2]);
        assert!(problems[3].contains("the source gives -0.104"), "{}", problems[3]);
        // The sign counts.
        write("[0.10](s.csv \"= P2&2/time_mean_s\")");
        assert_eq!(check(&page).unwrap().len(), 1);
        // A title that never closes is still checked, not passed over.
        write("[7](s.csv \"= P2/rate)");
        assert_eq!(check(&page).unwrap().len(), 1);
        // Records pooled over two files: 3 of 4 succeeded, 75 %; a CSV cannot be pooled.
        std::fs::write(dir.join("a.jsonl"), "{\"ok\":true}\n{\"ok\":false}\n").unwrap();
        std::fs::write(dir.join("b.jsonl"), "{\"ok\":true}\n{\"ok\":true}").unwrap();
        write("[4](a.jsonl+b.jsonl \"= | count\") [75 %](a.jsonl+b.jsonl \"= | share ok * 100\")");
        assert_eq!(check(&page).unwrap(), Vec::<String>::new());
        write("[2](a.jsonl \"= | count\") [4](a.jsonl+s.csv \"= | count\")");
        let problems = check(&page).unwrap();
        assert!(problems.len() == 1 && problems[0].contains("only .jsonl"), "{problems:?}");
        let _ = std::fs::remove_dir_all(&dir);
    }
}
