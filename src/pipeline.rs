//! The whole job, capture to material folder: load, crop, resample, linearize, write the map,
//! its record, its slices and a preview. The CLI and (later) the editor call this.

use std::path::{Path, PathBuf};

use serde::Serialize;

use crate::capture::crop::{crop, resample, CropRect};
use crate::capture::{load_capture, CaptureOptions, CapturedImage, SelectionSummary};
use crate::error::{Error, Result};
use crate::export::atomic::write_bytes_atomically;
use crate::export::png_image::write_png_rgb8;
use crate::render::{render, RenderSettings, ToneMapping};
use crate::shading_map::linearize::{linearize, SliceSource};
use crate::shading_map::slice_images::write_slice_pngs;
use crate::shading_map::{write_shading_map, SamplePrecision, ShadingMap};
use crate::synth::metrics::seam_score;
use crate::synth::{synthesize, CancelToken, SynthesisOptions};

/// The default working size, as the paper downscales to 512x512.
pub const DEFAULT_SIZE: u32 = 512;
/// The default slice count, as the paper resamples ten images to eight slices.
pub const DEFAULT_SLICES: usize = 8;

/// How to build a material.
#[derive(Debug, Clone, PartialEq)]
pub struct BuildOptions {
    pub capture: CaptureOptions,
    /// `None`: the largest centred square.
    pub crop: Option<CropRect>,
    /// Width of the result (height follows the crop's aspect). `None`: [`DEFAULT_SIZE`].
    pub size: Option<u32>,
    pub slices: usize,
    pub precision: SamplePrecision,
    /// Side of the preview sphere image; 0 skips it.
    pub preview_size: u32,
    /// Make the map tileable by synthesis, at this size (None: leave it as captured).
    pub tile: Option<SynthesisOptions>,
}

impl Default for BuildOptions {
    fn default() -> Self {
        Self {
            capture: CaptureOptions::default(),
            crop: None,
            size: None,
            slices: DEFAULT_SLICES,
            precision: SamplePrecision::Half,
            preview_size: 384,
            tile: None,
        }
    }
}

/// The stages of a build, reported as they start.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum BuildStage {
    Loading,
    Resampling,
    Linearizing,
    Writing,
    Previewing,
    Tiling,
}

/// What `material.json` records: what was done, with which parameters, from which images.
#[derive(Debug, Clone, Serialize)]
pub struct BuildReport {
    pub tool: String,
    pub capture: PathBuf,
    pub light_source: PathBuf,
    pub selection: SelectionSummary,
    pub encoding: String,
    pub source_size: [u32; 2],
    pub crop: CropRect,
    pub size: [u32; 2],
    pub slices: usize,
    pub precision: String,
    pub a_max: f64,
    pub rho: f32,
    pub slice_radiances: Vec<f64>,
    pub slice_sources: Vec<SliceSource>,
    pub source_images: Vec<SourceImage>,
    pub warnings: Vec<String>,
    /// The synthesis, where the map was made tileable.
    pub tile: Option<TileRecord>,
    pub files: Vec<PathBuf>,
}

/// How a map was made tileable.
#[derive(Debug, Clone, Serialize)]
pub struct TileRecord {
    pub size: [u32; 2],
    pub patch: u32,
    pub overlap: u32,
    pub seed: u64,
    /// Wrap seam score per slice (1.0: like the interior).
    pub seam_scores: Vec<f64>,
}

/// One source image as the record lists it.
#[derive(Debug, Clone, Serialize)]
pub struct SourceImage {
    pub file: PathBuf,
    pub elevation_deg: f32,
    pub azimuth_deg: f32,
    pub average_radiance: f64,
}

/// Loads, crops, resamples and linearizes a capture: everything but the writing.
pub fn make_shading_map(
    capture_folder: &Path,
    options: &BuildOptions,
    progress: &dyn Fn(BuildStage),
) -> Result<(ShadingMap, BuildReport)> {
    progress(BuildStage::Loading);
    let capture = load_capture(capture_folder, &options.capture)?;
    let (source_width, source_height) = capture.size();
    let crop_rect = options
        .crop
        .unwrap_or_else(|| CropRect::centered_square(source_width, source_height));
    crop_rect.check_inside(source_width, source_height)?;
    let width = match options.size {
        Some(size) if !(2..=8192).contains(&size) => {
            return Err(Error::parameter("size", size, "2 to 8192 texels"))
        }
        Some(size) => size,
        None => DEFAULT_SIZE,
    };
    let height = ((width as u64 * crop_rect.height as u64) as f64 / crop_rect.width as f64)
        .round()
        .max(1.0) as u32;

    progress(BuildStage::Resampling);
    let images: Vec<CapturedImage> = capture
        .images
        .iter()
        .map(|captured| CapturedImage {
            path: captured.path.clone(),
            light: captured.light,
            image: resample(&crop(&captured.image, crop_rect), width, height),
        })
        .collect();

    progress(BuildStage::Linearizing);
    let linearization = linearize(&images, options.slices)?;
    let mut map = linearization.map;
    let tile = match &options.tile {
        Some(tile_options) => {
            progress(BuildStage::Tiling);
            let synthesis = synthesize(
                &map,
                tile_options,
                None,
                &|_, _| {},
                &CancelToken::default(),
            )?;
            let record = TileRecord {
                size: [tile_options.width, tile_options.height],
                patch: synthesis.patch,
                overlap: synthesis.overlap,
                seed: tile_options.seed,
                seam_scores: (1..synthesis.map.slice_count())
                    .map(|s| seam_score(&synthesis.map, s))
                    .collect(),
            };
            map = synthesis.map;
            Some(record)
        }
        None => None,
    };
    let mut warnings = capture.warnings.clone();
    warnings.extend(linearization.warnings);
    let source_images = images
        .iter()
        .zip(&map.metadata.source_radiances)
        .map(|(image, &average_radiance)| SourceImage {
            file: image
                .path
                .strip_prefix(capture_folder)
                .unwrap_or(&image.path)
                .to_path_buf(),
            elevation_deg: image.light.elevation_deg,
            azimuth_deg: image.light.azimuth_deg,
            average_radiance,
        })
        .collect();
    let report = BuildReport {
        tool: format!("shadingmap {}", env!("CARGO_PKG_VERSION")),
        capture: capture_folder.to_path_buf(),
        light_source: capture.light_source.clone(),
        selection: capture.selection.clone(),
        encoding: format!("{:?}", options.capture.encoding).to_lowercase(),
        source_size: [source_width, source_height],
        crop: crop_rect,
        size: [width, height],
        slices: map.slice_count(),
        precision: format!("{:?}", options.precision).to_lowercase(),
        a_max: map.metadata.a_max,
        rho: map.metadata.rho,
        slice_radiances: map.metadata.slice_radiances.clone(),
        slice_sources: linearization.slice_sources,
        source_images,
        warnings,
        tile,
        files: Vec::new(),
    };
    Ok((map, report))
}

/// Builds a material folder: `shading_map.exr`, `material.json`, `slices/*.png`, `preview.png`.
/// Nothing is written unless the capture loads and linearizes; each file is written atomically.
pub fn build_material(
    capture_folder: &Path,
    output_folder: &Path,
    options: &BuildOptions,
    progress: &dyn Fn(BuildStage),
) -> Result<BuildReport> {
    let (map, mut report) = make_shading_map(capture_folder, options, progress)?;
    let preview = if options.preview_size > 0 {
        progress(BuildStage::Previewing);
        let settings = RenderSettings {
            width: options.preview_size,
            height: options.preview_size,
            ..RenderSettings::default()
        };
        Some(render(&map, &settings)?)
    } else {
        None
    };

    progress(BuildStage::Writing);
    std::fs::create_dir_all(output_folder).map_err(|e| Error::Write {
        path: output_folder.to_path_buf(),
        message: e.to_string(),
    })?;
    let map_path = output_folder.join("shading_map.exr");
    write_shading_map(&map_path, &map, options.precision)?;
    report.files.push(map_path);
    report
        .files
        .extend(write_slice_pngs(&map, &output_folder.join("slices"), 1.0)?);
    if let Some(preview) = preview {
        let path = output_folder.join("preview.png");
        let bytes = ToneMapping::default().to_srgb8(&preview);
        write_png_rgb8(&path, preview.width, preview.height, &bytes)?;
        report.files.push(path);
    }
    let record_path = output_folder.join("material.json");
    report.files.push(record_path.clone());
    let json = serde_json::to_string_pretty(&report).expect("plain data serializes");
    write_bytes_atomically(&record_path, json.as_bytes())?;
    Ok(report)
}
