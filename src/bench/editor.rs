//! `shadingmap bench editor`: the editor's frame time as a ratio to egui's own. A bare eframe
//! window of the editor's size and renderer drawing one empty panel is the yardstick (what
//! egui, the adapter and the display cost a frame); then the editor on a tiled project of the
//! bundled sample, at the Preview, Tile and Crop (at its closest zoom) steps, each a process of
//! its own under the same display and adapter. Each step's row takes the frames drawn once
//! the worker was idle; the worker's row takes the frames drawn while it built the project at
//! start. Targets (issue 24): each step's median within 1.25x of the bare window's; no frame
//! while the worker runs over 2x the bare window's median.

use std::path::{Path, PathBuf};

use serde::Serialize;

use crate::error::{Error, Result};
use crate::project::Project;
use crate::synth::SynthesisOptions;

/// One window's frames.
#[derive(Debug, Clone, Serialize)]
pub struct EditorRow {
    /// What was drawn: "bare window", "Preview", "Tile", "Crop at 32x zoom", "while the
    /// worker builds".
    pub window: String,
    pub frames: usize,
    pub median_ms: f64,
    pub p95_ms: f64,
    pub max_ms: f64,
    /// The median over the bare window's median.
    pub median_ratio: f64,
    /// The worst frame over the bare window's median.
    pub max_ratio: f64,
}

impl EditorRow {
    pub fn console_header() -> String {
        format!(
            "{:<22} {:>6} {:>10} {:>8} {:>8} {:>8} {:>8}",
            "window", "frames", "median ms", "p95 ms", "max ms", "median x", "max x"
        )
    }

    pub fn console_line(&self) -> String {
        format!(
            "{:<22} {:>6} {:>10.1} {:>8.1} {:>8.1} {:>8.2} {:>8.2}",
            self.window,
            self.frames,
            self.median_ms,
            self.p95_ms,
            self.max_ms,
            self.median_ratio,
            self.max_ratio
        )
    }
}

#[derive(Debug, Clone, Serialize)]
pub struct EditorReport {
    pub suite: String,
    /// The project measured: the bundled sample at 512, tiled at 512, compressed.
    pub project: String,
    /// Frames each window draws before it closes.
    pub frames_per_window: u64,
    pub rows: Vec<EditorRow>,
    /// Whether every step's median is within 1.25x of the bare window's.
    pub steps_within_target: bool,
    /// Whether no frame while the worker ran took over 2x the bare window's median.
    pub worker_within_target: bool,
}

/// The step medians' target, as a ratio to the bare window's median.
pub const STEP_MEDIAN_TARGET: f64 = 1.25;
/// The worst frame's target while the worker runs, as a ratio to the bare window's median.
pub const WORKER_MAX_TARGET: f64 = 2.0;

/// The statistics of one part of a frame report (as `--frame-report` writes them).
fn statistics(report: &serde_json::Value, part: &str) -> Option<(f64, f64, f64)> {
    let part = report.get(part)?;
    let at = |key: &str| part.get(key).and_then(serde_json::Value::as_f64);
    Some((at("median_ms")?, at("p95_ms")?, at("max_ms")?))
}

/// Runs `exe edit ARGUMENTS --quit-after-frames N --frame-report FILE` and reads the report.
fn measured_window(
    exe: &Path,
    arguments: &[String],
    frames: u64,
    report: &Path,
) -> Result<serde_json::Value> {
    let output = std::process::Command::new(exe)
        .arg("edit")
        .args(arguments)
        .arg("--quit-after-frames")
        .arg(frames.to_string())
        .arg("--frame-report")
        .arg(report)
        .output()
        .map_err(|source| Error::Read {
            path: exe.to_path_buf(),
            source,
        })?;
    if !output.status.success() {
        return Err(Error::parameter(
            "bench editor",
            format!("`edit {}`", arguments.join(" ")),
            format!(
                "a window that opens and closes cleanly; it said: {}",
                String::from_utf8_lossy(&output.stderr).trim()
            ),
        ));
    }
    let text = std::fs::read_to_string(report).map_err(|source| Error::Read {
        path: report.to_path_buf(),
        source,
    })?;
    serde_json::from_str(&text).map_err(|e| Error::Project {
        path: Some(report.to_path_buf()),
        message: format!("not a frame report: {e}"),
    })
}

/// The row of `part` of `report`, as a ratio to `bare_median_ms`.
fn row(
    window: &str,
    report: &serde_json::Value,
    part: &str,
    count: &str,
    bare_median_ms: f64,
) -> Result<EditorRow> {
    let frames = report
        .get(count)
        .and_then(serde_json::Value::as_u64)
        .unwrap_or(0) as usize;
    let (median_ms, p95_ms, max_ms) =
        statistics(report, part)
            .filter(|_| frames > 0)
            .ok_or_else(|| {
                Error::parameter(
                    "bench editor",
                    format!("{window}: no frames {part}"),
                    "more frames per window (the worker took them all)",
                )
            })?;
    Ok(EditorRow {
        window: window.into(),
        frames,
        median_ms,
        p95_ms,
        max_ms,
        median_ratio: median_ms / bare_median_ms,
        max_ratio: max_ms / bare_median_ms,
    })
}

/// Measures the bare window and the editor, `frames` frames a window, with the binary `exe`,
/// writing the project and the reports into `scratch`; `on_row` hears each row as it comes.
pub fn bench_editor(
    exe: &Path,
    scratch: &Path,
    frames: u64,
    on_row: &dyn Fn(&EditorRow),
) -> Result<EditorReport> {
    if !crate::gui::display_available() {
        return Err(Error::parameter(
            "bench editor",
            "no display",
            "a display to open windows on (run it under `xvfb-run -s \"-screen 0 1280x800x24\"`)",
        ));
    }
    let mut project = Project::for_capture(crate::sample::bundled_sample());
    project.build.tile = Some(SynthesisOptions::new(512, 512));
    let project_path = scratch.join("project.json");
    project.write(&project_path)?;
    let report_path = |name: &str| -> PathBuf { scratch.join(format!("{name}.json")) };

    let bare = measured_window(exe, &["--bare".into()], frames, &report_path("bare"))?;
    let (bare_median_ms, _, _) = statistics(&bare, "frame")
        .ok_or_else(|| Error::parameter("bench editor", "the bare window", "a frame report"))?;
    let mut rows = vec![row(
        "bare window",
        &bare,
        "frame",
        "frames",
        bare_median_ms,
    )?];
    on_row(&rows[0]);
    let zoom = crate::gui::steps::crop::MAX_ZOOM;
    let steps = [
        ("Preview", "preview", None),
        ("Tile", "tile", None),
        ("Crop at 32x zoom", "crop", Some(zoom)),
    ];
    let mut worker_row = None;
    for (window, step, crop_zoom) in steps {
        let mut arguments = vec![
            project_path.display().to_string(),
            "--step".into(),
            step.into(),
        ];
        if let Some(zoom) = crop_zoom {
            arguments.extend(["--crop-zoom".into(), zoom.to_string()]);
        }
        let report = measured_window(exe, &arguments, frames, &report_path(step))?;
        let step_row = row(
            window,
            &report,
            "frame_while_idle",
            "frames_while_idle",
            bare_median_ms,
        )?;
        on_row(&step_row);
        rows.push(step_row);
        if worker_row.is_none() {
            // The first editor run builds the project at start: its busy frames.
            let busy = row(
                "while the worker builds",
                &report,
                "frame_while_working",
                "frames_while_working",
                bare_median_ms,
            )?;
            worker_row = Some(busy);
        }
    }
    let worker_row = worker_row.expect("at least one step ran");
    on_row(&worker_row);
    let steps_within_target = rows[1..]
        .iter()
        .all(|row| row.median_ratio <= STEP_MEDIAN_TARGET);
    let worker_within_target = worker_row.max_ratio <= WORKER_MAX_TARGET;
    rows.push(worker_row);
    Ok(EditorReport {
        suite: "editor".into(),
        project: "the bundled weave at 512, tiled at 512, compressed (power, f16)".into(),
        frames_per_window: frames,
        rows,
        steps_within_target,
        worker_within_target,
    })
}
