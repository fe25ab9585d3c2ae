//! The tuning's page (tune.md) and its search history (history.csv).

use std::fmt::Write as _;
use std::path::Path;

use anyhow::Result;
use vfbench_report::report::{fmt, fmt_interval};

use super::{best, Evaluation, HeldOutRow, TuneConfig, HELD_OUT_RESAMPLES};
use crate::sensitivity::{Measure, MC_REPEATS};

fn digits_of(m: Measure) -> usize {
    match m {
        Measure::Success => 2,
        Measure::Jams => 2,
        _ => 1,
    }
}

/// The tuning page.
pub fn markdown(config: &TuneConfig, history: &[Evaluation], rows: &[HeldOutRow], command: &str, wall_s: f64) -> String {
    let mut s = String::new();
    let names: Vec<&str> = config.parameters.iter().map(|p| p.path.as_str()).collect();
    let _ = writeln!(s, "# Tuning: {}\n", names.join(", "));
    let _ = writeln!(s, "Command: `{command}` ({:.1} min).\n", wall_s / 60.0);
    let conditions: Vec<&str> = config.train.conditions.iter().map(|c| c.name()).collect();
    let _ = writeln!(
        s,
        "CMA-ES (λ = {}, {} generations, σ₀ = {} of the box, seed {}) over {} on a training population of {} participants × {} \
         trials (seed {}); objective per trial: the manipulation time if inserted, else {} s, plus {} s per N·s of effort. \
         Held out: {} participants × {} trials (seed {}), no seed shared.\n",
        config.search.population_size,
        config.search.generations,
        config.search.initial_step,
        config.search.seed,
        conditions.join(", "),
        config.train.participants,
        config.train.trials_per_condition,
        config.train.seed,
        config.objective.failure_cost_s,
        config.objective.effort_weight_s_per_n_s,
        config.held_out.participants,
        config.held_out.trials_per_condition,
        config.held_out.seed,
    );
    let _ = writeln!(s, "## Parameters\n");
    let _ = writeln!(s, "| parameter | searched | hand-set | tuned |\n|---|---|---:|---:|");
    let hand = history.first();
    let tuned = best(history);
    for (i, p) in config.parameters.iter().enumerate() {
        let v = |e: Option<&Evaluation>| e.and_then(|e| e.values.get(i)).map(|v| format!("{v:.4e}")).unwrap_or_default();
        let _ = writeln!(
            s,
            "| `{}` | [{:e}, {:e}]{} | {} | {} |",
            p.path,
            p.lower,
            p.upper,
            if p.log { " log" } else { "" },
            v(hand),
            v(tuned)
        );
    }
    history_md(&mut s, &names, history, tuned);
    held_out_md(&mut s, rows);
    s
}

/// The search history on the training population, the best evaluation marked.
fn history_md(s: &mut String, names: &[&str], history: &[Evaluation], tuned: Option<&Evaluation>) {
    let _ = writeln!(s, "\n## Search history (training population)\n");
    let _ = writeln!(s, "| # | gen | {} | inserted | time s | effort N·s | objective | penalty |", names.join(" | "));
    let _ = writeln!(s, "|---:|---:|{}---:|---:|---:|---:|---:|", "---:|".repeat(names.len()));
    for e in history {
        let values: Vec<String> = e.values.iter().map(|v| format!("{v:.3e}")).collect();
        let mark = if tuned.is_some_and(|t| t.index == e.index) { " **best**" } else { "" };
        let _ = writeln!(
            s,
            "| {}{} | {} | {} | {}/{} | {} | {} | {} | {} |",
            e.index,
            mark,
            e.generation,
            values.join(" | "),
            e.inserted,
            e.trials,
            fmt(e.time_mean_s, 1),
            fmt(e.effort_mean_n_s, 1),
            fmt(e.objective, 2),
            fmt(e.penalty, 2)
        );
    }
}

/// The held-out population: hand-set and tuned values with their intervals and Monte-Carlo errors.
fn held_out_md(s: &mut String, rows: &[HeldOutRow]) {
    if rows.is_empty() {
        return;
    }
    let _ = writeln!(s, "\n## Held-out population\n");
    let _ = writeln!(
        s,
        "Estimates with 95 % percentile intervals over {HELD_OUT_RESAMPLES} participant resamples, each followed by \
             ± the Monte-Carlo error of its bounds (their SD over {MC_REPEATS} other resampling seeds: how far another \
             seed would move them); the difference is paired (same participants, same trial seeds). A difference's \
             interval excludes 0 reliably only where its bound lies several such errors from 0.\n"
    );
    let _ = writeln!(s, "| condition | measure | hand-set | tuned | tuned − hand-set |\n|---|---|---|---|---|");
    for r in rows {
        let d = digits_of(r.measure);
        let with_mc = |v: (f64, f64, f64), e: f64| format!("{} ± {}", fmt_interval(v, d), fmt(e, d + 1));
        let _ = writeln!(
            s,
            "| {} | {} | {} | {} | {} |",
            r.condition.name(),
            r.measure.name(),
            with_mc(r.hand_set, r.mc_error[0]),
            with_mc(r.tuned, r.mc_error[1]),
            with_mc(r.difference, r.mc_error[2])
        );
    }
}

/// Writes the search history as CSV (one row per evaluation).
pub fn write_history_csv(path: &Path, config: &TuneConfig, history: &[Evaluation]) -> Result<()> {
    let mut w = csv::Writer::from_writer(Vec::new());
    let mut header: Vec<String> = vec!["index".into(), "generation".into()];
    header.extend(config.parameters.iter().map(|p| p.path.clone()));
    header.extend(config.parameters.iter().map(|p| format!("u:{}", p.path)));
    header.extend(["trials", "inserted", "time_mean_s", "effort_mean_n_s", "objective", "penalty"].map(String::from));
    w.write_record(&header)?;
    for e in history {
        let mut row: Vec<String> = vec![e.index.to_string(), e.generation.to_string()];
        row.extend(e.values.iter().map(|v| v.to_string()));
        row.extend(e.unit.iter().map(|v| v.to_string()));
        row.extend([e.trials, e.inserted].map(|v| v.to_string()));
        // A value that does not exist (no insertion, no mean time) is an empty cell, as in the
        // studies' CSVs.
        row.extend(
            [e.time_mean_s, e.effort_mean_n_s, e.objective, e.penalty].map(|v| if v.is_nan() { String::new() } else { v.to_string() }),
        );
        w.write_record(&row)?;
    }
    Ok(vfbench_trial::files::write_whole(path, w.into_inner()?)?)
}
