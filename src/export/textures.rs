//! The shading map and its compressed parameters as KTX2 textures (paper section 4's real-time
//! layout): the map as one 2D texture array, a layer per slice, each with its own full mip
//! chain; the parameters as an array with a layer per parameter, in their precision's format.
//! What a shader needs to read them (slice radiances, a_max, rho, the model, the planes' scales
//! and offsets) travels in the key/value data under the key `shadingmap`, as JSON.

use half::f16;
use ktx2::Format;
use rayon::prelude::*;
use serde::Serialize;

use super::block_compression::{encode_level, BlockFormat, BLOCK_BYTES};
use super::ktx2_file::Ktx2Texture;
use super::mip_chain::mip_chain;
use crate::color::encode_srgb_u8;
use crate::compress::{CompressedMap, CompressedMetadata, Precision};
use crate::error::{Error, Result};
use crate::linear_image::LinearImage;
use crate::shading_map::ShadingMap;

/// How the map's texels are stored (`export --gpu-format`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum MapEncoding {
    /// RGBA16F, linear radiance as the map holds it (8 bytes a texel).
    HalfFloat,
    /// RGBA8 UNORM, radiance divided by `radiance_scale`, linear (4 bytes a texel).
    Linear8,
    /// RGBA8 sRGB, radiance divided by `radiance_scale` (so an HDR map does not clip), then
    /// sRGB-encoded: what a GPU decodes back to linear when it samples (4 bytes a texel).
    Srgb8,
    /// BC6H unsigned float, linear radiance (1 byte a texel): desktop engines' HDR format.
    Bc6h,
    /// BC7 sRGB, radiance divided by `radiance_scale` (1 byte a texel).
    Bc7,
}

impl MapEncoding {
    /// Every encoding, by its command-line name.
    pub const ALL: [(&'static str, MapEncoding); 5] = [
        ("rgba16f", MapEncoding::HalfFloat),
        ("rgba8", MapEncoding::Linear8),
        ("rgba8-srgb", MapEncoding::Srgb8),
        ("bc6h", MapEncoding::Bc6h),
        ("bc7", MapEncoding::Bc7),
    ];

    /// The name `export --gpu-format` takes.
    pub fn name(self) -> &'static str {
        MapEncoding::ALL
            .iter()
            .find(|(_, encoding)| *encoding == self)
            .map(|(name, _)| *name)
            .expect("every encoding is listed")
    }

    /// Whether the texels are radiance divided by `radiance_scale` (the 8-bit formats).
    pub fn is_scaled(self) -> bool {
        matches!(self, Self::Linear8 | Self::Srgb8 | Self::Bc7)
    }

    /// The KTX2 (Vulkan) format, its bytes per texel or block, and its block's side.
    fn layout(self) -> (Format, usize, u32) {
        match self {
            Self::HalfFloat => (Format::R16G16B16A16_SFLOAT, 8, 1),
            Self::Linear8 => (Format::R8G8B8A8_UNORM, 4, 1),
            Self::Srgb8 => (Format::R8G8B8A8_SRGB, 4, 1),
            Self::Bc6h => (Format::BC6H_UFLOAT_BLOCK, BLOCK_BYTES, 4),
            Self::Bc7 => (Format::BC7_SRGB_BLOCK, BLOCK_BYTES, 4),
        }
    }

    /// In words, for the manifest.
    pub fn describe(self) -> &'static str {
        match self {
            Self::HalfFloat => "RGBA16F linear radiance",
            Self::Linear8 => "RGBA8 UNORM, linear radiance / radiance_scale",
            Self::Srgb8 => "RGBA8 sRGB, radiance / radiance_scale",
            Self::Bc6h => "BC6H unsigned float, linear radiance",
            Self::Bc7 => "BC7 sRGB, radiance / radiance_scale",
        }
    }
}

impl std::str::FromStr for MapEncoding {
    type Err = Error;
    fn from_str(text: &str) -> Result<Self> {
        MapEncoding::ALL
            .iter()
            .find(|(name, _)| *name == text.trim())
            .map(|(_, encoding)| *encoding)
            .ok_or_else(|| {
                Error::parameter(
                    "GPU format",
                    text,
                    "rgba16f, rgba8, rgba8-srgb, bc6h or bc7",
                )
            })
    }
}

/// The key/value entry `shadingmap` of a map texture.
#[derive(Debug, Clone, Serialize)]
pub struct MapTextureRecord {
    pub encoding: MapEncoding,
    pub slice_count: usize,
    /// r_i of Eq. 1, layer by layer: layer i holds slice i.
    pub slice_radiances: Vec<f64>,
    pub a_max: f64,
    pub rho: f32,
    /// Multiply a sampled texel by this to get radiance (1 for RGBA16F).
    pub radiance_scale: f32,
}

/// The key/value entry `shadingmap` of a parameter texture.
#[derive(Debug, Clone, Serialize)]
pub struct ParameterTextureRecord {
    /// Layer p holds parameter p of R, G and B; a plane's value is offset + scale * stored,
    /// where stored is the texel as its format holds it (for 8-bit, the code 0..255: a shader
    /// sampling UNORM reads code / 255).
    pub layout: &'static str,
    #[serde(flatten)]
    pub metadata: CompressedMetadata,
}

/// The key/value entry as JSON text.
fn record_bytes(record: &impl Serialize) -> Vec<u8> {
    let mut bytes = serde_json::to_vec(record).expect("plain data serializes");
    bytes.push(0);
    bytes
}

/// The largest channel value of the map: what RGBA8 divides by, at least 1.
pub fn radiance_scale(map: &ShadingMap) -> f32 {
    map.slices
        .iter()
        .flat_map(|slice| slice.pixels.iter())
        .map(|p| p.max_element())
        .fold(1.0f32, f32::max)
}

/// What the map's texels are divided by in `encoding` (1 where they are radiance).
pub fn radiance_scale_of(map: &ShadingMap, encoding: MapEncoding) -> f32 {
    if encoding.is_scaled() {
        radiance_scale(map)
    } else {
        1.0
    }
}

/// The map as a texture array with a full mip chain per slice.
pub fn map_texture(map: &ShadingMap, encoding: MapEncoding) -> Result<Ktx2Texture> {
    let scale = radiance_scale_of(map, encoding);
    if matches!(encoding, MapEncoding::HalfFloat | MapEncoding::Bc6h) {
        if let Some(value) = map
            .slices
            .iter()
            .flat_map(|s| s.pixels.iter())
            .map(|p| p.max_element())
            .find(|v| *v > f16::MAX.to_f32())
        {
            return Err(Error::parameter(
                "KTX2 encoding",
                encoding.name(),
                format!("radiance up to {} (half floats stop at 65504): choose rgba8 or lower the exposure; found {value}", f16::MAX),
            ));
        }
    }
    let chains: Vec<Vec<LinearImage>> = map.slices.par_iter().map(mip_chain).collect();
    let level_count = chains[0].len();
    let (format, texel_bytes, block_side) = encoding.layout();
    let levels = (0..level_count)
        .map(|level| {
            let mut bytes = Vec::new();
            if let Some(block) = block_format(encoding) {
                for chain in &chains {
                    bytes.extend(encode_level(&chain[level], block, scale));
                }
                return bytes;
            }
            for chain in &chains {
                for pixel in &chain[level].pixels {
                    let rgba = [pixel.x, pixel.y, pixel.z];
                    match encoding {
                        MapEncoding::HalfFloat | MapEncoding::Bc6h => {
                            for value in rgba.into_iter().chain([1.0]) {
                                bytes.extend_from_slice(&f16::from_f32(value).to_le_bytes());
                            }
                        }
                        MapEncoding::Srgb8 | MapEncoding::Bc7 => {
                            bytes.extend(rgba.map(|value| encode_srgb_u8(value / scale)));
                            bytes.push(255);
                        }
                        MapEncoding::Linear8 => {
                            bytes.extend(rgba.map(|value| {
                                (value / scale * 255.0).round().clamp(0.0, 255.0) as u8
                            }));
                            bytes.push(255);
                        }
                    }
                }
            }
            bytes
        })
        .collect();
    let record = MapTextureRecord {
        encoding,
        slice_count: map.slice_count(),
        slice_radiances: map.metadata.slice_radiances.clone(),
        a_max: map.metadata.a_max,
        rho: map.metadata.rho,
        radiance_scale: scale,
    };
    Ok(Ktx2Texture {
        format,
        texel_bytes,
        block_side,
        width: map.width(),
        height: map.height(),
        layers: map.slice_count() as u32,
        levels,
        key_values: vec![("shadingmap".into(), record_bytes(&record))],
    })
}

/// The block format of a block-compressed encoding.
pub fn block_format(encoding: MapEncoding) -> Option<BlockFormat> {
    match encoding {
        MapEncoding::Bc6h => Some(BlockFormat::Bc6h),
        MapEncoding::Bc7 => Some(BlockFormat::Bc7Srgb),
        _ => None,
    }
}

/// The compressed map's parameters as a texture array (one level), a layer per parameter.
pub fn parameter_texture(compressed: &CompressedMap) -> Ktx2Texture {
    let metadata = &compressed.metadata;
    let parameters = metadata.model.parameters_per_channel();
    let (format, texel_bytes) = match metadata.precision {
        Precision::F32 => (Format::R32G32B32A32_SFLOAT, 16),
        Precision::F16 => (Format::R16G16B16A16_SFLOAT, 8),
        Precision::U8 => (Format::R8G8B8A8_UNORM, 4),
    };
    let texels = metadata.width as usize * metadata.height as usize;
    let mut bytes = Vec::with_capacity(texels * parameters * texel_bytes);
    for parameter in 0..parameters {
        let planes: Vec<(&Vec<f32>, _)> = (0..3)
            .map(|channel| {
                let plane = parameter * 3 + channel;
                (&compressed.planes[plane], metadata.plane_scales[plane])
            })
            .collect();
        for texel in 0..texels {
            let stored: Vec<f32> = planes
                .iter()
                .map(|(plane, scale)| (plane[texel] - scale.offset) / scale.scale)
                .collect();
            match metadata.precision {
                Precision::F32 => {
                    for value in stored.iter().copied().chain([1.0]) {
                        bytes.extend_from_slice(&value.to_le_bytes());
                    }
                }
                Precision::F16 => {
                    for value in stored.iter().copied().chain([1.0]) {
                        bytes.extend_from_slice(&f16::from_f32(value).to_le_bytes());
                    }
                }
                Precision::U8 => {
                    bytes.extend(stored.iter().map(|v| v.round().clamp(0.0, 255.0) as u8));
                    bytes.push(255);
                }
            }
        }
    }
    let record = ParameterTextureRecord {
        layout: "layer p: parameter p of R, G, B; value = offset + scale * stored",
        metadata: metadata.clone(),
    };
    Ktx2Texture {
        format,
        texel_bytes,
        block_side: 1,
        width: metadata.width,
        height: metadata.height,
        layers: parameters as u32,
        levels: vec![bytes],
        key_values: vec![("shadingmap".into(), record_bytes(&record))],
    }
}

/// Level 0 of slice `layer` of a map texture, decoded as a GPU samples it (radiance, times the
/// radiance scale where the encoding divides by it).
pub fn decode_map_layer(
    texture: &Ktx2Texture,
    encoding: MapEncoding,
    scale: f32,
    layer: usize,
) -> LinearImage {
    let (width, height) = (texture.width, texture.height);
    let layer_bytes = texture.level_bytes(0) / texture.layers.max(1) as usize;
    let bytes = &texture.levels[0][layer * layer_bytes..(layer + 1) * layer_bytes];
    if let Some(block) = block_format(encoding) {
        return super::block_compression::decode_level(bytes, (width, height), block, scale);
    }
    let mut image = LinearImage::new(width, height);
    for (pixel, texel) in image
        .pixels
        .iter_mut()
        .zip(bytes.chunks_exact(texture.texel_bytes))
    {
        *pixel = match encoding {
            MapEncoding::Srgb8 | MapEncoding::Bc7 => {
                glam::Vec3::new(
                    crate::color::decode_srgb_u8(texel[0]),
                    crate::color::decode_srgb_u8(texel[1]),
                    crate::color::decode_srgb_u8(texel[2]),
                ) * scale
            }
            MapEncoding::Linear8 => {
                glam::Vec3::new(texel[0] as f32, texel[1] as f32, texel[2] as f32) / 255.0 * scale
            }
            MapEncoding::HalfFloat | MapEncoding::Bc6h => {
                let half = |i: usize| f16::from_le_bytes([texel[i], texel[i + 1]]).to_f32();
                glam::Vec3::new(half(0), half(2), half(4))
            }
        };
    }
    image
}

/// The RMS error, as a share of a_max, that `texture` (the map in `encoding`) adds to the map's
/// slices at full resolution, over every texel and channel.
pub fn map_texture_error(map: &ShadingMap, texture: &Ktx2Texture, encoding: MapEncoding) -> f64 {
    let scale = radiance_scale_of(map, encoding);
    let (sum, count) = map
        .slices
        .par_iter()
        .enumerate()
        .map(|(layer, slice)| {
            let decoded = decode_map_layer(texture, encoding, scale, layer);
            let sum: f64 = slice
                .pixels
                .iter()
                .zip(&decoded.pixels)
                .map(|(a, b)| (*a - *b).as_dvec3().length_squared())
                .sum();
            (sum, slice.pixels.len() * 3)
        })
        .reduce(|| (0.0, 0), |a, b| (a.0 + b.0, a.1 + b.1));
    (sum / count.max(1) as f64).sqrt() / map.metadata.a_max
}
