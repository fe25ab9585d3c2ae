//! People beside the simulated population: Table I of the trials people played with `vfbench
//! play` (the records with a `person` entry) beside a simulated study's, with the NASA-TLX and
//! SUS filled from the people's answers, and each metric's difference (people − simulated) with
//! a 95 % percentile-bootstrap interval over participants (each group resampled on its own,
//! `stats::bootstrap::difference_interval_with_mc_error`) and the Monte-Carlo error of its bounds.
//!
//! | column | over |
//! |---|---|
//! | inserted | every trial of the condition |
//! | manipulation time, mean [SD] (s) | the inserted trials (10 cm above the board to the insertion, the paper's) |
//! | raw TLX, mean [SD] (0–20) | the trials whose TLX was answered |
//! | SUS, mean [SD] (0–100) | the blocks whose SUS was answered |
//!
//! A simulated person answers no questionnaire: the paper's Table I stands beside the people's.

use std::fmt::Write as _;

use serde::Serialize;
use vfbench_study::study::TrialRecord;
use vfbench_trial::condition::Condition;

use crate::stats::bootstrap::difference_interval_with_mc_error;
use crate::stats::{mean, sample_variance};
use crate::summary::PAPER_TABLE_I;

/// Resamples per interval.
pub const RESAMPLES: usize = 10_000;
/// Other seeds for the Monte-Carlo error of the bounds.
pub const MC_REPEATS: usize = 10;

/// One group's figures for a condition.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Group {
    /// Participants (people: person ids; simulated: participant numbers).
    pub participants: usize,
    /// Trials.
    pub trials: usize,
    /// Inserted trials.
    pub inserted: usize,
    /// Manipulation time over the inserted trials (s): mean and SD (None without two).
    pub time_mean_s: Option<f64>,
    /// …
    pub time_sd_s: Option<f64>,
}

/// A mean, SD and count.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Spread {
    /// The mean.
    pub mean: f64,
    /// The sample SD (NaN for one value).
    pub sd: f64,
    /// How many values.
    pub n: usize,
}

/// people − simulated, with its 95 % interval and the bounds' Monte-Carlo error.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Difference {
    /// The difference of the two groups' statistics.
    pub estimate: f64,
    /// The interval's bounds.
    pub low: f64,
    /// …
    pub high: f64,
    /// The SD of the bounds over other resampling seeds.
    pub mc_error: f64,
}

/// One condition's row.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PeopleRow {
    /// The condition.
    pub condition: Condition,
    /// The people's trials.
    pub people: Group,
    /// The simulated population's.
    pub simulated: Group,
    /// Inserted fraction, people − simulated.
    pub inserted_difference: Option<Difference>,
    /// Mean manipulation time (s), people − simulated.
    pub time_difference_s: Option<Difference>,
    /// The people's raw TLX.
    pub tlx: Option<Spread>,
    /// The people's SUS.
    pub sus: Option<Spread>,
}

fn spread(v: &[f64]) -> Option<Spread> {
    (!v.is_empty()).then(|| Spread { mean: mean(v), sd: if v.len() > 1 { sample_variance(v).sqrt() } else { f64::NAN }, n: v.len() })
}

fn inserted_fraction(trials: &[&&TrialRecord]) -> f64 {
    trials.iter().filter(|r| r.success()).count() as f64 / trials.len() as f64
}

fn times(trials: &[&&TrialRecord]) -> Vec<f64> {
    trials.iter().filter(|r| r.success()).filter_map(|r| r.metrics.as_ref().and_then(|m| m.manipulation_time_s)).collect()
}

fn mean_time(trials: &[&&TrialRecord]) -> f64 {
    let t = times(trials);
    if t.is_empty() {
        f64::NAN
    } else {
        mean(&t)
    }
}

/// A group's records of `condition`, one cluster per participant (`key`).
fn clusters(records: &[TrialRecord], condition: Condition, key: impl Fn(&TrialRecord) -> String) -> Vec<Vec<&TrialRecord>> {
    let mut by: std::collections::BTreeMap<String, Vec<&TrialRecord>> = std::collections::BTreeMap::new();
    for r in records.iter().filter(|r| r.plan.condition == condition) {
        by.entry(key(r)).or_default().push(r);
    }
    by.into_values().collect()
}

fn group(clusters: &[Vec<&TrialRecord>]) -> Group {
    let all: Vec<&&TrialRecord> = clusters.iter().flatten().collect();
    let t = spread(&times(&all));
    Group {
        participants: clusters.len(),
        trials: all.len(),
        inserted: all.iter().filter(|r| r.success()).count(),
        time_mean_s: t.map(|s| s.mean),
        time_sd_s: t.map(|s| s.sd).filter(|s| s.is_finite()),
    }
}

fn difference(a: &[Vec<&TrialRecord>], b: &[Vec<&TrialRecord>], statistic: fn(&[&&TrialRecord]) -> f64, seed: u64) -> Option<Difference> {
    let (all_a, all_b): (Vec<&&TrialRecord>, Vec<&&TrialRecord>) = (a.iter().flatten().collect(), b.iter().flatten().collect());
    let estimate = statistic(&all_a) - statistic(&all_b);
    if a.is_empty() || b.is_empty() || !estimate.is_finite() {
        return None;
    }
    let (low, high, mc_error) = difference_interval_with_mc_error(a, b, statistic, RESAMPLES, seed, MC_REPEATS);
    Some(Difference { estimate, low, high, mc_error })
}

/// Table I of `people`'s person records beside `simulated`'s records, per condition the people
/// played (Table I's order first). Records of `people` without a person entry are left out.
pub fn people_rows(people: &[TrialRecord], simulated: &[TrialRecord], seed: u64) -> Vec<PeopleRow> {
    let people: Vec<TrialRecord> = people.iter().filter(|r| r.person.is_some()).cloned().collect();
    let mut conditions: Vec<Condition> = PAPER_TABLE_I.iter().map(|p| p.condition).collect();
    for r in &people {
        if !conditions.contains(&r.plan.condition) {
            conditions.push(r.plan.condition);
        }
    }
    let person_of = |r: &TrialRecord| r.person.as_ref().map(|p| p.person_id.clone()).unwrap_or_default();
    conditions
        .into_iter()
        .filter_map(|condition| {
            let a = clusters(&people, condition, person_of);
            if a.is_empty() {
                return None;
            }
            let b = clusters(simulated, condition, |r| format!("{:06}", r.plan.participant));
            let answers = |f: &dyn Fn(&TrialRecord) -> Option<f64>| spread(&a.iter().flatten().filter_map(|r| f(r)).collect::<Vec<_>>());
            Some(PeopleRow {
                condition,
                people: group(&a),
                simulated: group(&b),
                inserted_difference: difference(&a, &b, inserted_fraction, seed),
                time_difference_s: difference(&a, &b, mean_time, seed),
                tlx: answers(&|r| r.person.as_ref()?.tlx.as_ref().map(|t| t.raw())),
                sus: answers(&|r| r.person.as_ref()?.sus.as_ref().map(|s| s.score())),
            })
        })
        .collect()
}

fn mean_sd(mean: Option<f64>, sd: Option<f64>) -> String {
    match (mean, sd) {
        (Some(m), Some(s)) => format!("{m:.1} [{s:.1}]"),
        (Some(m), None) => format!("{m:.1}"),
        _ => "–".into(),
    }
}

fn interval(d: Option<Difference>, scale: f64) -> String {
    d.map_or_else(
        || "–".into(),
        |d| format!("{:+.1} [{:+.1}, {:+.1}] ± {:.1}", d.estimate * scale, d.low * scale, d.high * scale, d.mc_error * scale),
    )
}

/// The page: the table and what each column is over, under `header` (the command and sources).
pub fn people_page(rows: &[PeopleRow], header: &str) -> String {
    let mut md = String::from("# People beside the simulated population\n\n");
    let _ = writeln!(md, "{header}\n");
    md.push_str("| condition | people | inserted | simulated | inserted | difference, percentage points [95 %] ± MC | time people s | time simulated s | difference s [95 %] ± MC | raw TLX people | paper | SUS people | paper |\n");
    md.push_str("|---|---:|---:|---:|---:|---|---:|---:|---|---:|---:|---:|---:|\n");
    for r in rows {
        let paper = PAPER_TABLE_I.iter().find(|p| p.condition == r.condition);
        let spread = |s: Option<Spread>| s.map_or_else(|| "–".into(), |s| mean_sd(Some(s.mean), s.sd.is_finite().then_some(s.sd)));
        let _ = writeln!(
            md,
            "| {} | {} | {}/{} | {} | {}/{} | {} | {} | {} | {} | {} | {} | {} | {} |",
            r.condition.name(),
            r.people.participants,
            r.people.inserted,
            r.people.trials,
            r.simulated.participants,
            r.simulated.inserted,
            r.simulated.trials,
            interval(r.inserted_difference, 100.0),
            mean_sd(r.people.time_mean_s, r.people.time_sd_s),
            mean_sd(r.simulated.time_mean_s, r.simulated.time_sd_s),
            interval(r.time_difference_s, 1.0),
            spread(r.tlx),
            paper.map_or_else(|| "–".into(), |p| format!("{:.1} ({:.1})", p.tlx.0, p.tlx.1)),
            spread(r.sus),
            paper.map_or_else(|| "–".into(), |p| format!("{:.1} ({:.1})", p.sus.0, p.sus.1)),
        );
    }
    let _ = write!(
        md,
        "\nPeople: the trials of the person folders, one participant per person id; simulated: the study's trials, one participant per \
         participant number. Inserted over every trial; time over the inserted trials (10 cm above the board to the insertion); the \
         raw TLX (the mean of the six marks, 0–20) over the trials answered; the SUS (0–100) over the blocks answered. Differences \
         are people − simulated, with the 95 % percentile interval over {RESAMPLES} resamples of each group's participants and, after \
         ±, the SD of its bounds over {MC_REPEATS} other resampling seeds. The paper's TLX and SUS (its Table I; brackets labelled \
         \"variance\" there) stand beside the people's: a simulated person answers no questionnaire.\n"
    );
    md
}
