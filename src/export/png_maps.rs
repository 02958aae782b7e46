//! PNG for any tool: a file per slice and per parameter map, 8 or 16 bits a channel. Slices are
//! sRGB-encoded radiance divided by the map's largest value (at least 1), so an HDR map does not
//! clip; parameter maps hold each plane's stored codes rescaled to the full code range, with the
//! range (value = low + (high - low) * code / max code) in the manifest.

use std::path::{Path, PathBuf};

use serde::Serialize;

use crate::color::linear_to_srgb;
use crate::compress::CompressedMap;
use crate::error::Result;
use crate::io::png_image::{write_png_tagged, PngCodes, PngSamples};
use crate::shading_map::ShadingMap;

/// Bits a channel.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub enum PngDepth {
    Eight,
    Sixteen,
}

impl PngDepth {
    fn largest_code(self) -> f32 {
        match self {
            PngDepth::Eight => 255.0,
            PngDepth::Sixteen => 65535.0,
        }
    }
}

/// One plane's value range in a parameter PNG.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct PlaneRange {
    pub low: f32,
    pub high: f32,
}

/// Writes codes in [0, 1] (three a pixel) at the depth, tagged with what they are.
fn write_png(
    path: &Path,
    size: (u32, u32),
    unit: &[f32],
    depth: PngDepth,
    tag: PngCodes,
) -> Result<()> {
    let largest = depth.largest_code();
    match depth {
        PngDepth::Eight => {
            let bytes: Vec<u8> = unit
                .iter()
                .map(|v| (v.clamp(0.0, 1.0) * largest).round() as u8)
                .collect();
            write_png_tagged(path, size, PngSamples::Eight(&bytes), tag)
        }
        PngDepth::Sixteen => {
            let codes: Vec<u16> = unit
                .iter()
                .map(|v| (v.clamp(0.0, 1.0) * largest).round() as u16)
                .collect();
            write_png_tagged(path, size, PngSamples::Sixteen(&codes), tag)
        }
    }
}

/// The slices as `slices/slice_NN.png`; returns the files and the scale the radiance was
/// divided by.
pub fn write_slice_pngs(
    map: &ShadingMap,
    folder: &Path,
    depth: PngDepth,
) -> Result<(Vec<PathBuf>, f32)> {
    let scale = map
        .slices
        .iter()
        .flat_map(|s| s.pixels.iter())
        .map(|p| p.max_element())
        .fold(1.0f32, f32::max);
    let mut files = Vec::new();
    for (index, slice) in map.slices.iter().enumerate() {
        let unit: Vec<f32> = slice
            .pixels
            .iter()
            .flat_map(|p| (*p / scale).to_array().map(linear_to_srgb))
            .collect();
        let path = folder.join(format!("slice_{index:02}.png"));
        write_png(
            &path,
            (map.width(), map.height()),
            &unit,
            depth,
            PngCodes::Srgb,
        )?;
        files.push(path);
    }
    Ok((files, scale))
}

/// The parameters as `param_P.png` (RGB: the parameter of R, G, B); returns the files and each
/// plane's range.
pub fn write_parameter_pngs(
    compressed: &CompressedMap,
    folder: &Path,
    depth: PngDepth,
) -> Result<(Vec<PathBuf>, Vec<PlaneRange>)> {
    let metadata = &compressed.metadata;
    let ranges: Vec<PlaneRange> = compressed
        .planes
        .iter()
        .map(|plane| {
            let (low, high) = plane
                .iter()
                .fold((f32::INFINITY, f32::NEG_INFINITY), |(l, h), &v| {
                    (l.min(v), h.max(v))
                });
            PlaneRange { low, high }
        })
        .collect();
    let mut files = Vec::new();
    for parameter in 0..metadata.model.parameters_per_channel() {
        let texels = metadata.width as usize * metadata.height as usize;
        let mut unit = Vec::with_capacity(texels * 3);
        for texel in 0..texels {
            for channel in 0..3 {
                let plane = parameter * 3 + channel;
                let range = ranges[plane];
                let span = range.high - range.low;
                let value = compressed.planes[plane][texel];
                unit.push(if span > 0.0 {
                    (value - range.low) / span
                } else {
                    0.0
                });
            }
        }
        let path = folder.join(format!("param_{parameter}.png"));
        write_png(
            &path,
            (metadata.width, metadata.height),
            &unit,
            depth,
            PngCodes::Linear,
        )?;
        files.push(path);
    }
    Ok((files, ranges))
}
