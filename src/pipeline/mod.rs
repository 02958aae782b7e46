//! The build's stages, capture to material folder, as DESIGN section 3 orders them: load, crop
//! and resample, linearize (Eq. 1), make tileable, then write the map, its record, its slices
//! and a preview. Each stage is a function of its own; the one runner that calls them in order,
//! keeping each result until a setting it depends on changes, is `crate::project`'s
//! (`build_material` is that runner through the preview, then [`write_material_folder`]).

use std::path::{Path, PathBuf};

use serde::Serialize;

use crate::capture::crop::CropRect;
use crate::capture::{Capture, CapturedImage, Encoding, SelectionSummary};
use crate::error::Result;
use crate::io::atomic::{refuse_folder_holding_input, write_bytes_atomically};
use crate::io::png_image::write_png_rgb8;
use crate::linear_image::LinearImage;
use crate::render::{render, RenderSettings, ToneMapping};
use crate::shading_map::linearize::{linearize, Linearization, SliceSource};
use crate::shading_map::sector_count::{fit_picked_sectors, SectorCountChoice};
use crate::shading_map::sector_fit::{fitted_members, SectorFit};
use crate::shading_map::sectors::sector_members;
use crate::shading_map::slice_budget::{fewest_within, reproduction_error};
use crate::shading_map::slice_images::write_slice_pngs;
use crate::shading_map::{
    fewest_slices, linearize_sectors, write_shading_map, AzimuthSectors, SamplePrecision,
    ShadingSource, SliceChoice,
};
use crate::synth::metrics::seam_scores;
use crate::synth::Repetition;
use crate::synth::{synthesize, CancelToken, MaskSource, SynthesisOptions};

mod material_folder;
mod options;

pub use material_folder::{
    is_material_folder, listed_files, replace_material_folder_keeping, MATERIAL_RECORD,
    MATERIAL_WORDS,
};
pub use options::{BuildOptions, SectorCount, SliceCount, DEFAULT_SLICES};

pub use crate::capture::stack::{
    default_width, resample_capture, resample_capture_with_previews, Resampled, DEFAULT_SIZE,
    MAX_SIZE,
};

/// What `material.json` records: what was done, with which parameters, from which images.
#[derive(Debug, Clone, Serialize)]
pub struct BuildReport {
    pub tool: String,
    pub capture: PathBuf,
    pub light_source: PathBuf,
    pub selection: SelectionSummary,
    pub encoding: Encoding,
    pub source_size: [u32; 2],
    pub crop: CropRect,
    pub size: [u32; 2],
    pub slices: usize,
    /// How the slice count was picked, where an error budget picked it.
    pub slice_choice: Option<SliceChoice>,
    pub precision: SamplePrecision,
    pub a_max: f64,
    pub rho: f32,
    /// The BRDF and rho fitted to the photographs' average radiances (`render --brdf
    /// capture`), with its residual.
    pub capture_brdf: Option<crate::brdf::CaptureBrdf>,
    pub slice_radiances: Vec<f64>,
    pub slice_sources: Vec<SliceSource>,
    pub source_images: Vec<SourceImage>,
    pub warnings: Vec<String>,
    /// The synthesis, where the map was made tileable.
    pub tile: Option<TileRecord>,
    /// Maps per sector of light azimuth: each sector's centre and the images it was made of
    /// (empty for the paper's one map, whose images are all of `source_images` and whose
    /// slices `slice_sources` describes).
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub azimuth_sectors: Vec<SectorRecord>,
    /// How the sector count was picked, where it was (`--azimuth-sectors auto`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub sector_count_choice: Option<SectorCountChoice>,
    pub files: Vec<PathBuf>,
}

/// One sector of light azimuth as the record lists it.
#[derive(Debug, Clone, Serialize)]
pub struct SectorRecord {
    pub centre_deg: f32,
    /// Indices into `source_images`: those the sector was linearized from (per sector), or
    /// those whose lights fall between its centre and a neighbour's (least squares, where the
    /// others reach it only through its neighbours).
    pub images: Vec<usize>,
    pub fit: SectorFit,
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
    /// How evenly the tile's copies spread over the source.
    pub repetition: crate::synth::Repetition,
    /// The patch and overlap the options asked for, where the map was too small for them
    /// (the record says what was used, and the description says it was changed).
    #[serde(skip)]
    pub asked: Option<(u32, u32)>,
}

impl TileRecord {
    /// One line for the terminal.
    pub fn describe(&self) -> String {
        let scores: Vec<String> = self.seam_scores.iter().map(|s| format!("{s:.2}")).collect();
        let changed = match self.asked {
            Some((patch, overlap)) => format!(
                ", not the asked patch {patch} and overlap {overlap}, which the map is too small \
                 for"
            ),
            None => String::new(),
        };
        format!(
            "made tileable at {}x{} (patch {}, overlap {}{changed}); wrap seam scores {}; {}",
            self.size[0],
            self.size[1],
            self.patch,
            self.overlap,
            scores.join(" "),
            self.repetition.describe()
        )
    }
}

/// One source image as the record lists it.
#[derive(Debug, Clone, Serialize)]
pub struct SourceImage {
    pub file: PathBuf,
    pub elevation_deg: f32,
    pub azimuth_deg: f32,
    pub average_radiance: f64,
}

/// Makes a material tileable (every sector jointly, [`synthesize`]), and records how well its
/// wrap seams came out: per slice, the worst sector's score. `progress(done, total)` hears
/// each placed patch.
pub fn tile_material(
    material: &AzimuthSectors,
    options: &SynthesisOptions,
    mask: Option<&MaskSource>,
    progress: &dyn Fn(usize, usize),
    cancel: &CancelToken,
) -> Result<(AzimuthSectors, TileRecord)> {
    let (width, height) = material.size();
    let mask = mask.map(|source| source.load(width, height)).transpose()?;
    let synthesis = synthesize(material, options, mask.as_ref(), progress, cancel)?;
    let seam_scores = synthesis
        .material
        .maps()
        .iter()
        .map(seam_scores)
        .reduce(|worst, scores| worst.iter().zip(&scores).map(|(a, b)| a.max(*b)).collect())
        .unwrap_or_default();
    let record = TileRecord {
        size: [options.width, options.height],
        patch: synthesis.patch,
        overlap: synthesis.overlap,
        seed: options.seed,
        seam_scores,
        repetition: Repetition::of(&synthesis.source, width, height),
        asked: ((synthesis.patch, synthesis.overlap) != (options.patch, options.overlap))
            .then_some((options.patch, options.overlap)),
    };
    Ok((synthesis.material, record))
}

/// Linearizes with the slice count the options ask for: a fixed one, or the fewest within an
/// error budget.
pub fn linearize_as_asked(
    images: &[CapturedImage],
    options: &BuildOptions,
) -> Result<Linearization> {
    match options.slices {
        SliceCount::Fixed(count) => linearize(images, count),
        // Sectors under a budget search their own count (`linearize_capture_sectors`); this
        // one map is the arc's, at the default count.
        SliceCount::FewestWithin { .. } if options.makes_sectors() => {
            linearize(images, DEFAULT_SLICES)
        }
        SliceCount::FewestWithin { fewest_within } => Ok(fewest_slices(images, fewest_within)?.0),
    }
}

/// The record of a build from its stages' results; `map` is the final (possibly tiled) map,
/// `linearization` gives the slices' sources, its warnings and how the count was picked (its
/// map is not read).
pub fn build_report(
    capture: &Capture,
    options: &BuildOptions,
    (resampled, linearization): (&Resampled, &Linearization),
    material: &AzimuthSectors,
    tile: Option<TileRecord>,
    sectors: Option<&SectorChoices>,
) -> BuildReport {
    let map = material.first();
    let (source_width, source_height) = capture.size();
    let mut warnings = capture.warnings.clone();
    warnings.extend(resampled.warnings.iter().cloned());
    // Of maps per sector, the one map's slice sources and its warnings (a dome's lights do not
    // rise in radiance in file order) describe none: each sector's images are recorded instead.
    let slice_sources = match sectors {
        Some(choices) => {
            warnings.retain(|warning| !linearization.warnings.contains(warning));
            warnings.extend(same_images_warning(&choices.records));
            Vec::new()
        }
        None => {
            warnings.extend(linearization.warnings.iter().cloned());
            linearization.slice_sources.clone()
        }
    };
    let source_images = resampled
        .images
        .iter()
        .zip(&map.metadata.source_radiances)
        .map(|(image, &average_radiance)| SourceImage {
            file: image
                .path
                .strip_prefix(&capture.folder)
                .unwrap_or(&image.path)
                .to_path_buf(),
            elevation_deg: image.light.elevation_deg,
            azimuth_deg: image.light.azimuth_deg,
            average_radiance,
        })
        .collect();
    BuildReport {
        tool: format!("shadingmap {}", env!("CARGO_PKG_VERSION")),
        capture: capture.folder.clone(),
        light_source: capture.light_source.clone(),
        selection: capture.selection.clone(),
        encoding: options.capture.encoding,
        source_size: [source_width, source_height],
        crop: resampled.crop,
        size: resampled.size,
        slices: map.slice_count(),
        slice_choice: sectors
            .and_then(|choices| choices.slices.clone())
            .or_else(|| linearization.slice_choice.clone()),
        precision: options.precision,
        a_max: map.metadata.a_max,
        rho: map.metadata.rho,
        capture_brdf: map.capture_brdf(),
        slice_radiances: map.metadata.slice_radiances.clone(),
        slice_sources,
        source_images,
        warnings,
        tile,
        azimuth_sectors: sectors
            .map(|choices| choices.records.clone())
            .unwrap_or_default(),
        sector_count_choice: sectors.and_then(|choices| choices.count.clone()),
        files: Vec::new(),
    }
}

/// The warning where every sector took the same images: a capture of one arc (or too few
/// lights to split) makes K copies of one map.
fn same_images_warning(records: &[SectorRecord]) -> Option<String> {
    let first = &records.first()?.images;
    if records.len() > 1 && records.iter().all(|record| record.images == *first) {
        return Some(format!(
            "all {} azimuth sectors hold the same {} images (the lights do not spread in \
             azimuth): the sectors are copies of one map; expected a dome or several arcs",
            records.len(),
            first.len()
        ));
    }
    // Fitted sectors list the lights near each: where two neighbours at most hold them all,
    // the others only follow those two around the circle.
    let lit = records
        .iter()
        .filter(|record| !record.images.is_empty())
        .count();
    (records.len() > 2 && lit <= 2).then(|| {
        format!(
            "{lit} of {} azimuth sectors hold lights (the lights do not spread in azimuth): \
             the others follow them around the circle; expected a dome or several arcs",
            records.len()
        )
    })
}

/// What the sector stage made besides the maps: each sector's images, how their count was
/// picked, and, under a slice error budget, how their slice count was.
#[derive(Debug, Clone, Default)]
pub struct SectorChoices {
    pub records: Vec<SectorRecord>,
    pub count: Option<SectorCountChoice>,
    pub slices: Option<SliceChoice>,
}

/// The sectors of the capture that `options` ask for (their count, or the count picked, and
/// their fit), what each was made of and how the counts were picked: with the slice count
/// `linearization` has, or, under a slice error budget, the fewest slices whose sectors
/// reproduce every photograph (read at its light's azimuth) within it.
pub fn linearize_capture_sectors(
    images: &[CapturedImage],
    linearization: &Linearization,
    options: &BuildOptions,
) -> Result<(AzimuthSectors, SectorChoices)> {
    let references: Vec<&CapturedImage> = images.iter().collect();
    let fit = options.sector_fit;
    let make = |slices: usize| -> Result<(AzimuthSectors, Option<SectorCountChoice>)> {
        match options.azimuth_sectors.count() {
            None => {
                let (sectors, choice) = fit_picked_sectors(&references, slices, 0.0)?;
                Ok((sectors, Some(choice)))
            }
            Some(count) => Ok((
                linearize_sectors(&references, slices, count, 0.0, fit)?,
                None,
            )),
        }
    };
    let (sectors, count, slices) = match options.slices.budget() {
        None => {
            let (sectors, count) = make(linearization.map.slice_count())?;
            (sectors, count, None)
        }
        Some(max_rms) => {
            let ((sectors, count), choice) = fewest_within(max_rms, |slices| {
                let made = make(slices)?;
                let rms = reproduction_error(images, &made.0);
                Ok((made, rms))
            })?;
            (sectors, count, Some(choice))
        }
    };
    let spacing_deg = 360.0 / sectors.count() as f32;
    let records = sectors
        .centres_deg()
        .iter()
        .map(|&centre_deg| SectorRecord {
            centre_deg,
            images: match fit {
                SectorFit::PerSector => sector_members(&references, centre_deg, spacing_deg),
                SectorFit::LeastSquares => fitted_members(&references, centre_deg, spacing_deg),
            },
            fit,
        })
        .collect();
    Ok((
        sectors,
        SectorChoices {
            records,
            count,
            slices,
        },
    ))
}

/// The material folder's preview: the map on a sphere, modified Phong, light from 45 degrees;
/// `None` where `size` is 0.
pub fn render_preview(map: &dyn ShadingSource, size: u32) -> Result<Option<LinearImage>> {
    if size == 0 {
        return Ok(None);
    }
    let settings = RenderSettings {
        width: size,
        height: size,
        ..RenderSettings::default()
    };
    Ok(Some(render(map, &settings)?))
}

/// Makes `output_folder` as a whole or not at all (see
/// [`crate::io::atomic::replace_folder_atomically`]): `fill` writes into a fresh temporary
/// folder that then replaces it, stale files of the material and all; the files its record
/// does not list (the user's) are kept, each said in `report`'s warnings (not in the record).
pub fn replace_material_folder<T>(
    output_folder: &Path,
    report: &mut BuildReport,
    fill: impl FnOnce(&Path, &mut BuildReport) -> Result<T>,
) -> Result<T> {
    let (value, kept) =
        replace_material_folder_keeping(output_folder, |folder| fill(folder, &mut *report))?;
    report.warnings.extend(kept.iter().map(|file| {
        format!(
            "kept {} in the new folder: the material does not list it (it is not this \
             build's)",
            output_folder.join(file).display()
        )
    }));
    Ok(value)
}

/// Fills a material folder: `shading_map.exr`, `slices/*.png` (where `with_slices`; per
/// sector of light azimuth in `slices/sector_00/` and on), `preview.png` and `material.json`
/// (last, listing the others, relative to the folder, in `report.files`).
pub fn fill_material_folder(
    folder: &Path,
    (material, precision): (&AzimuthSectors, SamplePrecision),
    preview: Option<&LinearImage>,
    with_slices: bool,
    report: &mut BuildReport,
) -> Result<()> {
    let relative = |path: &Path| path.strip_prefix(folder).unwrap_or(path).to_path_buf();
    let map_path = folder.join("shading_map.exr");
    write_shading_map(&map_path, material, precision)?;
    report.files.push(relative(&map_path));
    if with_slices {
        let slices = write_slice_pngs(material, &folder.join("slices"), 1.0)?;
        report.files.extend(slices.iter().map(|p| relative(p)));
    }
    if let Some(preview) = preview {
        let path = folder.join("preview.png");
        let bytes = ToneMapping::default().to_srgb8(preview);
        write_png_rgb8(&path, preview.width, preview.height, &bytes)?;
        report.files.push(relative(&path));
    }
    let record_path = folder.join(MATERIAL_RECORD);
    report.files.push(relative(&record_path));
    let json = serde_json::to_string_pretty(&report).expect("plain data serializes");
    write_bytes_atomically(&record_path, json.as_bytes())
}

/// Writes a material folder as a whole (see [`fill_material_folder`]); the folder must not
/// hold the capture it was built from.
pub fn write_material_folder(
    output_folder: &Path,
    material: &AzimuthSectors,
    precision: SamplePrecision,
    preview: Option<&LinearImage>,
    report: &mut BuildReport,
) -> Result<()> {
    refuse_folder_holding_input(&report.capture, output_folder)?;
    replace_material_folder(output_folder, report, |folder, report| {
        fill_material_folder(folder, (material, precision), preview, true, report)
    })
}
