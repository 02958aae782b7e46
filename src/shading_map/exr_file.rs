//! The shading map's file: one OpenEXR file, a layer per slice (`slice_00`, `slice_01`, ...,
//! channels R, G, B in half or float) and the metadata as JSON in a `shadingmap` attribute.

use std::path::Path;

use exr::prelude::*;
use glam::Vec3;

use super::map::{ShadingMap, ShadingMapMetadata};
use crate::error::{Error, Result as LibResult};
use crate::io::exr_image::{read_layered_exr, text_attribute, write_layered_exr};
use crate::linear_image::LinearImage;

/// Sample precision of a shading-map file.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum SamplePrecision {
    /// 16-bit half floats: what the GPU samples; about 3 decimal digits. A map with values
    /// beyond the half range (65504) is written as float instead.
    #[default]
    Half,
    /// 32-bit floats: lossless.
    Float,
}

const METADATA_ATTRIBUTE: &str = "shadingmap";

/// The precision a map is written at when `precision` is asked for: half, unless a sample
/// lies beyond the half range, where float keeps it finite.
pub fn stored_precision(map: &ShadingMap, precision: SamplePrecision) -> SamplePrecision {
    let largest = map
        .slices
        .iter()
        .flat_map(|s| s.pixels.iter())
        .fold(0.0f32, |m, p| m.max(p.max_element()));
    if largest > f16::MAX.to_f32() {
        SamplePrecision::Float
    } else {
        precision
    }
}

/// The map as its file at `precision` holds it: what reading it back gives, without the file.
/// Stages after the map (compression, rendering) read this, so a project's run gives the same
/// results as the commands that read the written map.
pub fn as_stored(map: &ShadingMap, precision: SamplePrecision) -> ShadingMap {
    match stored_precision(map, precision) {
        SamplePrecision::Float => map.clone(),
        SamplePrecision::Half => {
            let round = |v: f32| f16::from_f32(v).to_f32();
            ShadingMap {
                slices: map
                    .slices
                    .iter()
                    .map(|slice| LinearImage {
                        width: slice.width,
                        height: slice.height,
                        pixels: slice
                            .pixels
                            .iter()
                            .map(|p| glam::Vec3::new(round(p.x), round(p.y), round(p.z)))
                            .collect(),
                    })
                    .collect(),
                metadata: map.metadata.clone(),
            }
        }
    }
}

/// Writes a shading map, atomically.
pub fn write_shading_map(
    path: &Path,
    map: &ShadingMap,
    precision: SamplePrecision,
) -> LibResult<()> {
    let precision = stored_precision(map, precision);
    let layers = map
        .slices
        .iter()
        .enumerate()
        .map(|(index, slice)| {
            let channel = |component: usize| {
                let values = slice.pixels.iter().map(|p| p[component]);
                match precision {
                    SamplePrecision::Half => FlatSamples::F16(values.map(f16::from_f32).collect()),
                    SamplePrecision::Float => FlatSamples::F32(values.collect()),
                }
            };
            (
                slice_layer_name(index),
                [channel(0), channel(1), channel(2)],
            )
        })
        .collect();
    write_layered_exr(
        path,
        (map.width() as usize, map.height() as usize),
        METADATA_ATTRIBUTE,
        &map.metadata,
        layers,
    )
}

fn slice_layer_name(index: usize) -> String {
    format!("slice_{index:02}")
}

/// Reads a shading map written by [`write_shading_map`], checking that it is complete and that
/// every sample is finite and non-negative.
pub fn read_shading_map(path: &Path) -> LibResult<ShadingMap> {
    let error = |message: String| Error::MapFile {
        path: path.to_path_buf(),
        message,
    };
    let image = read_layered_exr(path, "a shading-map EXR")?;
    let metadata_text = text_attribute(&image, METADATA_ATTRIBUTE).ok_or_else(|| {
        error("no shadingmap metadata: expected a file written by `shadingmap build`".into())
    })?;
    let metadata: ShadingMapMetadata = serde_json::from_str(&metadata_text)
        .map_err(|e| error(format!("corrupt metadata: {e}")))?;
    metadata
        .check()
        .map_err(|message| error(format!("metadata disagrees with itself: {message}")))?;
    let slice_count = metadata.slice_radiances.len();
    let slice_layers = image
        .layer_data
        .iter()
        .filter(|layer| {
            layer
                .attributes
                .layer_name
                .as_ref()
                .is_some_and(|n| n.to_string().starts_with("slice_"))
        })
        .count();
    if slice_layers != slice_count {
        return Err(error(format!(
            "the file holds {slice_layers} slice layers but its metadata names {slice_count}"
        )));
    }

    let mut slices = Vec::with_capacity(slice_count);
    for index in 0..slice_count {
        let name = slice_layer_name(index);
        let layer = image
            .layer_data
            .iter()
            .find(|layer| {
                layer.attributes.layer_name.as_ref().map(|n| n.to_string()) == Some(name.clone())
            })
            .ok_or_else(|| {
                error(format!(
                    "layer {name} is missing: the metadata names {slice_count} slices"
                ))
            })?;
        let channel = |wanted: &str| {
            layer
                .channel_data
                .list
                .iter()
                .find(|c| c.name.to_string() == wanted)
                .map(|c| c.sample_data.values_as_f32().collect::<Vec<f32>>())
                .ok_or_else(|| error(format!("layer {name} has no {wanted} channel")))
        };
        let (r, g, b) = (channel("R")?, channel("G")?, channel("B")?);
        let slice = LinearImage {
            width: layer.size.width() as u32,
            height: layer.size.height() as u32,
            pixels: (0..r.len()).map(|i| Vec3::new(r[i], g[i], b[i])).collect(),
        };
        crate::io::image_file::check_radiance(&slice, path)?;
        let mismatched = slices.first().is_some_and(|first: &LinearImage| {
            (first.width, first.height) != (slice.width, slice.height)
        });
        if mismatched {
            return Err(error(format!("layer {name} differs in size from slice_00")));
        }
        slices.push(slice);
    }
    Ok(ShadingMap { slices, metadata })
}
