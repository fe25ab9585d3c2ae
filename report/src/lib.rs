//! vfbench-report: what a study's records say — statistics, Table I and Table II, the report
//! pages, figures, and two studies compared trial by trial.
//!
//! | what | paper | module |
//! |---|---|---|
//! | descriptive statistics, bootstrap, rank tests, ANOVA, distributions | VI-D | [`stats`] |
//! | Table I and Table II, the report (report.md, report.json, summary.csv, figures) | Tables I, II | [`report`] (Table I's numbers in `summary.rs`, Table II's tests in `inference.rs`, report.md in `page.rs`, re-exported) |
//! | figures from recorded data | Figs. 5, 7 | [`figures`] |
//! | one trial over a link per coupling: the channel's energy and the contact force over time | – | [`link_figure`] |
//! | two studies compared trial by trial, and Table I with its bootstrap spread | – | [`compare`] |
//! | people's trials (`vfbench play`) beside a simulated study's: Table I with TLX and SUS, differences with intervals | Table I | [`people`] |
//!
//! Below: `vfbench-trial`, `vfbench-study`. Above: `vfbench-experiments`, the binary.

pub mod compare;
pub mod figures;
mod inference;
pub mod link_figure;
mod link_summary;
mod page;
pub mod people;
pub mod report;
pub mod stats;
mod summary;
