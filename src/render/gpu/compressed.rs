//! Compressed maps on the GPU (paper section 5, rendered): each model's parameter planes as a
//! texture array, one layer per parameter with the colour channels in RGB, in the format of the
//! map's precision: f32 as Rgba32Float, f16 as Rgba16Float (the plane's power-of-two scale
//! undone in the shader), u8 as Rgba8Unorm codes (offset + scale * code in the shader). The
//! stored values are the file's own codes, so the GPU decodes exactly what the CPU decodes.

use half::f16;

use super::material::{GpuMaterial, MaterialKind};
use super::renderer::{array_view, GpuRenderer};
use super::uniforms::{BASIS_VECTORS, MAX_PARAMETERS};
use crate::compress::quantize::stored_code;
use crate::compress::{CompressedMap, Precision};
use crate::error::{Error, Result};
use crate::render::texture_memory::compressed_map_bytes;

impl GpuRenderer {
    /// Uploads a compressed map, decoded in the shader.
    pub fn upload_compressed(&self, map: &CompressedMap) -> Result<GpuMaterial> {
        let metadata = &map.metadata;
        let per_channel = metadata.model.parameters_per_channel();
        let basis_values = metadata.basis.len() * metadata.slice_count;
        if basis_values > BASIS_VECTORS * 4 || per_channel > MAX_PARAMETERS {
            return Err(Error::parameter(
                "compressed map on the GPU",
                format!(
                    "{per_channel} parameters per channel, a basis of {} components of {} slices",
                    metadata.basis.len(),
                    metadata.slice_count
                ),
                format!(
                    "at most {MAX_PARAMETERS} parameters and {} basis values",
                    BASIS_VECTORS * 4
                ),
            ));
        }
        let precision = metadata.precision;
        // Four channels of parameter_texel_bytes(precision) in all.
        let format = match precision {
            Precision::F32 => wgpu::TextureFormat::Rgba32Float,
            Precision::F16 => wgpu::TextureFormat::Rgba16Float,
            Precision::U8 => wgpu::TextureFormat::Rgba8Unorm,
        };
        let texels = map.texel_count();
        let mut parameter_scale = [[0.0f32; 4]; MAX_PARAMETERS];
        let mut parameter_offset = [[0.0f32; 4]; MAX_PARAMETERS];
        let bytes = compressed_map_bytes(metadata.width, metadata.height, per_channel, precision);
        let mut data = Vec::with_capacity(bytes as usize);
        for parameter in 0..per_channel {
            let planes: Vec<_> = (0..3).map(|c| parameter * 3 + c).collect();
            for (channel, &plane) in planes.iter().enumerate() {
                let scale = metadata.plane_scales[plane];
                let (factor, offset) = match precision {
                    Precision::F32 => (1.0, 0.0),
                    Precision::F16 => (scale.scale, 0.0),
                    // Unorm reads code / 255.
                    Precision::U8 => (scale.scale * 255.0, scale.offset),
                };
                parameter_scale[parameter][channel] = factor;
                parameter_offset[parameter][channel] = offset;
            }
            for texel in 0..texels {
                for &plane in &planes {
                    let scale = metadata.plane_scales[plane];
                    let code = stored_code(map.planes[plane][texel], scale, precision);
                    push_code(&mut data, code, precision);
                }
                push_code(&mut data, 0.0, precision);
            }
        }
        let mut basis = [[0.0f32; 4]; BASIS_VECTORS];
        for (index, value) in metadata.basis.iter().flatten().enumerate() {
            basis[index / 4][index % 4] = *value;
        }
        debug_assert_eq!(data.len() as u64, bytes);
        let parameters = self.parameter_layers(
            (metadata.width, metadata.height, per_channel as u32),
            format,
            &data,
        );
        let placeholder = self.half_placeholder();
        Ok(GpuMaterial {
            view: array_view(&placeholder),
            view_level0: array_view(&placeholder),
            parameters: array_view(&parameters),
            kind: MaterialKind::of_model(metadata.model),
            parameters_per_channel: per_channel,
            size: [metadata.width, metadata.height],
            basis,
            parameter_scale,
            parameter_offset,
            bytes,
            a_max: metadata.a_max as f32,
            rho: metadata.rho,
            slice_count: metadata.slice_count,
            sector_count: 1,
            first_sector_deg: 0.0,
        })
    }
}

/// One stored code in the layer format of `precision`.
fn push_code(data: &mut Vec<u8>, code: f32, precision: Precision) {
    match precision {
        Precision::F32 => data.extend_from_slice(&code.to_le_bytes()),
        Precision::F16 => data.extend_from_slice(&f16::from_f32(code).to_bits().to_le_bytes()),
        Precision::U8 => data.push(code as u8),
    }
}
