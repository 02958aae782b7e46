//! The device the preview renders with (paper section 4.1's real-time path): found headless for
//! the CLI and the tests, or handed over by an editor (eframe's device serves as well), and
//! frames read back from it.

use crate::error::{Error, Result};

/// A device to render with, and what it is (cheap to clone: wgpu's handles are shared).
#[derive(Clone)]
pub struct GpuContext {
    pub device: wgpu::Device,
    pub queue: wgpu::Queue,
    pub adapter: wgpu::AdapterInfo,
    /// The format linear radiance is rendered into for reading back: Rgba32Float where the
    /// adapter can render to it, else Rgba16Float (OpenGL ES drivers without
    /// EXT_color_buffer_float, such as Mesa's GL on llvmpipe).
    pub linear_format: wgpu::TextureFormat,
}

impl GpuContext {
    /// A context over a device and queue of `adapter`, with the formats it supports picked.
    pub fn new(device: wgpu::Device, queue: wgpu::Queue, adapter: &wgpu::Adapter) -> Self {
        let renders_to = |format: wgpu::TextureFormat| {
            adapter
                .get_texture_format_features(format)
                .allowed_usages
                .contains(wgpu::TextureUsages::RENDER_ATTACHMENT)
        };
        let linear_format = if renders_to(wgpu::TextureFormat::Rgba32Float) {
            wgpu::TextureFormat::Rgba32Float
        } else {
            wgpu::TextureFormat::Rgba16Float
        };
        Self {
            device,
            queue,
            adapter: adapter.get_info(),
            linear_format,
        }
    }

    /// A GPU failure, naming the adapter and its backend.
    pub fn error(&self, operation: &'static str, message: impl std::fmt::Display) -> Error {
        Error::Gpu {
            adapter: self.describe(),
            operation,
            message: message.to_string(),
        }
    }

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
        .map_err(|e| Error::Gpu {
            adapter: describe_adapter(&adapter.get_info()),
            operation: "device request",
            message: format!("{e}; expected a device with the default limits"),
        })?;
        Ok(Some(Self::new(device, queue, &adapter)))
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
            .map_err(|e| self.error("readback", e))?;
        let mapped = slice
            .get_mapped_range()
            .map_err(|e| self.error("readback mapping", e))?;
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
        let adapter = describe_adapter(&self.adapter);
        if self.linear_format == wgpu::TextureFormat::Rgba32Float {
            adapter
        } else {
            format!("{adapter}, which cannot render 32-bit floats: read back at half precision")
        }
    }
}

fn describe_adapter(adapter: &wgpu::AdapterInfo) -> String {
    format!(
        "{} ({:?}, {:?})",
        adapter.name, adapter.backend, adapter.device_type
    )
}

/// Bytes of one row of a texture copy, padded to wgpu's alignment.
pub(super) fn padded_row(bytes: u32) -> u32 {
    bytes.div_ceil(wgpu::COPY_BYTES_PER_ROW_ALIGNMENT) * wgpu::COPY_BYTES_PER_ROW_ALIGNMENT
}
