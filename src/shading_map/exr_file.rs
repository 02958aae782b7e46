//! The shading map's file: one OpenEXR file, a layer per slice (`slice_00`, `slice_01`, ...,
//! channels R, G, B in half or float) and the metadata as JSON in a `shadingmap` attribute.
//! A map per sector of light azimuth (beyond the paper, `super::sectors`) is one file too: a
//! layer per sector and slice (`sector_00_slice_00`, ...), the sector centres in the metadata
//! as `azimuth_sectors_deg`. A file of one sector is the paper's map, byte for byte.

use std::path::Path;

use exr::prelude::*;
use glam::Vec3;

use super::map::{ShadingMap, ShadingMapMetadata};
use super::sectors::{AsSectors, AzimuthSectors};
use crate::error::{Error, Result as LibResult};
use crate::io::exr_image::{named_layer, read_layered_exr, text_attribute, write_layered_exr};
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

/// The metadata as the file holds it: the map's, and for a file of several sectors their
/// centres (absent, and so empty, in files of one sector and in files written before sectors).
#[derive(serde::Serialize, serde::Deserialize)]
struct FileMetadata {
    #[serde(flatten)]
    map: ShadingMapMetadata,
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    azimuth_sectors_deg: Vec<f32>,
    /// What neither took: refused by name (a field this version does not know is not data
    /// to render from on trust).
    #[serde(flatten, skip_serializing)]
    unknown: std::collections::BTreeMap<String, serde_json::Value>,
}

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

/// Writes a material of full shading maps atomically, in one file: a lone map (or one sector)
/// as the paper's map, several sectors of light azimuth with their layers prefixed and their
/// centres recorded. Every sector is stored at one precision: float where any sector needs it.
pub fn write_shading_map(
    path: &Path,
    material: &impl AsSectors<ShadingMap>,
    precision: SamplePrecision,
) -> LibResult<()> {
    let maps = material.sector_maps();
    let one = maps.len() == 1;
    let precision = sectors_precision(maps, precision);
    let layers = maps
        .iter()
        .enumerate()
        .flat_map(|(sector, map)| {
            slice_layers(map, precision, |slice| layer_name(one, sector, slice))
        })
        .collect();
    let metadata = FileMetadata {
        map: maps[0].metadata.clone(),
        azimuth_sectors_deg: material.recorded_centres_deg(),
        unknown: Default::default(),
    };
    write_layered_exr(
        path,
        (maps[0].width() as usize, maps[0].height() as usize),
        METADATA_ATTRIBUTE,
        &metadata,
        layers,
    )
}

/// The precision every sector is stored at: float where any sector needs it.
fn sectors_precision(maps: &[ShadingMap], precision: SamplePrecision) -> SamplePrecision {
    maps.iter()
        .map(|map| stored_precision(map, precision))
        .max_by_key(|stored| *stored == SamplePrecision::Float)
        .unwrap_or(precision)
}

/// A slice's layer: `slice_NN` in a file of one sector, `sector_SS_slice_NN` otherwise.
fn layer_name(one: bool, sector: usize, slice: usize) -> String {
    if one {
        slice_layer_name(slice)
    } else {
        sector_layer_name(sector, slice)
    }
}

/// A map's slices as EXR layers named by `name(slice)`.
fn slice_layers(
    map: &ShadingMap,
    precision: SamplePrecision,
    name: impl Fn(usize) -> String + Sync,
) -> Vec<(String, [FlatSamples; 3])> {
    gathered_layers(map, None, precision, name)
}

/// [`slice_layers`] of the map `source` gathers from `map` (output texel -> `map`'s texel), or
/// of `map` itself: the samples at the file's precision are all that is held. Slices are
/// gathered in parallel (a 2048x2048 tile of 8 slices is 100 million samples).
fn gathered_layers(
    map: &ShadingMap,
    source: Option<&[u32]>,
    precision: SamplePrecision,
    name: impl Fn(usize) -> String + Sync,
) -> Vec<(String, [FlatSamples; 3])> {
    use rayon::prelude::*;
    map.slices
        .par_iter()
        .enumerate()
        .map(|(index, slice)| {
            let channels = match precision {
                SamplePrecision::Half => {
                    gathered_channels(slice, source, f16::from_f32).map(FlatSamples::F16)
                }
                SamplePrecision::Float => {
                    gathered_channels(slice, source, |v| v).map(FlatSamples::F32)
                }
            };
            (name(index), channels)
        })
        .collect()
}

/// The red, green and blue samples of `slice` gathered through `source` (or all of them in
/// order), each made a sample by `sample`: one pass over the texels.
fn gathered_channels<T>(
    slice: &LinearImage,
    source: Option<&[u32]>,
    sample: impl Fn(f32) -> T,
) -> [Vec<T>; 3] {
    let count = source.map_or(slice.pixels.len(), <[u32]>::len);
    let [mut red, mut green, mut blue] = [(); 3].map(|_| Vec::with_capacity(count));
    let mut push = |p: Vec3| {
        red.push(sample(p.x));
        green.push(sample(p.y));
        blue.push(sample(p.z));
    };
    match source {
        Some(source) => source.iter().for_each(|&s| push(slice.pixels[s as usize])),
        None => slice.pixels.iter().for_each(|&p| push(p)),
    }
    [red, green, blue]
}

/// The precision [`write_gathered_map`] stores `material` at when `precision` is asked for
/// (float where any sector needs it), and the bytes of the samples it makes for a
/// `width` x `height` output: what to check against memory before planning one.
pub fn gathered_file_bytes(
    material: &impl AsSectors<ShadingMap>,
    (width, height): (u32, u32),
    precision: SamplePrecision,
) -> (SamplePrecision, u64) {
    let maps = material.sector_maps();
    let precision = sectors_precision(maps, precision);
    let sample_bytes = match precision {
        SamplePrecision::Half => 2,
        SamplePrecision::Float => 4,
    };
    let layers = maps.len() * maps[0].slice_count() * 3;
    let bytes = crate::memory_budget::grid_bytes(width, height, layers, sample_bytes);
    (precision, bytes)
}

/// Writes, atomically, the maps that `source` gathers from `material` (output texel, row-major
/// in `width` x `height` -> exemplar texel, as a synthesis plans them) without holding them:
/// only the file's samples, half floats where the maps are half, are made. The file is what
/// [`write_shading_map`] writes of the gathered maps.
pub fn write_gathered_map(
    path: &Path,
    material: &impl AsSectors<ShadingMap>,
    source: &[u32],
    (width, height): (u32, u32),
    precision: SamplePrecision,
) -> LibResult<()> {
    let maps = material.sector_maps();
    let texels = maps[0].slices[0].pixels.len();
    if source.len() != width as usize * height as usize
        || source.iter().any(|&s| s as usize >= texels)
    {
        return Err(Error::parameter(
            "gathered map",
            format!("{} indices for {width}x{height}", source.len()),
            format!("one index per output texel, each below the exemplar's {texels} texels"),
        ));
    }
    // The gathered values are the exemplar's, so the exemplar decides the precision.
    let (precision, bytes) = gathered_file_bytes(material, (width, height), precision);
    crate::memory_budget::check_fits(
        format_args!("writing a {width}x{height} map to {}", path.display()),
        bytes,
    )?;
    let one = maps.len() == 1;
    let layers = maps
        .iter()
        .enumerate()
        .flat_map(|(sector, map)| {
            gathered_layers(map, Some(source), precision, |slice| {
                layer_name(one, sector, slice)
            })
        })
        .collect();
    let metadata = FileMetadata {
        map: maps[0].metadata.clone(),
        azimuth_sectors_deg: material.recorded_centres_deg(),
        unknown: Default::default(),
    };
    write_layered_exr(
        path,
        (width as usize, height as usize),
        METADATA_ATTRIBUTE,
        &metadata,
        layers,
    )
}

fn sector_layer_name(sector: usize, slice: usize) -> String {
    format!("sector_{sector:02}_{}", slice_layer_name(slice))
}

fn slice_layer_name(index: usize) -> String {
    format!("slice_{index:02}")
}

/// Reads a file written by [`write_shading_map`] (one map is one sector), checking that it is
/// complete and that every sample is finite and non-negative.
pub fn read_shading_map(path: &Path) -> LibResult<AzimuthSectors> {
    let error = |message: String| Error::MapFile {
        path: path.to_path_buf(),
        message,
    };
    let image = read_layered_exr(path, "a shading-map EXR")?;
    let metadata_text = text_attribute(&image, METADATA_ATTRIBUTE).ok_or_else(|| {
        if text_attribute(&image, crate::compress::file::COMPRESSED_ATTRIBUTE).is_some() {
            error(
                "it is a compressed map (written by `shadingmap compress`): expected a full \
                 shading map (`shading_map.exr`, written by `shadingmap build`)"
                    .into(),
            )
        } else {
            error("no shadingmap metadata: expected a file written by `shadingmap build`".into())
        }
    })?;
    let FileMetadata {
        map: metadata,
        azimuth_sectors_deg,
        unknown,
    } = serde_json::from_str(&metadata_text)
        .map_err(|e| error(format!("corrupt metadata: {e}")))?;
    crate::io::exr_image::refuse_unknown_fields(&unknown).map_err(error)?;
    metadata
        .check()
        .map_err(|message| error(format!("metadata disagrees with itself: {message}")))?;
    let slice_count = metadata.slice_radiances.len();
    let sector_count = azimuth_sectors_deg.len().max(1);
    let max_sectors = super::sectors::MAX_SECTORS;
    if sector_count > max_sectors {
        return Err(error(format!(
            "its metadata names {sector_count} azimuth sectors: expected 1 to {max_sectors}"
        )));
    }
    let (prefix, kind) = if azimuth_sectors_deg.is_empty() {
        ("slice_", "slice layers")
    } else {
        ("sector_", "sector slice layers")
    };
    let layers_found = image
        .layer_data
        .iter()
        .filter(|layer| {
            layer
                .attributes
                .layer_name
                .as_ref()
                .is_some_and(|n| n.to_string().starts_with(prefix))
        })
        .count();
    if layers_found != slice_count * sector_count {
        return Err(error(format!(
            "the file holds {layers_found} {kind} but its metadata names {slice_count} slices \
             in {sector_count} sector(s)"
        )));
    }
    let mut maps = Vec::with_capacity(sector_count);
    for sector in 0..sector_count {
        let name = |slice: usize| layer_name(azimuth_sectors_deg.is_empty(), sector, slice);
        let slices = read_slices(&image, path, slice_count, name)?;
        maps.push(ShadingMap {
            slices,
            metadata: metadata.clone(),
        });
    }
    AzimuthSectors::from_file(azimuth_sectors_deg, maps)
        .map_err(|e| error(format!("its sectors disagree: {e}")))
}

/// The `count` layers named `name(0)`, `name(1)`, ... as slices of one size.
fn read_slices(
    image: &Image<Layers<AnyChannels<FlatSamples>>>,
    path: &Path,
    count: usize,
    name: impl Fn(usize) -> String,
) -> LibResult<Vec<LinearImage>> {
    let error = |message: String| Error::MapFile {
        path: path.to_path_buf(),
        message,
    };
    let mut slices = Vec::with_capacity(count);
    for index in 0..count {
        let name = name(index);
        let layer = named_layer(image, &name).ok_or_else(|| {
            error(format!(
                "layer {name} is missing: the metadata names {count} slices"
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
            return Err(error(format!(
                "layer {name} differs in size from {}'s first slice",
                if name.starts_with("sector_") {
                    "its sector"
                } else {
                    "the map"
                }
            )));
        }
        slices.push(slice);
    }
    Ok(slices)
}
