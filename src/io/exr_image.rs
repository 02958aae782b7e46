//! Plain linear RGB images as OpenEXR: reading captures and writing renders.

use std::path::Path;

use exr::prelude::*;
use glam::Vec3;

use super::atomic::write_atomically;
use crate::error::{Error, Result as LibResult};
use crate::linear_image::LinearImage;

/// An EXR file's headers, without its pixels.
fn read_headers(path: &Path) -> LibResult<exr::meta::MetaData> {
    crate::io::input_file::check_input_file(path, "an OpenEXR file")?;
    exr::meta::MetaData::read_from_file(path, false).map_err(|e| Error::ImageDecode {
        path: path.to_path_buf(),
        message: format!("{e}; expected an OpenEXR file"),
    })
}

/// Reads an EXR file's headers alone and refuses a file whose layers would not fit in memory
/// as floats: a corrupt or hostile header can claim any size, and the decoder would allocate
/// it before finding out the data is not there.
fn check_exr_fits(path: &Path) -> LibResult<()> {
    let meta = read_headers(path)?;
    let bytes = meta.headers.iter().fold(0u64, |total, header| {
        let size = header.layer_size;
        let channels = header.channels.list.len();
        total.saturating_add(crate::memory_budget::grid_bytes(
            size.width().min(u32::MAX as usize) as u32,
            size.height().min(u32::MAX as usize) as u32,
            channels,
            8,
        ))
    });
    // The file must also hold at least a byte per 5000 samples it claims (bytes counts 8 per
    // sample, so bytes / 40 > 1000 x the file's size): a header that claims gigabytes from a
    // few kilobytes is corrupt, whatever the compression.
    let file_bytes = std::fs::metadata(path).map(|m| m.len()).unwrap_or(0);
    if bytes / 4 / 10 > file_bytes.saturating_mul(1000) {
        return Err(Error::ImageDecode {
            path: path.to_path_buf(),
            message: format!(
                "its headers claim {} of samples in a file of {file_bytes} bytes: the file is \
                 corrupt",
                crate::memory_budget::describe_bytes(bytes)
            ),
        });
    }
    crate::memory_budget::check_fits(format_args!("reading {}", path.display()), bytes)
}

/// Reads the first layer of an EXR file as RGB (a Y-only file is read as grey).
pub fn read_exr_rgb(path: &Path) -> LibResult<LinearImage> {
    let error = |message: String| Error::ImageDecode {
        path: path.to_path_buf(),
        message,
    };
    check_exr_fits(path)?;
    let image = read()
        .no_deep_data()
        .largest_resolution_level()
        .all_channels()
        .first_valid_layer()
        .all_attributes()
        .from_file(path)
        .map_err(|e| error(format!("{e}; expected an OpenEXR file")))?;
    let layer = image.layer_data;
    let (width, height) = (layer.size.width(), layer.size.height());
    let find = |wanted: &str| {
        layer.channel_data.list.iter().find(|channel| {
            let name = channel.name.to_string();
            let short = name.rsplit('.').next().unwrap_or(&name).to_string();
            short.eq_ignore_ascii_case(wanted)
        })
    };
    let channels = match (find("R"), find("G"), find("B"), find("Y")) {
        (Some(r), Some(g), Some(b), _) => [r, g, b],
        (_, _, _, Some(y)) => [y, y, y],
        _ => {
            return Err(error(
                "no R, G, B (or Y) channels: expected an RGB or luminance image".into(),
            ))
        }
    };
    let samples: Vec<Vec<f32>> = channels
        .iter()
        .map(|channel| channel.sample_data.values_as_f32().collect())
        .collect();
    let pixels = (0..width * height)
        .map(|i| Vec3::new(samples[0][i], samples[1][i], samples[2][i]))
        .collect();
    Ok(LinearImage {
        width: width as u32,
        height: height as u32,
        pixels,
    })
}

/// Width and height of an EXR file's first layer, from its header alone.
pub fn exr_dimensions(path: &Path) -> LibResult<(u32, u32)> {
    let meta = read_headers(path)?;
    let header = meta.headers.first().ok_or_else(|| Error::ImageDecode {
        path: path.to_path_buf(),
        message: "the file has no layers: expected an OpenEXR image".into(),
    })?;
    let size = header.layer_size;
    Ok((size.width() as u32, size.height() as u32))
}

/// Every layer of an EXR file with all channels and attributes: what the map files are read
/// with. `expected` names the file kind for the message on failure.
pub fn read_layered_exr(
    path: &Path,
    expected: &str,
) -> LibResult<Image<Layers<AnyChannels<FlatSamples>>>> {
    check_exr_fits(path).map_err(|e| match e {
        Error::ImageDecode { path, message } => Error::MapFile {
            path,
            message: format!("{message}; expected {expected}"),
        },
        other => other,
    })?;
    read()
        .no_deep_data()
        .largest_resolution_level()
        .all_channels()
        .all_layers()
        .all_attributes()
        .from_file(path)
        .map_err(|e| Error::MapFile {
            path: path.to_path_buf(),
            message: format!("{e}; expected {expected}"),
        })
}

/// The layer called `name`, if the file has one.
pub fn named_layer<'a>(
    image: &'a Image<Layers<AnyChannels<FlatSamples>>>,
    name: &str,
) -> Option<&'a Layer<AnyChannels<FlatSamples>>> {
    image.layer_data.iter().find(|layer| {
        layer
            .attributes
            .layer_name
            .as_ref()
            .map(|n| n.to_string())
            .as_deref()
            == Some(name)
    })
}

/// The first text attribute called `name` on any layer.
pub fn text_attribute(
    image: &Image<Layers<AnyChannels<FlatSamples>>>,
    name: &str,
) -> Option<String> {
    image.layer_data.iter().find_map(
        |layer| match layer.attributes.other.get(&Text::from(name)) {
            Some(AttributeValue::Text(text)) => Some(text.to_string()),
            _ => None,
        },
    )
}

/// Writes a multi-layer EXR, atomically: one layer per (name, [R, G, B] samples), ZIP
/// compressed, and `metadata` as JSON in a text attribute called `attribute` on the first layer.
/// The shading map and the compressed map files are both written through this.
pub fn write_layered_exr(
    path: &Path,
    size: (usize, usize),
    attribute: &str,
    metadata: &impl serde::Serialize,
    layers: Vec<(String, [FlatSamples; 3])>,
) -> LibResult<()> {
    super::output_path::check_extension(path, &["exr"])?;
    let error = |message: String| Error::Write {
        path: path.to_path_buf(),
        message,
    };
    // The last guard of "every output is finite": earlier checks refuse the inputs that would
    // overflow, with the range that works; this one makes sure no file says otherwise.
    for (name, channels) in &layers {
        for (channel, samples) in ["R", "G", "B"].iter().zip(channels) {
            let finite = match samples {
                FlatSamples::F16(values) => values.iter().all(|v| v.is_finite()),
                FlatSamples::F32(values) => values.iter().all(|v| v.is_finite()),
                FlatSamples::U32(_) => true,
            };
            if !finite {
                return Err(error(format!(
                    "layer {name} channel {channel} holds a non-finite value: refusing to write \
                     it (expected finite samples within the precision's range)"
                )));
            }
        }
    }
    let json = serde_json::to_string(metadata).map_err(|e| error(e.to_string()))?;
    let text = Text::new_or_none(&json)
        .ok_or_else(|| error("the metadata holds characters EXR text cannot store".into()))?;
    let layers: Vec<Layer<AnyChannels<FlatSamples>>> = layers
        .into_iter()
        .enumerate()
        .map(|(index, (name, [r, g, b]))| {
            let mut attributes = LayerAttributes::named(name.as_str());
            if index == 0 {
                attributes
                    .other
                    .insert(Text::from(attribute), AttributeValue::Text(text.clone()));
            }
            let channels: SmallVec<[AnyChannel<FlatSamples>; 4]> = [
                AnyChannel::new("R", r),
                AnyChannel::new("G", g),
                AnyChannel::new("B", b),
            ]
            .into_iter()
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
        let file = std::fs::File::create(temporary).map_err(|e| e.to_string())?;
        super::exr_zip::write_zip16(file, &image)
    })
}

/// Writes a linear RGB image as a 32-bit float EXR, atomically.
pub fn write_exr_rgb(path: &Path, image: &LinearImage) -> LibResult<()> {
    super::output_path::check_extension(path, &["exr"])?;
    image.check_finite(
        &format!("the image for {}", path.display()),
        "refusing to write it",
    )?;
    let pixels = &image.pixels;
    let width = image.width as usize;
    write_atomically(path, |temporary| {
        let channels = SpecificChannels::rgb(|position: Vec2<usize>| {
            let p = pixels[position.y() * width + position.x()];
            (p.x, p.y, p.z)
        });
        Image::from_channels((image.width as usize, image.height as usize), channels)
            .write()
            .to_file(temporary)
            .map_err(|e| e.to_string())
    })
}

/// Refuses the fields of a file's JSON metadata that no part of it took (`unknown`, a
/// flattened map's leftovers), naming them: a field this version does not know is not data
/// to render from on trust.
pub fn refuse_unknown_fields(
    unknown: &std::collections::BTreeMap<String, serde_json::Value>,
) -> std::result::Result<(), String> {
    if unknown.is_empty() {
        return Ok(());
    }
    let names: Vec<&str> = unknown.keys().map(String::as_str).take(5).collect();
    Err(format!(
        "its metadata holds {} field(s) this version does not know ({}): expected only the \
         fields shadingmap writes (a file from a newer version, or edited by hand?)",
        unknown.len(),
        names.join(", ")
    ))
}
