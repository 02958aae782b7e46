//! The editor's worker thread (DESIGN section 4, after egui's demo: long jobs on a named thread
//! that reports over a channel and asks for a repaint): it owns the project's staged run, so the
//! UI thread never waits for a build, a synthesis or a fit, and each job can be cancelled.

use std::path::PathBuf;
use std::sync::mpsc::{channel, Receiver, Sender};
use std::sync::Arc;
use std::thread::JoinHandle;

use crate::compress::{
    compress, error_heat_map, fit_errors, smallest_model, CompressionModel, FitError, ModelChoice,
    Precision,
};
use crate::export::{export_material, ExportOptions};
use crate::linear_image::LinearImage;
use crate::material::Material;
use crate::pipeline::BuildReport;
use crate::project::{ExportChoice, Progress, Project, ProjectRun, ProjectStage};
use crate::synth::CancelToken;

/// What the UI asks of the worker.
enum Job {
    /// Run the project's stages through compression (the preview draws on the GPU).
    Run(Project),
    /// Run it and write the chosen outputs into a folder.
    Export(Project, PathBuf, ExportChoice),
    /// Fit every fast model (and the paper's, where asked) to a map at one precision.
    Compare(Arc<Material>, Precision, bool),
    /// Find the smallest model and precision within an RMS of the map.
    Smallest(Arc<Material>, f64),
    /// Run the project and export its material for engines into a folder.
    EngineExport(Project, PathBuf, ExportOptions),
}

/// One model fitted to the map, for the comparison table.
#[derive(Debug, Clone, PartialEq)]
pub struct ModelComparison {
    pub model: CompressionModel,
    pub rms: f64,
    pub bytes_per_texel: usize,
    pub seconds: f64,
}

/// Fits the bench's models to `map`; the paper's brute force, which gives `power`'s errors
/// several hundred times slower (`bench compress`), only where `with_paper` asks, and last.
/// Models the map cannot take, such as more PCA curves than slices, are left out.
fn compare(
    material: &Material,
    precision: Precision,
    with_paper: bool,
    cancel: &CancelToken,
) -> Report {
    let Material::Full(map) = material else {
        return Report::Failed("the comparison needs the full shading maps".into());
    };
    let mut rows = Vec::new();
    let mut models: Vec<CompressionModel> = CompressionModel::all()
        .into_iter()
        .filter(|m| *m != CompressionModel::Paper)
        .collect();
    if with_paper {
        models.push(CompressionModel::Paper);
    }
    for model in models {
        if cancel.is_cancelled() {
            return Report::Failed(crate::Error::Cancelled.to_string());
        }
        let started = std::time::Instant::now();
        let Ok(compressed) = compress(map, model, precision) else {
            continue;
        };
        let seconds = started.elapsed().as_secs_f64();
        let error = fit_errors(map, &compressed).total;
        rows.push(ModelComparison {
            model,
            rms: error.rms,
            bytes_per_texel: compressed.first().bytes_per_texel(),
            seconds,
        });
    }
    Report::Compared(rows)
}

/// What a finished run made, prepared on the worker for the views: the UI thread only moves it
/// into place, so no frame copies a map or measures a fit.
#[derive(Default)]
pub struct RunOutputs {
    pub report: Option<BuildReport>,
    /// The map as stored, and the compressed map, as the GPU preview uploads them.
    pub map: Option<Arc<Material>>,
    pub compressed: Option<Arc<Material>>,
    /// The linearized map before tiling, where the project tiles (the Linearize step's view).
    pub untiled: Option<Arc<Material>>,
    /// The compressed map's error, and its heat map (RGB, the map's size) with its white point:
    /// one per sector of light azimuth (one for the paper's map), none where not compressing.
    pub fit: Vec<(FitError, Vec<u8>, f32)>,
    /// Each chosen capture image shrunk for display, with its file name.
    pub sources: Vec<(String, LinearImage)>,
    /// The capture's full size in pixels.
    pub source_size: [u32; 2],
}

impl RunOutputs {
    fn of(run: &ProjectRun) -> Self {
        let fit_of = |map: &crate::ShadingMap, compressed: &crate::CompressedMap| {
            let errors = fit_errors(map, compressed);
            let (heat, scale) = error_heat_map(&errors.per_texel);
            (errors.total, heat, scale)
        };
        let fit = match (run.shading_map(), run.compressed()) {
            (Some(maps), Some(compressed)) => maps
                .maps()
                .iter()
                .zip(compressed.maps())
                .map(|(map, compressed)| fit_of(map, compressed))
                .collect(),
            _ => Vec::new(),
        };
        let (sources, source_size) = match (run.capture(), run.resampled()) {
            (Some(capture), Some(resampled)) => {
                let sources = capture
                    .images
                    .iter()
                    .zip(&resampled.previews)
                    .map(|(image, preview)| {
                        let name = image
                            .path
                            .file_name()
                            .map(|n| n.to_string_lossy().into_owned())
                            .unwrap_or_default();
                        (name, preview.clone())
                    })
                    .collect();
                let (width, height) = capture.size();
                (sources, [width, height])
            }
            _ => (Vec::new(), [0, 0]),
        };
        Self {
            report: run.report().cloned(),
            map: run.material().cloned().map(Arc::new),
            compressed: run.compressed_material().cloned().map(Arc::new),
            untiled: run.untiled_material().map(Arc::new),
            fit,
            sources,
            source_size,
        }
    }
}

/// What the worker reports.
#[derive(Clone)]
pub enum Report {
    /// A stage started.
    Stage(Progress),
    /// The run finished; these stages were remade, and this is what the views show now.
    Finished(Vec<ProjectStage>, Arc<RunOutputs>),
    /// The files an export wrote.
    Exported(Vec<PathBuf>),
    /// The fitted models, fastest first as listed.
    Compared(Vec<ModelComparison>),
    /// The smallest model and precision within the budget asked for.
    Smallest(ModelChoice),
    /// The job failed (or was cancelled); the message says why.
    Failed(String),
}

/// The thread and its channels; the thread owns the project's run, and the views get what a
/// run made through [`Report::Finished`].
pub struct Worker {
    jobs: Option<Sender<(Job, Arc<CancelToken>)>>,
    reports: Receiver<Report>,
    cancel: Arc<CancelToken>,
    busy: bool,
    /// When the job in flight was sent.
    sent: std::time::Instant,
    thread: Option<JoinHandle<()>>,
}

impl Worker {
    /// Starts the thread; `wake` is called after every report (egui's `request_repaint`).
    pub fn start(wake: impl Fn() + Send + 'static) -> Self {
        let (job_sender, jobs) = channel::<(Job, Arc<CancelToken>)>();
        let (report_sender, reports) = channel();
        let thread = std::thread::Builder::new()
            .name("shadingmap worker".into())
            .spawn(move || {
                let mut run = ProjectRun::new();
                for (job, cancel) in jobs {
                    let send = |report: Report| {
                        let _ = report_sender.send(report);
                        wake();
                    };
                    if let Job::Compare(map, precision, with_paper) = &job {
                        send(compare(map, *precision, *with_paper, &cancel));
                        continue;
                    }
                    if let Job::Smallest(map, max_rms) = &job {
                        send(match map.as_ref() {
                            Material::Full(map) => match smallest_model(map, *max_rms) {
                                Ok(smallest) => Report::Smallest(smallest.choice),
                                Err(error) => Report::Failed(error.to_string()),
                            },
                            Material::Compressed(_) => {
                                Report::Failed("the search needs the full shading maps".into())
                            }
                        });
                        continue;
                    }
                    if let Job::EngineExport(project, folder, options) = &job {
                        let outcome = run
                            .run_through(
                                project,
                                ProjectStage::Compress,
                                &|stage| send(Report::Stage(stage)),
                                &cancel,
                            )
                            .and_then(|_| {
                                let map = run.shading_map().expect("the run made the map");
                                export_material(map, run.compressed(), options, folder)
                            });
                        send(match outcome {
                            Ok(manifest) => Report::Exported(
                                manifest
                                    .files
                                    .iter()
                                    .map(|f| folder.join(&f.file))
                                    .collect(),
                            ),
                            Err(error) => Report::Failed(error.to_string()),
                        });
                        continue;
                    }
                    let (project, folder) = match &job {
                        Job::Run(project) => (project, None),
                        Job::Export(project, folder, choice) => (project, Some((folder, *choice))),
                        Job::Compare(..) | Job::Smallest(..) | Job::EngineExport(..) => {
                            unreachable!("answered above")
                        }
                    };
                    let last = match folder {
                        Some(_) => ProjectStage::Render,
                        None => ProjectStage::Compress,
                    };
                    let outcome = run.run_through(
                        project,
                        last,
                        &|stage| send(Report::Stage(stage)),
                        &cancel,
                    );
                    let report = match (outcome, folder) {
                        (Err(error), _) => Report::Failed(error.to_string()),
                        (Ok(ran), None) => Report::Finished(ran, Arc::new(RunOutputs::of(&run))),
                        (Ok(_), Some((folder, choice))) => {
                            match run.write_chosen(project, folder, choice) {
                                Ok(outputs) => Report::Exported(
                                    outputs.files.iter().map(|file| folder.join(file)).collect(),
                                ),
                                Err(error) => Report::Failed(error.to_string()),
                            }
                        }
                    };
                    send(report);
                }
            })
            .expect("the OS starts a thread");
        Self {
            jobs: Some(job_sender),
            reports,
            cancel: Arc::new(CancelToken::default()),
            busy: false,
            sent: std::time::Instant::now(),
            thread: Some(thread),
        }
    }

    fn send(&mut self, job: Job) {
        self.cancel = Arc::new(CancelToken::default());
        self.busy = true;
        self.sent = std::time::Instant::now();
        if let Some(jobs) = &self.jobs {
            let _ = jobs.send((job, Arc::clone(&self.cancel)));
        }
    }

    /// Runs the project's stages that its settings put out of date.
    pub fn run(&mut self, project: Project) {
        self.send(Job::Run(project));
    }

    /// Runs the project and writes the outputs `choice` picks into `folder`.
    pub fn export(&mut self, project: Project, folder: PathBuf, choice: ExportChoice) {
        self.send(Job::Export(project, folder, choice));
    }

    /// Fits every fast model (and the paper's where `with_paper`) to `map` at `precision`,
    /// for the comparison table.
    pub fn compare(&mut self, map: Arc<Material>, precision: Precision, with_paper: bool) {
        self.send(Job::Compare(map, precision, with_paper));
    }

    /// Runs the project and writes its material in the engine formats into `folder`.
    pub fn export_for_engines(
        &mut self,
        project: Project,
        folder: PathBuf,
        options: ExportOptions,
    ) {
        self.send(Job::EngineExport(project, folder, options));
    }

    /// Finds the smallest model and precision within `max_rms` of `map`.
    pub fn pick_smallest(&mut self, map: Arc<Material>, max_rms: f64) {
        self.send(Job::Smallest(map, max_rms));
    }

    /// Stops the job in flight between stages (or between patches of a synthesis).
    pub fn cancel(&self) {
        self.cancel.cancel();
    }

    /// Whether a job is in flight.
    pub fn is_busy(&self) -> bool {
        self.busy
    }

    /// How long the job in flight has run (0 when none is).
    pub fn busy_seconds(&self) -> f64 {
        if self.busy {
            self.sent.elapsed().as_secs_f64()
        } else {
            0.0
        }
    }

    /// The reports that arrived since the last call.
    pub fn poll(&mut self) -> Vec<Report> {
        let reports: Vec<Report> = self.reports.try_iter().collect();
        if reports.iter().any(|r| !matches!(r, Report::Stage(_))) {
            self.busy = false;
        }
        reports
    }
}

impl Drop for Worker {
    /// Cancels what runs and waits for the thread, so the process exits cleanly.
    fn drop(&mut self) {
        self.cancel();
        self.jobs = None;
        if let Some(thread) = self.thread.take() {
            let _ = thread.join();
        }
    }
}
