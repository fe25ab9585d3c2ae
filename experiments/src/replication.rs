//! A study replicated over study seeds (`vfbench replication`): the same design and settings
//! under new draws of participants and trials, to show which of a study's conclusions hang on
//! one seed. Over the replications, the fraction of studies in which a test of Table II rejects
//! at α is the test's power at the study's size against the simulated population (an empirical
//! estimate, with its Wilson interval), not the post-hoc power of one study's effect size.
//!
//! | quantity | formula | function |
//! |---|---|---|
//! | power of a test | #{studies with p_GG < α} / #studies | [`powers`] |
//! | its interval | Wilson score interval (`stats::proportion`) | [`powers`] |

use std::fmt::Write as _;
use std::path::Path;

use anyhow::{bail, Result};
use serde::Serialize;

use vfbench_report::report::{study_inferences, summarise, ConditionSummary, Inference};
use vfbench_report::stats::proportion::{wilson_interval, Z_95};
use vfbench_study::study::{read_complete, StudyConfig};

/// The level the tests are counted at.
pub const ALPHA: f64 = 0.05;

/// One replication: a complete study folder's summary and tests.
#[derive(Debug, Clone, Serialize)]
pub struct Replication {
    /// The study folder.
    pub folder: String,
    /// Its study seed.
    pub seed: u64,
    /// Its revision.
    pub git_revision: String,
    /// The revision of the binary that ran the study (absent from studies made before it was
    /// recorded).
    pub binary_revision: Option<String>,
    /// Table I's rows.
    pub summary: Vec<ConditionSummary>,
    /// Table II's tests.
    pub inferences: Vec<Inference>,
}

/// How often one test of Table II rejected over the replications.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct Power {
    /// Table II's variable.
    pub variable: String,
    /// The effect (Fixture, Run, Fixture × Run).
    pub source: String,
    /// Seeds under which it rejected at 5 %.
    pub rejected: usize,
    /// Replications in which the test could be computed.
    pub of: usize,
    /// A 95 % Wilson interval of the rejection rate.
    pub interval_95: Option<(f64, f64)>,
}

/// Reads one complete study folder (its manifest and every planned trial's record).
pub fn read_replication(folder: &Path) -> Result<(StudyConfig, Replication)> {
    let (manifest, records) = read_complete(folder)?;
    let config = manifest.config;
    let replication = Replication {
        folder: vfbench_trial::files::name_in_repository(folder),
        seed: config.seed,
        git_revision: manifest.git_revision,
        binary_revision: manifest.binary_revision,
        summary: summarise(&config.all_conditions(), &records),
        inferences: study_inferences(&config, &records),
    };
    Ok((config, replication))
}

/// Refuses replications that are not one design under different seeds.
pub fn check_one_design(configs: &[(StudyConfig, Replication)]) -> Result<()> {
    let Some((first, first_r)) = configs.first() else { bail!("no study folders given") };
    let mut seeds = Vec::new();
    for (c, r) in configs {
        let mut same = c.clone();
        same.seed = first.seed;
        if same != *first {
            bail!("{} is not the design of {} under another seed (its configuration differs beyond the seed)", r.folder, first_r.folder);
        }
        if seeds.contains(&c.seed) {
            bail!("{}: study seed {} is given twice", r.folder, c.seed);
        }
        seeds.push(c.seed);
    }
    Ok(())
}

/// The rejection rate of every test (variable × effect) at [`ALPHA`], by the
/// Greenhouse–Geisser p.
pub fn powers(replications: &[Replication]) -> Vec<Power> {
    let mut out: Vec<Power> = Vec::new();
    for r in replications {
        for inference in &r.inferences {
            for row in inference.anova.iter().flatten() {
                let i = match out.iter().position(|p| p.variable == inference.variable && p.source == row.source) {
                    Some(i) => i,
                    None => {
                        out.push(Power {
                            variable: inference.variable.clone(),
                            source: row.source.clone(),
                            rejected: 0,
                            of: 0,
                            interval_95: None,
                        });
                        out.len() - 1
                    }
                };
                if row.p_gg.is_finite() {
                    out[i].of += 1;
                    if row.p_gg < ALPHA {
                        out[i].rejected += 1;
                    }
                }
            }
        }
    }
    for p in &mut out {
        p.interval_95 = wilson_interval(p.rejected, p.of, Z_95);
    }
    out
}

/// replication.md: per seed the inserted trials and mean times per condition and the tests' p,
/// then each test's rejection rate.
pub fn markdown(command: &str, replications: &[Replication], powers: &[Power]) -> String {
    let mut s = String::new();
    let _ = writeln!(s, "# Replication over study seeds\n\nCommand: `{command}`\n");
    let conditions: Vec<String> =
        replications.first().map(|r| r.summary.iter().map(|c| c.condition.name().to_string()).collect()).unwrap_or_default();
    let _ = writeln!(s, "Inserted / trials and mean manipulation time (s, inserted trials) per condition:\n");
    let _ = writeln!(s, "| seed | revision | {} |", conditions.join(" | "));
    let _ = writeln!(s, "|---:|---|{}", "---:|".repeat(conditions.len()));
    for r in replications {
        let cells: Vec<String> = r.summary.iter().map(|c| format!("{}/{}, {:.1} s", c.inserted, c.trials, c.time_mean_s)).collect();
        let _ = writeln!(s, "| {} | `{}` | {} |", r.seed, r.git_revision.chars().take(7).collect::<String>(), cells.join(" | "));
    }
    let _ = writeln!(s, "\nGreenhouse–Geisser p of each test of Table II per seed:\n");
    let tests: Vec<(String, String)> = powers.iter().map(|p| (p.variable.clone(), p.source.clone())).collect();
    let _ = writeln!(s, "| seed | {} |", tests.iter().map(|(v, src)| format!("{} — {src}", short(v))).collect::<Vec<_>>().join(" | "));
    let _ = writeln!(s, "|---:|{}", "---:|".repeat(tests.len()));
    for r in replications {
        let cells: Vec<String> = tests
            .iter()
            .map(|(v, src)| {
                r.inferences
                    .iter()
                    .filter(|i| &i.variable == v)
                    .flat_map(|i| i.anova.iter().flatten())
                    .find(|row| &row.source == src)
                    .map_or("–".to_string(), |row| format!("{:.3}", row.p_gg))
            })
            .collect();
        let _ = writeln!(s, "| {} | {} |", r.seed, cells.join(" | "));
    }
    let _ = writeln!(
        s,
        "\nPower at this study's size: the fraction of the {} replications in which each test rejects at α = {ALPHA} \
         (Greenhouse–Geisser p), with its Wilson 95 % interval.\n",
        replications.len()
    );
    let _ = writeln!(s, "| variable | effect | rejected | power 95 % interval |\n|---|---|---:|---|");
    for p in powers {
        let interval = p.interval_95.map_or("–".into(), |(lo, hi)| format!("[{lo:.2}, {hi:.2}]"));
        let _ = writeln!(s, "| {} | {} | {}/{} | {interval} |", p.variable, p.source, p.rejected, p.of);
    }
    s
}

/// The variable's name up to its unit, for a column head.
fn short(variable: &str) -> &str {
    variable.split(" (").next().unwrap_or(variable)
}

#[cfg(test)]
mod tests {
    use super::*;
    use vfbench_report::stats::AnovaRow;

    fn replication(seed: u64, p_fixture: f64) -> Replication {
        let row = |source: &str, p: f64| AnovaRow {
            source: source.into(),
            ss: 1.0,
            ss_error: 1.0,
            df1: 2.0,
            df2: 28.0,
            f: 1.0,
            p_unc: p,
            epsilon_gg: 1.0,
            p_gg: p,
            partial_eta_sq: 0.1,
        };
        Replication {
            folder: format!("seed-{seed}"),
            seed,
            git_revision: "abc".into(),
            binary_revision: None,
            summary: Vec::new(),
            inferences: vec![Inference {
                variable: "Manipulation time (s)".into(),
                participants_used: 15,
                excluded: Vec::new(),
                anova: Some(vec![row("Fixture", p_fixture), row("Run", f64::NAN)]),
                anova_error: None,
                friedman: None,
                wilcoxon: Vec::new(),
            }],
        }
    }

    #[test]
    fn power_counts_the_rejections_and_skips_tests_that_could_not_be_computed() {
        let rs: Vec<Replication> = [0.01, 0.2, 0.049, 0.05, 0.7].iter().enumerate().map(|(i, &p)| replication(i as u64 + 1, p)).collect();
        let p = powers(&rs);
        let fixture = p.iter().find(|p| p.source == "Fixture").unwrap();
        // p < 0.05 rejects (0.01 and 0.049), p = 0.05 does not.
        assert_eq!((fixture.rejected, fixture.of), (2, 5));
        let (lo, hi) = fixture.interval_95.unwrap();
        assert!(lo < 0.4 && 0.4 < hi);
        let run = p.iter().find(|p| p.source == "Run").unwrap();
        assert_eq!((run.rejected, run.of, run.interval_95), (0, 0, None));
        let md = markdown("vfbench replication", &rs, &p);
        assert!(md.contains("| Manipulation time (s) | Fixture | 2/5 |"), "{md}");
    }

    #[test]
    fn only_one_design_under_different_seeds_is_a_replication() {
        let a = StudyConfig::default();
        let b = StudyConfig { seed: 2, ..StudyConfig::default() };
        let r = |seed| replication(seed, 0.5);
        assert!(check_one_design(&[(a.clone(), r(1)), (b.clone(), r(2))]).is_ok());
        assert!(check_one_design(&[(a.clone(), r(1)), (a.clone(), r(1))]).unwrap_err().to_string().contains("given twice"));
        let other = StudyConfig { participants: 4, ..b.clone() };
        assert!(check_one_design(&[(a, r(1)), (other, r(2))]).unwrap_err().to_string().contains("differs beyond the seed"));
    }
}
