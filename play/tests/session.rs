//! A person's session (play/src/session.rs): the steps follow the study's plan (practice, each
//! trial, its TLX, the SUS at each block's end); a folder opened again resumes at the step not
//! done; a folder of another person or participant, and a bad person id, are refused.

// A test or benchmark: its failure is its panic.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use vfbench_play::session::{Session, SessionConfig, Step};
use vfbench_study::questionnaire::{Sus, Tlx};
use vfbench_study::study::StudyConfig;
use vfbench_trial::demos::load_fixtures;
use vfbench_trial::{run_trial, Condition, Outputs};

fn config(out: &std::path::Path, person: &str, participant: usize) -> SessionConfig {
    let mut study = StudyConfig {
        participants: 2,
        trials_per_condition: 2,
        conditions: vec![Condition::ProbMultiModal, Condition::MultiModal],
        ..StudyConfig::default()
    };
    study.floor.clear();
    study.trial.time_limit_s = 0.3;
    SessionConfig {
        person_id: person.into(),
        participant,
        study,
        practice: Some(Condition::ProbVisualServoing),
        out: out.to_path_buf(),
        command: "test".into(),
    }
}

fn refused(config: SessionConfig) -> String {
    match Session::open(config) {
        Ok(_) => panic!("opened"),
        Err(e) => e.to_string(),
    }
}

fn play(session: &mut Session, step: Step) {
    let fixtures = load_fixtures(&vfbench_sim::repo_root()).unwrap();
    let trial = session.trial_at(step).unwrap();
    session.finish_trial(step, run_trial(&trial, &fixtures, &Outputs::default()).unwrap()).unwrap();
}

#[test]
fn the_steps_follow_the_plan_and_a_reopened_folder_resumes() {
    let out = std::env::temp_dir().join(format!("vfbench-session-test-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&out);
    let mut s = Session::open(config(&out, "p-7", 2)).unwrap();
    assert_eq!(s.plan().len(), 4);
    assert!(s.plan().iter().all(|p| p.participant == 2));
    assert_eq!(s.step(), Step::Practice);
    let practice = s.trial_at(Step::Practice).unwrap();
    assert_eq!((practice.condition, practice.seed), (Condition::ProbVisualServoing, u64::MAX - 2));
    assert!(s.plan().iter().all(|p| p.seed != practice.seed));
    play(&mut s, Step::Practice);
    assert_eq!((s.step(), s.practices()), (Step::Practice, 1), "practice until the person ends it");
    assert_eq!(s.trial_at(Step::Practice).unwrap().seed, u64::MAX - 2 - 1000);
    play(&mut s, Step::Practice);
    s.end_practice().unwrap();
    assert!(s.end_practice().is_err());
    assert_eq!(s.step(), Step::Trial(0));
    assert_eq!(s.trial_at(Step::Trial(0)).unwrap().condition, s.plan()[0].condition);
    assert!(s.answer_tlx(Tlx::new([1; 6], None).unwrap()).is_err(), "no TLX before the trial");
    play(&mut s, Step::Trial(0));
    assert_eq!(s.step(), Step::Tlx(0));
    s.answer_tlx(Tlx::new([4; 6], None).unwrap()).unwrap();
    // The block has two trials: no SUS after the first.
    assert_eq!(s.step(), Step::Trial(1));
    play(&mut s, Step::Trial(1));
    s.answer_tlx(Tlx::new([2; 6], None).unwrap()).unwrap();
    assert_eq!(s.step(), Step::Sus(1));
    drop(s);
    // Another person, another participant: refused; the same session resumes at the SUS.
    assert!(refused(config(&out, "someone-else", 2)).contains("played by someone else"));
    assert!(refused(config(&out, "p-7", 1)).contains("another study or participant"));
    let mut s = Session::open(config(&out, "p-7", 2)).unwrap();
    assert_eq!(s.step(), Step::Sus(1));
    s.answer_sus(Sus::new([3; 10]).unwrap()).unwrap();
    assert_eq!(s.step(), Step::Trial(2));
    assert_eq!(s.records().count(), 2);
    let last = s.records().last().unwrap().person.clone().unwrap();
    assert_eq!((last.tlx.unwrap().marks, last.sus.unwrap().score()), ([2; 6], 50.0));
    let practice_lines = std::fs::read_to_string(out.join("practice.jsonl")).unwrap();
    assert_eq!(practice_lines.lines().count(), 2);
    drop(s);
    assert!(refused(config(&out, "../etc", 2)).contains("letters, digits"));
    let _ = std::fs::remove_dir_all(&out);
}
