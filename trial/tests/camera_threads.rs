//! The camera threads (`camera_pipeline`) change the wall time only: a trial whose CAM1 render,
//! camera model and Algorithm 1 run beside the loop gives the numbers of the same trial run inline, at
//! no latency (delivery in the capture's own tick), the default 33 ms, and a latency of many
//! frames in flight. Its own file: the switch is process-wide.

// A test or benchmark: its failure is its panic.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use vfbench_trial::camera_pipeline::set_threaded;
use vfbench_trial::demos::load_fixtures;
use vfbench_trial::{run_trial, Condition, Outputs, TrialConfig};

#[test]
fn the_camera_threads_give_the_inline_trial_bit_for_bit() {
    let fixtures = load_fixtures(&vfbench_sim::repo_root()).expect("trained fixtures in models/fixtures");
    let outputs = Outputs { record_forces: true, ..Outputs::default() };
    for (condition, seed, latency_s) in
        [(Condition::ProbMultiModal, 2, 0.0), (Condition::ProbMultiModal, 1, 0.033), (Condition::MultiModal, 3, 0.25)]
    {
        let mut config = TrialConfig::new(condition, seed);
        config.settings.time_limit_s = 8.0;
        config.settings.camera_latency_s = latency_s;
        let mut runs = Vec::new();
        for threaded in [true, false] {
            set_threaded(threaded);
            let r = run_trial(&config, &fixtures, &outputs);
            set_threaded(true);
            runs.push(r.expect("trial"));
        }
        let (threaded, inline) = (&runs[0], &runs[1]);
        let case = format!("{condition:?} seed {seed}, latency {latency_s} s");
        // Both ran the camera stage, one of them through the threads (the loop waited for them),
        // and both count every frame captured.
        assert!(threaded.costs.detection.calls > 200, "{case}: {} frames", threaded.costs.detection.calls);
        assert_eq!(threaded.costs.detection.calls, inline.costs.detection.calls, "{case}");
        assert_eq!(threaded.costs.render.calls, inline.costs.render.calls, "{case}");
        assert_eq!(threaded.costs.camera_wait.calls, threaded.costs.detection.calls, "{case}");
        assert_eq!(inline.costs.camera_wait.calls, 0, "{case}");
        // Every delivered frame's wake-ups are counted threaded, the loop's only for frames it
        // waited for; none inline. A wake-up is a part of the wait, never more than all of it.
        let h = &threaded.costs.camera_wakeups;
        assert_eq!(h.render_wakeup.calls, threaded.costs.detection.calls, "{case}");
        assert_eq!(h.detection_wakeup.calls, threaded.costs.detection.calls, "{case}");
        assert!(h.loop_wakeup.calls <= threaded.costs.camera_wait.calls, "{case}");
        assert!(h.loop_wakeup.total_s() <= threaded.costs.camera_wait.total_s(), "{case}");
        assert_eq!(inline.costs.camera_wakeups, Default::default(), "{case}");
        assert!(threaded.metrics.time_to_first_detection_s.is_some(), "{case}: {:?}", threaded.metrics);
        assert_eq!(threaded.metrics, inline.metrics, "{case}");
        assert_eq!(threaded.forces, inline.forces, "{case}");
    }
}
