//! The preview renderer: one full-screen triangle whose fragment shader (preview.wgsl and the
//! WGSL files joined to it) casts the CPU renderer's camera rays, computes r per pixel and looks
//! the map up. It draws offscreen (the CLI, the tests, the bench) or into an editor's render
//! pass at a viewport's offset.

use glam::Vec3;
use wgpu::util::DeviceExt;

use super::context::GpuContext;
use super::full_screen::clear_pass;
use super::material::GpuMaterial;
use super::pipelines::{Output, PipelineCache, PipelineKey};
use super::shader::preview_source;
use super::uniforms::Params;
use super::{MAX_LIGHTS, MAX_SAMPLES};
use crate::error::{Error, Result};
use crate::linear_image::LinearImage;
use crate::render::scene::RenderSettings;
use crate::render::tone_map::ToneMapping;

/// The compiled preview pipeline, reusable for many frames and materials.
pub struct GpuRenderer {
    pub(super) context: GpuContext,
    layout: wgpu::BindGroupLayout,
    /// The pipelines compiled so far, one per PipelineKey.
    pipelines: PipelineCache,
    sampler: wgpu::Sampler,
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

impl GpuRenderer {
    /// Compiles the shader and the pipeline; a validation error (a driver that rejects the
    /// shader, say) is returned, not raised as a panic.
    /// The renderer keeps a handle on `context`'s device and queue.
    pub fn new(context: &GpuContext) -> Result<Self> {
        let device = &context.device;
        let scope = device.push_error_scope(wgpu::ErrorFilter::Validation);
        let shader = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("preview.wgsl"),
            source: wgpu::ShaderSource::Wgsl(preview_source().into()),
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
                fragment_entry(
                    4,
                    wgpu::BindingType::Texture {
                        sample_type: wgpu::TextureSampleType::Float { filterable: false },
                        view_dimension: wgpu::TextureViewDimension::D2,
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
            return Err(context.error("shader and pipeline layout", error));
        }
        Ok(Self {
            context: context.clone(),
            layout,
            pipelines,
            sampler,
        })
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
            &self.context,
            PipelineKey::new((material.kind, material.sector_count > 1), settings, output),
        )?;
        let uniforms = Params::new(material, settings, tone, origin);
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
                wgpu::BindGroupEntry {
                    binding: 4,
                    resource: wgpu::BindingResource::TextureView(&material.decoding),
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
        let format = output.format(&self.context);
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
            .map_err(|e| self.context.error("frame", e))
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
            return Err(self.context.error("frame", error));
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
        let floats: Vec<f32> = match self.context.linear_format {
            wgpu::TextureFormat::Rgba16Float => bytes
                .chunks_exact(2)
                .map(|pair| half::f16::from_le_bytes([pair[0], pair[1]]).to_f32())
                .collect(),
            _ => bytemuck::cast_slice(&bytes).to_vec(),
        };
        let mut image = LinearImage::new(settings.width, settings.height);
        for (pixel, rgba) in image.pixels.iter_mut().zip(floats.chunks_exact(4)) {
            *pixel = Vec3::new(rgba[0], rgba[1], rgba[2]);
        }
        image.check_finite("the render", crate::render::cpu::RENDER_OVERFLOW_ADVICE)?;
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

pub(super) fn array_view(texture: &wgpu::Texture) -> wgpu::TextureView {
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
