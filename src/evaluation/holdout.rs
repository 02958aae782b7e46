//! Real photographs, held out: each interior image of a capture's arc is left out in turn, the
//! shading map is built from the rest, and the image is predicted from its own average radiance
//! (the paper's lookup, r = a). Over a whole dome, every image off the arc is predicted from the
//! arc's map in the same way: where the light comes from another azimuth, the method, which
//! knows only how bright the light is, is expected to lose. Beside each prediction, the
//! baselines of [`super::baselines`] on the same training images (the polynomial texture map on
//! the dome without the held-out image).

use std::path::PathBuf;
use std::time::Instant;

use glam::{Vec2, Vec3};
use rayon::prelude::*;
use serde::Serialize;

use super::baselines::{interpolated_in_elevation, nearest_scaled};
use super::error_measure::{median, ErrorMeasure, SquaredError};
use super::light_basis::{LightBasis, LightBasisMap};
use crate::capture::arc::select_lights;
use crate::capture::stack::resample_capture;
use crate::capture::{load_capture, CaptureOptions, CapturedImage, LightSelection};
use crate::compress::{compress, CompressionModel, Precision};
use crate::error::{Error, Result};
use crate::linear_image::LinearImage;
use crate::lookup::{lookup, AboveMax};
use crate::shading_map::sector_count::fit_picked_sectors;
use crate::shading_map::sector_fit::{sector_map_label, sector_maps_to_evaluate};
use crate::shading_map::sectors::check_sector_counts;
use crate::shading_map::{linearize, linearize_sectors, AzimuthSectors, SectorFit, ShadingSource};

/// The largest map side a held-out capture is resampled to by default.
pub const DEFAULT_HOLDOUT_SIZE: u32 = 128;

/// LDR photographs decode to radiance in [0, 1]: the PSNR's peak.
pub const PEAK_RADIANCE: f64 = 1.0;

/// What to hold out.
#[derive(Debug, Clone)]
pub struct HoldoutOptions {
    pub capture: PathBuf,
    /// Texels across the map (the largest centred square, resampled); `None` takes the
    /// square's side up to [`DEFAULT_HOLDOUT_SIZE`], so a small capture is not upscaled.
    pub size: Option<u32>,
    pub slices: usize,
    /// The arc: `None` finds the azimuth holding the most lights.
    pub arc_azimuth_deg: Option<f32>,
    pub arc_tolerance_deg: f32,
    /// Slice counts of the storage table (the arc's held-out images only).
    pub slice_counts: Vec<usize>,
    /// Compressed models of the storage table, at `slices` slices and every precision.
    pub models: Vec<CompressionModel>,
    /// Sector counts of the azimuth-sector table (every image left out of the whole dome).
    pub sector_counts: Vec<usize>,
    /// Also least-squares sectors of the count the training images pick by leave-one-out.
    pub auto_sectors: bool,
    /// How the maps of more than one sector are made (each count is evaluated with each).
    pub sector_fits: Vec<SectorFit>,
}

impl HoldoutOptions {
    pub fn for_capture(capture: PathBuf) -> Self {
        Self {
            capture,
            size: None,
            slices: 8,
            arc_azimuth_deg: None,
            arc_tolerance_deg: 15.0,
            slice_counts: vec![4, 6, 8, 12, 16],
            models: super::synthetic::GroundTruthOptions::default().models,
            sector_counts: vec![1, 2, 4, 8],
            auto_sectors: true,
            sector_fits: SectorFit::ALL.to_vec(),
        }
    }
}

/// One method's prediction of one held-out image.
#[derive(Debug, Clone, Serialize)]
pub struct Prediction {
    pub method: String,
    #[serde(flatten)]
    pub error: ErrorMeasure,
}

/// One held-out image and every method's prediction of it.
#[derive(Debug, Clone, Serialize)]
pub struct HeldOutImage {
    pub file: PathBuf,
    pub elevation_deg: f32,
    pub azimuth_deg: f32,
    /// "arc" (an interior image of the arc, left out of its map) or "dome" (off the arc).
    pub set: String,
    pub predictions: Vec<Prediction>,
}

/// The shading map's prediction of the arc's held-out images from a slice count or a
/// compressed model: medians over the images.
#[derive(Debug, Clone, Serialize)]
pub struct StorageMedian {
    pub storage: String,
    pub bytes_per_texel: usize,
    pub median_psnr_db: f64,
    pub median_rms: f64,
}

/// The median PSNR of one method over one set.
#[derive(Debug, Clone, Serialize)]
pub struct MedianRow {
    pub set: String,
    pub method: String,
    pub images: usize,
    pub median_psnr_db: f64,
    pub median_rms: f64,
}

#[derive(Debug, Clone, Serialize)]
pub struct HoldoutReport {
    pub capture: PathBuf,
    pub size: [u32; 2],
    pub slices: usize,
    pub arc_azimuth_deg: f32,
    pub arc_images: usize,
    pub dome_images: usize,
    pub peak_radiance: f64,
    pub medians: Vec<MedianRow>,
    pub storage: Vec<StorageMedian>,
    /// Each image left out of the whole dome and predicted by maps of K sectors of light
    /// azimuth (named by [`sector_map_label`], the first centred on the arc) and by the nearest other image of
    /// the dome scaled ("nearest scaled (dome)"), on the arc's interior images and off the arc.
    pub sectors: Vec<MedianRow>,
    /// The counts "auto sectors" picked (by leave-one-out on the training images, among
    /// [`crate::shading_map::sector_count::CANDIDATE_SECTOR_COUNTS`]) for each held-out image, per set; empty where not asked.
    pub sector_picks: Vec<SectorPicks>,
    pub images: Vec<HeldOutImage>,
    pub seconds: f64,
}

/// The methods, in the report's order.
pub const METHODS: [&str; 10] = [
    "shading map",
    "shading map, capture BRDF (raw)",
    "nearest scaled",
    "elevation interpolation",
    "PTM (dome)",
    "PTM (dome), told",
    "HSH 9 (dome)",
    "HSH 9 (dome), told",
    "HSH 16 (dome)",
    "HSH 16 (dome), told",
];

/// The RTI standards fitted over the dome, in the report's order.
const DOME_BASES: [LightBasis; 3] = [
    LightBasis::Polynomial,
    LightBasis::Hemispherical { order: 3 },
    LightBasis::Hemispherical { order: 4 },
];

/// The shading map of `training`'s images read texel by texel, told the held-out image's
/// average radiance (as the paper's figures are), and raw: at the r that the BRDF and rho
/// fitted to the training images give for `light` (Eq. 2), as a render would be.
fn shading_map_predictions(
    training: &[&CapturedImage],
    slices: usize,
    average_radiance: f64,
    light: crate::capture::LightDirection,
) -> Result<[LinearImage; 2]> {
    let owned: Vec<CapturedImage> = training.iter().map(|image| (*image).clone()).collect();
    let map = linearize(&owned, slices)?.map;
    let raw_radiance = map
        .capture_brdf()
        .map_or(0.0, |fit| fit.radiance_under(light));
    let (width, height) = (map.width(), map.height());
    let read_at = |radiance: f32| {
        let mut image = LinearImage::new(width, height);
        for (index, pixel) in image.pixels.iter_mut().enumerate() {
            let (x, y) = (index as u32 % width, index as u32 / width);
            let uv = Vec2::new(
                (x as f32 + 0.5) / width as f32,
                (y as f32 + 0.5) / height as f32,
            );
            *pixel = lookup(&map, uv, radiance, AboveMax::Scale);
        }
        image
    };
    Ok([read_at(average_radiance as f32), read_at(raw_radiance)])
}

/// Leaves each image out in turn; `progress` hears one line per image.
pub fn evaluate_holdout(
    options: &HoldoutOptions,
    progress: &dyn Fn(&str),
) -> Result<HoldoutReport> {
    let started = Instant::now();
    check_sector_counts(&options.sector_counts)?;
    if let Some(azimuth) = options.arc_azimuth_deg {
        crate::values::check_azimuth("arc azimuth", azimuth)?;
    }
    crate::values::check_arc_tolerance(options.arc_tolerance_deg)?;
    let capture_options = CaptureOptions {
        selection: LightSelection::All,
        ..CaptureOptions::default()
    };
    let capture = load_capture(&options.capture, &capture_options)?;
    let (width, height) = capture.size();
    let size = options
        .size
        .unwrap_or_else(|| width.min(height).min(DEFAULT_HOLDOUT_SIZE));
    let resampled = resample_capture(&capture, None, Some(size))?;
    let images = resampled.images;
    let lights: Vec<_> = images.iter().map(|image| image.light).collect();
    let arc = select_lights(
        &lights,
        LightSelection::Arc {
            azimuth_deg: options.arc_azimuth_deg,
            tolerance_deg: options.arc_tolerance_deg,
        },
    );
    let arc_azimuth_deg = arc.azimuth_deg.unwrap_or(0.0);
    if arc.chosen.len() < 3 {
        return Err(Error::Capture {
            path: options.capture.clone(),
            message: format!(
                "{}; holding images out needs an arc of at least 3 (one left out between two)",
                arc.describe()
            ),
        });
    }
    let on_arc: Vec<usize> = arc.chosen.clone();
    let off_arc: Vec<usize> = (0..images.len()).filter(|i| !on_arc.contains(i)).collect();
    let mut held_out = Vec::new();
    let mut storage_errors: Vec<(String, usize, Vec<ErrorMeasure>)> = Vec::new();
    // Interior images of the arc: the ends would be extrapolations, which no method is for.
    for position in 1..on_arc.len() - 1 {
        let index = on_arc[position];
        let training: Vec<usize> = on_arc.iter().copied().filter(|&i| i != index).collect();
        progress(&format!("arc: {}", images[index].path.display()));
        held_out.push(predict(&images, index, &training, "arc", options.slices)?);
        for (label, bytes, error) in storage_predictions(&images, index, &training, options)? {
            match storage_errors.iter_mut().find(|row| row.0 == label) {
                Some(row) => row.2.push(error),
                None => storage_errors.push((label, bytes, vec![error])),
            }
        }
    }
    let storage = storage_errors
        .into_iter()
        .filter_map(|(storage, bytes_per_texel, errors)| {
            let psnr: Vec<f64> = errors.iter().map(|e| e.psnr_db).collect();
            let rms: Vec<f64> = errors.iter().map(|e| e.rms).collect();
            Some(StorageMedian {
                storage,
                bytes_per_texel,
                median_psnr_db: median(&psnr)?,
                median_rms: median(&rms)?,
            })
        })
        .collect();
    for &index in &off_arc {
        progress(&format!("dome: {}", images[index].path.display()));
        held_out.push(predict(&images, index, &on_arc, "dome", options.slices)?);
    }
    let interior = &on_arc[1..on_arc.len() - 1];
    let (sectors, sector_picks) = sector_medians(
        &images,
        [("arc", interior), ("dome", &off_arc)],
        arc_azimuth_deg,
        options,
        progress,
    )?;
    let mut medians = Vec::new();
    for set in ["arc", "dome"] {
        for method in METHODS {
            let errors: Vec<ErrorMeasure> = held_out
                .iter()
                .filter(|h| h.set == set)
                .filter_map(|h| {
                    h.predictions
                        .iter()
                        .find(|p| p.method == method)
                        .map(|p| p.error)
                })
                .collect();
            medians.extend(median_row(set, method, &errors));
        }
    }
    Ok(HoldoutReport {
        capture: options.capture.clone(),
        size: resampled.size,
        slices: options.slices,
        arc_azimuth_deg,
        arc_images: on_arc.len(),
        dome_images: off_arc.len(),
        peak_radiance: PEAK_RADIANCE,
        medians,
        storage,
        sectors,
        sector_picks,
        images: held_out,
        seconds: started.elapsed().as_secs_f64(),
    })
}

/// The image read at its average radiance from maps of each slice count and each compressed
/// model: (label, bytes per texel, error).
fn storage_predictions(
    images: &[CapturedImage],
    index: usize,
    training: &[usize],
    options: &HoldoutOptions,
) -> Result<Vec<(String, usize, ErrorMeasure)>> {
    let target = &images[index];
    let average = target.image.average_radiance() as f32;
    let owned: Vec<CapturedImage> = training.iter().map(|&i| images[i].clone()).collect();
    let measure = |source: &dyn ShadingSource| {
        lookup_error(target, |uv| lookup(source, uv, average, AboveMax::Scale))
    };
    let mut rows = Vec::new();
    for &slices in &options.slice_counts {
        let map = linearize(&owned, slices)?.map;
        rows.push((format!("{slices} slices"), slices * 3 * 2, measure(&map)));
    }
    let map = linearize(&owned, options.slices)?.map;
    // A PCA of more components than the map has slices does not apply.
    for &model in options.models.iter().filter(|m| m.fits(options.slices)) {
        for precision in Precision::ALL {
            let compressed = compress(&map, model, precision)?.into_one("the evaluation")?;
            rows.push((
                format!("{model} {precision}"),
                compressed.bytes_per_texel(),
                measure(&compressed),
            ));
        }
    }
    Ok(rows)
}

/// The median PSNR and RMS of one method's `errors` over one set (`None` where it has none).
fn median_row(set: &str, method: &str, errors: &[ErrorMeasure]) -> Option<MedianRow> {
    let psnr: Vec<f64> = errors.iter().map(|e| e.psnr_db).collect();
    let rms: Vec<f64> = errors.iter().map(|e| e.rms).collect();
    Some(MedianRow {
        set: set.into(),
        method: method.into(),
        images: errors.len(),
        median_psnr_db: median(&psnr)?,
        median_rms: median(&rms)?,
    })
}

/// How far `read` (a lookup at each texel centre's (s, t)) is from the image `target`.
fn lookup_error(target: &CapturedImage, read: impl Fn(Vec2) -> Vec3 + Sync) -> ErrorMeasure {
    let (width, height) = (target.image.width, target.image.height);
    SquaredError::of_rows(width, height, |x, y| {
        let uv = Vec2::new(
            (x as f32 + 0.5) / width as f32,
            (y as f32 + 0.5) / height as f32,
        );
        (read(uv), target.image.pixels[(y * width + x) as usize])
    })
    .measure(PEAK_RADIANCE)
}

/// Each image of each set left out of the whole dome: predicted by maps of every sector count
/// (the first sector centred on `first_deg`), at its own average radiance and light azimuth,
/// and by the nearest other image scaled to that radiance. Medians per set and method.
fn sector_medians(
    images: &[CapturedImage],
    sets: [(&str, &[usize]); 2],
    first_deg: f32,
    options: &HoldoutOptions,
    progress: &dyn Fn(&str),
) -> Result<(Vec<MedianRow>, Vec<SectorPicks>)> {
    let others = |index: usize| -> Vec<&CapturedImage> {
        images
            .iter()
            .enumerate()
            .filter(|&(other, _)| other != index)
            .map(|(_, image)| image)
            .collect()
    };
    // Image `index` read from `sectors` at its light azimuth, at `radiance`.
    let error_at = |index: usize, sectors: &AzimuthSectors, radiance: f32| {
        let target = &images[index];
        let azimuth = target.light.azimuth_deg;
        lookup_error(target, |uv| {
            crate::lookup::lookup_toward(sectors, uv, radiance, azimuth, AboveMax::Scale)
        })
    };
    // Told its own average radiance.
    let prediction_error = |index: usize, sectors: &AzimuthSectors| {
        error_at(
            index,
            sectors,
            images[index].image.average_radiance() as f32,
        )
    };
    // Raw: at the r the BRDF fitted to the training images gives for its light.
    let raw_error = |index: usize, sectors: &AzimuthSectors| {
        let radiance = sectors
            .capture_brdf()
            .map_or(0.0, |fit| fit.radiance_under(images[index].light));
        error_at(index, sectors, radiance)
    };
    let mut rows = Vec::new();
    let mut picks = Vec::new();
    for (set, members) in sets {
        if options.auto_sectors {
            progress(&format!("{set}: {AUTO_SECTORS}"));
            let picked = members
                .par_iter()
                .map(|&index| {
                    let (sectors, choice) =
                        fit_picked_sectors(&others(index), options.slices, first_deg)?;
                    Ok((choice.count, prediction_error(index, &sectors)))
                })
                .collect::<Result<Vec<_>>>()?;
            let errors: Vec<ErrorMeasure> = picked.iter().map(|&(_, error)| error).collect();
            rows.extend(median_row(set, AUTO_SECTORS, &errors));
            picks.push(SectorPicks {
                set: set.into(),
                counts: picked.iter().map(|&(count, _)| count).collect(),
            });
        }
        for (count, fit) in sector_maps_to_evaluate(&options.sector_counts, &options.sector_fits) {
            let label = sector_map_label(count, fit);
            progress(&format!("{set}: {label}"));
            let (errors, raw): (Vec<_>, Vec<_>) = members
                .par_iter()
                .map(|&index| {
                    let sectors =
                        linearize_sectors(&others(index), options.slices, count, first_deg, fit)?;
                    Ok((
                        prediction_error(index, &sectors),
                        raw_error(index, &sectors),
                    ))
                })
                .collect::<Result<Vec<_>>>()?
                .into_iter()
                .unzip();
            rows.extend(median_row(set, &label, &errors));
            rows.extend(median_row(
                set,
                &format!("{label}, capture BRDF (raw)"),
                &raw,
            ));
        }
        let nearest: Vec<ErrorMeasure> = members
            .par_iter()
            .map(|&index| {
                let target = &images[index];
                let prediction = nearest_scaled(
                    &others(index),
                    target.light,
                    target.image.average_radiance(),
                );
                SquaredError::between(&prediction, &target.image).measure(PEAK_RADIANCE)
            })
            .collect();
        rows.extend(median_row(set, "nearest scaled (dome)", &nearest));
    }
    Ok((rows, picks))
}

/// The label of least-squares sectors whose count each held-out image's training images
/// picked.
pub const AUTO_SECTORS: &str = "auto sectors";

/// The sector counts picked for the images of one set, in the set's order.
#[derive(Debug, Clone, Serialize)]
pub struct SectorPicks {
    pub set: String,
    pub counts: Vec<usize>,
}

impl SectorPicks {
    /// "8 x47, 16 x1": each count picked and how often, fewest sectors first.
    pub fn describe(&self) -> String {
        let mut counts = self.counts.clone();
        counts.sort_unstable();
        counts.dedup();
        counts
            .iter()
            .map(|&count| {
                let times = self.counts.iter().filter(|&&c| c == count).count();
                format!("{count} x{times}")
            })
            .collect::<Vec<_>>()
            .join(", ")
    }
}

/// Every method's prediction of image `index` from the images `training` (the PTM from every
/// image but `index`).
fn predict(
    images: &[CapturedImage],
    index: usize,
    training: &[usize],
    set: &str,
    slices: usize,
) -> Result<HeldOutImage> {
    let target = &images[index];
    let average = target.image.average_radiance();
    let training_images: Vec<&CapturedImage> = training.iter().map(|&i| &images[i]).collect();
    let dome: Vec<&CapturedImage> = images
        .iter()
        .enumerate()
        .filter(|&(i, _)| i != index)
        .map(|(_, image)| image)
        .collect();
    let [told, raw] = shading_map_predictions(&training_images, slices, average, target.light)?;
    let mut predictions = vec![
        (METHODS[0].to_string(), told),
        (METHODS[1].to_string(), raw),
        (
            METHODS[2].to_string(),
            nearest_scaled(&training_images, target.light, average),
        ),
        (
            METHODS[3].to_string(),
            interpolated_in_elevation(&training_images, target.light.elevation_deg),
        ),
    ];
    // A capture that is a single arc has no dome to fit them to: those columns stay empty.
    // Each is also told the held-out image's average radiance (scaled to it), as the map is.
    for basis in DOME_BASES {
        if let Ok(map) = LightBasisMap::fit(&dome, basis) {
            let predicted = map.predict(target.light);
            let own = predicted.average_radiance();
            let mut told = predicted.clone();
            if own > 0.0 {
                for pixel in &mut told.pixels {
                    *pixel *= (average / own) as f32;
                }
            }
            let name = basis.name();
            predictions.push((format!("{name} (dome)"), predicted));
            predictions.push((format!("{name} (dome), told"), told));
        }
    }
    Ok(HeldOutImage {
        file: target
            .path
            .file_name()
            .map(PathBuf::from)
            .unwrap_or_else(|| target.path.clone()),
        elevation_deg: target.light.elevation_deg,
        azimuth_deg: target.light.azimuth_deg,
        set: set.into(),
        predictions: predictions
            .iter()
            .map(|(method, prediction)| Prediction {
                method: method.clone(),
                error: SquaredError::between(prediction, &target.image).measure(PEAK_RADIANCE),
            })
            .collect(),
    })
}
