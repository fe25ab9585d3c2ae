//! From capture to detections: CAM1 drawn at the capture's instant, then the camera model,
//! Algorithm 1 and the poses in the world, for the frames in the order they were captured.
//! Either all of it in the loop's thread (inline: drawn at capture, detected at delivery), or in
//! two threads beside the loop (threaded): at capture the loop only takes MuJoCo's abstract scene
//! ([`vfbench_sim::Snapshot`]); a render thread draws it, a detection thread detects, and the loop
//! steps the physics meanwhile.
//!
//! A frame is delivered a latency after its capture (`TrialSettings::camera_latency_s`, 33 ms by
//! default) and what is delivered depends only on the scene at capture, the camera model's random
//! draws and the detector's settings, never on what the loop does in between: so it can be
//! computed while the loop goes on, as the paper's system ran its camera and detector beside the
//! 1 kHz controller. A snapshot drawn later is the frame of its instant (tested in
//! sim/tests/render.rs), and the detection thread takes the frames one after the other in capture
//! order and owns the camera model's random stream, so it draws the same numbers in the same
//! order as the inline path: the same detections, the same trial, bit for bit (tested:
//! tests/camera_threads.rs).
//!
//! In a study every core already runs a trial, and more threads per trial only contend with the
//! other workers: the study runs the pipeline inline ([`set_threaded`]).

use std::collections::VecDeque;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc;
use std::thread::JoinHandle;
use std::time::{Duration, Instant};

use anyhow::{anyhow, Result};
use nalgebra::Isometry3;
use vfbench_detector::{DetectorError, DetectorParams};
use vfbench_sim::{CameraId, Channels, Frame, RenderError, Renderer, Sim, Snapshot};

use crate::detection::{detect_in_world_from, housing_top_z_m, DetectorSetup, ToolMask, WorldDetection};
use crate::metrics::StageCosts;

static THREADED: AtomicBool = AtomicBool::new(true);

/// Whether trials started from now on draw and detect in threads beside the loop (default:
/// yes). The numbers do not depend on it, only the wall time.
pub fn set_threaded(on: bool) {
    THREADED.store(on, Ordering::Relaxed);
}

/// Whether new trials draw and detect in threads beside the loop.
pub fn threaded() -> bool {
    THREADED.load(Ordering::Relaxed)
}

/// Everything that turns one frame into world detections.
pub struct FrameDetector {
    /// The camera model applied to each render.
    pub sensor: crate::camera::Sensor,
    /// The camera model's random stream (`seeds::Stream::Camera`).
    pub rng: rand_chacha::ChaCha8Rng,
    /// Algorithm 1's parameters.
    pub params: DetectorParams,
    /// The camera model's calibration error (`config::CalibrationError`); None when exact.
    pub camera_error: Option<Isometry3<f64>>,
    /// The calibration's board-height error (m).
    pub board_height_error_m: f64,
    /// Detections within this margin of the tool are dropped (px).
    pub tool_reject_margin_px: f64,
}

impl FrameDetector {
    /// The camera model and Algorithm 1 on `frame`, with the samples in the world frame the
    /// detector believes; the camera model's output is left in `gray`.
    pub fn detect(
        &mut self,
        frame: &Frame,
        world_from_ee_at_capture: &Isometry3<f64>,
        gray: &mut Vec<u8>,
    ) -> Result<Vec<WorldDetection>, DetectorError> {
        let reject = ToolMask::new(frame, world_from_ee_at_capture, self.tool_reject_margin_px);
        // Exact calibration: the frame's own pose, untouched.
        let believed_camera = self.camera_error.map(|e| frame.world_from_camera * e).unwrap_or(frame.world_from_camera);
        detect_in_world_from(
            frame,
            &believed_camera,
            &mut self.sensor,
            gray,
            &mut self.rng,
            DetectorSetup { params: &self.params, top_z_world: housing_top_z_m() + self.board_height_error_m, mask: Some(&reject) },
        )
    }
}

/// A captured frame with its detections, at delivery.
pub struct Detected {
    /// The render.
    pub frame: Frame,
    /// The end effector's pose when the frame was captured.
    pub world_from_ee_at_capture: Isometry3<f64>,
    /// The camera model's output: the image the detector saw.
    pub gray: Vec<u8>,
    /// Algorithm 1's connectors in the world, or why there are none.
    pub detections: Result<Vec<WorldDetection>, DetectorError>,
    /// Wall time of the detection itself.
    pub detect_time: Duration,
    /// Wall time of the frame's render (snapshot and drawing).
    pub render_time: Duration,
    /// Threaded: the camera threads' wake-ups for the frame.
    wakeups: Option<FrameWakeups>,
    /// The scene it was drawn from (threaded), for the next capture.
    snapshot: Option<Snapshot>,
    /// Set when the render failed (then nothing was detected): the trial ends with it.
    render_error: Option<RenderError>,
}

/// One frame's waits for a free camera thread to run ([`crate::metrics::CameraWakeups`]), and
/// when its detections were done (for the loop's own wake-up).
struct FrameWakeups {
    render: Duration,
    detection: Duration,
    detected_at: Instant,
}

/// A frame between its stages.
struct Job {
    snapshot: Option<Snapshot>,
    frame: Frame,
    world_from_ee_at_capture: Isometry3<f64>,
    gray: Vec<u8>,
    render_time: Duration,
    /// Set when the render failed: the trial ends with it at delivery.
    render_error: Option<RenderError>,
    /// Threaded: when the loop sent it to the render thread, the render thread's wake-up for it,
    /// and when the drawn frame was sent to the detection thread.
    captured_at: Option<Instant>,
    render_wakeup: Duration,
    drawn_at: Option<Instant>,
}

impl Job {
    /// Detects; `free_since` is when the detecting thread finished its previous work.
    fn detect(mut self, detector: &mut FrameDetector, free_since: Instant) -> Detected {
        let c0 = Instant::now();
        let detection_wakeup = self.drawn_at.map(|t| c0.saturating_duration_since(t.max(free_since)));
        let detections = match self.render_error {
            None => detector.detect(&self.frame, &self.world_from_ee_at_capture, &mut self.gray),
            Some(_) => Ok(Vec::new()),
        };
        Detected {
            frame: self.frame,
            world_from_ee_at_capture: self.world_from_ee_at_capture,
            gray: self.gray,
            detections,
            detect_time: c0.elapsed(),
            render_time: self.render_time,
            wakeups: detection_wakeup.map(|detection| FrameWakeups { render: self.render_wakeup, detection, detected_at: Instant::now() }),
            snapshot: self.snapshot,
            render_error: self.render_error,
        }
    }
}

/// A covered lens: the frame black.
fn cover_lens(frame: &mut Frame) {
    frame.rgb.iter_mut().for_each(|v| *v = 0);
}

/// The frames captured and not yet taken, in capture order.
pub struct CameraPipeline(Mode);

enum Mode {
    /// Drawn at capture and detected when taken, in the loop's thread.
    Inline { renderer: Box<Renderer>, detector: Box<FrameDetector>, captured: VecDeque<Job>, lens_covered: bool },
    /// Drawn and detected from capture on, in a render thread and a detection thread.
    Threaded {
        to_render: Option<mpsc::Sender<Job>>,
        done: mpsc::Receiver<Detected>,
        threads: Vec<JoinHandle<()>>,
        in_flight: usize,
        spare_snapshots: Vec<Snapshot>,
    },
}

impl CameraPipeline {
    /// A pipeline drawing with `renderer` (a covered lens blackens every frame) and detecting
    /// with `detector`, in threads of its own when `threaded`.
    pub fn new(renderer: Renderer, detector: FrameDetector, lens_covered: bool, threaded: bool) -> Result<CameraPipeline> {
        if !threaded {
            return Ok(CameraPipeline(Mode::Inline {
                renderer: Box::new(renderer),
                detector: Box::new(detector),
                captured: VecDeque::new(),
                lens_covered,
            }));
        }
        let (to_render, render_rx) = mpsc::channel::<Job>();
        let (to_detect, detect_rx) = mpsc::channel::<Job>();
        let (done_tx, done) = mpsc::channel::<Detected>();
        let renderer_size = renderer.size();
        let mut renderer = renderer;
        let render = std::thread::Builder::new()
            .name("vfbench-render".into())
            .spawn(move || {
                let mut free_since = Instant::now();
                for mut job in render_rx {
                    let c0 = Instant::now();
                    job.render_wakeup = job.captured_at.map(|t| c0.saturating_duration_since(t.max(free_since))).unwrap_or_default();
                    if let Some(snapshot) = job.snapshot.as_mut() {
                        job.render_error = renderer.draw_into(snapshot, Channels::Rgb, &mut job.frame).err();
                    }
                    if lens_covered {
                        cover_lens(&mut job.frame);
                    }
                    job.render_time += c0.elapsed();
                    job.drawn_at = Some(Instant::now());
                    if to_detect.send(job).is_err() {
                        break;
                    }
                    free_since = Instant::now();
                }
            })
            .map_err(|e| anyhow!("cannot start the render thread: {e}"))?;
        let mut detector = detector;
        let (w, h) = renderer_size;
        let pixels = (w * h) as usize;
        let detect = std::thread::Builder::new()
            .name("vfbench-detection".into())
            .spawn(move || {
                // The camera model's noise does not depend on the image: each frame's is drawn
                // while the thread waits for it, the draws in the same order.
                detector.sensor.prepare_noise(pixels, &mut detector.rng);
                let mut free_since = Instant::now();
                for job in detect_rx {
                    if done_tx.send(job.detect(&mut detector, free_since)).is_err() {
                        break;
                    }
                    detector.sensor.prepare_noise(pixels, &mut detector.rng);
                    free_since = Instant::now();
                }
            })
            .map_err(|e| anyhow!("cannot start the detection thread: {e}"))?;
        Ok(CameraPipeline(Mode::Threaded {
            to_render: Some(to_render),
            done,
            threads: vec![render, detect],
            in_flight: 0,
            spare_snapshots: Vec::new(),
        }))
    }

    /// Captures camera `cam` of `sim` now into `frame` (a reused buffer, as `gray`), with the
    /// end-effector pose of this instant. Inline, the render's cost goes into `costs` now;
    /// threaded, when the frame is taken.
    pub fn capture(
        &mut self,
        sim: &mut Sim,
        cam: CameraId,
        world_from_ee_at_capture: Isometry3<f64>,
        mut frame: Frame,
        gray: Vec<u8>,
        costs: &mut StageCosts,
    ) -> Result<()> {
        let c0 = Instant::now();
        match &mut self.0 {
            Mode::Inline { renderer, captured, lens_covered, .. } => {
                renderer.render_into(sim, cam, Channels::Rgb, &mut frame)?;
                if *lens_covered {
                    cover_lens(&mut frame);
                }
                costs.render.add(c0.elapsed());
                captured.push_back(Job {
                    snapshot: None,
                    frame,
                    world_from_ee_at_capture,
                    gray,
                    render_time: Duration::ZERO,
                    render_error: None,
                    captured_at: None,
                    render_wakeup: Duration::ZERO,
                    drawn_at: None,
                });
                Ok(())
            }
            Mode::Threaded { to_render, in_flight, spare_snapshots, .. } => {
                let mut snapshot = spare_snapshots.pop().unwrap_or_else(|| Snapshot::new(sim));
                snapshot.take(sim, cam)?;
                let job = Job {
                    snapshot: Some(snapshot),
                    frame,
                    world_from_ee_at_capture,
                    gray,
                    render_time: c0.elapsed(),
                    render_error: None,
                    captured_at: Some(Instant::now()),
                    render_wakeup: Duration::ZERO,
                    drawn_at: None,
                };
                if to_render.as_ref().is_some_and(|t| t.send(job).is_ok()) {
                    *in_flight += 1;
                    Ok(())
                } else {
                    Err(self.thread_failure())
                }
            }
        }
    }

    /// The oldest frame captured, detected; None when none is waiting. Threaded, the loop's
    /// wait for it goes into `costs.camera_wait`, its render into `costs.render`.
    pub fn take(&mut self, costs: &mut StageCosts) -> Result<Option<Detected>> {
        match &mut self.0 {
            Mode::Inline { detector, captured, .. } => Ok(captured.pop_front().map(|job| job.detect(detector, Instant::now()))),
            Mode::Threaded { done, in_flight, spare_snapshots, .. } => {
                if *in_flight == 0 {
                    return Ok(None);
                }
                let c0 = Instant::now();
                let Ok(mut detected) = done.recv() else { return Err(self.thread_failure()) };
                let c1 = Instant::now();
                *in_flight -= 1;
                costs.camera_wait.add(c1 - c0);
                costs.render.add(detected.render_time);
                if let Some(w) = &detected.wakeups {
                    let h = &mut costs.camera_wakeups;
                    h.render_wakeup.add(w.render);
                    h.detection_wakeup.add(w.detection);
                    if w.detected_at > c0 {
                        h.loop_wakeup.add(c1.saturating_duration_since(w.detected_at));
                    }
                }
                spare_snapshots.extend(detected.snapshot.take());
                match detected.render_error.take() {
                    Some(e) => Err(e.into()),
                    None => Ok(Some(detected)),
                }
            }
        }
    }

    /// At the end of a trial: waits for the frames still in the threads, so that every frame
    /// captured has its render counted (inline ones were, at capture), and detects none of
    /// the rest.
    pub fn finish(&mut self, costs: &mut StageCosts) -> Result<()> {
        if let Mode::Threaded { done, in_flight, .. } = &mut self.0 {
            while *in_flight > 0 {
                let Ok(detected) = done.recv() else { return Err(self.thread_failure()) };
                *in_flight -= 1;
                costs.render.add(detected.render_time);
            }
        }
        Ok(())
    }

    /// Why the threads stopped taking frames: the first panic's message.
    fn thread_failure(&mut self) -> anyhow::Error {
        let Mode::Threaded { to_render, threads, .. } = &mut self.0 else {
            return anyhow!("the camera pipeline has no threads");
        };
        to_render.take();
        let panics: Vec<String> = threads
            .drain(..)
            .filter_map(|t| t.join().err())
            .map(|payload| {
                payload
                    .downcast_ref::<&str>()
                    .map(|s| s.to_string())
                    .or_else(|| payload.downcast_ref::<String>().cloned())
                    .unwrap_or_else(|| "(no message)".into())
            })
            .collect();
        match panics.first() {
            Some(msg) => anyhow!("a camera thread panicked: {msg}"),
            None => anyhow!("the camera threads stopped"),
        }
    }
}

impl Drop for CameraPipeline {
    fn drop(&mut self) {
        if let Mode::Threaded { to_render, threads, .. } = &mut self.0 {
            // Closing the first channel ends each thread's loop after the frame it is on.
            to_render.take();
            for t in threads.drain(..) {
                let _ = t.join();
            }
        }
    }
}
