//! Frame times as `--frame-report` writes them, for the editor and for the bare window that
//! `bench editor` measures it against: the time between frames (a measured run draws
//! continuously, so that is the frame time), split by whether the worker was busy, and the
//! time spent building the UI.

use std::path::Path;
use std::time::Instant;

/// Frame times of one window's run.
#[derive(Debug, Default)]
pub struct FrameClock {
    frames: u64,
    frame_seconds: Vec<f64>,
    /// The frames drawn while the worker ran a job (a build, a synthesis, a fit).
    busy_frame_seconds: Vec<f64>,
    /// The frames drawn while it was idle: what the step itself costs.
    idle_frame_seconds: Vec<f64>,
    /// Seconds spent building each frame's UI (the rest of a frame is drawing and presenting).
    ui_seconds: Vec<f64>,
}

/// The median, 95th percentile and worst of some seconds, in milliseconds.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct FrameStatistics {
    pub median_ms: f64,
    pub p95_ms: f64,
    pub max_ms: f64,
}

impl FrameStatistics {
    fn of(seconds: &[f64]) -> Self {
        let mut sorted = seconds.to_vec();
        sorted.sort_by(f64::total_cmp);
        let at = |q: f64| {
            sorted
                .get(((sorted.len().max(1) - 1) as f64 * q) as usize)
                .copied()
                .unwrap_or(0.0)
                * 1000.0
        };
        Self {
            median_ms: at(0.5),
            p95_ms: at(0.95),
            max_ms: at(1.0),
        }
    }
}

/// What `--frame-report` writes.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct FrameReport {
    pub frames: usize,
    /// The step shown at the end (the bare window's is "bare").
    pub step: String,
    pub frame: FrameStatistics,
    pub frames_while_working: usize,
    pub frame_while_working: FrameStatistics,
    pub frames_while_idle: usize,
    pub frame_while_idle: FrameStatistics,
    pub ui: FrameStatistics,
}

impl FrameClock {
    /// Counts a frame; `measuring` runs record the time since the last one (the first frame
    /// has none), under `busy` or idle.
    pub fn tick(&mut self, ctx: &egui::Context, measuring: bool, busy: bool) {
        self.frames += 1;
        if !measuring {
            return;
        }
        // Measured runs draw continuously: the time between frames is the frame time.
        ctx.request_repaint();
        if self.frames > 1 {
            let seconds = ctx.input(|i| i.unstable_dt) as f64;
            self.frame_seconds.push(seconds);
            if busy {
                self.busy_frame_seconds.push(seconds);
            } else {
                self.idle_frame_seconds.push(seconds);
            }
        }
    }

    /// Records how long this frame's UI took to build, from `started`.
    pub fn ui_built(&mut self, started: Instant) {
        self.ui_seconds.push(started.elapsed().as_secs_f64());
    }

    /// Frames counted so far, measured or not.
    pub fn frames(&self) -> u64 {
        self.frames
    }

    pub fn report(&self, step: &str) -> FrameReport {
        FrameReport {
            frames: self.frame_seconds.len(),
            step: step.into(),
            frame: FrameStatistics::of(&self.frame_seconds),
            frames_while_working: self.busy_frame_seconds.len(),
            frame_while_working: FrameStatistics::of(&self.busy_frame_seconds),
            frames_while_idle: self.idle_frame_seconds.len(),
            frame_while_idle: FrameStatistics::of(&self.idle_frame_seconds),
            ui: FrameStatistics::of(&self.ui_seconds),
        }
    }

    /// Writes the report to `path` atomically; a failure is said on stderr (the window has
    /// closed: there is nowhere else to say it).
    pub fn write_report(&self, step: &str, path: &Path) {
        let json = serde_json::to_string_pretty(&self.report(step)).expect("plain data serializes");
        if let Err(error) = crate::io::atomic::write_bytes_atomically(path, json.as_bytes()) {
            eprintln!("error: {error}");
        }
    }
}
