//! One OpenEXR file for tools (Blender, Nuke): a single part whose channels are named
//! `LAYER.R`, `LAYER.G`, `LAYER.B`, the multilayer convention both read as layers: a layer per
//! slice (`slice_00` ...) and, where the map is compressed, a layer per parameter (`param_0`
//! ...), in half floats where every value is one (a map read from a half-float file, f16
//! parameters) and 32-bit floats otherwise, the metadata as JSON in header attributes.

use std::path::Path;

use exr::prelude::*;
use half::f16;

use crate::compress::CompressedMap;
use crate::error::{Error, Result};
use crate::io::atomic::write_atomically;
use crate::shading_map::ShadingMap;

/// The attribute holding the map's metadata (as the map file's).
pub const MAP_ATTRIBUTE: &str = "shadingmap";
/// The attribute holding the compressed map's metadata.
pub const PARAMETER_ATTRIBUTE: &str = "shadingmap-compressed";

/// The channel names a layer of three channels takes.
pub fn channel_names(layer: &str) -> [String; 3] {
    ["R", "G", "B"].map(|channel| format!("{layer}.{channel}"))
}

/// Whether every value is a half float exactly (so storing it as one loses nothing).
fn is_half_exact(values: &[f32]) -> bool {
    values.iter().all(|&v| f16::from_f32(v).to_f32() == v)
}

/// Writes the map's slices (and the compressed map's parameters) into one single-part EXR,
/// atomically.
pub fn write_exr_layers(
    path: &Path,
    map: &ShadingMap,
    compressed: Option<&CompressedMap>,
) -> Result<()> {
    let error = |message: String| Error::Write {
        path: path.to_path_buf(),
        message,
    };
    let mut planes: Vec<(String, Vec<f32>)> = Vec::new();
    for (index, slice) in map.slices.iter().enumerate() {
        let names = channel_names(&format!("slice_{index:02}"));
        for (component, name) in names.into_iter().enumerate() {
            planes.push((name, slice.pixels.iter().map(|p| p[component]).collect()));
        }
    }
    let slice_planes = planes.len();
    if let Some(compressed) = compressed {
        for parameter in 0..compressed.metadata.model.parameters_per_channel() {
            let names = channel_names(&format!("param_{parameter}"));
            for (component, name) in names.into_iter().enumerate() {
                planes.push((name, compressed.planes[parameter * 3 + component].clone()));
            }
        }
    }
    // Half floats where they lose nothing: the slices all at once (one type for the map), the
    // parameters plane by plane.
    let slices_half = planes[..slice_planes]
        .iter()
        .all(|(_, values)| is_half_exact(values));
    let channels: Vec<AnyChannel<FlatSamples>> = planes
        .into_iter()
        .enumerate()
        .map(|(index, (name, values))| {
            let half = if index < slice_planes {
                slices_half
            } else {
                is_half_exact(&values)
            };
            let samples = if half {
                FlatSamples::F16(values.into_iter().map(f16::from_f32).collect())
            } else {
                FlatSamples::F32(values)
            };
            AnyChannel::new(name.as_str(), samples)
        })
        .collect();
    let mut attributes = LayerAttributes::default();
    let text = |value: String| {
        Text::new_or_none(&value)
            .map(AttributeValue::Text)
            .ok_or_else(|| error("metadata EXR text cannot hold".into()))
    };
    let map_json = serde_json::to_string(&map.metadata).map_err(|e| error(e.to_string()))?;
    attributes
        .other
        .insert(Text::from(MAP_ATTRIBUTE), text(map_json)?);
    if let Some(compressed) = compressed {
        let json = serde_json::to_string(&compressed.metadata).map_err(|e| error(e.to_string()))?;
        attributes
            .other
            .insert(Text::from(PARAMETER_ATTRIBUTE), text(json)?);
    }
    let size = (map.width() as usize, map.height() as usize);
    let channels: SmallVec<[AnyChannel<FlatSamples>; 4]> = channels.into_iter().collect();
    let layer = Layer::new(
        size,
        attributes,
        Encoding::SMALL_LOSSLESS,
        AnyChannels::sort(channels),
    );
    let image = Image::from_layer(layer);
    write_atomically(path, |temporary| {
        image.write().to_file(temporary).map_err(|e| e.to_string())
    })
}
