//! The compressed map's file: an OpenEXR file with a layer per parameter (`param_0`, ...,
//! channels R, G, B) and the metadata as JSON in a `shadingmap-compressed` attribute. u8 planes
//! store their integer codes (exact in half floats), f16 planes half floats, f32 planes floats.
//! Maps per sector of light azimuth, each fitted alone, are one file too: layers
//! `sector_00_param_0`, ..., sector 0's metadata with `azimuth_sectors_deg` beside it and the
//! other sectors' metadata (their own plane scales and bases) in `other_sectors`. A file of one
//! sector is the one map's file, byte for byte.

use std::path::Path;

use exr::prelude::*;

use super::compressed_map::{CompressedMap, CompressedMetadata, MAX_PARAMETER};
use super::model::Precision;
use super::quantize::{decode_code, stored_code};
use crate::error::{Error, Result as LibResult};
use crate::io::exr_image::{named_layer, read_layered_exr, text_attribute, write_layered_exr};
use crate::shading_map::sectors::{AsSectors, AzimuthSectors, MAX_SECTORS};

pub const COMPRESSED_ATTRIBUTE: &str = "shadingmap-compressed";

/// The metadata as the file holds it: one map's, and for several sectors their centres and the
/// other sectors' metadata (absent in files of one map).
#[derive(serde::Serialize, serde::Deserialize)]
struct FileMetadata {
    #[serde(flatten)]
    first: CompressedMetadata,
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    azimuth_sectors_deg: Vec<f32>,
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    other_sectors: Vec<CompressedMetadata>,
    /// What none took: refused by name.
    #[serde(flatten, skip_serializing)]
    unknown: std::collections::BTreeMap<String, serde_json::Value>,
}

/// Writes a compressed material atomically, in one file: a lone map (or one sector) as the
/// paper's one map, several sectors with their layers prefixed and their centres recorded.
pub fn write_compressed_map(
    path: &Path,
    material: &impl AsSectors<CompressedMap>,
) -> LibResult<()> {
    let maps = material.sector_maps();
    let one = maps.len() == 1;
    let layers = maps
        .iter()
        .enumerate()
        .flat_map(|(sector, map)| {
            parameter_layers(map, |parameter| {
                parameter_layer_name((!one).then_some(sector), parameter)
            })
        })
        .collect();
    let metadata = FileMetadata {
        first: maps[0].metadata.clone(),
        azimuth_sectors_deg: material.recorded_centres_deg(),
        other_sectors: maps[1..].iter().map(|map| map.metadata.clone()).collect(),
        unknown: Default::default(),
    };
    write_layered_exr(
        path,
        (
            maps[0].metadata.width as usize,
            maps[0].metadata.height as usize,
        ),
        COMPRESSED_ATTRIBUTE,
        &metadata,
        layers,
    )
}

fn parameter_layer_name(sector: Option<usize>, parameter: usize) -> String {
    match sector {
        None => format!("param_{parameter}"),
        Some(sector) => format!("sector_{sector:02}_param_{parameter}"),
    }
}

/// A map's parameter planes as EXR layers named by `name(parameter)`, in its stored codes.
fn parameter_layers(
    map: &CompressedMap,
    name: impl Fn(usize) -> String,
) -> Vec<(String, [FlatSamples; 3])> {
    let metadata = &map.metadata;
    (0..metadata.model.parameters_per_channel())
        .map(|parameter| {
            let channel = |channel: usize| {
                let plane = parameter * 3 + channel;
                let scale = metadata.plane_scales[plane];
                let codes = map.planes[plane]
                    .iter()
                    .map(move |&v| stored_code(v, scale, metadata.precision));
                match metadata.precision {
                    Precision::F32 => FlatSamples::F32(codes.collect()),
                    Precision::F16 | Precision::U8 => {
                        FlatSamples::F16(codes.map(f16::from_f32).collect())
                    }
                }
            };
            (name(parameter), [channel(0), channel(1), channel(2)])
        })
        .collect()
}

/// Whether `code` is one a plane of `precision` stores.
fn is_code_of(code: f32, precision: Precision) -> bool {
    match precision {
        Precision::U8 => code.fract() == 0.0 && (0.0..=255.0).contains(&code),
        Precision::F16 => code.is_finite() && half::f16::from_f32(code).to_f32() == code,
        Precision::F32 => code.is_finite(),
    }
}

/// Whether an EXR file is a compressed map (reads only its headers).
pub fn is_compressed_map(path: &Path) -> bool {
    // Only a regular file is opened (a FIFO would block): the reader then says what it is.
    if !path.is_file() {
        return false;
    }
    exr::meta::MetaData::read_from_file(path, false)
        .map(|meta| {
            meta.headers.iter().any(|h| {
                h.own_attributes
                    .other
                    .contains_key(&Text::from(COMPRESSED_ATTRIBUTE))
            })
        })
        .unwrap_or(false)
}

/// Reads a compressed material (one map is one sector), checking it is complete and finite.
pub fn read_compressed_map(path: &Path) -> LibResult<AzimuthSectors<CompressedMap>> {
    let error = |message: String| Error::MapFile {
        path: path.to_path_buf(),
        message,
    };
    let image = read_layered_exr(path, "a compressed shading-map EXR")?;
    let json = text_attribute(&image, COMPRESSED_ATTRIBUTE).ok_or_else(|| {
        error(
            "no shadingmap-compressed metadata: expected a file written by `shadingmap compress`"
                .into(),
        )
    })?;
    let FileMetadata {
        first,
        azimuth_sectors_deg,
        other_sectors,
        unknown,
    } = serde_json::from_str(&json).map_err(|e| error(format!("corrupt metadata: {e}")))?;
    crate::io::exr_image::refuse_unknown_fields(&unknown).map_err(error)?;
    let count = azimuth_sectors_deg.len().max(1);
    if count > MAX_SECTORS || other_sectors.len() + 1 != count {
        return Err(error(format!(
            "its metadata names {} azimuth sectors and {} sectors' metadata: expected 1 to \
             {MAX_SECTORS} sectors with metadata for each",
            azimuth_sectors_deg.len(),
            other_sectors.len() + 1
        )));
    }
    let mut maps = Vec::with_capacity(count);
    for (sector, metadata) in std::iter::once(first).chain(other_sectors).enumerate() {
        let sector = (!azimuth_sectors_deg.is_empty()).then_some(sector);
        maps.push(read_planes(&image, path, metadata, |parameter| {
            parameter_layer_name(sector, parameter)
        })?);
    }
    AzimuthSectors::from_file(azimuth_sectors_deg, maps)
        .map_err(|e| error(format!("its sectors disagree: {e}")))
}

/// One map's parameter planes, from the layers `name(0)`, `name(1)`, ...
fn read_planes(
    image: &Image<Layers<AnyChannels<FlatSamples>>>,
    path: &Path,
    metadata: CompressedMetadata,
    name: impl Fn(usize) -> String,
) -> LibResult<CompressedMap> {
    let error = |message: String| Error::MapFile {
        path: path.to_path_buf(),
        message,
    };
    metadata
        .check()
        .map_err(|message| error(format!("metadata disagrees with itself: {message}")))?;
    let per_channel = metadata.model.parameters_per_channel();
    let texels = metadata.width as usize * metadata.height as usize;
    let mut planes = vec![Vec::new(); per_channel * 3];
    for parameter in 0..per_channel {
        let name = name(parameter);
        let layer =
            named_layer(image, &name).ok_or_else(|| error(format!("layer {name} is missing")))?;
        let size = (layer.size.width(), layer.size.height());
        if size != (metadata.width as usize, metadata.height as usize) {
            return Err(error(format!(
                "layer {name} is {}x{} but the metadata says {}x{}",
                size.0, size.1, metadata.width, metadata.height
            )));
        }
        for (channel, channel_name) in ["R", "G", "B"].iter().enumerate() {
            let plane = parameter * 3 + channel;
            let scale = metadata.plane_scales[plane];
            let codes: Vec<f32> = layer
                .channel_data
                .list
                .iter()
                .find(|c| c.name.to_string() == *channel_name)
                .ok_or_else(|| error(format!("layer {name} has no {channel_name} channel")))?
                .sample_data
                .values_as_f32()
                .collect();
            if codes.len() != texels {
                return Err(error(format!(
                    "layer {name} channel {channel_name}: {} samples for {texels} texels",
                    codes.len()
                )));
            }
            if let Some(code) = codes
                .iter()
                .find(|code| !is_code_of(**code, metadata.precision))
            {
                return Err(error(format!(
                    "layer {name} channel {channel_name} holds {code:e}: expected {}",
                    match metadata.precision {
                        Precision::U8 => "whole codes 0 to 255 (the map is u8)",
                        Precision::F16 => "half floats (the map is f16)",
                        Precision::F32 => "finite values",
                    }
                )));
            }
            let values: Vec<f32> = codes
                .iter()
                .map(|code| decode_code(*code, scale, metadata.precision))
                .collect();
            if let Some(value) = values
                .iter()
                .find(|v| !(v.is_finite() && v.abs() <= MAX_PARAMETER))
            {
                return Err(error(format!(
                    "layer {name} channel {channel_name} decodes to {value:e}: expected \
                     parameters within +-{MAX_PARAMETER:e}"
                )));
            }
            if metadata.model.is_power() && parameter == 1 {
                // r^K with K < 0 grows without bound as r nears 0: no fit stores one (they
                // search K from 0.1 to 16).
                if let Some(exponent) = values.iter().find(|k| **k < 0.0) {
                    return Err(error(format!(
                        "layer {name} channel {channel_name} holds the exponent {exponent:e}: \
                         expected exponents K of 0 or more (the fits store 0.1 to 16)"
                    )));
                }
            }
            planes[plane] = values;
        }
    }
    Ok(CompressedMap { metadata, planes })
}
