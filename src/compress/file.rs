//! The compressed map's file: an OpenEXR file with a layer per parameter (`param_0`, ...,
//! channels R, G, B) and the metadata as JSON in a `shadingmap-compressed` attribute. u8 planes
//! store their integer codes (exact in half floats), f16 planes half floats, f32 planes floats.

use std::path::Path;

use exr::prelude::*;

use super::compressed_map::{CompressedMap, CompressedMetadata};
use super::model::Precision;
use super::quantize::{decode_code, stored_code};
use crate::error::{Error, Result as LibResult};
use crate::io::exr_image::{read_layered_exr, text_attribute, write_layered_exr};

pub const COMPRESSED_ATTRIBUTE: &str = "shadingmap-compressed";

/// Writes a compressed map, atomically.
pub fn write_compressed_map(path: &Path, map: &CompressedMap) -> LibResult<()> {
    let metadata = &map.metadata;
    let layers = (0..metadata.model.parameters_per_channel())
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
            (
                format!("param_{parameter}"),
                [channel(0), channel(1), channel(2)],
            )
        })
        .collect();
    write_layered_exr(
        path,
        (metadata.width as usize, metadata.height as usize),
        COMPRESSED_ATTRIBUTE,
        metadata,
        layers,
    )
}

/// Whether an EXR file is a compressed map (reads only its headers).
pub fn is_compressed_map(path: &Path) -> bool {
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

/// Reads a compressed map, checking it is complete and finite.
pub fn read_compressed_map(path: &Path) -> LibResult<CompressedMap> {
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
    let metadata: CompressedMetadata =
        serde_json::from_str(&json).map_err(|e| error(format!("corrupt metadata: {e}")))?;
    metadata
        .check()
        .map_err(|message| error(format!("metadata disagrees with itself: {message}")))?;
    let per_channel = metadata.model.parameters_per_channel();
    let texels = metadata.width as usize * metadata.height as usize;
    let mut planes = vec![Vec::new(); per_channel * 3];
    for parameter in 0..per_channel {
        let name = format!("param_{parameter}");
        let layer = image
            .layer_data
            .iter()
            .find(|l| l.attributes.layer_name.as_ref().map(|n| n.to_string()) == Some(name.clone()))
            .ok_or_else(|| error(format!("layer {name} is missing")))?;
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
            let values: Vec<f32> = layer
                .channel_data
                .list
                .iter()
                .find(|c| c.name.to_string() == *channel_name)
                .ok_or_else(|| error(format!("layer {name} has no {channel_name} channel")))?
                .sample_data
                .values_as_f32()
                .map(|code| decode_code(code, scale, metadata.precision))
                .collect();
            if values.len() != texels || values.iter().any(|v| !v.is_finite()) {
                return Err(error(format!(
                    "layer {name} channel {channel_name}: wrong size or non-finite values"
                )));
            }
            planes[plane] = values;
        }
    }
    Ok(CompressedMap { metadata, planes })
}
