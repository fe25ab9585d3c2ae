//! The `vfbench` binary on bad input: every case exits with a clear one-line error chain (no
//! backtrace, even with RUST_BACKTRACE=1) before doing any work, and a closed stdout ends quietly.

// A test or benchmark: its failure is its panic.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use std::process::{Command, Stdio};

fn vfbench(args: &[&str]) -> (i32, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_vfbench"))
        .args(args)
        .env("RUST_BACKTRACE", "1")
        .current_dir(vfbench_sim::repo_root())
        .output()
        .expect("the vfbench binary runs");
    (out.status.code().unwrap_or(-1), String::from_utf8_lossy(&out.stdout).into(), String::from_utf8_lossy(&out.stderr).into())
}

fn tmp(name: &str, text: &str) -> std::path::PathBuf {
    let path = std::env::temp_dir().join(format!("vfbench-cli-{}-{name}", std::process::id()));
    std::fs::write(&path, text).unwrap();
    path
}

#[track_caller]
fn refused(args: &[&str], expect: &str) {
    let (code, _, err) = vfbench(args);
    assert_ne!(code, 0, "{args:?} was accepted");
    assert!(err.contains(expect), "{args:?}: expected {expect:?} in {err}");
    assert!(!err.contains("stack backtrace") && !err.contains("panicked"), "{args:?}: {err}");
}

#[test]
fn a_trial_from_a_study_takes_the_studys_settings_and_no_others() {
    let dim = "results/operator-v3/sweeps/lighting/lighting=dim";
    refused(&["trial", "--from-study", dim, "--id", "p02-scaled-sum-r1", "--time-limit-s", "5"], "cannot be used with");
    refused(&["trial", "--from-study", dim, "--id", "p02-scaled-sum-r1", "--condition", "no-fixture"], "cannot be used with");
    refused(&["trial", "--from-study", dim], "--id");
    refused(&["trial", "--from-study", dim, "--id", "p99-x"], "the study has no trial \"p99-x\"");
    refused(&["trial"], "--condition");
    refused(&["trial", "--from-study", dim, "--id", "p02-scaled-sum-r1", "--link", r#"{"profile": "ideal"}"#], "cannot be used with");
}

#[test]
fn a_bad_link_is_refused_by_name_before_the_trial() {
    refused(
        &["trial", "--condition", "no-fixture", "--link", r#"{"profile": "mars"}"#],
        "trial.link.profile: unknown profile \"mars\"; the named ones are ideal, ground, geo-relay, analog-1, tdrss, rotex",
    );
    refused(&["trial", "--condition", "no-fixture", "--link", r#"{"round_trip_s": 0.1, "delay": 1}"#], "--link: unknown field `delay`");
    refused(&["trial", "--condition", "no-fixture", "--link", r#"{"round_trip_s": -1}"#], "delay and jitter must be ≥ 0 s");
}

#[test]
fn bad_trial_and_study_input_is_refused_with_a_clear_error() {
    refused(&["trial", "--condition", "no-fixture", "--time-limit-s", "0"], "time_limit_s must be within (0, 3600] s, got 0");
    refused(&["trial", "--condition", "no-fixture", "--time-limit", "NaN"], "time_limit_s must be within");
    refused(&["trial", "--condition", "no-fixture", "--fitts-b-s-per-bit=-1"], "fitts_b_s_per_bit must be within");
    refused(&["study", "--threads", "0"], "0 is not in 1..=256");
    refused(&["study", "--participants", "100000"], "participants must be within 1..=1000");
    // A camera size past the offscreen buffer is refused by the parser, not by a child process.
    refused(&["bench-loop", "--camera-size-px", "0x0"], "0x0: must be within 1..=640 × 1..=480 px");
    // render: a depth output that is a folder is refused before the RGB file is written.
    let rgb = std::env::temp_dir().join(format!("vfbench-cli-render-{}.png", std::process::id()));
    refused(&["render", "--out", rgb.to_str().unwrap(), "--depth-out", "results"], "results: a folder, not an image file");
    assert!(!rgb.exists(), "the RGB file was written before the refusal");
    // A --reuse folder that holds no study is refused by name before anything is written.
    let fresh = std::env::temp_dir().join(format!("vfbench-cli-reuse-{}", std::process::id()));
    for cmd in ["study", "sweep", "tune"] {
        let out = fresh.join(cmd);
        let mut args = vec![cmd, "--reuse", "results/no-such-study", "--out", out.to_str().unwrap()];
        if cmd == "sweep" {
            args.extend(["--vary", "trial.camera_latency_s=0.033"]);
        }
        refused(&args, "--reuse results/no-such-study: not a study folder");
        assert!(!out.join("study.json").exists() && !out.join("config.json").exists(), "{cmd} wrote into {}", out.display());
    }
    let _ = std::fs::remove_dir_all(&fresh);
    refused(&["bench-loop", "--trials", "0"], "0 is not in 1..=100");
    refused(&["train-fixture", "--components", "0"], "0 is not in 1..=64");
    refused(&["train-fixture", "--demos", "0"], "0 is not in 1..=1000");
    refused(&["train-fixture", "--set", "10"], "10 is not in 0..=9");
    // Trajectory fixture sets: past the bound, and one that is not trained (the committed ones
    // are 1-5), refused before any trial runs.
    let many_sets = tmp("many-sets.json", r#"{"trajectory_fixture_sets": 10}"#);
    refused(
        &["study", "--config", many_sets.to_str().unwrap(), "--out", "results/never"],
        "trajectory_fixture_sets must be within 0..=9, got 10",
    );
    let untrained = tmp("untrained-set.json", r#"{"trajectory_fixture_sets": 7}"#);
    let untrained_out = std::env::temp_dir().join(format!("vfbench-cli-untrained-{}", std::process::id()));
    refused(
        &["study", "--config", untrained.to_str().unwrap(), "--out", untrained_out.to_str().unwrap()],
        "trajectory fixture set 6 is not trained",
    );
    assert!(!untrained_out.join("trials.jsonl").exists(), "a trial ran with an untrained set");
    // The products that take a base study refuse the same untrained set before any folder.
    for cmd in ["sensitivity", "flexibility", "designs"] {
        let out = untrained_out.join(cmd);
        refused(&[cmd, "--config", untrained.to_str().unwrap(), "--out", out.to_str().unwrap()], "trajectory fixture set 6 is not trained");
        assert!(!out.exists(), "{cmd} wrote {} before refusing", out.display());
    }
    // The calibration population's seed is not a study's: its numbers would be the fit.
    refused(&["study", "--seed", "20241126", "--out", "results/never"], "is the calibration population's");
    // Operator v2 is calibrated by its Fitts slope; operator v3 (the default) by its look dwell,
    // whose range is its own.
    refused(
        &["calibrate", "--config", "results/operator-v2.json", "--start", "1", "1"],
        "two different values of trial.calibration.fitts_b_s_per_bit",
    );
    refused(&["calibrate", "--start", "1", "1"], "two different values of trial.calibration.look_dwell_s");
    let v3 = tmp("v3.json", r#"{"trial": {"operator_motor": "literature"}}"#);
    refused(&["calibrate", "--config", v3.to_str().unwrap(), "--start", "0", "11"], "trial.calibration.look_dwell_s within [0, 10] s");
    let bad_dwell = tmp("bad-dwell.json", r#"{"trial": {"calibration": {"fitts_b_s_per_bit": 3.857, "look_dwell_s": -1}}}"#);
    refused(&["study", "--config", bad_dwell.to_str().unwrap()], "look_dwell_s must be within [0, 10] s");
    refused(&["trial", "--condition", "no-fixture", "--start-spread-m", "0.5"], "start_spread_m must be within [0, 0.2] m");
    refused(&["replication", "--out", "results/never", "results/no-such-study", "results/no-such-either"], "no-such-study");
    let dwell = tmp("dwell.json", r#"{"trial": {"calibration": {"fitts_b_s_per_bit": 1.5, "align_dwell_s": 12}}}"#);
    refused(&["study", "--config", dwell.to_str().unwrap()], "unknown field `align_dwell_s`");
    let list = tmp("list.json", "[3, 1]");
    refused(&["study", "--config", list.to_str().unwrap()], "is a JSON object");
    let nested = tmp("nested.json", r#"{"trial": {"camera": {"blur": 1.0}}}"#);
    refused(&["study", "--config", nested.to_str().unwrap()], "unknown field `blur`");
    let huge = tmp("huge.json", r#"{"trial": {"camera": {"blur_sigma_px": 1e9, "noise_sigma": 2}}}"#);
    refused(&["study", "--config", huge.to_str().unwrap()], "camera.blur_sigma_px must be within [0, 20] px");
    refused(&["study", "--config", huge.to_str().unwrap(), "--quick"], "cannot be used with");
    // A confirmation rule that cannot confirm (more hits than updates).
    let rule = tmp("rule.json", r#"{"trial": {"track_confirmation": {"m-of-n": {"m": 6, "n": 5}}}}"#);
    refused(&["study", "--config", rule.to_str().unwrap()], "trial.track_confirmation: MOfN { m: 6, n: 5 }: m-of-n needs 1 ≤ m ≤ n ≤ 32");
    let gate = tmp("gate.json", r#"{"trial": {"track_gate_chi2": -1}}"#);
    refused(&["study", "--config", gate.to_str().unwrap()], "trial.track_gate_chi2: must be a positive number");
    // Noise past 32 grey levels: each frame's detection would cost a quarter of a second or more.
    let noisy = tmp("noisy.json", r#"{"trial": {"camera": {"blur_sigma_px": 1.2, "noise_sigma": 64}}}"#);
    refused(&["study", "--config", noisy.to_str().unwrap()], "camera.noise_sigma must be within [0, 32] grey levels");
    // Operator populations: a name that is not one, a hand-written one with an empty range.
    refused(&["study", "--population", "martian"], "unknown population \"martian\"; the named ones are default, novice");
    refused(&["sensitivity", "--populations", "expert,martian", "--out", "results/never"], "unknown population");
    let crowd = tmp("crowd.json", r#"{"trial": {"population": {"name": "custom", "tremor_rms_m": [0.001, 0.0001]}}}"#);
    refused(
        &["study", "--config", crowd.to_str().unwrap()],
        "trial.population.tremor_rms_m: must be a range 0 < lo ≤ hi ≤ 0.01, got [0.001, 0.0001] (population \"custom\")",
    );
    // The flexibility experiment: a switch to the connector one sets out for is no switch.
    refused(&["flexibility", "--to", "A,F", "--out", "results/never"], "switching from F to F is no switch");
    refused(&["flexibility", "--to", "Q", "--out", "results/never"], "unknown connector 'Q'");
    for p in [list, nested, huge, noisy, rule, gate, crowd, v3, bad_dwell, dwell, many_sets, untrained] {
        let _ = std::fs::remove_file(p);
    }
}

#[test]
fn an_unwritable_output_folder_is_refused_before_any_work() {
    let file = tmp("not-a-folder", "");
    let out = file.join("sub");
    let o = out.to_str().unwrap();
    // Every subcommand that writes a folder (merge checks its shards first, and passes, render
    // and a trial's recording write a file, below; train-fixture and gen-models write into the
    // repository's models/, compare and verify write nothing).
    let commands: [&[&str]; 12] = [
        &["bench"],
        &["bench-loop"],
        &["eval-detector"],
        &["study"],
        &["calibrate"],
        &["sensitivity"],
        &["flexibility"],
        &["designs"],
        &["sweep", "--vary", "trial.camera_latency_s=0.1"],
        &["tune"],
        &["replication", "results/study", "results/operator-v3/sets/seed-2"],
        &["track-oc"],
    ];
    for cmd in commands {
        let started = std::time::Instant::now();
        let mut args = cmd.to_vec();
        args.extend(["--out", o]);
        refused(&args, &format!("error: creating the folder {o}: Not a directory"));
        assert!(started.elapsed().as_secs_f64() < 5.0, "{cmd:?} computed before checking --out");
    }
    refused(&["render", "--out", &format!("{o}/x.png")], &format!("error: cannot write {o}/x.png: Not a directory"));
    refused(&["passes", "--out", &format!("{o}/x.md")], &format!("error: writing {o}/x.md: Not a directory"));
    // A trial's recording: opened before the trial runs.
    let started = std::time::Instant::now();
    refused(&["trial", "--condition", "no-fixture", "--rrd", &format!("{o}/x.rrd")], &format!("error: opening {o}/x.rrd"));
    assert!(started.elapsed().as_secs_f64() < 5.0, "trial ran before opening its recording");
    let _ = std::fs::remove_file(file);
}

#[test]
fn a_closed_stdout_ends_quietly() {
    let mut child = Command::new(env!("CARGO_BIN_EXE_vfbench"))
        .args(["trial", "--condition", "no-fixture", "--time-limit-s", "0.05"])
        .current_dir(vfbench_sim::repo_root())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    drop(child.stdout.take());
    let out = child.wait_with_output().unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{:?}: {err}", out.status);
    assert!(!err.contains("panicked"), "{err}");
}

/// bench-loop's limit round, the child process it runs: JSON with every figure measured, and the
/// rasteriser setting it was given (the user's, or Mesa's default when none), never the
/// `LP_NUM_THREADS=0` that trial-running commands set for themselves.
#[test]
fn the_limit_round_reports_its_figures_and_its_rasteriser() {
    for (setting, expected) in [(None, "default"), (Some("1"), "LP_NUM_THREADS=1")] {
        let mut cmd = Command::new(env!("CARGO_BIN_EXE_vfbench"));
        cmd.args(["bench-limit-round", "--camera-size-px", "160x120"]).current_dir(vfbench_sim::repo_root());
        match setting {
            Some(v) => cmd.env("LP_NUM_THREADS", v),
            None => cmd.env_remove("LP_NUM_THREADS"),
        };
        let out = cmd.output().unwrap();
        assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
        let round: vfbench_experiments::bench::LimitRound = serde_json::from_slice(&out.stdout).unwrap();
        for (what, samples, n) in [
            ("physics", &round.physics, 2),
            ("render", &round.render, 2),
            ("render near the board", &round.render_near_board, 1),
            ("render by MuJoCo's calls", &round.render_mujoco_reference, 1),
        ] {
            assert_eq!(samples.len(), n, "{what}");
            assert!(samples.iter().all(|x| x.is_finite() && *x > 0.0), "{what}: {samples:?}");
        }
        assert!(round.rasteriser.contains(expected), "{setting:?}: {}", round.rasteriser);
    }
}

#[test]
fn default_folders_are_the_repositorys_from_any_working_directory() {
    // Run from an empty folder, the sensitivity analysis reads the committed default study (not
    // `./results/study`, which would start a 135-trial study) and names it from the repository.
    let cwd = std::env::temp_dir().join(format!("vfbench-cli-cwd-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&cwd);
    std::fs::create_dir_all(&cwd).unwrap();
    let out = cwd.join("out");
    let run = Command::new(env!("CARGO_BIN_EXE_vfbench"))
        .args(["sensitivity", "--populations", "default", "--out", out.to_str().unwrap()])
        .current_dir(&cwd)
        .output()
        .unwrap();
    assert!(run.status.success(), "{}", String::from_utf8_lossy(&run.stderr));
    let json: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(out.join("sensitivity.json")).unwrap()).unwrap();
    assert_eq!(json["populations"][0]["folder"], "results/study");
    let left: Vec<_> = std::fs::read_dir(&cwd).unwrap().map(|e| e.unwrap().file_name()).collect();
    assert_eq!(left, vec![std::ffi::OsString::from("out")], "nothing written into the working directory");
    let _ = std::fs::remove_dir_all(&cwd);
}

#[test]
fn a_recordings_folder_that_is_a_file_is_refused_before_the_manifest() {
    let out = std::env::temp_dir().join(format!("vfbench-cli-rrd-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&out);
    std::fs::create_dir_all(&out).unwrap();
    std::fs::write(out.join("rrd"), "in the way").unwrap();
    let o = out.to_str().unwrap();
    refused(&["study", "--quick", "--rrd", "p01-multi-modal-r1", "--out", o], &format!("error: creating the folder {o}/rrd: File exists"));
    let mut left: Vec<_> = std::fs::read_dir(&out).unwrap().map(|e| e.unwrap().file_name().into_string().unwrap()).collect();
    left.sort();
    assert_eq!(left, [".lock", "rrd"], "nothing written but the lock");
    let _ = std::fs::remove_dir_all(&out);
}

#[test]
fn two_studies_started_into_one_folder_at_once_meet_at_the_lock() {
    let out = std::env::temp_dir().join(format!("vfbench-cli-twice-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&out);
    let start = || {
        Command::new(env!("CARGO_BIN_EXE_vfbench"))
            .args(["study", "--quick", "--threads", "1", "--no-figures", "--out", out.to_str().unwrap()])
            .current_dir(vfbench_sim::repo_root())
            .stdout(Stdio::null())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap()
    };
    let mut both = [start(), start()];
    // One of them holds the folder for its trials (seconds each); the other gives up after the
    // lock's patience, 2 s, naming the holder.
    let (loser, winner) = loop {
        if let Some(i) = (0..2).find(|&i| both[i].try_wait().unwrap().is_some()) {
            break (i, 1 - i);
        }
        std::thread::sleep(std::time::Duration::from_millis(50));
    };
    let _ = both[winner].kill();
    let _ = both[winner].wait();
    let mut err = String::new();
    std::io::Read::read_to_string(both[loser].stderr.as_mut().unwrap(), &mut err).unwrap();
    assert!(!both[loser].wait().unwrap().success(), "{err}");
    let holder = format!("is in use by another vfbench study (pid {} on ", both[winner].id());
    assert!(err.contains(&holder), "expected {holder:?} in {err}");
    assert!(!err.contains("probe"), "{err}");
    let _ = std::fs::remove_dir_all(&out);
}
