//! Mip chains for every layer of the shading map, made on the GPU (the real-time section's
//! point: a 2D texture array can be mipmapped per layer where a 3D texture could not, so (s, t)
//! is filtered at every distance while the r axis keeps all its layers).

use super::full_screen::{clear_pass, full_screen_pipeline};
use super::GpuContext;

/// Fills levels 1.. of every layer of `texture` (Rgba16Float, RENDER_ATTACHMENT) from level 0.
pub fn generate_mipmaps(context: &GpuContext, texture: &wgpu::Texture) {
    let device = &context.device;
    let shader = device.create_shader_module(wgpu::ShaderModuleDescriptor {
        label: Some("mipmap.wgsl"),
        source: wgpu::ShaderSource::Wgsl(include_str!("mipmap.wgsl").into()),
    });
    let pipeline = full_screen_pipeline(device, "mipmap", &shader, None, &[], texture.format());
    let sampler = device.create_sampler(&wgpu::SamplerDescriptor {
        label: Some("mipmap"),
        mag_filter: wgpu::FilterMode::Linear,
        min_filter: wgpu::FilterMode::Linear,
        ..Default::default()
    });
    let layout = pipeline.get_bind_group_layout(0);
    let mut encoder = device.create_command_encoder(&wgpu::CommandEncoderDescriptor {
        label: Some("mipmaps"),
    });
    let view = |level: u32, layer: u32| {
        texture.create_view(&wgpu::TextureViewDescriptor {
            dimension: Some(wgpu::TextureViewDimension::D2),
            base_mip_level: level,
            mip_level_count: Some(1),
            base_array_layer: layer,
            array_layer_count: Some(1),
            ..Default::default()
        })
    };
    for layer in 0..texture.depth_or_array_layers() {
        for level in 1..texture.mip_level_count() {
            let source = view(level - 1, layer);
            let target = view(level, layer);
            let bind_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
                label: Some("mipmap"),
                layout: &layout,
                entries: &[
                    wgpu::BindGroupEntry {
                        binding: 0,
                        resource: wgpu::BindingResource::TextureView(&source),
                    },
                    wgpu::BindGroupEntry {
                        binding: 1,
                        resource: wgpu::BindingResource::Sampler(&sampler),
                    },
                ],
            });
            let mut pass = clear_pass(&mut encoder, &target, "mipmap");
            pass.set_pipeline(&pipeline);
            pass.set_bind_group(0, &bind_group, &[]);
            pass.draw(0..3, 0..1);
        }
    }
    context.queue.submit([encoder.finish()]);
}
