//! How far a compressed map is from the full one: over every texel, slice and channel, in the
//! map's own units (linear radiance; 0..1 for LDR captures).

use rayon::prelude::*;
use serde::Serialize;

use super::compressed_map::CompressedMap;
use crate::shading_map::sectors::AsSectors;
use crate::shading_map::ShadingMap;

/// Errors of a compressed map against its source, at the slices' own layers.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct FitError {
    pub rms: f64,
    pub max_error: f64,
    /// 20 log10(peak / rms), peak the largest value of the full map.
    pub psnr_db: f64,
}

/// A compressed material's errors against its full one.
#[derive(Debug, Clone, PartialEq)]
pub struct FitErrors {
    /// Over every sector, texel, slice and channel.
    pub total: FitError,
    /// Each texel's RMS over sectors, slices and channels, row-major (for heat maps).
    pub per_texel: Vec<f32>,
}

/// The errors of a compressed material against its full one (a lone map is one sector): the
/// totals and each texel's.
pub fn fit_errors(
    full: &impl AsSectors<ShadingMap>,
    compressed: &impl AsSectors<CompressedMap>,
) -> FitErrors {
    let pairs: Vec<(&ShadingMap, &CompressedMap)> = full
        .sector_maps()
        .iter()
        .zip(compressed.sector_maps())
        .collect();
    let map = pairs[0].0;
    let texels = map.width() as usize * map.height() as usize;
    let values = pairs.len() * map.slice_count() * 3;
    let per_texel: Vec<(f64, f64, f64)> = (0..texels)
        .into_par_iter()
        .map(|texel| {
            let (mut squares, mut worst, mut peak) = (0.0f64, 0.0f64, 0.0f64);
            for (map, compressed) in &pairs {
                for (layer, slice) in map.slices.iter().enumerate() {
                    let full = slice.pixels[texel];
                    for channel in 0..3 {
                        let decoded = compressed.decode(texel, channel, layer as f32) as f64;
                        let difference = decoded - full[channel] as f64;
                        squares += difference * difference;
                        worst = worst.max(difference.abs());
                        peak = peak.max(full[channel] as f64);
                    }
                }
            }
            (squares, worst, peak)
        })
        .collect();
    let total: f64 = per_texel.iter().map(|t| t.0).sum();
    let rms = (total / (texels * values) as f64).sqrt();
    let max_error = per_texel.iter().map(|t| t.1).fold(0.0, f64::max);
    let peak = per_texel.iter().map(|t| t.2).fold(0.0, f64::max);
    let psnr_db = if rms > 0.0 && peak > 0.0 {
        20.0 * (peak / rms).log10()
    } else {
        f64::INFINITY
    };
    FitErrors {
        total: FitError {
            rms,
            max_error,
            psnr_db,
        },
        per_texel: per_texel
            .iter()
            .map(|t| (t.0 / values as f64).sqrt() as f32)
            .collect(),
    }
}

/// The error heat map's white point: the 99.9th percentile of the per-texel errors, so a few
/// outliers do not turn the rest black.
pub const HEAT_MAP_PERCENTILE: f64 = 0.999;

/// Per-texel errors as a heat map (8-bit RGB) and the error at which it turns white: the
/// [`HEAT_MAP_PERCENTILE`] of `errors`.
pub fn error_heat_map(errors: &[f32]) -> (Vec<u8>, f32) {
    let mut sorted = errors.to_vec();
    sorted.sort_by(f32::total_cmp);
    let scale = match sorted.len() {
        0 => f32::MIN_POSITIVE,
        n => sorted[((n - 1) as f64 * HEAT_MAP_PERCENTILE) as usize].max(f32::MIN_POSITIVE),
    };
    (heat_map_rgb8(errors, scale), scale)
}

/// Colours per-texel errors black -> red -> yellow -> white, white at `scale`; 8-bit RGB.
pub fn heat_map_rgb8(errors: &[f32], scale: f32) -> Vec<u8> {
    errors
        .iter()
        .flat_map(|&e| {
            let t = if scale > 0.0 {
                (e / scale).clamp(0.0, 1.0)
            } else {
                0.0
            } * 3.0;
            let channel = |offset: f32| ((t - offset).clamp(0.0, 1.0) * 255.0).round() as u8;
            [channel(0.0), channel(1.0), channel(2.0)]
        })
        .collect()
}
