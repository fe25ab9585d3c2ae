//! The closed-loop benchmark's page (results/bench/closed_loop.md).

use super::LoopReport;

/// The loop's report as Markdown (results/bench/closed_loop.md).
pub fn loop_markdown(r: &LoopReport) -> String {
    let mut s = String::from("# Closed-loop real-time factor\n\n");
    s.push_str(&format!(
        "Command: `{}` — revision `{}` — {} — {} ({} cores). Condition {}, seeds {:?}, camera 30 Hz.\n\n",
        r.provenance.command, r.provenance.git_revision, r.provenance.date_utc, r.provenance.cpu, r.provenance.cores, r.condition, r.seeds
    ));
    s.push_str(&format!(
        "**{:.1} simulated s in {:.1} wall s: real-time factor {:.2}**, **{:.0} % of this machine's limit** \
         measured in the same run, before each trial and after the last (medians of {} repetitions): {:.0} physics steps/s \
         and {:.0} CAM1 frames/s outside the loop allow {:.2}× with 1000 steps and {:.0} frames per simulated second. \
         The render's figure is the faster of two settings of llvmpipe's rasteriser threads (a setting of the whole \
         process, trial/src/rasteriser.rs): {:.0} frames/s in a child process with {}, {:.0} frames/s in this \
         process, {}, as the loop's render thread draws.\n\n",
        r.sim_time_s,
        r.wall_time_s,
        r.real_time_factor,
        100.0 * r.fraction_of_limit,
        r.limit.render.repetitions,
        r.limit.physics.median,
        r.limit.render.median.max(r.limit.render_loop_setting.median),
        r.limit.real_time_factor,
        r.limit.camera_rate_hz,
        r.limit.render.median,
        r.rasteriser_limit_child,
        r.limit.render_loop_setting.median,
        r.rasteriser_loop,
    ));
    let per_trial: Vec<String> = r.fraction_of_limit_per_trial.iter().map(|f| format!("{:.0} %", 100.0 * f)).collect();
    s.push_str(&format!(
        "Each trial against the limit measured just before and just after it (that round's own repetitions): {}. \
         This VM's speed drifts by tens of per cent within minutes, so a single run's fraction is good to several points.\n\n",
        per_trial.join(", ")
    ));
    s.push_str(&format!(
        "With CAM1 rendered near the board (tool 15 mm above F: {:.0} frames/s) the limit is {:.2}× and the loop reaches {:.0} % of it.\n\n",
        r.limit.render_near_board.median,
        r.limit.real_time_factor_near_board,
        100.0 * r.real_time_factor / r.limit.real_time_factor_near_board
    ));
    s.push_str(&format!(
        "CAM1 as raw MuJoCo + OSMesa draws and reads it (every quad of the table's grid on every frame, RGB from mjr_readPixels; the same image: {:.0} frames/s) \
         allows {:.2}×: the loop runs at {:.2}× that limit ({:.0} %).\n\n",
        r.limit.render_mujoco_reference.median,
        r.limit.real_time_factor_mujoco_reference,
        r.real_time_factor / r.limit.real_time_factor_mujoco_reference,
        100.0 * r.real_time_factor / r.limit.real_time_factor_mujoco_reference
    ));
    s.push_str(&format!(
        "At capture the loop only takes MuJoCo's abstract scene; a render thread draws it and a detection thread runs the \
         camera model and Algorithm 1 on it, beside the physics (trial/src/camera_pipeline.rs; the same frames and \
         detections, bit for bit): the render and camera rows are those threads' times, the loop's own cost of them is \
         its wait. The wake-up rows are the time a frame waits for a thread that is free to take it, woken but not \
         yet on a core (the loop, both camera threads and llvmpipe's rasterisers share the cores): from the later of \
         the frame's arrival and the thread's end of its previous work to the thread running with it; the loop's \
         counts only the frames it was already waiting for (trial/src/metrics.rs, `CameraWakeups`). The same trials with all of it in the loop's thread, as a study's workers run them: \
         **{:.2}×** ({:.0} % of the limit).\n\n",
        r.real_time_factor_inline,
        100.0 * r.real_time_factor_inline / r.limit.real_time_factor
    ));
    s.push_str("| stage | wall s per simulated s | mean per call (µs) | worst call (µs) | inline: wall s per simulated s |\n|---|---:|---:|---:|---:|\n");
    for (i, ((n, per), (_, mean, worst))) in r.per_sim_second_s.iter().zip(r.per_call_us.iter()).enumerate() {
        let inline = r.per_sim_second_inline_s.get(i).map(|(_, x)| format!("{x:.3}")).unwrap_or_else(|| "–".into());
        s.push_str(&format!("| {n} | {per:.3} | {mean:.1} | {worst:.0} | {inline} |\n"));
    }
    s
}
