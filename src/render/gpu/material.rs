//! Materials on the GPU: a full shading map as a 2D texture array of half floats, one layer per
//! slice with its own mip chain (so (s, t) is filtered and the r axis never is); compressed maps
//! in compressed.rs.

use wgpu::util::DeviceExt;

use super::context::GpuContext;
use super::mipmaps;
use super::renderer::{array_view, GpuRenderer};
use crate::compress::CompressionModel;
use crate::error::{Error, Result};
use crate::linear_image::LinearImage;
use crate::material::Material;
use crate::render::texture_memory;
use crate::shading_map::{AsSectors, ShadingMap, ShadingSource};

/// What a material's texels hold, and so which decoder its pipelines carry.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum MaterialKind {
    /// The slices themselves.
    FullMap,
    /// k r^K per channel (the paper's model and its free-k variant).
    Power,
    /// a + b r + c r^2 per channel.
    Quadratic,
    /// Weights of the map's PCA basis curves.
    Pca,
}

impl MaterialKind {
    /// The decoder a compressed model needs.
    pub fn of_model(model: CompressionModel) -> Self {
        match model {
            CompressionModel::Paper | CompressionModel::Power | CompressionModel::PowerFree => {
                MaterialKind::Power
            }
            CompressionModel::Quadratic => MaterialKind::Quadratic,
            CompressionModel::Pca { .. } => MaterialKind::Pca,
        }
    }
}

/// A shading map on the GPU: a full map's slices, or a compressed map's parameters.
pub struct GpuMaterial {
    pub kind: MaterialKind,
    /// Every mip level, for frames with mipmaps.
    pub(super) view: wgpu::TextureView,
    /// Level 0 only: a view with one level keeps software rasterizers on their fast path.
    pub(super) view_level0: wgpu::TextureView,
    pub(super) parameters: wgpu::TextureView,
    /// Parameters per channel of a compressed map (0 for a full map).
    pub(super) parameters_per_channel: usize,
    /// Width and height in texels.
    pub size: [u32; 2],
    /// The decoding table (preview.wgsl's `decoding`): per parameter layer and channel the
    /// scale and offset of value = stored * scale + offset, then the PCA basis.
    pub(super) decoding: wgpu::TextureView,
    /// Parameter layers of a compressed map, sectors x parameters per channel (0 for a full
    /// map).
    pub(super) parameter_layers: usize,
    /// Bytes of texture memory it takes.
    pub bytes: u64,
    pub(super) a_max: f32,
    pub(super) rho: f32,
    pub(super) slice_count: usize,
    /// Sectors of light azimuth (1: the paper's map) and the first one's centre in degrees;
    /// the sectors' slices or parameter layers follow one another in the arrays.
    pub(super) sector_count: usize,
    pub(super) first_sector_deg: f32,
}

/// Slices of one size as a 2D texture array of half floats, one layer per slice, in order.
fn upload_slices(context: &GpuContext, slices: &[&LinearImage]) -> wgpu::Texture {
    let (width, height) = (slices[0].width, slices[0].height);
    let size = wgpu::Extent3d {
        width,
        height,
        depth_or_array_layers: slices.len() as u32,
    };
    let mut texels = Vec::with_capacity(slices.len() * slices[0].pixels.len() * 4);
    for slice in slices {
        for p in &slice.pixels {
            texels.extend([p.x, p.y, p.z, 1.0].map(|c| half::f16::from_f32(c).to_bits()));
        }
    }
    let texture = context.device.create_texture(&wgpu::TextureDescriptor {
        label: Some("shading map"),
        size,
        mip_level_count: texture_memory::mip_level_count(width, height),
        sample_count: 1,
        dimension: wgpu::TextureDimension::D2,
        format: wgpu::TextureFormat::Rgba16Float,
        usage: wgpu::TextureUsages::TEXTURE_BINDING
            | wgpu::TextureUsages::COPY_DST
            | wgpu::TextureUsages::RENDER_ATTACHMENT,
        view_formats: &[],
    });
    context.queue.write_texture(
        wgpu::TexelCopyTextureInfo {
            texture: &texture,
            mip_level: 0,
            origin: wgpu::Origin3d::ZERO,
            aspect: wgpu::TextureAspect::All,
        },
        bytemuck::cast_slice(&texels),
        wgpu::TexelCopyBufferLayout {
            offset: 0,
            bytes_per_row: Some(width * 8),
            rows_per_image: Some(height),
        },
        size,
    );
    mipmaps::generate_mipmaps(context, &texture);
    texture
}

impl GpuRenderer {
    /// Uploads a material of any number of sectors, full or compressed.
    pub fn upload(&self, material: &Material) -> Result<GpuMaterial> {
        match material {
            Material::Full(sectors) => self.upload_full(sectors),
            Material::Compressed(sectors) => self.upload_compressed(sectors),
        }
    }

    /// Uploads full maps (a lone map is one sector) as one texture array of half floats, K x N
    /// layers, sector after sector; the shader blends the two sectors around the light.
    /// Refused where the device holds fewer layers in an array.
    pub fn upload_full(&self, material: &impl AsSectors<ShadingMap>) -> Result<GpuMaterial> {
        let maps = material.sector_maps();
        let slices: Vec<&LinearImage> = maps.iter().flat_map(|m| &m.slices).collect();
        let layers = slices.len();
        let most = self.context.device.limits().max_texture_array_layers as usize;
        if layers > most {
            return Err(Error::parameter(
                "azimuth sectors x slices",
                format!("{} x {} = {layers}", maps.len(), maps[0].slice_count()),
                format!("at most {most} texture layers, what this GPU holds in one array"),
            ));
        }
        self.upload_layers(
            &slices,
            &maps[0],
            MaterialKind::FullMap,
            (maps.len(), material.sector_centres_deg()[0]),
        )
    }

    /// `slices` (N per sector, sector after sector) with the scalars of `source`.
    fn upload_layers(
        &self,
        slices: &[&LinearImage],
        source: &dyn ShadingSource,
        kind: MaterialKind,
        (sector_count, first_sector_deg): (usize, f32),
    ) -> Result<GpuMaterial> {
        let (width, height) = (slices[0].width, slices[0].height);
        let texture = upload_slices(&self.context, slices);
        Ok(GpuMaterial {
            view: array_view(&texture),
            view_level0: texture.create_view(&wgpu::TextureViewDescriptor {
                dimension: Some(wgpu::TextureViewDimension::D2Array),
                mip_level_count: Some(1),
                ..Default::default()
            }),
            parameters: array_view(&self.parameter_layers(
                (1, 1, 1),
                wgpu::TextureFormat::Rgba32Float,
                &[0u8; 16],
            )),
            kind,
            parameters_per_channel: 0,
            size: [width, height],
            decoding: self.decoding_table(&[[0.0; 4]])?,
            parameter_layers: 0,
            bytes: texture_memory::full_map_bytes(width, height, slices.len()),
            a_max: source.a_max(),
            rho: source.rho(),
            slice_count: source.slice_count(),
            sector_count,
            first_sector_deg,
        })
    }

    /// The decoding table of `entries` as an Rgba32Float texture, texel i at
    /// (i % width, i / width), its width the widest this device allows: a map's scales and
    /// basis grow with its sectors and components, not with a constant of the shader.
    pub(super) fn decoding_table(&self, entries: &[[f32; 4]]) -> Result<wgpu::TextureView> {
        let largest = self.context.device.limits().max_texture_dimension_2d as usize;
        let width = entries.len().clamp(1, largest);
        let height = entries.len().div_ceil(width).max(1);
        if height > largest {
            return Err(Error::parameter(
                "compressed map on the GPU",
                format!("a decoding table of {} entries", entries.len()),
                format!(
                    "at most {} entries, a {largest}x{largest} table on this GPU",
                    largest * largest
                ),
            ));
        }
        let mut texels = entries.to_vec();
        texels.resize(width * height, [0.0; 4]);
        let texture = self.parameter_layers(
            (width as u32, height as u32, 1),
            wgpu::TextureFormat::Rgba32Float,
            bytemuck::cast_slice(&texels),
        );
        Ok(texture.create_view(&wgpu::TextureViewDescriptor::default()))
    }

    /// A texture array of `layers` layers of `width` x `height` texels of `format`, from
    /// `data` (layer-major, rows tightly packed): a compressed map's parameters, or (one layer)
    /// its decoding table.
    pub(super) fn parameter_layers(
        &self,
        (width, height, layers): (u32, u32, u32),
        format: wgpu::TextureFormat,
        data: &[u8],
    ) -> wgpu::Texture {
        self.context.device.create_texture_with_data(
            &self.context.queue,
            &wgpu::TextureDescriptor {
                label: Some("parameters"),
                size: wgpu::Extent3d {
                    width,
                    height,
                    depth_or_array_layers: layers,
                },
                mip_level_count: 1,
                sample_count: 1,
                dimension: wgpu::TextureDimension::D2,
                format,
                usage: wgpu::TextureUsages::TEXTURE_BINDING | wgpu::TextureUsages::COPY_DST,
                view_formats: &[],
            },
            wgpu::util::TextureDataOrder::LayerMajor,
            data,
        )
    }

    /// A 1x1 texture array standing in for the slices of a compressed material.
    pub(super) fn half_placeholder(&self) -> wgpu::Texture {
        self.context.device.create_texture_with_data(
            &self.context.queue,
            &wgpu::TextureDescriptor {
                label: Some("no slices"),
                size: wgpu::Extent3d {
                    width: 1,
                    height: 1,
                    depth_or_array_layers: 2,
                },
                mip_level_count: 1,
                sample_count: 1,
                dimension: wgpu::TextureDimension::D2,
                format: wgpu::TextureFormat::Rgba16Float,
                usage: wgpu::TextureUsages::TEXTURE_BINDING | wgpu::TextureUsages::COPY_DST,
                view_formats: &[],
            },
            wgpu::util::TextureDataOrder::LayerMajor,
            &[0u8; 16],
        )
    }
}
