//! The editor's state and its frame: the steps down the side, the step's view in the middle, its
//! settings on the right, the status line at the bottom. The app holds the project document
//! (what undo, save and open act on) and what the worker's last run made; the pixels live
//! outside the undone state.

use std::path::{Path, PathBuf};
use std::sync::Arc;

use egui::util::undoer::Undoer;

use super::options::EditorOptions;
use super::pictures::Textures;
use super::remembered::{Remembered, RememberedView, REMEMBERED_VIEWS, STORAGE_KEY};
use super::steps::layout::file_name;
use super::steps::{self, Step};
use super::worker::{Report, RunOutputs, Worker};
use crate::project::{Progress, Project};
use crate::sample::bundled_sample;

/// The status line after the user's Cancel: the views are the last finished run's, not the
/// settings shown.
pub const CANCELLED_MESSAGE: &str =
    "cancelled: the views show the last finished run, not these settings (change a setting to \
     run again)";

/// How long a run for older settings may go on before newer settings cancel it. Cancelling
/// at once would show nothing while a slider is dragged (every frame's value cancels the run
/// before), though retiling 512x512 takes about 0.2 s (`bench synth-sizes`): a run this
/// short is let finish and shown, and the newest value runs next.
pub const LIVE_RUN_SECONDS: f64 = 0.5;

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
    pub running: Option<Progress>,
    /// An error of the user's last action (an open, a save, an export): it stays until it is
    /// dismissed or replaced, so it cannot scroll away while the artist looks elsewhere.
    pub error: Option<String>,
    /// Why the last run failed: cleared when a run succeeds (the settings that caused it are
    /// gone).
    pub run_error: Option<String>,
    pub message: Option<String>,
    /// The message tells of the settings the next run makes, so that run keeps it.
    pub message_leads_to_run: bool,
}

impl Status {
    /// Shows the error of an action, on standard error too (a terminal that started the
    /// editor keeps it after the window has closed).
    pub fn fail(&mut self, error: impl std::fmt::Display) {
        let error = error.to_string();
        eprintln!("error: {error}");
        self.error = Some(error);
        self.message = None;
    }
}

/// An in-window dialog: a path to open or save, or the question before quitting or before
/// opening another document over unsaved changes.
pub enum Dialog {
    Open(String),
    SaveAs(String),
    ConfirmQuit,
    ConfirmOpen(PathBuf),
}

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
    /// Whether the job in flight is that run (not a comparison or an export).
    run_in_flight: bool,
    /// Whether the user pressed Cancel on the job in flight.
    cancel_asked: bool,
    /// The settings whose run the user cancelled: they are not run again until the settings
    /// change (the last finished results stay shown meanwhile).
    cancelled: Option<Project>,
    pub results: Results,
    pub status: Status,
    pub undoer: Undoer<Project>,
    pub textures: Textures,
    pub dialog: Option<Dialog>,
    /// The file and folder browsers now open.
    pub file_dialogs: super::file_dialogs::FileDialogs,
    pub views: steps::Views,
    pub recent_captures: Vec<PathBuf>,
    /// Where recent projects were left, newest first.
    pub remembered_views: Vec<(PathBuf, RememberedView)>,
    pub gpu: Result<(), String>,
    /// The adapter the preview draws with.
    pub adapter: Option<String>,
    pub target_format: wgpu::TextureFormat,
    /// eframe's wgpu state, where the preview's renderer keeps its resources and last error.
    pub render_state: Option<egui_wgpu::RenderState>,
    /// Frame times, for `--frame-report`.
    pub clock: super::frame_clock::FrameClock,
    options: EditorOptions,
    allowed_to_close: bool,
    /// The window's title as last sent: it names the document being edited.
    window_title: String,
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
            run_in_flight: false,
            cancel_asked: false,
            cancelled: None,
            results: Results::default(),
            status: Status::default(),
            undoer: Undoer::default(),
            textures: Textures::default(),
            dialog: None,
            file_dialogs: Default::default(),
            views: Default::default(),
            recent_captures: remembered.recent_captures,
            remembered_views: remembered.views,
            gpu,
            adapter,
            target_format,
            render_state: cc.wgpu_render_state.clone(),
            clock: Default::default(),
            options: options.clone(),
            allowed_to_close: false,
            window_title: String::new(),
        };
        let start = options
            .open
            .or(remembered.last_project.filter(|p| p.is_file()));
        if let Some(path) = &start {
            app.open(path);
        }
        if let Some(step) = options.step {
            app.step = step;
        }
        if let Some(zoom) = options.crop_zoom {
            app.views.crop_zoom = zoom.clamp(1.0, steps::crop::MAX_ZOOM);
        }
        if let Err(error) = app.options.check() {
            app.status.fail(error);
            app.options.frame_report = None;
        }
        if let (Some(path), Some(report)) = (&start, &app.options.frame_report) {
            // The remembered project is known only now: the report must not replace it either.
            if let Err(error) = crate::io::atomic::refuse_overwriting_input(path, report) {
                app.status.fail(error);
                app.options.frame_report = None;
            }
        }
        app
    }

    /// Opens a project file, or a capture folder as a new project. Over unsaved changes it
    /// asks first (the open happens when the user answers).
    pub fn open(&mut self, path: &Path) {
        if self.has_unsaved_changes() {
            self.dialog = Some(Dialog::ConfirmOpen(path.to_path_buf()));
            return;
        }
        self.open_discarding_changes(path);
    }

    /// Opens `path` as the new document with a history of its own: undo never reaches back
    /// into the document before, whose settings would then be saved into this one's file. A
    /// path that cannot be opened changes nothing but the error shown.
    pub fn open_discarding_changes(&mut self, path: &Path) {
        let path = capture_folder_or_project(path);
        let opened = if path.is_dir() {
            // The capture's light file and image headers are read now, so a folder that is
            // no capture is refused before it replaces anything.
            let project = Project::for_capture(&path);
            crate::capture::load_capture(&path, &project.build.capture).map(|_| (project, None))
        } else {
            Project::read(&path).map(|project| (project, Some(path.clone())))
        };
        match opened {
            Ok((project, project_path)) => {
                self.remember_view();
                if project_path.is_none() {
                    self.remember_capture(&path);
                }
                if let Some(file) = &project_path {
                    self.restore_view(file);
                }
                self.status.message = Some(match &project_path {
                    Some(file) => format!("opened {}", file_name(file)),
                    None => format!("opened capture {}", file_name(&path)),
                });
                self.status.error = None;
                self.project = project;
                self.saved = self.project.clone();
                self.project_path = project_path;
                self.undoer = Undoer::default();
                self.cancelled = None;
                // The last export was the other document's.
                self.results.exported.clear();
                self.results.comparison.clear();
            }
            Err(error) => self
                .status
                .fail(format!("could not open {}: {error}", path.display())),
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
            Err(error) => self.status.fail(error),
        }
    }

    /// The user's Cancel: the job stops, the last finished results stay shown, and a cancelled
    /// run is not started again until a setting changes.
    pub fn cancel(&mut self) {
        self.cancel_asked = true;
        self.worker.cancel();
    }

    /// Records where the open project was left, for when it is opened again.
    pub fn remember_view(&mut self) {
        let Some(path) = self.project_path.clone() else {
            return;
        };
        let view = RememberedView {
            step: self.step.name().into(),
            split: self.views.preview.split,
            second_brdf: self.views.preview.second_brdf.to_string(),
            slice: self.views.slice,
            sector: self.views.sector,
        };
        self.remembered_views.retain(|(p, _)| *p != path);
        self.remembered_views.insert(0, (path, view));
        self.remembered_views.truncate(REMEMBERED_VIEWS);
    }

    /// Returns to where `path` was left, if it was open before.
    fn restore_view(&mut self, path: &Path) {
        let Some((_, view)) = self.remembered_views.iter().find(|(p, _)| p == path) else {
            return;
        };
        if let Some(step) = Step::ALL.into_iter().find(|s| s.name() == view.step) {
            self.step = step;
        }
        self.views.preview.split = view.split;
        if let Ok(brdf) = view.second_brdf.parse() {
            self.views.preview.second_brdf = brdf;
        }
        self.views.slice = view.slice;
        self.views.sector = view.sector;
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

    /// The window's title: the document's file (or that it has none) and whether it has
    /// unsaved changes.
    pub fn title(&self) -> String {
        let name = match &self.project_path {
            Some(path) => path.display().to_string(),
            None => format!("unsaved project on {}", file_name(&self.project.capture)),
        };
        let marker = if self.has_unsaved_changes() { " *" } else { "" };
        format!("{name}{marker} — shadingmap")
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
        if let Some(cancelled) = &self.cancelled {
            if same_build(cancelled, &self.project) {
                return;
            }
            self.cancelled = None;
        }
        if self.worker.is_busy() {
            if self.worker.busy_seconds() > LIVE_RUN_SECONDS {
                self.worker.cancel();
            }
            return;
        }
        if let Err(error) = self.project.validate() {
            // Nothing runs on settings that cannot work; the status line says why.
            self.status.run_error = Some(error.to_string());
            return;
        }
        self.requested = Some(self.project.clone());
        self.run_in_flight = true;
        // The last job's message (an export's file count) is stale once the next one starts,
        // unless that job asked for this run (the smallest model found is now compressed).
        if !std::mem::take(&mut self.status.message_leads_to_run) {
            self.status.message = None;
        }
        self.worker.run(self.project.clone());
    }

    fn take_reports(&mut self) {
        for report in self.worker.poll() {
            let ends_the_job = !matches!(report, Report::Stage(_));
            if ends_the_job {
                self.status.running = None;
            }
            match report {
                Report::Stage(progress) => self.status.running = Some(progress),
                Report::Finished(_, outputs) => {
                    self.status.run_error = None;
                    self.collect_results(outputs);
                }
                Report::Exported(files) => {
                    self.status.message = Some(format!("exported {} files", files.len()));
                    self.results.exported = files;
                }
                Report::Compared(rows) => self.results.comparison = rows,
                Report::Smallest(choice) => {
                    self.status.message = Some(format!(
                        "{} at {}: the smallest within RMS {} ({} bytes per texel, RMS {:.5})",
                        choice.model,
                        choice.precision,
                        choice.max_rms,
                        choice.bytes_per_texel,
                        choice.rms
                    ));
                    let compression = Some(crate::project::CompressionSettings {
                        model: choice.model,
                        precision: choice.precision,
                    });
                    self.status.message_leads_to_run = compression != self.project.compression;
                    self.project.compression = compression;
                }
                Report::Failed(message) if message == crate::Error::Cancelled.to_string() => {
                    if !self.run_in_flight {
                        self.status.message = Some("cancelled".into());
                    } else if self.cancel_asked {
                        // The user's Cancel: the results of the last finished run stay, and
                        // these settings wait for a change before they run again.
                        self.cancelled = self.requested.take();
                        self.status.message = Some(CANCELLED_MESSAGE.into());
                    } else {
                        // Cancelled for newer settings: those run next.
                        self.requested = None;
                    }
                }
                Report::Failed(message) if self.run_in_flight => {
                    self.status.run_error = Some(message)
                }
                Report::Failed(message) => self.status.fail(message),
            }
            if ends_the_job {
                self.run_in_flight = false;
                self.cancel_asked = false;
            }
        }
    }

    /// Takes what the worker prepared for the views.
    fn collect_results(&mut self, outputs: Arc<RunOutputs>) {
        self.results.generation += 1;
        let capture = self.requested.as_ref().map(|r| r.capture.clone());
        if let (Some(report), true) = (&outputs.report, capture != self.views.crop_image_of) {
            // A new capture's Crop step opens on its brightest image, where the material
            // shows best (the darkest is nearly black).
            self.views.crop_image = report
                .source_images
                .iter()
                .enumerate()
                .max_by(|a, b| a.1.average_radiance.total_cmp(&b.1.average_radiance))
                .map_or(0, |(index, _)| index);
            self.views.crop_image_of = capture;
        }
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
            if self.clock.frames() >= limit {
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

    /// Frame-time statistics, as `--frame-report` writes them.
    pub fn frame_statistics(&self) -> super::frame_clock::FrameReport {
        self.clock.report(self.step.name())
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
        let measuring =
            self.options.quit_after_frames.is_some() || self.options.frame_report.is_some();
        self.clock.tick(&ctx, measuring, self.worker.is_busy());
        self.take_reports();
        self.shortcuts(&ctx);
        self.dropped_files(&ctx);
        self.close_requests(&ctx);
        self.schedule_run();
        let title = self.title();
        if title != self.window_title {
            ctx.send_viewport_cmd(egui::ViewportCommand::Title(title.clone()));
            self.window_title = title;
        }
        steps::layout::frame(self, ui);
        super::dialogs::show(self, &ctx);
        super::file_dialogs::show(self, &ctx);
        let time = ctx.input(|i| i.time);
        self.undoer.feed_state(time, &self.project);
        if self.worker.is_busy() {
            ctx.request_repaint_after(std::time::Duration::from_millis(100));
        }
        self.clock.ui_built(started);
    }

    fn save(&mut self, storage: &mut dyn eframe::Storage) {
        self.remember_view();
        let remembered = Remembered {
            last_project: self.project_path.clone(),
            recent_captures: self.recent_captures.clone(),
            views: self.remembered_views.clone(),
        };
        eframe::set_value(storage, STORAGE_KEY, &remembered);
    }

    fn on_exit(&mut self) {
        if let Some(path) = &self.options.frame_report {
            self.clock.write_report(self.step.name(), path);
        }
    }
}
