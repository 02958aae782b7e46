//! The editor's state and its frame: the steps down the side, the step's view in the middle, its
//! settings on the right, the status line at the bottom. The app holds the project document
//! (what undo, save and open act on) and what the worker's last run made; the pixels live
//! outside the undone state.

use std::path::{Path, PathBuf};
use std::sync::Arc;

use egui::util::undoer::Undoer;

use super::pictures::Textures;
use super::steps::layout::file_name;
use super::steps::{self, Step};
use super::worker::{Report, RunOutputs, Worker};
use crate::project::{Project, ProjectStage};
use crate::sample::bundled_sample;

/// How long a run for older settings may go on before newer settings cancel it. Cancelling
/// at once would show nothing while a slider is dragged (every frame's value cancels the run
/// before), though retiling 512x512 takes about 0.2 s (`bench synth-sizes`): a run this
/// short is let finish and shown, and the newest value runs next.
pub const LIVE_RUN_SECONDS: f64 = 0.5;

/// How the editor starts.
#[derive(Debug, Clone, Default)]
pub struct EditorOptions {
    /// A project file or a capture folder (None: the last project, or the bundled sample).
    pub open: Option<PathBuf>,
    /// Close after this many frames (the smoke test).
    pub quit_after_frames: Option<u64>,
    /// Write frame-time statistics here at exit.
    pub frame_report: Option<PathBuf>,
    /// The step to show first.
    pub step: Option<Step>,
}

/// What the worker's last run made, as the views show it.
#[derive(Default)]
pub struct Results {
    /// Counts finished runs: textures made from an older run are remade.
    pub generation: u64,
    /// The last run's outputs, prepared on the worker.
    pub run: Arc<RunOutputs>,
    /// Files the last export wrote.
    pub exported: Vec<PathBuf>,
    /// The last model comparison.
    pub comparison: Vec<super::worker::ModelComparison>,
}

/// The status line's state.
#[derive(Default)]
pub struct Status {
    pub running: Option<ProjectStage>,
    pub error: Option<String>,
    pub message: Option<String>,
}

/// An in-window dialog: a path to open or save, or the question before quitting.
pub enum Dialog {
    Open(String),
    SaveAs(String),
    ConfirmQuit,
}

/// What eframe keeps between sessions.
#[derive(serde::Serialize, serde::Deserialize, Default)]
#[serde(default)]
struct Remembered {
    last_project: Option<PathBuf>,
    recent_captures: Vec<PathBuf>,
}

const STORAGE_KEY: &str = "shadingmap-editor";

/// The editor.
pub struct EditorApp {
    pub project: Project,
    pub project_path: Option<PathBuf>,
    /// The document as last saved or opened: differences are unsaved changes.
    pub saved: Project,
    pub step: Step,
    pub worker: Worker,
    /// The settings the last run was asked for (capture, build, compression).
    requested: Option<Project>,
    pub results: Results,
    pub status: Status,
    pub undoer: Undoer<Project>,
    pub textures: Textures,
    pub dialog: Option<Dialog>,
    /// The file and folder browsers now open.
    pub file_dialogs: super::file_dialogs::FileDialogs,
    pub views: steps::Views,
    pub recent_captures: Vec<PathBuf>,
    pub gpu: Result<(), String>,
    /// The adapter the preview draws with.
    pub adapter: Option<String>,
    pub target_format: wgpu::TextureFormat,
    frames: u64,
    frame_seconds: Vec<f64>,
    /// The frames drawn while the worker ran a job (a build, a synthesis, a fit).
    busy_frame_seconds: Vec<f64>,
    /// Seconds spent building each frame's UI (the rest of a frame is drawing and presenting).
    ui_seconds: Vec<f64>,
    options: EditorOptions,
    allowed_to_close: bool,
}

impl EditorApp {
    /// The app for eframe (or egui_kittest): the project named, or the last one, or the sample.
    pub fn new(cc: &eframe::CreationContext<'_>, options: EditorOptions) -> Self {
        let remembered: Remembered = cc
            .storage
            .and_then(|s| eframe::get_value(s, STORAGE_KEY))
            .unwrap_or_default();
        super::fonts::install_fallback(&cc.egui_ctx);
        let ctx = cc.egui_ctx.clone();
        let worker = Worker::start(move || ctx.request_repaint());
        let gpu = super::viewport::install(cc.wgpu_render_state.as_ref());
        let adapter = super::viewport::adapter(cc.wgpu_render_state.as_ref());
        let target_format = cc
            .wgpu_render_state
            .as_ref()
            .map(|s| s.target_format)
            .unwrap_or(wgpu::TextureFormat::Rgba8Unorm);
        let mut app = Self {
            project: Project::for_capture(bundled_sample()),
            project_path: None,
            saved: Project::for_capture(bundled_sample()),
            step: options.step.unwrap_or(Step::Import),
            worker,
            requested: None,
            results: Results::default(),
            status: Status::default(),
            undoer: Undoer::default(),
            textures: Textures::default(),
            dialog: None,
            file_dialogs: Default::default(),
            views: Default::default(),
            recent_captures: remembered.recent_captures,
            gpu,
            adapter,
            target_format,
            frames: 0,
            frame_seconds: Vec::new(),
            busy_frame_seconds: Vec::new(),
            ui_seconds: Vec::new(),
            options: options.clone(),
            allowed_to_close: false,
        };
        let start = options
            .open
            .or(remembered.last_project.filter(|p| p.is_file()));
        if let Some(path) = start {
            app.open(&path);
        }
        app
    }

    /// Opens a project file, or a capture folder as a new project. A bad file is a message in
    /// the status line; the current project stays.
    pub fn open(&mut self, path: &Path) {
        let path = &capture_folder_or_project(path);
        if path.is_dir() {
            self.project = Project::for_capture(path);
            self.project_path = None;
            self.saved = self.project.clone();
            self.remember_capture(path);
            self.status.message = Some(format!("opened capture {}", file_name(path)));
            return;
        }
        match Project::read(path) {
            Ok(project) => {
                self.project = project;
                self.project_path = Some(path.to_path_buf());
                self.saved = self.project.clone();
                self.status.message = Some(format!("opened {}", file_name(path)));
                self.status.error = None;
            }
            Err(error) => self.status.error = Some(error.to_string()),
        }
    }

    /// Saves the project to its file (or `path`), atomically; the captures are never touched.
    pub fn save(&mut self, path: Option<PathBuf>) {
        let Some(path) = path.or_else(|| self.project_path.clone()) else {
            self.dialog = Some(Dialog::SaveAs("project.json".into()));
            return;
        };
        match self.project.write(&path) {
            Ok(()) => {
                self.saved = self.project.clone();
                self.status.message = Some(format!("saved {}", file_name(&path)));
                self.project_path = Some(path);
            }
            Err(error) => self.status.error = Some(error.to_string()),
        }
    }

    fn remember_capture(&mut self, path: &Path) {
        self.recent_captures.retain(|p| p != path);
        self.recent_captures.insert(0, path.to_path_buf());
        self.recent_captures.truncate(8);
    }

    /// Closes the window, unsaved changes or not.
    pub fn quit(&mut self, ctx: &egui::Context) {
        self.allowed_to_close = true;
        ctx.send_viewport_cmd(egui::ViewportCommand::Close);
    }

    /// Whether the document differs from its file.
    pub fn has_unsaved_changes(&self) -> bool {
        self.project != self.saved
    }

    /// Whether the worker is idle and the results match the settings.
    pub fn is_settled(&self) -> bool {
        !self.worker.is_busy()
            && self
                .requested
                .as_ref()
                .is_some_and(|r| same_build(r, &self.project))
    }

    /// Sends a run when the settings that need one changed. A run in flight for older settings
    /// is let finish while it is quick (under [`LIVE_RUN_SECONDS`]), so a dragged slider shows
    /// results as it moves; a longer one is cancelled. The newest settings run when it stops.
    fn schedule_run(&mut self) {
        let current = self
            .requested
            .as_ref()
            .is_some_and(|r| same_build(r, &self.project));
        if current {
            return;
        }
        if self.worker.is_busy() {
            if self.worker.busy_seconds() > LIVE_RUN_SECONDS {
                self.worker.cancel();
            }
            return;
        }
        if let Err(error) = self.project.validate() {
            // Nothing runs on settings that cannot work; the status line says why.
            self.status.error = Some(error.to_string());
            return;
        }
        self.requested = Some(self.project.clone());
        self.worker.run(self.project.clone());
    }

    fn take_reports(&mut self) {
        for report in self.worker.poll() {
            match report {
                Report::Stage(stage) => self.status.running = Some(stage),
                Report::Finished(_, outputs) => {
                    self.status.running = None;
                    self.status.error = None;
                    self.collect_results(outputs);
                }
                Report::Exported(files) => {
                    self.status.running = None;
                    self.status.message = Some(format!("exported {} files", files.len()));
                    self.results.exported = files;
                }
                Report::Compared(rows) => {
                    self.status.running = None;
                    self.results.comparison = rows;
                }
                Report::Smallest(choice) => {
                    self.status.running = None;
                    self.status.message = Some(format!(
                        "{} at {}: the smallest within RMS {} ({} bytes per texel, RMS {:.5})",
                        choice.model,
                        choice.precision,
                        choice.max_rms,
                        choice.bytes_per_texel,
                        choice.rms
                    ));
                    self.project.compression = Some(crate::project::CompressionSettings {
                        model: choice.model,
                        precision: choice.precision,
                    });
                }
                Report::Failed(message) => {
                    self.status.running = None;
                    if message != crate::Error::Cancelled.to_string() {
                        self.status.error = Some(message);
                    } else {
                        // Cancelled for newer settings: those run next.
                        self.requested = None;
                    }
                }
            }
        }
    }

    /// Takes what the worker prepared for the views.
    fn collect_results(&mut self, outputs: Arc<RunOutputs>) {
        self.results.generation += 1;
        self.results.run = outputs;
    }

    fn shortcuts(&mut self, ctx: &egui::Context) {
        use egui::{Key, KeyboardShortcut, Modifiers};
        let save = KeyboardShortcut::new(Modifiers::COMMAND, Key::S);
        let open = KeyboardShortcut::new(Modifiers::COMMAND, Key::O);
        let redo = KeyboardShortcut::new(Modifiers::COMMAND | Modifiers::SHIFT, Key::Z);
        let undo = KeyboardShortcut::new(Modifiers::COMMAND, Key::Z);
        if ctx.input_mut(|i| i.consume_shortcut(&save)) {
            self.save(None);
        }
        if ctx.input_mut(|i| i.consume_shortcut(&open)) {
            self.dialog = Some(Dialog::Open(String::new()));
        }
        // Redo first: its shortcut contains undo's.
        if ctx.input_mut(|i| i.consume_shortcut(&redo)) {
            self.redo();
        }
        if ctx.input_mut(|i| i.consume_shortcut(&undo)) {
            self.undo();
        }
    }

    pub fn undo(&mut self) {
        if let Some(state) = self.undoer.undo(&self.project) {
            self.project = state.clone();
        }
    }

    pub fn redo(&mut self) {
        if let Some(state) = self.undoer.redo(&self.project) {
            self.project = state.clone();
        }
    }

    fn dropped_files(&mut self, ctx: &egui::Context) {
        let dropped: Vec<PathBuf> = ctx.input(|i| {
            i.raw
                .dropped_files
                .iter()
                .map(|f| f.path().to_path_buf())
                .collect()
        });
        if let Some(path) = dropped.first() {
            self.open(path);
            self.step = Step::Import;
        }
    }

    fn close_requests(&mut self, ctx: &egui::Context) {
        if let Some(limit) = self.options.quit_after_frames {
            if self.frames >= limit {
                self.allowed_to_close = true;
                ctx.send_viewport_cmd(egui::ViewportCommand::Close);
            }
        }
        if ctx.input(|i| i.viewport().close_requested())
            && self.has_unsaved_changes()
            && !self.allowed_to_close
        {
            ctx.send_viewport_cmd(egui::ViewportCommand::CancelClose);
            self.dialog = Some(Dialog::ConfirmQuit);
        }
    }

    /// Frame-time statistics: frames, median and worst seconds, as `--frame-report` writes.
    pub fn frame_statistics(&self) -> serde_json::Value {
        let statistics = |seconds: &[f64]| {
            let mut sorted = seconds.to_vec();
            sorted.sort_by(f64::total_cmp);
            let at = |q: f64| {
                sorted
                    .get(((sorted.len().max(1) - 1) as f64 * q) as usize)
                    .copied()
                    .unwrap_or(0.0)
                    * 1000.0
            };
            serde_json::json!({
                "median_ms": at(0.5),
                "p95_ms": at(0.95),
                "max_ms": at(1.0),
            })
        };
        serde_json::json!({
            "frames": self.frame_seconds.len(),
            "step": self.step.name(),
            "frame": statistics(&self.frame_seconds),
            "frames_while_working": self.busy_frame_seconds.len(),
            "frame_while_working": statistics(&self.busy_frame_seconds),
            "ui": statistics(&self.ui_seconds),
        })
    }
}

/// What opening `path` means: a folder is a capture; a capture's light description (`dirs.lp`,
/// `capture.json`) or one of its images stands for its folder; any other `.json` is a project.
fn capture_folder_or_project(path: &Path) -> PathBuf {
    let is_light_description = path
        .file_name()
        .is_some_and(|name| name == "dirs.lp" || name == "capture.json");
    let is_json = path
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("json"));
    match path.parent() {
        Some(folder) if path.is_file() && (is_light_description || !is_json) => {
            // A bare file name lies in the working folder.
            if folder.as_os_str().is_empty() {
                PathBuf::from(".")
            } else {
                folder.to_path_buf()
            }
        }
        _ => path.to_path_buf(),
    }
}

/// Whether two projects need the same run (the preview's settings need none).
fn same_build(a: &Project, b: &Project) -> bool {
    a.capture == b.capture && a.build == b.build && a.compression == b.compression
}

impl eframe::App for EditorApp {
    fn ui(&mut self, ui: &mut egui::Ui, _frame: &mut eframe::Frame) {
        let ctx = ui.ctx().clone();
        let started = std::time::Instant::now();
        self.frames += 1;
        if self.options.quit_after_frames.is_some() || self.options.frame_report.is_some() {
            // Measured runs draw continuously: the time between frames is the frame time.
            ctx.request_repaint();
            if self.frames > 1 {
                let seconds = ctx.input(|i| i.unstable_dt) as f64;
                self.frame_seconds.push(seconds);
                if self.worker.is_busy() {
                    self.busy_frame_seconds.push(seconds);
                }
            }
        }
        self.take_reports();
        self.shortcuts(&ctx);
        self.dropped_files(&ctx);
        self.close_requests(&ctx);
        self.schedule_run();
        steps::layout::frame(self, ui);
        super::dialogs::show(self, &ctx);
        super::file_dialogs::show(self, &ctx);
        let time = ctx.input(|i| i.time);
        self.undoer.feed_state(time, &self.project);
        if self.worker.is_busy() {
            ctx.request_repaint_after(std::time::Duration::from_millis(100));
        }
        self.ui_seconds.push(started.elapsed().as_secs_f64());
    }

    fn save(&mut self, storage: &mut dyn eframe::Storage) {
        let remembered = Remembered {
            last_project: self.project_path.clone(),
            recent_captures: self.recent_captures.clone(),
        };
        eframe::set_value(storage, STORAGE_KEY, &remembered);
    }

    fn on_exit(&mut self) {
        if let Some(path) = &self.options.frame_report {
            let json = serde_json::to_string_pretty(&self.frame_statistics())
                .expect("plain data serializes");
            if let Err(error) = crate::io::atomic::write_bytes_atomically(path, json.as_bytes()) {
                eprintln!("error: {error}");
            }
        }
    }
}
