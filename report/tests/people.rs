//! People beside the simulated population (report/src/people.rs) on constructed records whose
//! figures are computed here by hand: the counts, means and SDs, the differences' estimates, the
//! TLX and SUS from the answers, rows only for the conditions people played, and records
//! without a person entry left out.

// A test or benchmark: its failure is its panic.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use vfbench_report::people::{people_page, people_rows};
use vfbench_study::questionnaire::{Sus, Tlx};
use vfbench_study::study::{PersonTrial, PlannedTrial, TrialRecord};
use vfbench_trial::{Condition, Metrics};

fn record(participant: usize, condition: Condition, time_s: Option<f64>, person: Option<(&str, u8, Option<u8>)>) -> TrialRecord {
    let plan = PlannedTrial {
        id: format!("p{participant}-{}", condition.name()),
        participant,
        condition,
        block: 1,
        run: 1,
        participant_seed: 0,
        seed: 0,
    };
    let metrics = Metrics { success: time_s.is_some(), manipulation_time_s: time_s, ..Metrics::default() };
    let person = person.map(|(id, tlx, sus)| PersonTrial {
        operator: "person".into(),
        person_id: id.into(),
        tlx: Some(Tlx::new([tlx; 6], None).unwrap()),
        sus: sus.map(|a| Sus::new(std::array::from_fn(|i| if i % 2 == 0 { a } else { 6 - a })).unwrap()),
    });
    TrialRecord { person, ..TrialRecord::of_metrics(plan, metrics, 1.0) }
}

#[test]
fn the_table_is_what_the_records_give() {
    let p2 = Condition::ProbMultiModal;
    let people = vec![
        record(1, p2, Some(20.0), Some(("ann", 10, Some(5)))),
        record(1, p2, None, Some(("ann", 14, None))),
        record(2, p2, Some(30.0), Some(("bob", 6, Some(3)))),
        // Not a person's: left out.
        record(3, p2, Some(99.0), None),
    ];
    let simulated =
        vec![record(1, p2, Some(10.0), None), record(2, p2, Some(14.0), None), record(3, p2, None, None), record(4, p2, Some(12.0), None)];
    let rows = people_rows(&people, &simulated, 1);
    assert_eq!(rows.len(), 1, "only the condition people played");
    let r = &rows[0];
    assert_eq!((r.people.participants, r.people.trials, r.people.inserted), (2, 3, 2));
    assert_eq!((r.simulated.participants, r.simulated.trials, r.simulated.inserted), (4, 4, 3));
    assert_eq!(r.people.time_mean_s, Some(25.0));
    assert!((r.people.time_sd_s.unwrap() - 50.0_f64.sqrt()).abs() < 1e-12);
    assert_eq!(r.simulated.time_mean_s, Some(12.0));
    // Inserted 2/3 − 3/4; time 25 − 12.
    let d = r.inserted_difference.unwrap();
    assert!((d.estimate - (2.0 / 3.0 - 0.75)).abs() < 1e-12 && d.low <= d.estimate && d.estimate <= d.high);
    let t = r.time_difference_s.unwrap();
    assert!((t.estimate - 13.0).abs() < 1e-12 && t.low <= 13.0 && 13.0 <= t.high && t.mc_error >= 0.0);
    // Raw TLX: marks all equal, so the raw TLX is the mark: 10, 14, 6 → mean 10, SD 4.
    let tlx = r.tlx.unwrap();
    assert_eq!((tlx.mean, tlx.n), (10.0, 3));
    assert!((tlx.sd - 4.0).abs() < 1e-12);
    // SUS: agreeing fully with the positive statements and not at all with the negative → 100,
    // neutral throughout → 50 (Brooke's scoring); mean 75.
    let sus = r.sus.unwrap();
    assert_eq!((sus.mean, sus.n), (75.0, 2));
    let page = people_page(&rows, "header");
    assert!(page.contains("| prob-multi-modal | 2 | 2/3 | 4 | 3/4 | -8.3 ["), "{page}");
    assert!(page.contains("| 25.0 [7.1] | 12.0 [2.0] | +13.0 ["), "{page}");
    assert!(page.contains("| 10.0 [4.0] | 5.9 (3.4) | 75.0 [35.4] | 70.2 (15.6) |"), "{page}");
}
