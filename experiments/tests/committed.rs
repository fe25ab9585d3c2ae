//! The committed results' study folders: their configurations parse and are the designed
//! studies, and their trials run again give their records (also alone, as `vfbench trial
//! --from-study` runs one).

// A test or benchmark: its failure is its panic.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use vfbench_experiments::comparison::Family;
use vfbench_study::study::{read_records, trial_of_study, StudyConfig};
use vfbench_trial::{Condition, Metrics, Outputs};

/// The committed study configurations (results/calibration/*.json) still read as studies.
#[test]
fn committed_study_configurations_parse() {
    // The committed study and every calibration evaluation: their study.json parse, validate,
    // and plan what their records hold; the calibration populations are calibrations, with
    // seeds disjoint from the default study's.
    let root = vfbench_sim::repo_root();
    let mut folders = vec![root.join("results/study")];
    for entry in std::fs::read_dir(root.join("results/calibration")).unwrap() {
        let path = entry.unwrap().path();
        if path.join("study.json").exists() {
            folders.push(path);
        }
    }
    assert!(folders.len() >= 3, "{folders:?}");
    for folder in &folders {
        let m = manifest_of(folder);
        m.config.validate().unwrap_or_else(|e| panic!("{}: {e:#}", folder.display()));
        let records = vfbench_study::study::read_records(&folder.join("trials.jsonl")).unwrap();
        assert_eq!(records.len(), m.config.plan().len(), "{}", folder.display());
        if folder.ends_with("study") {
            assert_eq!(m.config.purpose, vfbench_study::study::Purpose::Study);
        } else {
            assert_eq!(m.config.purpose, vfbench_study::study::Purpose::Calibration);
            assert!(vfbench_experiments::calibrate::shared_seeds(&StudyConfig::default(), &m.config).is_empty());
        }
    }
}

/// The committed sensitivity, flexibility and designs folders hold the studies the code designs
/// for them (their configuration is the one `vfbench sensitivity` / `flexibility` / `designs`
/// would run from their base study), and they are complete: operator v3's under
/// results/operator-v3/ from the default study, operator v2's under results/ from
/// results/operator-v2.json (their format-2 manifests read with the settings they left out set
/// to operator v2's).
#[test]
fn committed_sensitivity_and_flexibility_folders_are_the_designed_studies() {
    let root = vfbench_sim::repo_root();
    let v2: StudyConfig = serde_json::from_str(&std::fs::read_to_string(root.join("results/operator-v2.json")).unwrap()).unwrap();
    assert_ne!(v2, StudyConfig::default(), "operator v2's base must differ from the default study");
    let mut checked = 0;
    for (products, base) in [(root.join("results/operator-v3"), StudyConfig::default()), (root.join("results"), v2)] {
        let mut checked_here = 0;
        if let Ok(entries) = std::fs::read_dir(products.join("sensitivity")) {
            for entry in entries {
                let folder = entry.unwrap().path();
                if !folder.join("study.json").exists() {
                    continue;
                }
                let name = folder.file_name().unwrap().to_string_lossy().to_string();
                let mut expected = base.clone();
                expected.trial.population =
                    vfbench_trial::operator::Population::named(&name).unwrap_or_else(|| panic!("{name}: no such population"));
                let m = manifest_of(&folder);
                assert_eq!(m.config, expected, "{}", folder.display());
                assert_eq!(vfbench_study::study::read_records(&folder.join("trials.jsonl")).unwrap().len(), expected.plan().len());
                checked_here += 1;
            }
        }
        let design = vfbench_experiments::flexibility::Design { base: base.clone(), ..Default::default() };
        for &variant in &design.variants {
            for &to in &design.to {
                let folder = vfbench_experiments::flexibility::Design::folder(&products.join("flexibility"), variant, to);
                if !folder.join("study.json").exists() {
                    continue;
                }
                let m = manifest_of(&folder);
                assert_eq!(m.config, design.study(variant, to), "{}", folder.display());
                assert_eq!(vfbench_study::study::read_records(&folder.join("trials.jsonl")).unwrap().len(), m.config.plan().len());
                checked_here += 1;
            }
        }
        // The designs comparison: the base study design over every design, and the
        // flexibility experiment over them.
        let designs = products.join("designs/study");
        if designs.join("study.json").exists() {
            let expected = vfbench_experiments::comparison::study(&base, Family::Paper);
            assert_eq!(manifest_of(&designs).config, expected, "{}", designs.display());
            assert_eq!(vfbench_study::study::read_records(&designs.join("trials.jsonl")).unwrap().len(), expected.plan().len());
            checked_here += 1;
        }
        let design = vfbench_experiments::comparison::flexibility_design(&base, Family::Paper);
        for &to in &design.to {
            let folder = vfbench_experiments::flexibility::Design::folder(
                &products.join("designs/flexibility"),
                vfbench_experiments::flexibility::Variant::Study,
                to,
            );
            if folder.join("study.json").exists() {
                assert_eq!(
                    manifest_of(&folder).config,
                    design.study(vfbench_experiments::flexibility::Variant::Study, to),
                    "{}",
                    folder.display()
                );
                checked_here += 1;
            }
        }
        // Four populations, six flexibility folders, the designs study and three switch folders.
        assert!(checked_here >= 14, "only {checked_here} sensitivity, flexibility and designs folders under {}", products.display());
        checked += checked_here;
    }
    assert!(checked >= 28, "{checked}");
    // The follow-up's family (results/framework): the default study over its designs, and the
    // switch experiment over them, complete.
    let framework = root.join("results/framework");
    let expected = vfbench_experiments::comparison::study(&StudyConfig::default(), Family::Framework);
    assert_eq!(manifest_of(&framework.join("study")).config, expected);
    assert_eq!(vfbench_study::study::read_records(&framework.join("study/trials.jsonl")).unwrap().len(), expected.plan().len());
    let design = vfbench_experiments::comparison::flexibility_design(&StudyConfig::default(), Family::Framework);
    for &to in &design.to {
        let folder = vfbench_experiments::flexibility::Design::folder(
            &framework.join("flexibility"),
            vfbench_experiments::flexibility::Variant::Study,
            to,
        );
        let config = design.study(vfbench_experiments::flexibility::Variant::Study, to);
        assert_eq!(manifest_of(&folder).config, config, "{}", folder.display());
        assert_eq!(vfbench_study::study::read_records(&folder.join("trials.jsonl")).unwrap().len(), config.plan().len());
    }
}

/// A committed result is what the code produces: one trial of the default study, of a
/// sensitivity population, of the flexibility experiment, of the designs comparison, of a sweep
/// point and of the tuning's held-out study run again from its folder's configuration and seeds
/// gives the committed record's metrics.
#[test]
fn committed_trials_run_again_give_their_records() {
    let root = vfbench_sim::repo_root();
    let fixtures = vfbench_trial::demos::load_fixtures(&root).unwrap();
    let folders = [
        ("results/study", Condition::ProbVisualServoing, true),
        ("results/operator-v3/sensitivity/novice", Condition::ProbVisualServoing, true),
        ("results/operator-v3/flexibility/literal/to_B", Condition::ProbVisualServoing, true),
        // Operator v2's (record format 2, retired): the format-2 manifest still reads as v2.
        ("results/sensitivity/novice", Condition::ProbVisualServoing, true),
        ("results/flexibility/study/to_A", Condition::ProbVisualServoing, true),
        ("results/designs/study", Condition::LikelihoodLibrary, false),
        // The follow-up's coupled-stiffness MoE (results/framework), run there.
        ("results/framework/study", Condition::FrameworkVisualServoing, true),
        // A point of a committed sweep (a detection delay of 1 s) and the tuned values' held-out
        // study: each is a plain study of its own configuration.
        ("results/sweeps/latency/camera_latency_s=1.0", Condition::ProbVisualServoing, true),
        ("results/tuning/held_out/tuned", Condition::ProbMultiModal, true),
    ];
    for (folder, condition, required) in folders {
        let folder = root.join(folder);
        if !folder.join("study.json").exists() {
            assert!(!required, "{} is not committed", folder.display());
            continue;
        }
        let m = manifest_of(&folder);
        let records = vfbench_study::study::read_records(&folder.join("trials.jsonl")).unwrap();
        // The folder's shortest inserted trial of the condition (P = 1 has no trajectory fixture;
        // in the designs study, one of the literature's designs, run there rather than reused):
        // any trial checks that the code still computes the record, the shortest costs least.
        let plan =
            shortest_inserted(&m, condition, |id| records.get(id).and_then(|r| r.metrics.as_ref()).and_then(|m| m.manipulation_time_s));
        let committed = records[&plan.id].metrics.clone().expect("committed metrics");
        let mut again = vfbench_trial::run_trial(&m.config.trial_config(&plan), &fixtures, &Outputs::default()).unwrap().metrics;
        // Measured since 2026-12-24: a record made before has none.
        again.false_fixture_impulse_n_s = again.false_fixture_impulse_n_s.filter(|_| committed.false_fixture_impulse_n_s.is_some());
        assert_eq!(again, committed, "{}: {} differs from its committed record", folder.display(), plan.id);
    }
}

/// The hands-off study (results/framework/hands-off, `trial.hands_off`): its shortest inserted
/// trial under the DS and the coupled MoE, run again with its participant's fixture set, gives
/// its committed record.
#[test]
fn a_committed_hands_off_trial_runs_again_to_its_record() {
    let root = vfbench_sim::repo_root();
    let folder = root.join("results/framework/hands-off");
    let m = manifest_of(&folder);
    assert!(m.config.trial.hands_off, "the hands-off study's configuration takes the hand off");
    let records = vfbench_study::study::read_records(&folder.join("trials.jsonl")).unwrap();
    let plan = shortest_inserted(&m, Condition::FrameworkDsVisualServoing, |id| {
        records.get(id).and_then(|r| r.metrics.as_ref()).and_then(|m| m.manipulation_time_s)
    });
    let config = m.config.trial_config(&plan);
    let set = vfbench_trial::demos::set_dir(&root, config.settings.trajectory_fixture_set);
    let fixtures = vfbench_trial::demos::load_fixtures_from(&set).unwrap();
    let again = vfbench_trial::run_trial(&config, &fixtures, &Outputs::default()).unwrap().metrics;
    assert_eq!(again.effort_n_s, 0.0, "nobody's hand");
    assert_eq!(again, records[&plan.id].metrics.clone().expect("committed metrics"), "{} differs from its record", plan.id);
}

/// The study's inserted trial of `condition` with the shortest manipulation time (any trial
/// checks that the code still computes its record; the shortest costs least).
/// `manipulation_time` reads a trial's committed time by its id (None: not inserted).
fn shortest_inserted(
    m: &vfbench_study::study::StudyManifest,
    condition: Condition,
    manipulation_time: impl Fn(&str) -> Option<f64>,
) -> vfbench_study::study::PlannedTrial {
    let time = |p: &vfbench_study::study::PlannedTrial| manipulation_time(&p.id).unwrap_or(f64::INFINITY);
    m.config
        .plan()
        .into_iter()
        .filter(|p| p.condition == condition && time(p).is_finite())
        .min_by(|a, b| time(a).total_cmp(&time(b)))
        .unwrap()
}

fn manifest_of(folder: &std::path::Path) -> vfbench_study::study::StudyManifest {
    vfbench_study::study::StudyManifest::read(&folder.join("study.json")).unwrap_or_else(|e| panic!("{e:#}"))
}

/// A dim-light trial of the robustness sweeps (operator v3; the scaled sum inserts in 9.5 s).
const FOLDER: &str = "results/operator-v3/sweeps/lighting/lighting=dim";
const ID: &str = "p02-scaled-sum-r1";

fn metrics(config: &vfbench_trial::TrialConfig) -> Metrics {
    let value = vfbench_experiments::commands::trial::execute(config, &Outputs::default(), false).unwrap();
    let mut metrics: Metrics = serde_json::from_value(value["metrics"].clone()).unwrap();
    // Measured since (2026-12-24); the record predates it.
    metrics.false_fixture_impulse_n_s = None;
    metrics
}

#[test]
fn a_studys_trial_run_alone_gives_its_record() {
    let folder = vfbench_sim::repo_root().join(FOLDER);
    let config = trial_of_study(&folder, ID).unwrap();
    let record = read_records(&folder.join("trials.jsonl")).unwrap().remove(ID).unwrap();
    assert_eq!((config.seed, config.participant_seed), (record.plan.seed, Some(record.plan.participant_seed)));
    assert_eq!(config.settings.lighting, vfbench_trial::lighting::Lighting::Dim);
    let again = metrics(&config);
    assert_eq!(Some(&again), record.metrics.as_ref());
    // The study's settings matter: the same seeds in nominal light end otherwise.
    let mut nominal = config.clone();
    nominal.settings.lighting = vfbench_trial::lighting::Lighting::Nominal;
    assert_ne!(Some(&metrics(&nominal)), record.metrics.as_ref());
}

#[test]
fn an_id_the_plan_lacks_is_an_error_naming_the_folder() {
    let folder = vfbench_sim::repo_root().join(FOLDER);
    let err = trial_of_study(&folder, "p99-scaled-sum-r1").unwrap_err().to_string();
    assert!(err.contains("lighting=dim") && err.contains("no trial \"p99-scaled-sum-r1\"") && err.contains("p01-"), "{err}");
    let err = format!("{:#}", trial_of_study(&vfbench_sim::repo_root().join("results/no-such-study"), ID).unwrap_err());
    assert!(err.contains("no-such-study") && err.contains("study.json"), "{err}");
}
