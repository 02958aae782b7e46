//! Running a project: its stages in the data flow's order (capture -> resample -> linearize ->
//! tile -> compress -> render), each result kept and reused until a setting it depends on, or
//! an earlier stage's result, changes. Changing the BRDF re-renders only; changing the crop
//! resamples, relinearizes, retiles, recompresses and re-renders. This is what the editor holds
//! between edits, and what `shadingmap run` runs once.

use std::path::{Path, PathBuf};

use crate::capture::crop::CropRect;
use crate::capture::{load_capture, Capture, CaptureOptions};
use crate::compress::{compress, write_compressed_map, CompressedMap};
use crate::error::{Error, Result};
use crate::io::atomic::refuse_folder_holding_input;
use crate::io::png_image::write_png_rgb8;
use crate::linear_image::LinearImage;
use crate::material::Material;
use crate::pipeline::{
    build_report, fill_material_folder, linearize_as_asked, linearize_capture_sectors,
    render_preview, replace_material_folder, resample_capture, resample_capture_with_previews,
    tile_material, BuildReport, Resampled, SectorChoices, SectorCount, SliceCount, TileRecord,
};
use crate::render::{render, RenderSettings};
use crate::shading_map::linearize::Linearization;
use crate::shading_map::{as_stored, AzimuthSectors, SectorFit};
use crate::synth::{CancelToken, MaskSource, SynthesisOptions};

use super::document::{CompressionSettings, Project};
use super::progress::{Progress, StepCount};

/// The stages of a project, in the order they run.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum ProjectStage {
    /// Reading the light file and decoding the chosen images.
    Capture,
    /// Cropping and resampling to the working size.
    Resample,
    /// Linearization (Eq. 1) into the shading map.
    Linearize,
    /// Making it tileable (where the project asks).
    Tile,
    /// The material folder's preview sphere.
    Preview,
    /// Fitting the compressed map (where the project asks).
    Compress,
    /// Rendering the project's scene.
    Render,
    /// Writing the material folder (reported by the writers, never run by [`ProjectRun`]).
    Write,
}

impl ProjectStage {
    /// What the stage does, for a progress line.
    pub fn describe(self) -> &'static str {
        match self {
            ProjectStage::Capture => "loading capture",
            ProjectStage::Resample => "cropping and resampling",
            ProjectStage::Linearize => "linearizing",
            ProjectStage::Tile => "making it tile",
            ProjectStage::Preview => "rendering preview",
            ProjectStage::Compress => "compressing",
            ProjectStage::Render => "rendering",
            ProjectStage::Write => "writing",
        }
    }

    /// What the stage's counted steps are (see [`Progress`]).
    pub fn step_name(self) -> &'static str {
        match self {
            ProjectStage::Tile => "patches",
            _ => "steps",
        }
    }
}

/// A stage's result and the settings it was made with.
#[derive(Debug, Clone)]
struct Kept<K, V> {
    settings: K,
    value: V,
}

/// Remakes a kept result where there is none, its settings changed or an earlier stage was
/// remade; returns whether it was remade.
fn refresh<K: PartialEq + Clone, V>(
    slot: &mut Option<Kept<K, V>>,
    settings: &K,
    earlier_remade: bool,
    make: impl FnOnce() -> Result<V>,
) -> Result<bool> {
    let current = slot.as_ref().is_some_and(|kept| kept.settings == *settings);
    if current && !earlier_remade {
        return Ok(false);
    }
    // A failed stage leaves nothing behind, so the next run tries it again.
    *slot = None;
    *slot = Some(Kept {
        settings: settings.clone(),
        value: make()?,
    });
    Ok(true)
}

/// Records a stage that did its work (a stage the project skips, such as tiling when it does
/// not tile, is remade empty and not listed) and stops where the user cancelled; returns
/// whether the stage was remade.
fn step(
    ran: &mut Vec<ProjectStage>,
    cancel: &CancelToken,
    stage: ProjectStage,
    remade: bool,
    worked: bool,
) -> Result<bool> {
    if remade && worked {
        ran.push(stage);
    }
    if cancel.is_cancelled() {
        return Err(Error::Cancelled);
    }
    Ok(remade)
}

/// The settings tiling depends on: the synthesis and its mask.
type TileSettings = (Option<SynthesisOptions>, Option<MaskSource>);
/// The settings resampling depends on: the crop and the width.
type ResampleSettings = (Option<CropRect>, Option<u32>);

/// The linearized material (one sector: the linearization's map), with each sector's images
/// where there are several, and how their counts were picked.
type SectorMaps = (AzimuthSectors, SectorChoices);
/// What the sector stage depends on: the count (or that it is picked) and the fit.
type SectorSettings = (SectorCount, SectorFit);

/// The results of a project's stages, kept between runs.
#[derive(Debug, Default)]
pub struct ProjectRun {
    /// Whether resampling keeps a preview of each whole image (the editor's crop view).
    previews: bool,
    capture: Option<Kept<(PathBuf, CaptureOptions), Capture>>,
    resampled: Option<Kept<ResampleSettings, Resampled>>,
    /// Kept for the slice count (or the error budget that picks it).
    linearization: Option<Kept<SliceCount, Linearization>>,
    /// The linearized material: the linearization's map, or maps per sector of light azimuth
    /// where the project asks for several.
    sectors: Option<Kept<SectorSettings, SectorMaps>>,
    tiled: Option<Kept<TileSettings, Option<(AzimuthSectors, TileRecord)>>>,
    /// The final material (`Material::Full`) as its file stores it, and the record of the
    /// build.
    stored: Option<Kept<crate::shading_map::SamplePrecision, (Material, BuildReport)>>,
    preview: Option<Kept<u32, Option<LinearImage>>>,
    /// `Material::Compressed`, where the project compresses.
    compressed: Option<Kept<Option<CompressionSettings>, Option<Material>>>,
    rendered: Option<Kept<RenderSettings, LinearImage>>,
}

/// Which of a run's outputs to write; the map and its `material.json` always are.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ExportChoice {
    /// `slices/slice_NN.png`.
    pub slices: bool,
    /// `preview.png`.
    pub preview: bool,
    /// `compressed.exr`, where the project compresses.
    pub compressed: bool,
    /// `render.png`.
    pub render: bool,
}

impl Default for ExportChoice {
    /// Everything.
    fn default() -> Self {
        Self {
            slices: true,
            preview: true,
            compressed: true,
            render: true,
        }
    }
}

/// What went into a material folder and beside it.
#[derive(Debug, Clone)]
pub struct ProjectOutputs {
    pub report: BuildReport,
    /// Every file written, relative to the output folder: the material folder's, the
    /// compressed map and the render.
    pub files: Vec<PathBuf>,
}

impl ProjectRun {
    /// A run for the editor and `run`: resampling keeps previews of the whole images.
    pub fn new() -> Self {
        Self {
            previews: true,
            ..Self::default()
        }
    }

    /// A run for `build`: no previews of the whole images (about a tenth of the resampling).
    pub fn for_build() -> Self {
        Self::default()
    }

    /// Runs every stage whose result is missing or out of date for `project`, in order;
    /// `progress` hears each stage that runs, and the stages that ran are returned. A cancelled
    /// or failed stage keeps the results before it.
    pub fn run(
        &mut self,
        project: &Project,
        progress: &dyn Fn(Progress),
        cancel: &CancelToken,
    ) -> Result<Vec<ProjectStage>> {
        self.run_through(project, ProjectStage::Render, progress, cancel)
    }

    /// [`run`](Self::run), but only the stages up to `last`: the editor previews on the GPU
    /// and needs no CPU render.
    pub fn run_through(
        &mut self,
        project: &Project,
        last: ProjectStage,
        progress: &dyn Fn(Progress),
        cancel: &CancelToken,
    ) -> Result<Vec<ProjectStage>> {
        project.validate()?;
        let build = &project.build;
        let mut ran = Vec::new();

        let settings = (project.capture.clone(), build.capture.clone());
        let remade = refresh(&mut self.capture, &settings, false, || {
            progress(ProjectStage::Capture.into());
            load_capture(&project.capture, &build.capture)
        })?;
        let remade = step(&mut ran, cancel, ProjectStage::Capture, remade, true)?;
        let capture = &self.capture.as_ref().expect("just made").value;
        if last <= ProjectStage::Capture {
            return Ok(ran);
        }

        let remade = refresh(
            &mut self.resampled,
            &(build.crop, build.size),
            remade,
            || {
                progress(ProjectStage::Resample.into());
                if self.previews {
                    resample_capture_with_previews(capture, build.crop, build.size)
                } else {
                    resample_capture(capture, build.crop, build.size)
                }
            },
        )?;
        let remade = step(&mut ran, cancel, ProjectStage::Resample, remade, true)?;
        let resampled = &self.resampled.as_ref().expect("just made").value;
        if last <= ProjectStage::Resample {
            return Ok(ran);
        }

        let remade = refresh(&mut self.linearization, &build.slices, remade, || {
            progress(ProjectStage::Linearize.into());
            linearize_as_asked(&resampled.images, build)
        })?;
        let remade = step(&mut ran, cancel, ProjectStage::Linearize, remade, true)?;
        let linearization = &self.linearization.as_ref().expect("just made").value;
        if last <= ProjectStage::Linearize {
            return Ok(ran);
        }

        let sector_settings = (build.azimuth_sectors, build.sector_fit);
        let remade = refresh(&mut self.sectors, &sector_settings, remade, || {
            if !build.makes_sectors() {
                let one = AzimuthSectors::one(linearization.map.clone());
                return Ok((one, SectorChoices::default()));
            }
            progress(ProjectStage::Linearize.into());
            linearize_capture_sectors(&resampled.images, linearization, build)
        })?;
        // Listed once, whether the map or only its sectors were remade.
        let listed = ran.last() == Some(&ProjectStage::Linearize);
        let remade = step(
            &mut ran,
            cancel,
            ProjectStage::Linearize,
            remade,
            build.makes_sectors() && !listed,
        )?;
        let (linearized, choices) = &self.sectors.as_ref().expect("just made").value;

        let tile_settings = (build.tile.clone(), build.tile_mask.clone());
        let remade = refresh(&mut self.tiled, &tile_settings, remade, || {
            let Some(options) = &build.tile else {
                return Ok(None);
            };
            progress(ProjectStage::Tile.into());
            let mask = build.tile_mask.as_ref();
            let started = std::time::Instant::now();
            let patches = |done: usize, total: usize| {
                progress(Progress {
                    stage: ProjectStage::Tile,
                    steps: Some(StepCount {
                        done,
                        total,
                        elapsed: started.elapsed(),
                    }),
                })
            };
            tile_material(linearized, options, mask, &patches, cancel).map(Some)
        })?;
        let remade = step(
            &mut ran,
            cancel,
            ProjectStage::Tile,
            remade,
            build.tile.is_some(),
        )?;
        let tiled = &self.tiled.as_ref().expect("just made").value;
        let (built, tile) = match tiled {
            Some((built, record)) => (built, Some(record.clone())),
            None => (linearized, None),
        };

        let remade_map = refresh(&mut self.stored, &build.precision, remade, || {
            let sectors = (built.count() > 1).then_some(choices);
            let report = build_report(
                capture,
                build,
                (resampled, linearization),
                built,
                tile,
                sectors,
            );
            let stored = built.map_each(|map| Ok(as_stored(map, build.precision)))?;
            Ok((Material::Full(stored), report))
        })?;
        let stored = &self.stored.as_ref().expect("just made").value.0;
        if last <= ProjectStage::Tile {
            return Ok(ran);
        }

        // The preview reads the map as built, as `build` renders it before writing.
        let remade_preview = refresh(&mut self.preview, &build.preview_size, remade, || {
            if build.preview_size > 0 {
                progress(ProjectStage::Preview.into());
            }
            render_preview(built, build.preview_size)
        })?;
        step(
            &mut ran,
            cancel,
            ProjectStage::Preview,
            remade_preview,
            build.preview_size > 0,
        )?;

        let remade = refresh(
            &mut self.compressed,
            &project.compression,
            remade_map,
            || {
                let Some(settings) = project.compression else {
                    return Ok(None);
                };
                progress(ProjectStage::Compress.into());
                let full = stored.full().expect("the stored stage holds full maps");
                let compressed = compress(full, settings.model, settings.precision)?;
                Ok(Some(Material::Compressed(compressed)))
            },
        )?;
        let remade = step(
            &mut ran,
            cancel,
            ProjectStage::Compress,
            remade,
            project.compression.is_some(),
        )?;
        let compressed = &self.compressed.as_ref().expect("just made").value;
        if last <= ProjectStage::Compress {
            return Ok(ran);
        }

        let remade = refresh(&mut self.rendered, &project.render, remade, || {
            progress(ProjectStage::Render.into());
            let source: &Material = compressed.as_ref().unwrap_or(stored);
            render(source, &project.render)
        })?;
        step(&mut ran, cancel, ProjectStage::Render, remade, true)?;
        Ok(ran)
    }

    /// The loaded capture: its images' files and lights, their size, the selection.
    pub fn capture(&self) -> Option<&Capture> {
        self.capture.as_ref().map(|kept| &kept.value)
    }

    /// The images cropped and resampled, with previews of the whole images.
    pub fn resampled(&self) -> Option<&Resampled> {
        self.resampled.as_ref().map(|kept| &kept.value)
    }

    /// The final material as its file stores it (after the last [`run`](Self::run)): its
    /// full maps, one sector or several of light azimuth.
    pub fn shading_map(&self) -> Option<&AzimuthSectors> {
        self.material().and_then(Material::full)
    }

    /// The final material as its file stores it: always `Material::Full`.
    pub fn material(&self) -> Option<&Material> {
        self.stored.as_ref().map(|kept| &kept.value.0)
    }

    /// The compressed material (`Material::Compressed`), where the project compresses.
    pub fn compressed_material(&self) -> Option<&Material> {
        self.compressed
            .as_ref()
            .and_then(|kept| kept.value.as_ref())
    }

    /// The linearized material before tiling, where the project tiles (None where it does
    /// not: then the final material is the linearized one). The Linearize step shows it, so
    /// the slices it shows are the crop's, not the synthesis's.
    pub fn untiled_material(&self) -> Option<Material> {
        self.tiled.as_ref()?.value.as_ref()?;
        let (linearized, _) = &self.sectors.as_ref()?.value;
        Some(Material::Full(linearized.clone()))
    }

    /// The build's record (without the files, which writing adds).
    pub fn report(&self) -> Option<&BuildReport> {
        self.stored.as_ref().map(|kept| &kept.value.1)
    }

    /// The compressed maps, where the project compresses.
    pub fn compressed(&self) -> Option<&AzimuthSectors<CompressedMap>> {
        self.compressed_material().and_then(Material::compressed)
    }

    /// The project's render in linear radiance.
    pub fn rendered(&self) -> Option<&LinearImage> {
        self.rendered.as_ref().map(|kept| &kept.value)
    }

    /// Writes what the last run made: the material folder (`shading_map.exr`, `slices/`,
    /// `preview.png`, `material.json`), `compressed.exr` where the project compresses, and
    /// `render.png` through the project's tone mapping. The same files as `build`, `compress`
    /// and `render` with the same settings.
    pub fn write(&self, project: &Project, output_folder: &Path) -> Result<ProjectOutputs> {
        self.write_chosen(project, output_folder, ExportChoice::default())
    }

    /// [`write`](Self::write), but only the outputs `choice` picks (the map and its
    /// `material.json` always), the folder as a whole all the same.
    pub fn write_chosen(
        &self,
        project: &Project,
        output_folder: &Path,
        choice: ExportChoice,
    ) -> Result<ProjectOutputs> {
        let (Some(report), Some(preview), Some(image)) =
            (self.report(), self.preview.as_ref(), self.rendered())
        else {
            return Err(Error::parameter(
                "project output",
                output_folder.display(),
                "a project that has run (nothing to write yet)",
            ));
        };
        let mut report = report.clone();
        refuse_folder_holding_input(&project.capture, output_folder)?;
        let files = replace_material_folder(output_folder, &mut report, |folder, report| {
            // Written first, so that the record (`material.json`, last) lists them too: a
            // file it does not list is the user's, kept by the next run.
            let mut extras: Vec<PathBuf> = Vec::new();
            if let (Some(compressed), true) = (self.compressed(), choice.compressed) {
                write_compressed_map(&folder.join("compressed.exr"), compressed)?;
                extras.push("compressed.exr".into());
            }
            if choice.render {
                let bytes = project.tone.to_srgb8(image);
                write_png_rgb8(
                    &folder.join("render.png"),
                    image.width,
                    image.height,
                    &bytes,
                )?;
                extras.push("render.png".into());
            }
            let preview = preview.value.as_ref().filter(|_| choice.preview);
            report.files.extend(extras.iter().cloned());
            fill_material_folder(
                folder,
                (self.built_material(), project.build.precision),
                preview,
                choice.slices,
                report,
            )?;
            Ok(report.files.clone())
        })?;
        Ok(ProjectOutputs { report, files })
    }

    /// The material folder's preview sphere, where the project renders one (after a run
    /// through [`ProjectStage::Preview`]).
    pub fn preview(&self) -> Option<&LinearImage> {
        self.preview.as_ref().and_then(|kept| kept.value.as_ref())
    }

    /// The final material as built (before storage rounding): what the material folder
    /// writes. Panics before a run through [`ProjectStage::Linearize`].
    pub fn built_material(&self) -> &AzimuthSectors {
        if let Some(Kept {
            value: Some((tiled, _)),
            ..
        }) = &self.tiled
        {
            return tiled;
        }
        &self.sectors.as_ref().expect("ran").value.0
    }
}
