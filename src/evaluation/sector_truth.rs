//! Maps per sector of light azimuth against ground truth (beyond the paper, whose section 7
//! names the limit they lift): each procedural material is photographed over a whole dome (HDR,
//! unit light) and built into K = 1, 2, 4, 8 ... sectors; then lit from azimuths and elevations
//! between the dome's lamps, so no test light was captured, and compared with the material's own
//! BTF. The paper's map from one arc (azimuth 0) is measured beside them, on its arc and off it.
//!
//! Each prediction is the lookup at the truth's own average radiance, seen from straight above
//! (the capture's view), as the held-out evaluation of real photographs does: the figures are
//! the maps' errors, not a BRDF's.

use std::path::PathBuf;
use std::time::Instant;

use glam::Vec2;
use rayon::prelude::*;
use serde::Serialize;

use super::error_measure::{median, ErrorMeasure, SquaredError};
use super::holdout::AUTO_SECTORS;
use super::sweep::PEAK_RADIANCE;
use crate::capture::{CapturedImage, LightDirection};
use crate::error::Result;
use crate::ground_truth::photograph::{arc_elevations_deg, dome_lights, photograph};
use crate::ground_truth::{ProceduralMaterial, SampleKind};
use crate::linear_image::LinearImage;
use crate::lookup::{lookup_toward, AboveMax};
use crate::shading_map::sector_count::fit_picked_sectors;
use crate::shading_map::sector_fit::{sector_map_label, sector_maps_to_evaluate};
use crate::shading_map::sectors::check_sector_counts;
use crate::shading_map::{linearize, linearize_sectors, SectorFit, ShadingSource};

/// What to evaluate.
#[derive(Debug, Clone)]
pub struct SectorTruthOptions {
    /// Texels along each side of the materials and their maps.
    pub size: u32,
    pub slices: usize,
    pub materials: Vec<SampleKind>,
    pub sector_counts: Vec<usize>,
    /// How the maps of more than one sector are made (each count is evaluated with each).
    pub sector_fits: Vec<SectorFit>,
    /// Also least-squares sectors of the count the dome's images pick by leave-one-out.
    pub auto_sectors: bool,
    /// The captured dome: rings of lamps from 10 to 80 degrees, lamps per ring.
    pub rings: u32,
    pub lamps_per_ring: u32,
}

impl Default for SectorTruthOptions {
    fn default() -> Self {
        Self {
            size: 64,
            slices: 8,
            materials: SampleKind::ALL.to_vec(),
            sector_counts: vec![1, 2, 4, 8],
            sector_fits: SectorFit::ALL.to_vec(),
            auto_sectors: true,
            rings: 6,
            lamps_per_ring: 12,
        }
    }
}

/// Test lights: elevations halfway between the dome's rings, twelve azimuths halfway between
/// an even ring's lamps.
pub const TEST_ELEVATIONS_DEG: [f32; 4] = [17.0, 31.0, 45.0, 59.0];
const TEST_AZIMUTHS: u32 = 12;

/// One map of one material over its test lights.
#[derive(Debug, Clone, Serialize)]
pub struct SectorTruthRow {
    pub material: String,
    /// "arc map on its arc", "arc map off it", or a map of sectors as
    /// [`sector_map_label`] names it.
    pub map: String,
    /// Sectors of the map (the arc map: 1).
    pub sectors: usize,
    /// The median over the test lights of each light's RMS.
    pub median_rms: f64,
    /// All test lights together.
    #[serde(flatten)]
    pub error: ErrorMeasure,
}

/// Everything the comparison measures.
#[derive(Debug, Clone, Serialize)]
pub struct SectorTruthReport {
    pub size: u32,
    pub slices: usize,
    pub dome_lights: usize,
    pub test_elevations_deg: Vec<f32>,
    pub test_azimuths_deg: Vec<f32>,
    pub rows: Vec<SectorTruthRow>,
    pub seconds: f64,
}

/// One test light and the material's true radiance under it.
struct TrueCase {
    light: LightDirection,
    truth: LinearImage,
    average: f32,
}

fn capture(material: &ProceduralMaterial, lights: &[LightDirection]) -> Vec<CapturedImage> {
    lights
        .iter()
        .map(|&light| CapturedImage {
            path: PathBuf::from(format!(
                "{:.1} deg at {:.1} deg",
                light.elevation_deg, light.azimuth_deg
            )),
            light,
            image: photograph(material, light, 1.0),
        })
        .collect()
}

/// The squared error of the lookup at each case's average radiance and azimuth.
fn case_error(source: &dyn ShadingSource, case: &TrueCase) -> SquaredError {
    let (width, height) = (case.truth.width, case.truth.height);
    SquaredError::of_rows(width, height, |x, y| {
        let uv = Vec2::new(
            (x as f32 + 0.5) / width as f32,
            (y as f32 + 0.5) / height as f32,
        );
        let predicted = lookup_toward(
            source,
            uv,
            case.average,
            case.light.azimuth_deg,
            AboveMax::Scale,
        );
        (predicted, case.truth.pixels[(y * width + x) as usize])
    })
}

fn row(
    material: SampleKind,
    map: String,
    sectors: usize,
    errors: &[SquaredError],
) -> SectorTruthRow {
    let per_light: Vec<f64> = errors
        .iter()
        .map(|error| error.measure(PEAK_RADIANCE).rms)
        .collect();
    let median_rms = median(&per_light).unwrap_or(0.0);
    let total = errors
        .iter()
        .fold(SquaredError::default(), |sum, error| sum + *error);
    SectorTruthRow {
        material: material.name().into(),
        map,
        sectors,
        median_rms,
        error: total.measure(PEAK_RADIANCE),
    }
}

/// Runs the comparison; `progress` hears one line per material.
pub fn evaluate_sector_truth(
    options: &SectorTruthOptions,
    progress: &dyn Fn(&str),
) -> Result<SectorTruthReport> {
    check_sector_counts(&options.sector_counts)?;
    let started = Instant::now();
    let dome = dome_lights(options.rings, options.lamps_per_ring);
    let step = 360.0 / TEST_AZIMUTHS as f32;
    let test_azimuths: Vec<f32> = (0..TEST_AZIMUTHS)
        .map(|index| (index as f32 + 0.5) * step)
        .collect();
    let mut rows = Vec::new();
    for &kind in &options.materials {
        progress(kind.name());
        let material = kind.material(options.size);
        let truth_for = |light: LightDirection| {
            let truth = photograph(&material, light, 1.0);
            TrueCase {
                light,
                average: truth.average_radiance() as f32,
                truth,
            }
        };
        let off_arc: Vec<TrueCase> = TEST_ELEVATIONS_DEG
            .iter()
            .flat_map(|&elevation_deg| {
                test_azimuths
                    .iter()
                    .map(move |&azimuth_deg| LightDirection {
                        elevation_deg,
                        azimuth_deg,
                    })
            })
            .collect::<Vec<_>>()
            .into_par_iter()
            .map(truth_for)
            .collect();
        let on_arc: Vec<TrueCase> = TEST_ELEVATIONS_DEG
            .iter()
            .map(|&elevation_deg| {
                truth_for(LightDirection {
                    elevation_deg,
                    azimuth_deg: 0.0,
                })
            })
            .collect();
        let errors = |source: &dyn ShadingSource, cases: &[TrueCase]| -> Vec<SquaredError> {
            cases.iter().map(|case| case_error(source, case)).collect()
        };

        let arc_lights: Vec<LightDirection> = arc_elevations_deg()
            .into_iter()
            .map(|elevation_deg| LightDirection {
                elevation_deg,
                azimuth_deg: 0.0,
            })
            .collect();
        let arc_map = linearize(&capture(&material, &arc_lights), options.slices)?.map;
        rows.push(row(
            kind,
            "arc map on its arc".into(),
            1,
            &errors(&arc_map, &on_arc),
        ));
        rows.push(row(
            kind,
            "arc map off it".into(),
            1,
            &errors(&arc_map, &off_arc),
        ));

        let images = capture(&material, &dome);
        let references: Vec<&CapturedImage> = images.iter().collect();
        if options.auto_sectors {
            let (sectors, choice) = fit_picked_sectors(&references, options.slices, 0.0)?;
            rows.push(row(
                kind,
                AUTO_SECTORS.into(),
                choice.count,
                &errors(&sectors, &off_arc),
            ));
        }
        for (count, fit) in sector_maps_to_evaluate(&options.sector_counts, &options.sector_fits) {
            let sectors = linearize_sectors(&references, options.slices, count, 0.0, fit)?;
            rows.push(row(
                kind,
                sector_map_label(count, fit),
                count,
                &errors(&sectors, &off_arc),
            ));
        }
    }
    Ok(SectorTruthReport {
        size: options.size,
        slices: options.slices,
        dome_lights: dome.len(),
        test_elevations_deg: TEST_ELEVATIONS_DEG.to_vec(),
        test_azimuths_deg: test_azimuths,
        rows,
        seconds: started.elapsed().as_secs_f64(),
    })
}

/// The median RMS per map (rows) and material (columns), as Markdown.
pub fn sector_truth_table(report: &SectorTruthReport) -> String {
    let mut materials: Vec<&str> = Vec::new();
    let mut maps: Vec<&str> = Vec::new();
    for row in &report.rows {
        if !materials.contains(&row.material.as_str()) {
            materials.push(&row.material);
        }
        if !maps.contains(&row.map.as_str()) {
            maps.push(&row.map);
        }
    }
    let mut text = format!(
        "Median RMS against the procedural BTF, lights between a {}-lamp dome's ({}x{} texels, \
         {} slices):\n\n| map | {} |\n| --- |{}\n",
        report.dome_lights,
        report.size,
        report.size,
        report.slices,
        materials.join(" | "),
        " --- |".repeat(materials.len())
    );
    for map in maps {
        let cells: Vec<String> = materials
            .iter()
            .map(|material| {
                report
                    .rows
                    .iter()
                    .find(|row| row.map == map && row.material == *material)
                    .map_or("-".into(), |row| format!("{:.4}", row.median_rms))
            })
            .collect();
        text.push_str(&format!("| {map} | {} |\n", cells.join(" | ")));
    }
    let picked: Vec<String> = report
        .rows
        .iter()
        .filter(|row| row.map == AUTO_SECTORS)
        .map(|row| format!("{} {}", row.material, row.sectors))
        .collect();
    if !picked.is_empty() {
        text.push_str(&format!("\n{AUTO_SECTORS} picked: {}\n", picked.join(", ")));
    }
    text
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn test_lights_fall_between_the_lamps() {
        let dome = dome_lights(6, 12);
        for elevation in TEST_ELEVATIONS_DEG {
            assert!(dome
                .iter()
                .all(|lamp| (lamp.elevation_deg - elevation).abs() > 5.0));
        }
    }
}
