//! The real-time preview on wgpu (paper section 4.1, with what old hardware could not do): the
//! shading map is a 2D texture array, one layer per slice, sampled bilinearly in (s, t) with the
//! two layers around r blended in the shader, so the r axis is never filtered across. This
//! module renders headless into an offscreen texture; `preview.wgsl` beside it holds the shader,
//! whose every function mirrors the CPU renderer's.

mod compressed;
pub mod mipmaps;
mod pipelines;

use glam::Vec3;
use wgpu::util::DeviceExt;

use crate::error::{Error, Result};
use crate::linear_image::LinearImage;
use crate::lookup::AboveMax;
use crate::material::Material;
use crate::render::camera::{sample_offsets, CameraFrame};
use crate::render::scene::{Light, RenderSettings};
use crate::render::texture_memory;
use crate::render::tone_map::{ToneCurve, ToneMapping};
use crate::shading_map::ShadingMap;
use crate::shading_map::ShadingSource;
pub use pipelines::Output;
use pipelines::{PipelineCache, PipelineKey};

/// The most lights the shader takes.
pub const MAX_LIGHTS: usize = 4;
/// The most samples per pixel the shader takes.
pub const MAX_SAMPLES: u32 = 64;

/// A device to render with, and what it is.
pub struct GpuContext {
    pub device: wgpu::Device,
    pub queue: wgpu::Queue,
    pub adapter: wgpu::AdapterInfo,
}

impl GpuContext {
    /// The best adapter there is, headless; `Ok(None)` where there is none.
    pub fn headless() -> Result<Option<Self>> {
        let instance =
            wgpu::Instance::new(wgpu::InstanceDescriptor::new_without_display_handle_from_env());
        let adapter =
            match pollster::block_on(instance.request_adapter(&wgpu::RequestAdapterOptions {
                power_preference: wgpu::PowerPreference::HighPerformance,
                force_fallback_adapter: false,
                compatible_surface: None,
                ..Default::default()
            })) {
                Ok(adapter) => adapter,
                Err(_) => return Ok(None),
            };
        let (device, queue) = pollster::block_on(adapter.request_device(&wgpu::DeviceDescriptor {
            label: Some("shadingmap"),
            required_limits: wgpu::Limits::downlevel_defaults().using_resolution(adapter.limits()),
            ..Default::default()
        }))
        .map_err(|e| Error::parameter("GPU device", e, "a device with the default limits"))?;
        Ok(Some(Self {
            device,
            queue,
            adapter: adapter.get_info(),
        }))
    }

    /// A texture's level 0 read back, rows tightly packed: for the offscreen frames, and for an
    /// editor's screenshots. Waits for the GPU.
    pub fn read_texture(&self, texture: &wgpu::Texture) -> Result<Vec<u8>> {
        let size = texture.size();
        let pixel_bytes = texture.format().block_copy_size(None).ok_or_else(|| {
            Error::parameter(
                "texture to read back",
                format!("{:?}", texture.format()),
                "a colour format",
            )
        })?;
        let (row_bytes, padded) = (
            size.width * pixel_bytes,
            padded_row(size.width * pixel_bytes),
        );
        let readback = self.device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("readback"),
            size: padded as u64 * size.height as u64,
            usage: wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let mut encoder = self
            .device
            .create_command_encoder(&wgpu::CommandEncoderDescriptor {
                label: Some("readback"),
            });
        encoder.copy_texture_to_buffer(
            texture.as_image_copy(),
            wgpu::TexelCopyBufferInfo {
                buffer: &readback,
                layout: wgpu::TexelCopyBufferLayout {
                    offset: 0,
                    bytes_per_row: Some(padded),
                    rows_per_image: Some(size.height),
                },
            },
            wgpu::Extent3d {
                depth_or_array_layers: 1,
                ..size
            },
        );
        self.queue.submit([encoder.finish()]);
        let slice = readback.slice(..);
        slice.map_async(wgpu::MapMode::Read, |_| {});
        self.device
            .poll(wgpu::PollType::Wait {
                submission_index: None,
                timeout: None,
            })
            .map_err(|e| Error::parameter("GPU readback", e, "the GPU to finish the copy"))?;
        let mapped = slice
            .get_mapped_range()
            .map_err(|e| Error::parameter("GPU readback", e, "a mapped readback buffer"))?;
        let bytes = mapped
            .chunks_exact(padded as usize)
            .flat_map(|row| &row[..row_bytes as usize])
            .copied()
            .collect();
        drop(mapped);
        readback.unmap();
        Ok(bytes)
    }

    /// "name (backend, device type)", as the CLI prints it.
    pub fn describe(&self) -> String {
        format!(
            "{} ({:?}, {:?})",
            self.adapter.name, self.adapter.backend, self.adapter.device_type
        )
    }
}

/// Uniforms, laid out as `Params` in preview.wgsl (every field a vec4 for alignment).
#[repr(C)]
#[derive(Clone, Copy, bytemuck::Pod, bytemuck::Zeroable)]
struct Params {
    eye: [f32; 4],
    forward: [f32; 4],
    right: [f32; 4],
    up: [f32; 4],
    material: [f32; 4],
    above_max: [f32; 4],
    brdf: [f32; 4],
    background: [f32; 4],
    lights: [[f32; 12]; MAX_LIGHTS],
    offsets: [[f32; 4]; MAX_SAMPLES as usize],
    compressed: [f32; 4],
    basis: [[f32; 4]; BASIS_VECTORS],
    display: [f32; 4],
    parameter_scale: [[f32; 4]; MAX_PARAMETERS],
    parameter_offset: [[f32; 4]; MAX_PARAMETERS],
}

/// vec4s of PCA basis in the uniforms: components x slices at most 4 x this.
const BASIS_VECTORS: usize = 64;
/// The most parameters per channel a compressed material may have on the GPU.
const MAX_PARAMETERS: usize = 16;

fn with_w(v: Vec3, w: f32) -> [f32; 4] {
    [v.x, v.y, v.z, w]
}

fn params(map: &GpuMaterial, settings: &RenderSettings) -> Params {
    let camera = CameraFrame::new(settings);
    let mut brdf = [0.0f32; 4];
    for (slot, (_, value)) in brdf.iter_mut().zip(settings.brdf.parameters()) {
        *slot = value;
    }
    let mut lights = [[0.0f32; 12]; MAX_LIGHTS];
    for (slot, light) in lights.iter_mut().zip(&settings.lights) {
        let (kind, vector, colour) = match *light {
            Light::Directional {
                direction,
                radiance,
            } => (0.0, direction, radiance),
            Light::Point {
                position,
                intensity,
            } => (1.0, position, intensity),
        };
        slot[0] = kind;
        slot[4..8].copy_from_slice(&with_w(vector, 0.0));
        slot[8..12].copy_from_slice(&with_w(colour, 0.0));
    }
    let mut offsets = [[0.0f32; 4]; MAX_SAMPLES as usize];
    for (slot, offset) in offsets
        .iter_mut()
        .zip(sample_offsets(settings.samples_per_pixel))
    {
        *slot = [offset.x, offset.y, 0.0, 0.0];
    }
    Params {
        eye: with_w(camera.eye, if camera.perspective { 1.0 } else { 0.0 }),
        forward: with_w(camera.forward, camera.pixel_size),
        right: with_w(camera.right, camera.centre.x),
        up: with_w(camera.up, camera.centre.y),
        material: [
            map.a_max,
            map.slice_count as f32,
            settings.rho.unwrap_or(map.rho),
            settings.uv_repeat,
        ],
        above_max: [
            match settings.above_max {
                AboveMax::Clamp => 0.0,
                AboveMax::Scale => 1.0,
            },
            0.0,
            0.0,
            0.0,
        ],
        brdf,
        background: with_w(settings.background, 1.0),
        lights,
        offsets,
        compressed: map.compressed,
        basis: map.basis,
        display: [1.0, 0.0, 0.0, 0.0],
        parameter_scale: map.parameter_scale,
        parameter_offset: map.parameter_offset,
    }
}

/// Bytes of one row of a texture copy, padded to wgpu's alignment.
fn padded_row(bytes: u32) -> u32 {
    bytes.div_ceil(wgpu::COPY_BYTES_PER_ROW_ALIGNMENT) * wgpu::COPY_BYTES_PER_ROW_ALIGNMENT
}

/// The shading map as a 2D texture array of half floats, one layer per slice.
fn upload_slices(context: &GpuContext, map: &ShadingMap) -> wgpu::Texture {
    let size = wgpu::Extent3d {
        width: map.width(),
        height: map.height(),
        depth_or_array_layers: map.slice_count() as u32,
    };
    let mut texels = Vec::with_capacity(map.slices.len() * map.slices[0].pixels.len() * 4);
    for slice in &map.slices {
        for p in &slice.pixels {
            texels.extend([p.x, p.y, p.z, 1.0].map(|c| half::f16::from_f32(c).to_bits()));
        }
    }
    let texture = context.device.create_texture(&wgpu::TextureDescriptor {
        label: Some("shading map"),
        size,
        mip_level_count: texture_memory::mip_level_count(map.width(), map.height()),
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
            bytes_per_row: Some(map.width() * 8),
            rows_per_image: Some(map.height()),
        },
        size,
    );
    mipmaps::generate_mipmaps(context, &texture);
    texture
}

/// The compiled preview pipeline, reusable for many frames and materials.
pub struct GpuRenderer<'a> {
    context: &'a GpuContext,
    layout: wgpu::BindGroupLayout,
    /// One pipeline per material kind and mipmap mode (MATERIAL_KIND * 2 + MIPMAPS).
    pipelines: PipelineCache,
    sampler: wgpu::Sampler,
}

/// A shading map on the GPU: a full map's slices, or a compressed map's parameters.
pub struct GpuMaterial {
    /// Every mip level, for frames with mipmaps.
    view: wgpu::TextureView,
    /// Level 0 only: a view with one level keeps software rasterizers on their fast path.
    view_level0: wgpu::TextureView,
    parameters: wgpu::TextureView,
    compressed: [f32; 4],
    basis: [[f32; 4]; BASIS_VECTORS],
    /// Per parameter layer, per channel: value = stored * scale + offset.
    parameter_scale: [[f32; 4]; MAX_PARAMETERS],
    parameter_offset: [[f32; 4]; MAX_PARAMETERS],
    /// Bytes of texture memory it takes.
    pub bytes: u64,
    a_max: f32,
    rho: f32,
    slice_count: usize,
}

/// What draws one frame: the pipeline for its settings and output, and its bindings (the
/// uniforms, the material).
pub struct PreparedFrame {
    pipeline: wgpu::RenderPipeline,
    bind_group: wgpu::BindGroup,
}

/// An offscreen frame: the prepared draw and its target.
struct Frame {
    target_view: wgpu::TextureView,
    target: wgpu::Texture,
    prepared: PreparedFrame,
}

impl<'a> GpuRenderer<'a> {
    /// Compiles the shader and the pipeline; a validation error (a driver that rejects the
    /// shader, say) is returned, not raised as a panic.
    pub fn new(context: &'a GpuContext) -> Result<Self> {
        let device = &context.device;
        let scope = device.push_error_scope(wgpu::ErrorFilter::Validation);
        let shader = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("preview.wgsl"),
            source: wgpu::ShaderSource::Wgsl(include_str!("preview.wgsl").into()),
        });
        let fragment_entry = |binding, ty| wgpu::BindGroupLayoutEntry {
            binding,
            visibility: wgpu::ShaderStages::FRAGMENT,
            ty,
            count: None,
        };
        let layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("preview"),
            entries: &[
                fragment_entry(
                    0,
                    wgpu::BindingType::Buffer {
                        ty: wgpu::BufferBindingType::Uniform,
                        has_dynamic_offset: false,
                        min_binding_size: None,
                    },
                ),
                fragment_entry(
                    1,
                    wgpu::BindingType::Texture {
                        sample_type: wgpu::TextureSampleType::Float { filterable: true },
                        view_dimension: wgpu::TextureViewDimension::D2Array,
                        multisampled: false,
                    },
                ),
                fragment_entry(
                    2,
                    wgpu::BindingType::Sampler(wgpu::SamplerBindingType::Filtering),
                ),
                fragment_entry(
                    3,
                    wgpu::BindingType::Texture {
                        sample_type: wgpu::TextureSampleType::Float { filterable: false },
                        view_dimension: wgpu::TextureViewDimension::D2Array,
                        multisampled: false,
                    },
                ),
            ],
        });
        let pipeline_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("preview"),
            bind_group_layouts: &[Some(&layout)],
            immediate_size: 0,
        });
        let pipelines = PipelineCache::new(shader, pipeline_layout);
        let sampler = device.create_sampler(&wgpu::SamplerDescriptor {
            label: Some("slices"),
            address_mode_u: wgpu::AddressMode::Repeat,
            address_mode_v: wgpu::AddressMode::Repeat,
            mag_filter: wgpu::FilterMode::Linear,
            min_filter: wgpu::FilterMode::Linear,
            mipmap_filter: wgpu::MipmapFilterMode::Linear,
            ..Default::default()
        });
        if let Some(error) = pollster::block_on(scope.pop()) {
            return Err(Error::parameter(
                "GPU pipeline",
                error,
                "a shader and pipeline the device accepts",
            ));
        }
        Ok(Self {
            context,
            layout,
            pipelines,
            sampler,
        })
    }

    /// Uploads a shading map as a texture array of half floats.
    pub fn upload(&self, map: &ShadingMap) -> GpuMaterial {
        let texture = upload_slices(self.context, map);
        GpuMaterial {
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
            compressed: [0.0; 4],
            basis: [[0.0; 4]; BASIS_VECTORS],
            parameter_scale: [[0.0; 4]; MAX_PARAMETERS],
            parameter_offset: [[0.0; 4]; MAX_PARAMETERS],
            bytes: texture_memory::full_map_bytes(map.width(), map.height(), map.slice_count()),
            a_max: map.a_max(),
            rho: map.rho(),
            slice_count: map.slice_count(),
        }
    }

    /// Uploads either kind of material.
    pub fn upload_material(&self, material: &Material) -> Result<GpuMaterial> {
        match material {
            Material::Full(map) => Ok(self.upload(map)),
            Material::Compressed(map) => self.upload_compressed(map),
        }
    }

    /// A texture array of `layers` layers of `width` x `height` texels of `format`, from
    /// `data` (layer-major, rows tightly packed).
    fn parameter_layers(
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
    fn half_placeholder(&self) -> wgpu::Texture {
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

    /// The pipeline and bindings that draw `material` with `settings` into a target of
    /// `output`'s kind: what an editor prepares before its render pass, then hands to
    /// [`paint`](Self::paint). `origin` is where the preview's pixel (0, 0) lies in the target
    /// (a viewport's corner); `tone` applies to display output only.
    pub fn prepare(
        &self,
        material: &GpuMaterial,
        settings: &RenderSettings,
        output: Output,
        tone: &ToneMapping,
        origin: [u32; 2],
    ) -> Result<PreparedFrame> {
        settings.validate()?;
        let device = &self.context.device;
        let largest = device.limits().max_texture_dimension_2d;
        if settings.width > largest || settings.height > largest {
            return Err(Error::parameter(
                "image size",
                format!("{}x{}", settings.width, settings.height),
                format!("each side at most {largest} on this GPU"),
            ));
        }
        if settings.samples_per_pixel > MAX_SAMPLES || settings.lights.len() > MAX_LIGHTS {
            return Err(Error::parameter(
                "GPU samples and lights",
                format!(
                    "{} samples, {} lights",
                    settings.samples_per_pixel,
                    settings.lights.len()
                ),
                format!("at most {MAX_SAMPLES} samples per pixel and {MAX_LIGHTS} lights"),
            ));
        }
        let pipeline = self.pipelines.get(
            device,
            PipelineKey::new(material.compressed[0] as u32, settings, output),
        )?;
        let mut uniforms = params(material, settings);
        uniforms.display = [
            tone.exposure_stops.exp2(),
            match tone.curve {
                ToneCurve::Filmic => 0.0,
                ToneCurve::Clamp => 1.0,
            },
            origin[0] as f32,
            origin[1] as f32,
        ];
        let uniforms = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("params"),
            contents: bytemuck::bytes_of(&uniforms),
            usage: wgpu::BufferUsages::UNIFORM,
        });
        let bind_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("preview"),
            layout: &self.layout,
            entries: &[
                wgpu::BindGroupEntry {
                    binding: 0,
                    resource: uniforms.as_entire_binding(),
                },
                wgpu::BindGroupEntry {
                    binding: 1,
                    resource: wgpu::BindingResource::TextureView(if settings.mipmaps {
                        &material.view
                    } else {
                        &material.view_level0
                    }),
                },
                wgpu::BindGroupEntry {
                    binding: 2,
                    resource: wgpu::BindingResource::Sampler(&self.sampler),
                },
                wgpu::BindGroupEntry {
                    binding: 3,
                    resource: wgpu::BindingResource::TextureView(&material.parameters),
                },
            ],
        });
        Ok(PreparedFrame {
            pipeline,
            bind_group,
        })
    }

    /// Records the prepared frame's draw into `pass` (one full-screen triangle; the pass's
    /// viewport and scissor pick where it lands).
    pub fn paint(&self, frame: &PreparedFrame, pass: &mut wgpu::RenderPass<'_>) {
        pass.set_pipeline(&frame.pipeline);
        pass.set_bind_group(0, &frame.bind_group, &[]);
        pass.draw(0..3, 0..1);
    }

    /// A prepared frame and an offscreen target of `output`'s format.
    fn frame(
        &self,
        material: &GpuMaterial,
        settings: &RenderSettings,
        output: Output,
        tone: &ToneMapping,
    ) -> Result<Frame> {
        let prepared = self.prepare(material, settings, output, tone, [0, 0])?;
        let device = &self.context.device;
        let format = output.format();
        let target = device.create_texture(&wgpu::TextureDescriptor {
            label: Some("preview target"),
            size: extent(settings),
            mip_level_count: 1,
            sample_count: 1,
            dimension: wgpu::TextureDimension::D2,
            format,
            usage: wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::COPY_SRC,
            view_formats: &[],
        });
        Ok(Frame {
            target_view: target.create_view(&wgpu::TextureViewDescriptor::default()),
            target,
            prepared,
        })
    }

    fn draw(&self, frame: &Frame, encoder: &mut wgpu::CommandEncoder) {
        let mut pass = clear_pass(encoder, &frame.target_view, "preview");
        self.paint(&frame.prepared, &mut pass);
    }

    fn wait(&self) -> Result<()> {
        self.context
            .device
            .poll(wgpu::PollType::Wait {
                submission_index: None,
                timeout: None,
            })
            .map(|_| ())
            .map_err(|e| Error::parameter("GPU frame", e, "the GPU to finish the frame"))
    }

    /// Draws one offscreen frame and reads it back, rows tightly packed.
    fn draw_and_read(
        &self,
        material: &GpuMaterial,
        settings: &RenderSettings,
        output: Output,
        tone: &ToneMapping,
    ) -> Result<Vec<u8>> {
        let device = &self.context.device;
        let scope = device.push_error_scope(wgpu::ErrorFilter::Validation);
        let frame = self.frame(material, settings, output, tone);
        let validation = pollster::block_on(scope.pop());
        let frame = frame?;
        if let Some(error) = validation {
            return Err(Error::parameter(
                "GPU frame",
                error,
                "resources the device accepts",
            ));
        }
        let mut encoder = device.create_command_encoder(&wgpu::CommandEncoderDescriptor {
            label: Some("preview"),
        });
        self.draw(&frame, &mut encoder);
        self.context.queue.submit([encoder.finish()]);
        self.context.read_texture(&frame.target)
    }

    /// Renders linear radiance with the same settings the CPU renderer takes.
    pub fn render(&self, material: &GpuMaterial, settings: &RenderSettings) -> Result<LinearImage> {
        let bytes =
            self.draw_and_read(material, settings, Output::Linear, &ToneMapping::default())?;
        let floats: &[f32] = bytemuck::cast_slice(&bytes);
        let mut image = LinearImage::new(settings.width, settings.height);
        for (pixel, rgba) in image.pixels.iter_mut().zip(floats.chunks_exact(4)) {
            *pixel = Vec3::new(rgba[0], rgba[1], rgba[2]);
        }
        Ok(image)
    }

    /// Renders what the preview shows: exposed, tone-mapped and sRGB-encoded in the shader,
    /// into an `Rgba8UnormSrgb` or `Rgba8Unorm` target; returns 8-bit sRGB RGB bytes, as
    /// [`ToneMapping::to_srgb8`] gives for the CPU's image.
    pub fn render_display(
        &self,
        material: &GpuMaterial,
        settings: &RenderSettings,
        tone: &ToneMapping,
        format: wgpu::TextureFormat,
    ) -> Result<Vec<u8>> {
        if !matches!(
            format,
            wgpu::TextureFormat::Rgba8UnormSrgb | wgpu::TextureFormat::Rgba8Unorm
        ) {
            return Err(Error::parameter(
                "display format",
                format!("{format:?}"),
                "Rgba8UnormSrgb or Rgba8Unorm",
            ));
        }
        let bytes = self.draw_and_read(material, settings, Output::Display(format), tone)?;
        Ok(bytes
            .chunks_exact(4)
            .flat_map(|rgba| [rgba[0], rgba[1], rgba[2]])
            .collect())
    }

    /// Seconds per frame for `frames` redraws after `warm_up` (each submitted and waited for;
    /// nothing read back): what the preview costs the GPU per redraw.
    pub fn frame_seconds(
        &self,
        material: &GpuMaterial,
        settings: &RenderSettings,
        output: Output,
        warm_up: usize,
        frames: usize,
    ) -> Result<Vec<f64>> {
        let frame = self.frame(material, settings, output, &ToneMapping::default())?;
        let mut times = Vec::with_capacity(frames);
        for index in 0..warm_up + frames {
            let started = std::time::Instant::now();
            let mut encoder =
                self.context
                    .device
                    .create_command_encoder(&wgpu::CommandEncoderDescriptor {
                        label: Some("frame"),
                    });
            self.draw(&frame, &mut encoder);
            self.context.queue.submit([encoder.finish()]);
            self.wait()?;
            if index >= warm_up {
                times.push(started.elapsed().as_secs_f64());
            }
        }
        Ok(times)
    }
}

/// A render pass into `view` that first clears it to black: the preview's and the mip chains'.
fn clear_pass<'e>(
    encoder: &'e mut wgpu::CommandEncoder,
    view: &wgpu::TextureView,
    label: &str,
) -> wgpu::RenderPass<'e> {
    encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
        label: Some(label),
        color_attachments: &[Some(wgpu::RenderPassColorAttachment {
            view,
            depth_slice: None,
            resolve_target: None,
            ops: wgpu::Operations {
                load: wgpu::LoadOp::Clear(wgpu::Color::BLACK),
                store: wgpu::StoreOp::Store,
            },
        })],
        ..Default::default()
    })
}

fn array_view(texture: &wgpu::Texture) -> wgpu::TextureView {
    texture.create_view(&wgpu::TextureViewDescriptor {
        dimension: Some(wgpu::TextureViewDimension::D2Array),
        ..Default::default()
    })
}

fn extent(settings: &RenderSettings) -> wgpu::Extent3d {
    wgpu::Extent3d {
        width: settings.width,
        height: settings.height,
        depth_or_array_layers: 1,
    }
}

/// Renders a material once on the best adapter there is, headless: the image and the
/// adapter's description ("name (backend, device type)"); `Ok(None)` where there is no adapter.
pub fn render_material_headless(
    material: &Material,
    settings: &RenderSettings,
) -> Result<Option<(LinearImage, String)>> {
    let Some(context) = GpuContext::headless()? else {
        return Ok(None);
    };
    let renderer = GpuRenderer::new(&context)?;
    let uploaded = renderer.upload_material(material)?;
    let image = renderer.render(&uploaded, settings)?;
    Ok(Some((image, context.describe())))
}

/// Renders once: compiles the pipeline, uploads the map, renders, reads back.
pub fn render_on_gpu(
    context: &GpuContext,
    map: &ShadingMap,
    settings: &RenderSettings,
) -> Result<LinearImage> {
    let renderer = GpuRenderer::new(context)?;
    let material = renderer.upload(map);
    renderer.render(&material, settings)
}
