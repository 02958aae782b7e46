//! A compressed shading map: per texel and colour channel a few parameters of a model, stored
//! at a precision, read by renderers through the same [`ShadingSource`] as a full map.

use glam::{Vec2, Vec3};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use super::fast_power::{PowerBatch, LANES};
use super::linear_fit::quadratic_projection;
use super::model::{CompressionModel, Precision};
use super::power_fit::{fit_paper, fit_power_free, PowerFit, PowerTables};
use super::quantize::{quantize_plane, PlaneScale};
use crate::error::{Error, Result};
use crate::principal_components::{leading_eigenvectors, second_moment};
use crate::shading_map::sectors::{AsSectors, AzimuthSectors};
use crate::shading_map::{bilinear_wrapped, ShadingMap, ShadingSource};

/// What a compressed map's file stores beside its parameter planes.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CompressedMetadata {
    pub model: CompressionModel,
    pub precision: Precision,
    pub width: u32,
    pub height: u32,
    pub slice_count: usize,
    pub a_max: f64,
    pub rho: f32,
    /// One per plane: how its stored codes decode.
    pub plane_scales: Vec<PlaneScale>,
    /// PCA only: the basis curves, `components` of N samples each.
    pub basis: Vec<Vec<f32>>,
    /// The source map's [`ShadingSource::capture_brdf`], which its photographs' radiances
    /// (not kept here) gave; absent in files written before it was stored.
    #[serde(default)]
    pub capture_brdf: Option<crate::brdf::CaptureBrdf>,
}

impl CompressedMetadata {
    /// Checks metadata read from a file before anything indexes with it: a size, 2 to
    /// `MAX_SLICES` slices, a_max and rho as a shading map's, one scale per plane (finite, with a
    /// non-zero scale), and for PCA one basis curve of `slice_count` finite samples per
    /// component. The message says what disagrees.
    pub fn check(&self) -> std::result::Result<(), String> {
        let max_slices = crate::shading_map::linearize::MAX_SLICES;
        if self.width == 0 || self.height == 0 {
            return Err(format!(
                "size {}x{}: expected both sides above 0",
                self.width, self.height
            ));
        }
        if !(2..=max_slices).contains(&self.slice_count) {
            return Err(format!(
                "{} slices: expected 2 to {max_slices}",
                self.slice_count
            ));
        }
        crate::shading_map::map::check_a_max_and_rho(self.a_max, self.rho)?;
        if let Some(fit) = &self.capture_brdf {
            fit.check()?;
        }
        let planes = self.model.parameters_per_channel() * 3;
        if self.plane_scales.len() != planes {
            return Err(format!(
                "{} plane scales for {} ({planes} planes): expected one per plane",
                self.plane_scales.len(),
                self.model
            ));
        }
        for (plane, scale) in self.plane_scales.iter().enumerate() {
            check_plane_scale(*scale, self.precision).map_err(|why| {
                format!(
                    "plane {plane} decodes with offset {:e} and scale {:e}: {why}",
                    scale.offset, scale.scale
                )
            })?;
        }
        let expected_curves = match self.model {
            CompressionModel::Pca { components } => components,
            _ => 0,
        };
        if self.basis.len() != expected_curves {
            return Err(format!(
                "{} basis curves for {}: expected {expected_curves}",
                self.basis.len(),
                self.model
            ));
        }
        for (index, curve) in self.basis.iter().enumerate() {
            if curve.len() != self.slice_count || curve.iter().any(|v| !v.is_finite()) {
                return Err(format!(
                    "basis curve {index} has {} samples: expected {} finite ones (one per slice)",
                    curve.len(),
                    self.slice_count
                ));
            }
            // The basis is unit eigenvectors: no sample beyond 1 (f32's rounding aside).
            if let Some(value) = curve.iter().find(|v| v.abs() > 1.0 + 1e-4) {
                return Err(format!(
                    "basis curve {index} holds {value:e}: expected the samples of a unit \
                     vector, each within -1 to 1"
                ));
            }
        }
        Ok(())
    }
}

/// The largest parameter a compressed map may decode to: far beyond any fit (k_s of the
/// brightest capture, radiance 1e9, is below 1e10), low enough that a render through it (times
/// rho, at most 1e10, and a light, at most 1e6) stays finite.
pub const MAX_PARAMETER: f32 = 1e15;

/// How a plane's codes decode, as each precision writes it: f32 as is (0, 1); f16 times a
/// power of two; u8 as offset + scale * code with a positive normal scale; and no code decodes
/// beyond [`MAX_PARAMETER`].
fn check_plane_scale(scale: PlaneScale, precision: Precision) -> std::result::Result<(), String> {
    let PlaneScale { offset, scale } = scale;
    match precision {
        Precision::F32 if (offset, scale) != (0.0, 1.0) => {
            Err("expected offset 0 and scale 1 for f32 planes".into())
        }
        Precision::F16
            if !(offset == 0.0 && scale.is_normal() && scale > 0.0)
                || scale.log2().fract() != 0.0
                || scale > MAX_PARAMETER =>
        {
            Err(format!(
                "expected offset 0 and a power of two at most {MAX_PARAMETER:e} for f16 planes"
            ))
        }
        Precision::U8
            if !(offset.is_finite() && scale.is_normal() && scale > 0.0)
                || offset.abs() + scale * 255.0 > MAX_PARAMETER =>
        {
            Err(format!(
                "expected a positive scale and codes 0 to 255 decoding within +-{MAX_PARAMETER:e} \
                 for u8 planes"
            ))
        }
        _ => Ok(()),
    }
}

/// Parameter planes and their metadata. Plane `p * 3 + c` holds parameter `p` of channel `c`
/// for every texel (row-major), already rounded to the precision.
#[derive(Debug, Clone, PartialEq)]
pub struct CompressedMap {
    pub metadata: CompressedMetadata,
    pub planes: Vec<Vec<f32>>,
}

/// Compresses a material of any number of sectors of light azimuth (a lone map is one): each
/// sector fitted alone with `model` at `precision` (its own plane scales, and for PCA its own
/// basis), as the file and the renderers decode each sector.
pub fn compress(
    material: &impl AsSectors<ShadingMap>,
    model: CompressionModel,
    precision: Precision,
) -> Result<AzimuthSectors<CompressedMap>> {
    let maps = material
        .sector_maps()
        .iter()
        .map(|map| compress_map(map, model, precision))
        .collect::<Result<Vec<_>>>()?;
    AzimuthSectors::new(material.sector_centres_deg().to_vec(), maps)
}

/// One sector's map: fits every texel with `model`, then rounds the parameters to `precision`.
fn compress_map(
    map: &ShadingMap,
    model: CompressionModel,
    precision: Precision,
) -> Result<CompressedMap> {
    let compressed = fit(map, model)?.quantize(precision);
    if let Some(plane) = compressed
        .planes
        .iter()
        .position(|plane| plane.iter().any(|v| !v.is_finite()))
    {
        return Err(Error::parameter(
            "compression",
            format!("{model} at {precision}"),
            format!(
                "parameters that fit the precision, but parameter {} overflows it: choose a \
                 wider precision (f32) or another model",
                plane / 3
            ),
        ));
    }
    Ok(compressed)
}

/// Fitted parameters before quantization: `compress` is `fit` then `quantize`, split so one fit
/// can be stored at several precisions.
#[derive(Debug, Clone, PartialEq)]
pub struct FittedMap {
    metadata: CompressedMetadata,
    planes: Vec<Vec<f32>>,
}

impl FittedMap {
    /// Rounds the parameter planes to `precision`.
    pub fn quantize(&self, precision: Precision) -> CompressedMap {
        let mut planes = self.planes.clone();
        let plane_scales = planes
            .iter_mut()
            .map(|plane| quantize_plane(plane, precision))
            .collect();
        CompressedMap {
            metadata: CompressedMetadata {
                precision,
                plane_scales,
                ..self.metadata.clone()
            },
            planes,
        }
    }
}

/// Fits every texel of `map` with `model`, at full precision.
pub fn fit(map: &ShadingMap, model: CompressionModel) -> Result<FittedMap> {
    let slice_count = map.slice_count();
    if let CompressionModel::Pca { components } = model {
        if components > slice_count {
            return Err(Error::parameter(
                "PCA components",
                components,
                format!("at most the slice count, {slice_count}"),
            ));
        }
    }
    let texels = map.width() as usize * map.height() as usize;
    let per_channel = model.parameters_per_channel();
    let basis = match model {
        CompressionModel::Pca { components } => pca_basis(map, components),
        _ => Vec::new(),
    };
    let tables = PowerTables::new(slice_count);
    let quadratic = quadratic_projection(slice_count);

    // Texel-major parameters, [texel][channel][parameter], fitted in chunks of LANES texels:
    // texels fit independently and chunks are fixed by texel index, so the result is the same
    // for any thread count.
    let mut parameters = vec![0.0f32; texels * 3 * per_channel];
    parameters
        .par_chunks_mut(LANES * 3 * per_channel)
        .enumerate()
        // Buffers per rayon work item, not per chunk.
        .for_each_init(
            || ChunkScratch::new(slice_count),
            |scratch, (chunk, out)| {
                let first = chunk * LANES;
                let chunk_texels = out.len() / (3 * per_channel);
                if model == CompressionModel::Power {
                    fit_power_chunk(map, &tables, scratch, first, chunk_texels, out);
                    return;
                }
                for (offset, out) in out.chunks_exact_mut(3 * per_channel).enumerate() {
                    let texel = first + offset;
                    for channel in 0..3 {
                        let samples = &mut scratch.samples[..];
                        for (sample, slice) in samples.iter_mut().zip(&map.slices) {
                            *sample = slice.pixels[texel][channel] as f64;
                        }
                        let out = &mut out[channel * per_channel..(channel + 1) * per_channel];
                        fit_texel_channel(model, &tables, &quadratic, &basis, samples, out);
                    }
                }
            },
        );

    let plane_count = 3 * per_channel;
    let planes: Vec<Vec<f32>> = (0..plane_count)
        .into_par_iter()
        .map(|plane| {
            let (parameter, channel) = (plane / 3, plane % 3);
            (0..texels)
                .map(|t| parameters[t * plane_count + channel * per_channel + parameter])
                .collect()
        })
        .collect();
    Ok(FittedMap {
        metadata: CompressedMetadata {
            model,
            precision: Precision::F32,
            width: map.width(),
            height: map.height(),
            slice_count,
            a_max: map.metadata.a_max,
            rho: map.metadata.rho,
            plane_scales: vec![PlaneScale::IDENTITY; plane_count],
            basis,
            capture_brdf: map.capture_brdf(),
        },
        planes,
    })
}

/// Buffers for fitting one chunk of texels.
struct ChunkScratch {
    samples: Vec<f64>,
    lanes: Vec<[f64; LANES]>,
    batch: PowerBatch,
}

impl ChunkScratch {
    fn new(slice_count: usize) -> Self {
        Self {
            samples: vec![0.0; slice_count],
            lanes: vec![[0.0; LANES]; slice_count],
            batch: PowerBatch::new(slice_count),
        }
    }
}

/// The fast power fit of up to LANES texels from `first`, a batch per channel (a short last
/// chunk repeats its last texel in the spare lanes).
fn fit_power_chunk(
    map: &ShadingMap,
    tables: &PowerTables,
    scratch: &mut ChunkScratch,
    first: usize,
    chunk_texels: usize,
    out: &mut [f32],
) {
    for channel in 0..3 {
        for (row, slice) in scratch.lanes.iter_mut().zip(&map.slices) {
            for (lane, value) in row.iter_mut().enumerate() {
                *value = slice.pixels[first + lane.min(chunk_texels - 1)][channel] as f64;
            }
        }
        let fits = scratch.batch.fit(tables, &scratch.lanes);
        for (lane, fit) in fits.iter().take(chunk_texels).enumerate() {
            let parameters = &mut out[(lane * 3 + channel) * 2..][..2];
            parameters[0] = fit.k as f32;
            parameters[1] = fit.exponent as f32;
        }
    }
}

/// One texel channel's parameters under any model but the batched power fit (`fit` sends
/// power to `fit_power_chunk`).
fn fit_texel_channel(
    model: CompressionModel,
    tables: &PowerTables,
    quadratic: &[[f64; 3]],
    basis: &[Vec<f32>],
    samples: &[f64],
    out: &mut [f32],
) {
    let power = |fit: PowerFit, out: &mut [f32]| {
        out[0] = fit.k as f32;
        out[1] = fit.exponent as f32;
    };
    match model {
        CompressionModel::Paper => power(fit_paper(samples), out),
        CompressionModel::Power => unreachable!("power fits run in batches: fit_power_chunk"),
        CompressionModel::PowerFree => power(fit_power_free(tables, samples), out),
        CompressionModel::Quadratic => {
            for (p, value) in out.iter_mut().enumerate() {
                *value = quadratic
                    .iter()
                    .zip(samples.iter())
                    .map(|(w, s)| w[p] * s)
                    .sum::<f64>() as f32;
            }
        }
        CompressionModel::Pca { .. } => {
            for (value, curve) in out.iter_mut().zip(basis) {
                *value = curve
                    .iter()
                    .zip(samples.iter())
                    .map(|(b, s)| *b as f64 * s)
                    .sum::<f64>() as f32;
            }
        }
    }
}

/// The `components` leading eigenvectors of the second moment of all texel curves.
fn pca_basis(map: &ShadingMap, components: usize) -> Vec<Vec<f32>> {
    let n = map.slice_count();
    let texels = map.width() as usize * map.height() as usize;
    // Sum of s s^T over the N-sample curves of every texel and channel.
    let width = map.width() as usize;
    let mut moment = second_moment(n, map.height() as usize, width * 3, |y, item, curve| {
        let (texel, channel) = (y * width + item / 3, item % 3);
        for (value, slice) in curve.iter_mut().zip(&map.slices) {
            *value = slice.pixels[texel][channel] as f64;
        }
    });
    let scale = 1.0 / (texels * 3) as f64;
    moment.iter_mut().for_each(|m| *m *= scale);
    leading_eigenvectors(&moment, n, components)
        .into_iter()
        .map(|v| v.into_iter().map(|x| x as f32).collect())
        .collect()
}

impl CompressedMap {
    pub fn texel_count(&self) -> usize {
        self.metadata.width as usize * self.metadata.height as usize
    }

    /// Bytes of parameters per texel at the stored precision.
    pub fn bytes_per_texel(&self) -> usize {
        3 * self.metadata.model.parameters_per_channel() * self.metadata.precision.bytes()
    }

    /// The decoded value of one texel's channel at fractional layer `layer` in [0, N - 1].
    pub fn decode(&self, texel: usize, channel: usize, layer: f32) -> f32 {
        let plane = |parameter: usize| self.planes[parameter * 3 + channel][texel];
        let top = (self.metadata.slice_count - 1) as f32;
        let r = (layer / top).clamp(0.0, 1.0);
        let value = match self.metadata.model {
            CompressionModel::Paper | CompressionModel::Power | CompressionModel::PowerFree => {
                if r <= 0.0 {
                    0.0
                } else {
                    plane(0) * r.powf(plane(1))
                }
            }
            CompressionModel::Quadratic => plane(0) + r * (plane(1) + r * plane(2)),
            CompressionModel::Pca { .. } => {
                let position = layer.clamp(0.0, top);
                let lower = (position.floor() as usize).min(self.metadata.slice_count - 1);
                let upper = (lower + 1).min(self.metadata.slice_count - 1);
                let weight = position - lower as f32;
                self.metadata
                    .basis
                    .iter()
                    .enumerate()
                    .map(|(p, curve)| {
                        plane(p) * (curve[lower] + (curve[upper] - curve[lower]) * weight)
                    })
                    .sum()
            }
        };
        // Radiance is never negative; a fit may dip below zero between samples.
        value.max(0.0)
    }

    fn decode_texel(&self, texel: usize, layer: f32) -> Vec3 {
        Vec3::new(
            self.decode(texel, 0, layer),
            self.decode(texel, 1, layer),
            self.decode(texel, 2, layer),
        )
    }
}

impl crate::shading_map::sectors::SectorMap for CompressedMap {
    fn size(&self) -> (u32, u32) {
        (self.metadata.width, self.metadata.height)
    }

    /// The same targets and shade factor, fitted by the same model at the same precision (each
    /// sector keeps its own plane scales and, for PCA, its own basis).
    fn agrees_with(&self, other: &Self) -> bool {
        let (a, b) = (&self.metadata, &other.metadata);
        (a.a_max, a.rho, a.slice_count, a.model, a.precision)
            == (b.a_max, b.rho, b.slice_count, b.model, b.precision)
    }
}

impl ShadingSource for CompressedMap {
    fn slice_count(&self) -> usize {
        self.metadata.slice_count
    }

    fn a_max(&self) -> f32 {
        self.metadata.a_max as f32
    }

    fn rho(&self) -> f32 {
        self.metadata.rho
    }

    fn capture_brdf(&self) -> Option<crate::brdf::CaptureBrdf> {
        self.metadata.capture_brdf.clone()
    }

    fn sample_layer(&self, uv: Vec2, layer: f32) -> Vec3 {
        bilinear_wrapped(self.metadata.width, self.metadata.height, uv, |texel| {
            self.decode_texel(texel, layer)
        })
    }
}
