//! The compressed map's file: an OpenEXR file with a layer per parameter (`param_0`, ...,
//! channels R, G, B) and the metadata as JSON in a `shadingmap-compressed` attribute. u8 planes
//! store their integer codes (exact in half floats), f16 planes half floats, f32 planes floats.

use std::path::Path;

use exr::prelude::*;

use super::compressed_map::{CompressedMap, CompressedMetadata};
use super::model::Precision;
use super::quantize::{decode_code, stored_code};
use crate::error::{Error, Result as LibResult};
use crate::export::atomic::write_atomically;
use crate::export::exr_image::{read_layered_exr, text_attribute};

pub const COMPRESSED_ATTRIBUTE: &str = "shadingmap-compressed";

/// Writes a compressed map, atomically.
pub fn write_compressed_map(path: &Path, map: &CompressedMap) -> LibResult<()> {
    let error = |message: String| Error::Write {
        path: path.to_path_buf(),
        message,
    };
    let json = serde_json::to_string(&map.metadata).map_err(|e| error(e.to_string()))?;
    let text = Text::new_or_none(&json)
        .ok_or_else(|| error("metadata not storable as EXR text".into()))?;
    let metadata = &map.metadata;
    let size = (metadata.width as usize, metadata.height as usize);
    let layers: Vec<Layer<AnyChannels<FlatSamples>>> = (0..metadata.model.parameters_per_channel())
        .map(|parameter| {
            let mut attributes = LayerAttributes::named(format!("param_{parameter}").as_str());
            if parameter == 0 {
                attributes.other.insert(
                    Text::from(COMPRESSED_ATTRIBUTE),
                    AttributeValue::Text(text.clone()),
                );
            }
            let channels: SmallVec<[AnyChannel<FlatSamples>; 4]> = ["R", "G", "B"]
                .iter()
                .enumerate()
                .map(|(channel, name)| {
                    let plane = parameter * 3 + channel;
                    let scale = metadata.plane_scales[plane];
                    let codes = map.planes[plane]
                        .iter()
                        .map(move |&v| stored_code(v, scale, metadata.precision));
                    let samples = match metadata.precision {
                        Precision::F32 => FlatSamples::F32(codes.collect()),
                        Precision::F16 | Precision::U8 => {
                            FlatSamples::F16(codes.map(f16::from_f32).collect())
                        }
                    };
                    AnyChannel::new(*name, samples)
                })
                .collect();
            Layer::new(
                size,
                attributes,
                Encoding::SMALL_LOSSLESS,
                AnyChannels::sort(channels),
            )
        })
        .collect();
    let image = Image::from_layers(
        ImageAttributes::new(IntegerBounds::from_dimensions(size)),
        layers,
    );
    write_atomically(path, |temporary| {
        image.write().to_file(temporary).map_err(|e| e.to_string())
    })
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
    let per_channel = metadata.model.parameters_per_channel();
    let texels = metadata.width as usize * metadata.height as usize;
    if metadata.slice_count < 2 || metadata.plane_scales.len() != per_channel * 3 || texels == 0 {
        return Err(error(
            "inconsistent metadata: slice count, planes or size".into(),
        ));
    }
    let mut planes = vec![Vec::new(); per_channel * 3];
    for parameter in 0..per_channel {
        let name = format!("param_{parameter}");
        let layer = image
            .layer_data
            .iter()
            .find(|l| l.attributes.layer_name.as_ref().map(|n| n.to_string()) == Some(name.clone()))
            .ok_or_else(|| error(format!("layer {name} is missing")))?;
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
