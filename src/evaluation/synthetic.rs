//! The paper's comparison (its Figure 6) as numbers: each ground-truth material is captured
//! along one arc (HDR, the paper's ten elevations), linearized into a shading map, and looked up
//! with each of the four techniques beside the material's own BTF, over light elevations from
//! 5 to 85 degrees and views from the normal to grazing. The same sweep measures slice counts and
//! compressed models, so the fewest slices and the smallest model can be read off a table.
//!
//! The numbers are taken on the plane in texture space: one sample per texel, every texel seeing
//! the same view and light, so each figure belongs to one pair of angles. The contact sheet
//! shows the same on a sphere.

use std::path::PathBuf;
use std::time::Instant;

use glam::{Vec2, Vec3};
use rayon::prelude::*;
use serde::Serialize;

use super::contact_sheet::ContactSheet;
use super::error_measure::{ErrorMeasure, SquaredError};
use super::rho::{best_rho, calibrated_rho};
use super::sweep::{
    band_rows, light_direction, predictor_index, sweep_angles, view_direction, Predictor,
    LIGHT_ELEVATIONS_DEG, PEAK_RADIANCE, PHONG_EXPONENTS, SWEEP_LIGHT_RADIANCE, VIEW_ANGLES_DEG,
};
use crate::brdf::{BrdfModel, ModifiedPhong};
use crate::capture::{CapturedImage, LightDirection};
use crate::compress::fit_error::heat_map_rgb8;
use crate::compress::{compress, CompressionModel, Precision};
use crate::error::Result;
use crate::ground_truth::photograph::{arc_elevations_deg, photograph};
use crate::ground_truth::truth_render::render_truth;
use crate::ground_truth::{ProceduralMaterial, SampleKind};
use crate::linear_image::{LinearImage, LUMINANCE_WEIGHTS};
use crate::lookup::{lookup, shade, AboveMax, Response, ShadingPoint, Technique};
use crate::render::scene::direction_from_angles;
use crate::render::{render, Light, RenderSettings, ToneCurve, ToneMapping};
use crate::shading_map::{linearize, ShadingMap, ShadingSource};

/// What to evaluate.
#[derive(Debug, Clone)]
pub struct GroundTruthOptions {
    /// Texels along each side of the materials and their maps.
    pub size: u32,
    /// Slices of the map the techniques are compared on.
    pub slices: usize,
    pub materials: Vec<SampleKind>,
    /// Slice counts of the slices table.
    pub slice_counts: Vec<usize>,
    /// Compressed models of the compression table (at `slices` slices), each at every precision.
    pub models: Vec<CompressionModel>,
    /// Side of each sphere on the contact sheet, in pixels; 0 writes no sheet.
    pub sheet_tile: u32,
}

impl Default for GroundTruthOptions {
    fn default() -> Self {
        Self {
            size: 128,
            slices: 8,
            materials: SampleKind::ALL.to_vec(),
            slice_counts: vec![4, 6, 8, 12, 16],
            // The bench's models but the paper's brute force, which fits as `power` does,
            // hundreds of times slower.
            models: CompressionModel::all()
                .into_iter()
                .filter(|model| *model != CompressionModel::Paper)
                .collect(),
            sheet_tile: 112,
        }
    }
}

/// One technique at one light and view on one material and BRDF.
#[derive(Debug, Clone, Serialize)]
pub struct CaseRow {
    pub material: String,
    pub phong_exponent: f32,
    pub light_elevation_deg: f32,
    pub view_angle_deg: f32,
    pub technique: String,
    #[serde(flatten)]
    pub error: ErrorMeasure,
}

/// One technique over a band of the sweep, all materials together.
#[derive(Debug, Clone, Serialize)]
pub struct BandRow {
    pub phong_exponent: f32,
    pub technique: String,
    /// "light 5-15", "view 60", "all" and so on.
    pub band: String,
    #[serde(flatten)]
    pub error: ErrorMeasure,
}

/// The lookup with r from a map of `slices` slices, or from a compressed map, over the whole
/// sweep, all materials together.
#[derive(Debug, Clone, Serialize)]
pub struct StorageRow {
    pub phong_exponent: f32,
    /// "8 slices" or a compressed model and precision ("pca:3 f16").
    pub storage: String,
    pub slices: usize,
    pub bytes_per_texel: usize,
    #[serde(flatten)]
    pub error: ErrorMeasure,
}

/// Each material's map and its error with each technique over the whole sweep.
#[derive(Debug, Clone, Serialize)]
pub struct MaterialRow {
    pub material: String,
    pub phong_exponent: f32,
    pub a_max: f64,
    /// The rho this technique was compared at: the one that suits it best.
    pub rho: f32,
    pub technique: String,
    #[serde(flatten)]
    pub error: ErrorMeasure,
}

/// Everything `shadingmap eval` measures against ground truth.
#[derive(Debug, Clone, Serialize)]
pub struct GroundTruthReport {
    pub size: u32,
    pub slices: usize,
    pub capture_elevations_deg: Vec<f32>,
    pub light_elevations_deg: Vec<f32>,
    pub view_angles_deg: Vec<f32>,
    pub peak_radiance: f64,
    pub bands: Vec<BandRow>,
    pub materials: Vec<MaterialRow>,
    pub storage: Vec<StorageRow>,
    pub cases: Vec<CaseRow>,
    pub seconds: f64,
    #[serde(skip)]
    pub contact_sheet: Option<ContactSheet>,
}

/// The BRDF of the sweep with a Phong exponent.
pub fn sweep_brdf(exponent: f32) -> BrdfModel {
    BrdfModel::ModifiedPhong(ModifiedPhong {
        diffuse: 0.6,
        specular: 0.4,
        exponent,
    })
}

/// One (light, view) pair of the sweep and the material's true radiance there, per texel.
struct TrueCase {
    view: Vec3,
    light: Vec3,
    truth: LinearImage,
    /// The truth's average radiance (luminance, as the shading map's).
    average: f32,
}

/// The squared error of one predictor on one map against one case's truth, texel by texel.
fn case_error(
    source: &dyn ShadingSource,
    predictor: Predictor,
    brdf: &BrdfModel,
    rho: f32,
    case: &TrueCase,
) -> SquaredError {
    let (width, height) = (case.truth.width, case.truth.height);
    SquaredError::of_rows(width, height, |x, y| {
        let point = ShadingPoint {
            uv: Vec2::new(
                (x as f32 + 0.5) / width as f32,
                (y as f32 + 0.5) / height as f32,
            ),
            view: case.view,
            light: case.light,
            incident: Vec3::splat(SWEEP_LIGHT_RADIANCE),
        };
        let predicted = match predictor {
            Predictor::Technique(technique) => {
                shade(
                    source,
                    technique,
                    brdf,
                    &Response::rho(rho),
                    AboveMax::Scale,
                    &point,
                ) / SWEEP_LIGHT_RADIANCE
            }
            Predictor::TrueAverage => lookup(source, point.uv, case.average, AboveMax::Scale),
        };
        (predicted, case.truth.pixels[(y * width + x) as usize])
    })
}

/// The material captured along the arc (HDR, unit light) and its map.
fn capture_and_linearize(
    material: &ProceduralMaterial,
    slices: usize,
) -> Result<(Vec<CapturedImage>, ShadingMap)> {
    let images: Vec<CapturedImage> = arc_elevations_deg()
        .into_iter()
        .map(|elevation_deg| {
            let light = LightDirection {
                elevation_deg,
                azimuth_deg: 0.0,
            };
            CapturedImage {
                path: PathBuf::from(format!("arc {elevation_deg:.1} deg")),
                light,
                image: photograph(material, light, 1.0),
            }
        })
        .collect();
    let map = linearize(&images, slices)?.map;
    Ok((images, map))
}

/// The error totals one (material, BRDF) pair adds to the report.
struct PairResult {
    cases: Vec<(usize, Predictor, SquaredError)>,
    storage: Vec<(String, usize, usize, SquaredError)>,
    materials: Vec<MaterialRow>,
    sheet_row: Option<Vec<Vec<u8>>>,
}

/// Runs the whole comparison; `progress` hears one line per material and BRDF.
pub fn evaluate_ground_truth(
    options: &GroundTruthOptions,
    progress: &dyn Fn(&str),
) -> Result<GroundTruthReport> {
    let started = Instant::now();
    let mut report = GroundTruthReport {
        size: options.size,
        slices: options.slices,
        capture_elevations_deg: arc_elevations_deg(),
        light_elevations_deg: LIGHT_ELEVATIONS_DEG.to_vec(),
        view_angles_deg: VIEW_ANGLES_DEG.to_vec(),
        peak_radiance: PEAK_RADIANCE,
        bands: Vec::new(),
        materials: Vec::new(),
        storage: Vec::new(),
        cases: Vec::new(),
        seconds: 0.0,
        contact_sheet: None,
    };
    let mut sheet = (options.sheet_tile > 0).then(|| ContactSheet::new(options.sheet_tile));
    for exponent in PHONG_EXPONENTS {
        let brdf = sweep_brdf(exponent);
        // Per case index and technique; per storage label: totals over the materials.
        let mut case_totals: Vec<Vec<SquaredError>> = Vec::new();
        let mut storage_totals: Vec<(String, usize, usize, SquaredError)> = Vec::new();
        for &kind in &options.materials {
            progress(&format!("{} with phong exponent {exponent}", kind.name()));
            let material = kind.mesostructure(options.size);
            let material = ProceduralMaterial::new(material, brdf);
            let pair = evaluate_pair(&material, kind, exponent, options)?;
            for (case_index, technique, error) in pair.cases {
                let row = &report_case_row(kind, exponent, case_index, technique, error);
                report.cases.push(row.clone());
                if case_totals.len() <= case_index {
                    case_totals.resize(
                        case_index + 1,
                        vec![SquaredError::default(); Predictor::ALL.len()],
                    );
                }
                let slot = predictor_index(technique);
                case_totals[case_index][slot] = case_totals[case_index][slot] + error;
            }
            for (label, slices, bytes, error) in pair.storage {
                match storage_totals.iter_mut().find(|row| row.0 == label) {
                    Some(row) => row.3 = row.3 + error,
                    None => storage_totals.push((label, slices, bytes, error)),
                }
            }
            report.materials.extend(pair.materials);
            if let (Some(sheet), Some(row)) = (sheet.as_mut(), pair.sheet_row) {
                sheet.push_row(row);
            }
        }
        report.bands.extend(band_rows(exponent, &case_totals));
        report.storage.extend(
            storage_totals
                .into_iter()
                .map(|(storage, slices, bytes, error)| StorageRow {
                    phong_exponent: exponent,
                    storage,
                    slices,
                    bytes_per_texel: bytes,
                    error: error.measure(PEAK_RADIANCE),
                }),
        );
    }
    report.contact_sheet = sheet;
    report.seconds = started.elapsed().as_secs_f64();
    Ok(report)
}

fn report_case_row(
    kind: SampleKind,
    exponent: f32,
    case_index: usize,
    predictor: Predictor,
    error: SquaredError,
) -> CaseRow {
    let (light, view) = sweep_angles()[case_index];
    CaseRow {
        material: kind.name().into(),
        phong_exponent: exponent,
        light_elevation_deg: light,
        view_angle_deg: view,
        technique: predictor.name().into(),
        error: error.measure(PEAK_RADIANCE),
    }
}

/// One material with one BRDF: its map, the techniques, slice counts and compressed models
/// over the sweep, and its row of the contact sheet.
fn evaluate_pair(
    material: &ProceduralMaterial,
    kind: SampleKind,
    exponent: f32,
    options: &GroundTruthOptions,
) -> Result<PairResult> {
    let brdf = material.brdf;
    let (images, map) = capture_and_linearize(material, options.slices)?;
    let lights: Vec<LightDirection> = images.iter().map(|image| image.light).collect();
    let calibrated = calibrated_rho(&brdf, &lights, &map.metadata.source_radiances);
    let truths: Vec<TrueCase> = sweep_angles()
        .into_iter()
        .map(|(light_elevation_deg, view_angle_deg)| {
            let (view, light) = (
                view_direction(view_angle_deg),
                light_direction(light_elevation_deg),
            );
            let truth = material.radiance_image(view, light);
            TrueCase {
                view,
                light,
                average: truth.average_radiance() as f32,
                truth,
            }
        })
        .collect();
    let mut result = PairResult {
        cases: Vec::new(),
        storage: Vec::new(),
        materials: Vec::new(),
        sheet_row: None,
    };
    let sweep_total = |source: &dyn ShadingSource, predictor: Predictor, rho: f32| {
        truths
            .iter()
            .map(|case| case_error(source, predictor, &brdf, rho, case))
            .fold(SquaredError::default(), |a, b| a + b)
    };
    let mut best_rho_of_r = calibrated;
    for technique in Predictor::ALL {
        let rho = match technique {
            Predictor::TrueAverage => calibrated,
            Predictor::Technique(_) => {
                best_rho(calibrated, |rho| sweep_total(&map, technique, rho).sum)
            }
        };
        if technique == Predictor::Technique(Technique::LookupWithR) {
            best_rho_of_r = rho;
        }
        let mut total = SquaredError::default();
        for (index, case) in truths.iter().enumerate() {
            let error = case_error(&map, technique, &brdf, rho, case);
            total = total + error;
            result.cases.push((index, technique, error));
        }
        result.materials.push(MaterialRow {
            material: kind.name().into(),
            phong_exponent: exponent,
            a_max: map.metadata.a_max,
            rho,
            technique: technique.name().into(),
            error: total.measure(PEAK_RADIANCE),
        });
    }
    let sweep_error = |source: &dyn ShadingSource| {
        sweep_total(
            source,
            Predictor::Technique(Technique::LookupWithR),
            best_rho_of_r,
        )
    };
    for &slices in &options.slice_counts {
        let resliced = linearize(&images, slices)?.map;
        // A full map stores 3 half floats per texel and slice (the map file's precision).
        result.storage.push((
            format!("{slices} slices"),
            slices,
            slices * 3 * 2,
            sweep_error(&resliced),
        ));
    }
    // A PCA of more components than the map has slices (`eval --slices 3`) does not apply.
    for &model in options.models.iter().filter(|m| m.fits(options.slices)) {
        for precision in Precision::ALL {
            let compressed = compress(&map, model, precision)?.into_one("the evaluation")?;
            result.storage.push((
                format!("{model} {precision}"),
                options.slices,
                model.parameters_per_channel() * 3 * precision.bytes(),
                sweep_error(&compressed),
            ));
        }
    }
    if options.sheet_tile > 0 {
        result.sheet_row = Some(sheet_row(
            material,
            &map,
            &result.materials,
            options.sheet_tile,
        )?);
    }
    Ok(result)
}

/// The light of the contact sheet's spheres: low, from the upper left, so part of each sphere
/// is lit at grazing angles.
fn sheet_light() -> Light {
    Light::Directional {
        direction: direction_from_angles(20.0, -50.0),
        radiance: Vec3::splat(SWEEP_LIGHT_RADIANCE),
    }
}

/// Truth, the four techniques, and each technique's error map (black to white at the row's
/// largest error), on a sphere.
fn sheet_row(
    material: &ProceduralMaterial,
    map: &ShadingMap,
    rows: &[MaterialRow],
    tile: u32,
) -> Result<Vec<Vec<u8>>> {
    let rho_of = |technique: Technique| {
        rows.iter()
            .find(|row| row.technique == technique.name())
            .map(|row| row.rho)
            .unwrap_or(1.0)
    };
    let settings = RenderSettings {
        width: tile,
        height: tile,
        samples_per_pixel: 1,
        lights: vec![sheet_light()],
        brdf: material.brdf,
        background: Vec3::ZERO,
        ..RenderSettings::default()
    };
    // One stop up from the unit light's radiance, which the sheet's light doubles.
    let tone = ToneMapping {
        exposure_stops: 1.0 - SWEEP_LIGHT_RADIANCE.log2(),
        curve: ToneCurve::Filmic,
    };
    let truth = render_truth(material, &settings)?;
    let renders: Vec<LinearImage> = Technique::ALL
        .par_iter()
        .map(|&technique| {
            render(
                map,
                &RenderSettings {
                    technique,
                    rho: Some(rho_of(technique)),
                    ..settings.clone()
                },
            )
        })
        .collect::<Result<_>>()?;
    let errors: Vec<Vec<f32>> = renders
        .iter()
        .map(|render| {
            render
                .pixels
                .iter()
                .zip(&truth.pixels)
                .map(|(a, b)| (*a - *b).abs().dot(LUMINANCE_WEIGHTS))
                .collect()
        })
        .collect();
    let scale = errors
        .iter()
        .flatten()
        .copied()
        .fold(0.0f32, f32::max)
        .max(f32::MIN_POSITIVE);
    let mut row = vec![tone.to_srgb8(&truth)];
    row.extend(renders.iter().map(|render| tone.to_srgb8(render)));
    row.extend(errors.iter().map(|error| heat_map_rgb8(error, scale)));
    Ok(row)
}
