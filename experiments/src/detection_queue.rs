//! The camera stage's per-frame work (camera model, Algorithm 1, the poses in the world) run on
//! the frames in the order they were captured: at delivery, in the loop's own thread, or from
//! capture on, in a thread of its own.
//!
//! A frame is delivered a latency after its capture (`TrialSettings::camera_latency_s`, 33 ms by
//! default), and its detections depend only on the frame, the camera model's random draws and
//! the detector's settings, never on what the loop does in between. So they can be computed while
//! the loop steps the physics and renders the next frame (which, at 30 Hz and 33 ms, is captured
//! in the tick that delivers the previous one, before it), as the paper's system ran its detector
//! beside the 1 kHz controller. The thread processes the frames one after the other in capture
//! order and owns the camera model's random stream, so it draws the same numbers in the same order
//! as the inline path: the same detections, bit for bit (tested: `tests/detection_thread.rs`).
//!
//! In a study every core already runs a trial, and a second thread per trial only contends with
//! the other workers: the study turns the thread off ([`set_detection_thread`]).

use std::collections::VecDeque;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc;
use std::thread::JoinHandle;
use std::time::{Duration, Instant};

use anyhow::{anyhow, Result};
use nalgebra::Isometry3;
use vfbench_detector::{DetectorError, DetectorParams};
use vfbench_sim::Frame;

use crate::detection::{detect_in_world_from, housing_top_z_m, ToolMask, WorldDetection};
use crate::metrics::Cost;

static DETECTION_THREAD: AtomicBool = AtomicBool::new(true);

/// Whether trials started from now on run their detection in a thread of their own (default:
/// yes). The numbers do not depend on it, only the wall time.
pub fn set_detection_thread(on: bool) {
    DETECTION_THREAD.store(on, Ordering::Relaxed);
}

/// Whether new trials run their detection in a thread of their own.
pub fn detection_thread() -> bool {
    DETECTION_THREAD.load(Ordering::Relaxed)
}

/// Everything that turns one frame into world detections.
pub struct FrameDetector {
    pub sensor: crate::camera::Sensor,
    /// The camera model's random stream (`seeds::Stream::Camera`).
    pub rng: rand_chacha::ChaCha8Rng,
    pub params: DetectorParams,
    /// The camera model's calibration error (`config::CalibrationError`); None when exact.
    pub camera_error: Option<Isometry3<f64>>,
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
            &self.params,
            housing_top_z_m() + self.board_height_error_m,
            Some(&reject),
        )
    }
}

/// A captured frame on its way to the detector, with the buffer its grey image goes into.
pub struct Job {
    pub frame: Frame,
    pub world_from_ee_at_capture: Isometry3<f64>,
    pub gray: Vec<u8>,
}

/// A frame with its detections.
pub struct Detected {
    pub frame: Frame,
    pub world_from_ee_at_capture: Isometry3<f64>,
    /// The camera model's output: the image the detector saw.
    pub gray: Vec<u8>,
    pub detections: Result<Vec<WorldDetection>, DetectorError>,
    /// Wall time of the detection itself.
    pub compute: Duration,
}

impl Job {
    fn run(mut self, detector: &mut FrameDetector) -> Detected {
        let c0 = Instant::now();
        let detections = detector.detect(&self.frame, &self.world_from_ee_at_capture, &mut self.gray);
        Detected {
            frame: self.frame,
            world_from_ee_at_capture: self.world_from_ee_at_capture,
            gray: self.gray,
            detections,
            compute: c0.elapsed(),
        }
    }
}

/// The frames submitted and not yet taken, detected in submission order.
pub enum DetectionQueue {
    /// Detected when taken, in the caller's thread.
    Inline { detector: Box<FrameDetector>, submitted: VecDeque<Job> },
    /// Detected from submission on, in a thread that owns the detector.
    Threaded { jobs: Option<mpsc::Sender<Job>>, done: mpsc::Receiver<Detected>, thread: Option<JoinHandle<()>>, in_flight: usize },
}

impl DetectionQueue {
    /// A queue for `detector`, in a thread of its own when `threaded`.
    pub fn new(detector: FrameDetector, threaded: bool) -> Result<DetectionQueue> {
        if !threaded {
            return Ok(DetectionQueue::Inline { detector: Box::new(detector), submitted: VecDeque::new() });
        }
        let (jobs, job_rx) = mpsc::channel::<Job>();
        let (done_tx, done) = mpsc::channel::<Detected>();
        let mut detector = detector;
        let thread = std::thread::Builder::new()
            .name("vfbench-detection".into())
            .spawn(move || {
                for job in job_rx {
                    if done_tx.send(job.run(&mut detector)).is_err() {
                        break;
                    }
                }
            })
            .map_err(|e| anyhow!("cannot start the detection thread: {e}"))?;
        Ok(DetectionQueue::Threaded { jobs: Some(jobs), done, thread: Some(thread), in_flight: 0 })
    }

    /// Hands a captured frame to the detector.
    pub fn submit(&mut self, job: Job) -> Result<()> {
        match self {
            DetectionQueue::Inline { submitted, .. } => {
                submitted.push_back(job);
                Ok(())
            }
            DetectionQueue::Threaded { jobs, in_flight, .. } => {
                if jobs.as_ref().is_some_and(|j| j.send(job).is_ok()) {
                    *in_flight += 1;
                    Ok(())
                } else {
                    Err(self.thread_failure())
                }
            }
        }
    }

    /// The oldest frame submitted, detected; None when none is waiting. The time spent waiting
    /// for the thread goes into `wait`.
    pub fn take(&mut self, wait: &mut Cost) -> Result<Option<Detected>> {
        match self {
            DetectionQueue::Inline { detector, submitted } => Ok(submitted.pop_front().map(|job| job.run(detector))),
            DetectionQueue::Threaded { done, in_flight, .. } => {
                if *in_flight == 0 {
                    return Ok(None);
                }
                let c0 = Instant::now();
                match done.recv() {
                    Ok(d) => {
                        *in_flight -= 1;
                        wait.add(c0.elapsed());
                        Ok(Some(d))
                    }
                    Err(_) => Err(self.thread_failure()),
                }
            }
        }
    }

    /// Why the thread stopped taking frames: its panic's message.
    fn thread_failure(&mut self) -> anyhow::Error {
        let DetectionQueue::Threaded { jobs, thread, .. } = self else {
            return anyhow!("the detection queue has no thread");
        };
        jobs.take();
        match thread.take().map(|t| t.join()) {
            Some(Err(payload)) => {
                let msg = payload
                    .downcast_ref::<&str>()
                    .map(|s| s.to_string())
                    .or_else(|| payload.downcast_ref::<String>().cloned())
                    .unwrap_or_else(|| "(no message)".into());
                anyhow!("the detection thread panicked: {msg}")
            }
            _ => anyhow!("the detection thread stopped"),
        }
    }
}

impl Drop for DetectionQueue {
    fn drop(&mut self) {
        if let DetectionQueue::Threaded { jobs, thread, .. } = self {
            // Closing the channel ends the thread's loop after the frame it is on.
            jobs.take();
            if let Some(t) = thread.take() {
                let _ = t.join();
            }
        }
    }
}
