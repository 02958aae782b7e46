//! `build` (DESIGN section 3's data flow, capture to material folder): the project's one staged
//! runner through its last stage of the map, then the material folder's one writer. The CLI's
//! `build` and the library's `make_material` and `build_material` are this; `run` and the
//! editor run the same stages further (compress, render).

use std::path::Path;

use super::document::Project;
use super::progress::Progress;
use super::run::{ProjectRun, ProjectStage};
use crate::error::Result;
use crate::io::atomic::refuse_folder_holding_input;
use crate::pipeline::{write_material_folder, BuildOptions, BuildReport};
use crate::shading_map::AzimuthSectors;
use crate::synth::CancelToken;

/// The project of a build (the capture and its options, nothing compressed or rendered), run
/// through `last`.
fn run_build(
    capture_folder: &Path,
    options: &BuildOptions,
    last: ProjectStage,
    progress: &dyn Fn(Progress),
) -> Result<ProjectRun> {
    // The options' own errors, as they read outside a project.
    options.validate()?;
    let project = Project {
        capture: capture_folder.to_path_buf(),
        build: options.clone(),
        compression: None,
        ..Project::default()
    };
    let mut run = ProjectRun::for_build();
    run.run_through(&project, last, progress, &CancelToken::default())?;
    Ok(run)
}

/// A material as [`make_material`] makes it: the maps (one sector for the paper's method) and
/// the record of how they were made.
#[derive(Clone, Debug)]
pub struct MadeMaterial {
    pub material: AzimuthSectors,
    pub report: BuildReport,
}

/// Loads, crops, resamples, linearizes and (where asked) tiles a capture: everything but the
/// writing.
pub fn make_material(capture_folder: &Path, options: &BuildOptions) -> Result<MadeMaterial> {
    make_material_with_progress(capture_folder, options, &|_| {})
}

/// [`make_material`], saying each stage as it starts (a progress bar, the editor's status).
pub fn make_material_with_progress(
    capture_folder: &Path,
    options: &BuildOptions,
    progress: &dyn Fn(Progress),
) -> Result<MadeMaterial> {
    let run = run_build(capture_folder, options, ProjectStage::Tile, progress)?;
    Ok(MadeMaterial {
        material: run.built_material().clone(),
        report: run.report().expect("the run made the map").clone(),
    })
}

/// Builds a material folder: `shading_map.exr`, `material.json`, `slices/*.png` (a folder per
/// sector of light azimuth where there are several), `preview.png`. Nothing is written unless
/// every stage succeeds, and the folder changes as a whole.
pub fn build_material(
    capture_folder: &Path,
    output_folder: &Path,
    options: &BuildOptions,
    progress: &dyn Fn(Progress),
) -> Result<BuildReport> {
    refuse_folder_holding_input(capture_folder, output_folder)?;
    let run = run_build(capture_folder, options, ProjectStage::Preview, progress)?;
    progress(ProjectStage::Write.into());
    let mut report = run.report().expect("the run made the map").clone();
    write_material_folder(
        output_folder,
        run.built_material(),
        options.precision,
        run.preview(),
        &mut report,
    )?;
    Ok(report)
}
