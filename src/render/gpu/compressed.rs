//! Compressed maps on the GPU (paper section 5, rendered): each model's parameter planes as a
//! texture array, one layer per parameter with the colour channels in RGB, in the format of the
//! map's precision: f32 as Rgba32Float, f16 as Rgba16Float (the plane's power-of-two scale
//! undone in the shader), u8 as Rgba8Unorm codes (offset + scale * code in the shader). The
//! stored values are the file's own codes, so the GPU decodes exactly what the CPU decodes.
//! Compressed maps per sector of light azimuth put every sector's layers in one array. The
//! per-layer scales and offsets and the PCA basis go in a decoding table, a texture as large as
//! the material needs (up to what the adapter allows), not in arrays of the uniforms.

use half::f16;

use super::material::{GpuMaterial, MaterialKind};
use super::renderer::{array_view, GpuRenderer};
use crate::compress::quantize::stored_code;
use crate::compress::{CompressedMap, Precision};
use crate::error::{Error, Result};
use crate::render::texture_memory::compressed_map_bytes;
use crate::shading_map::AsSectors;

impl GpuRenderer {
    /// Uploads a compressed material (a lone map is one sector), decoded in the shader: every
    /// sector's parameter layers in one array, sector after sector, each decoded with its own
    /// scales (and PCA basis), as the CPU decodes each sector.
    pub fn upload_compressed(
        &self,
        material: &impl AsSectors<CompressedMap>,
    ) -> Result<GpuMaterial> {
        let maps: Vec<&CompressedMap> = material.sector_maps().iter().collect();
        self.upload_compressed_maps(&maps, material.sector_centres_deg()[0])
    }

    /// Maps of one size, model and precision (one, or one per sector).
    fn upload_compressed_maps(
        &self,
        maps: &[&CompressedMap],
        first_sector_deg: f32,
    ) -> Result<GpuMaterial> {
        let metadata = &maps[0].metadata;
        let per_channel = metadata.model.parameters_per_channel();
        let layers = per_channel * maps.len();
        let most = self.context.device.limits().max_texture_array_layers as usize;
        if layers > most {
            return Err(Error::parameter(
                "compressed map on the GPU",
                format!(
                    "{} sector(s) of {per_channel} parameters per channel, {layers} layers",
                    maps.len()
                ),
                format!("at most {most} parameter layers, what this GPU holds in one array"),
            ));
        }
        let precision = metadata.precision;
        // Four channels of parameter_texel_bytes(precision) in all.
        let format = match precision {
            Precision::F32 => wgpu::TextureFormat::Rgba32Float,
            Precision::F16 => wgpu::TextureFormat::Rgba16Float,
            Precision::U8 => wgpu::TextureFormat::Rgba8Unorm,
        };
        let texels = maps[0].texel_count();
        let mut parameter_scale = vec![[0.0f32; 4]; layers];
        let mut parameter_offset = vec![[0.0f32; 4]; layers];
        let bytes = maps.len() as u64
            * compressed_map_bytes(metadata.width, metadata.height, per_channel, precision);
        let mut data = Vec::with_capacity(bytes as usize);
        let mut basis: Vec<f32> = Vec::new();
        for (sector, map) in maps.iter().enumerate() {
            let metadata = &map.metadata;
            for parameter in 0..per_channel {
                let layer = sector * per_channel + parameter;
                let planes: Vec<_> = (0..3).map(|c| parameter * 3 + c).collect();
                for (channel, &plane) in planes.iter().enumerate() {
                    let scale = metadata.plane_scales[plane];
                    let (factor, offset) = match precision {
                        Precision::F32 => (1.0, 0.0),
                        Precision::F16 => (scale.scale, 0.0),
                        // Unorm reads code / 255.
                        Precision::U8 => (scale.scale * 255.0, scale.offset),
                    };
                    parameter_scale[layer][channel] = factor;
                    parameter_offset[layer][channel] = offset;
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
            basis.extend(metadata.basis.iter().flatten());
        }
        debug_assert_eq!(data.len() as u64, bytes);
        let parameters = self.parameter_layers(
            (metadata.width, metadata.height, layers as u32),
            format,
            &data,
        );
        // Scales, offsets, then the basis four to a texel: the table preview.wgsl reads.
        let mut decoding = parameter_scale;
        decoding.extend(parameter_offset);
        decoding.extend(basis.chunks(4).map(|chunk| {
            let mut texel = [0.0f32; 4];
            texel[..chunk.len()].copy_from_slice(chunk);
            texel
        }));
        let placeholder = self.half_placeholder();
        Ok(GpuMaterial {
            view: array_view(&placeholder),
            view_level0: array_view(&placeholder),
            parameters: array_view(&parameters),
            kind: MaterialKind::of_model(metadata.model),
            parameters_per_channel: per_channel,
            size: [metadata.width, metadata.height],
            decoding: self.decoding_table(&decoding)?,
            parameter_layers: layers,
            bytes,
            a_max: metadata.a_max as f32,
            rho: metadata.rho,
            slice_count: metadata.slice_count,
            sector_count: maps.len(),
            first_sector_deg,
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
