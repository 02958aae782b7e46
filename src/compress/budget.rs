//! The smallest compressed model and precision within an error budget (DESIGN.md section 2:
//! model only what a scene needs): candidates are tried from the fewest bytes per texel up,
//! and the first whose RMS against the full map is within the budget wins.

use serde::Serialize;

use super::compressed_map::{compress, CompressedMap};
use super::fit_error::fit_errors;
use super::model::{CompressionModel, Precision};
use crate::error::{Error, Result};
use crate::shading_map::sectors::{AsSectors, AzimuthSectors};
use crate::shading_map::slice_budget::check_error_budget;
use crate::shading_map::ShadingMap;

/// The most PCA components the search tries.
const MAX_AUTO_COMPONENTS: usize = 6;

/// The model a budget picked, and the error of every candidate tried.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ModelChoice {
    #[serde(with = "crate::serde_text")]
    pub model: CompressionModel,
    pub precision: Precision,
    pub bytes_per_texel: usize,
    pub rms: f64,
    pub max_rms: f64,
    /// ("model precision", bytes per texel, RMS) of every candidate tried, smallest first.
    pub tried: Vec<(String, usize, f64)>,
}

/// Every candidate for a map of `slices` slices, fewest bytes per texel first; at equal size
/// the simpler model and then the wider precision first, so a tie goes to the cheaper decode.
pub fn candidates(slices: usize) -> Vec<(CompressionModel, Precision)> {
    let mut models = vec![
        CompressionModel::Power,
        CompressionModel::PowerFree,
        CompressionModel::Quadratic,
    ];
    models.extend(
        (1..=MAX_AUTO_COMPONENTS.min(slices))
            .map(|components| CompressionModel::Pca { components }),
    );
    let mut all: Vec<(usize, usize, usize, CompressionModel, Precision)> = Vec::new();
    for (model_rank, &model) in models.iter().enumerate() {
        for (precision_rank, precision) in [Precision::F32, Precision::F16, Precision::U8]
            .into_iter()
            .enumerate()
        {
            let bytes = 3 * model.parameters_per_channel() * precision.bytes();
            all.push((bytes, model_rank, precision_rank, model, precision));
        }
    }
    all.sort_by_key(|&(bytes, model_rank, precision_rank, _, _)| {
        (bytes, model_rank, precision_rank)
    });
    all.into_iter()
        .map(|(_, _, _, model, precision)| (model, precision))
        .collect()
}

/// What [`smallest_model`] found: the material compressed, and the choice with every
/// candidate tried.
#[derive(Debug, Clone)]
pub struct SmallestModel {
    pub compressed: AzimuthSectors<CompressedMap>,
    pub choice: ModelChoice,
}

/// The smallest model and precision whose RMS against `material` (every sector, texel, slice
/// and channel; one model for every sector, as the file and the renderers hold them) is at
/// most `max_rms`.
pub fn smallest_model(
    material: &impl AsSectors<ShadingMap>,
    max_rms: f64,
) -> Result<SmallestModel> {
    check_error_budget("max error", max_rms, "the map's radiance")?;
    let mut tried = Vec::new();
    for (model, precision) in candidates(material.sector_maps()[0].slice_count()) {
        // A candidate whose parameters overflow its precision is no candidate.
        let Ok(compressed) = compress(material, model, precision) else {
            continue;
        };
        let rms = fit_errors(material, &compressed).total.rms;
        let bytes_per_texel = compressed.first().bytes_per_texel();
        tried.push((format!("{model} {precision}"), bytes_per_texel, rms));
        if rms <= max_rms {
            return Ok(SmallestModel {
                compressed,
                choice: ModelChoice {
                    model,
                    precision,
                    bytes_per_texel,
                    rms,
                    max_rms,
                    tried,
                },
            });
        }
    }
    let best = tried
        .iter()
        .min_by(|a, b| a.2.total_cmp(&b.2))
        .map(|(name, _, rms)| format!("the best is {name} at {rms:.6}"))
        .unwrap_or_else(|| "no model fits this map".into());
    Err(Error::parameter(
        "max error",
        max_rms,
        format!("an RMS some compressed model reaches ({best}); keep the full map instead"),
    ))
}
