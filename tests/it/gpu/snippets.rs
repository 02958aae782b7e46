//! The exported shader snippets, compiled and run on the GPU as an engine would: they render
//! the exported textures as the GPU renderer renders the map.

use super::*;

/// A fragment shader around the exported WGSL snippet, as an engine would write it: an
/// orthographic camera in front of the unit sphere (the renderers' default view), the sphere's
/// texture coordinates and tangent frame as `render/cpu/geometry.rs` makes them, one light.
/// Nothing returns early, so the snippet's texture samples stay in uniform control flow.
fn snippet_harness(snippet: &str, size: u32, half_extent: f32, light: glam::Vec3) -> String {
    format!(
        "{snippet}
const SIZE: f32 = {size:?};
const PIXEL: f32 = {pixel:?};
const LIGHT: vec3<f32> = vec3<f32>({lx:?}, {ly:?}, {lz:?});
const REPEAT: f32 = 2.0;
// The engine's own PI, beside the snippet's prefixed one: the names do not meet.
const PI: f32 = 3.14159265358979;

@vertex
fn vertex(@builtin(vertex_index) index: u32) -> @builtin(position) vec4<f32> {{
    let corner = vec2<f32>(f32((index << 1u) & 2u), f32(index & 2u));
    return vec4<f32>(corner * 2.0 - 1.0, 0.0, 1.0);
}}

@fragment
fn fragment(@builtin(position) position: vec4<f32>) -> @location(0) vec4<f32> {{
    let offset = (position.xy - vec2<f32>(SIZE * 0.5)) * PIXEL;
    let origin = vec3<f32>(offset.x, -offset.y, 10.0);
    let direction = vec3<f32>(0.0, 0.0, -1.0);
    let half_b = dot(origin, direction);
    let discriminant = half_b * half_b - (dot(origin, origin) - 1.0);
    let hit = discriminant >= 0.0;
    let t = -half_b - sqrt(max(discriminant, 0.0));
    let normal = normalize(origin + t * direction);
    let horizontal = sqrt(normal.x * normal.x + normal.z * normal.z);
    let tangent = select(vec3<f32>(1.0, 0.0, 0.0), vec3<f32>(normal.z, 0.0, -normal.x) / max(horizontal, 1e-20), horizontal > 0.0);
    let bitangent = cross(normal, tangent);
    let uv = vec2<f32>(
        atan2(normal.x, normal.z) / (2.0 * PI) * REPEAT + 0.5,
        acos(clamp(normal.y, -1.0, 1.0)) / PI * REPEAT * 0.5,
    );
    let local = mat3x3<f32>(tangent, bitangent, normal);
    let view = -direction * local;
    let toward_light = LIGHT * local;
    let radiance = {prefix}_radiance(uv, view, toward_light, vec3<f32>(1.0));
    return vec4<f32>(select(vec3<f32>(0.0), radiance, hit), 1.0);
}}
",
        prefix = crate::export::snippet_prefix(snippet),
        pixel = 2.0 * half_extent / size as f32,
        lx = light.x,
        ly = light.y,
        lz = light.z,
    )
}

/// Uploads an exported KTX2 file, read back by the `ktx2` crate, level by level into a wgpu
/// texture array, as an engine's loader would.
fn upload_ktx2(context: &GpuContext, bytes: &[u8]) -> wgpu::Texture {
    let reader = ktx2::Reader::new(bytes).unwrap();
    let header = reader.header();
    let (format, texel_bytes) = match header.format {
        Some(ktx2::Format::R16G16B16A16_SFLOAT) => (wgpu::TextureFormat::Rgba16Float, 8),
        Some(ktx2::Format::R8G8B8A8_UNORM) => (wgpu::TextureFormat::Rgba8Unorm, 4),
        Some(ktx2::Format::R8G8B8A8_SRGB) => (wgpu::TextureFormat::Rgba8UnormSrgb, 4),
        other => panic!("no wgpu format in this test for {other:?}"),
    };
    let layers = header.layer_count.max(1);
    let texture = context.device.create_texture(&wgpu::TextureDescriptor {
        label: Some("exported KTX2"),
        size: wgpu::Extent3d {
            width: header.pixel_width,
            height: header.pixel_height,
            depth_or_array_layers: layers,
        },
        mip_level_count: header.level_count.max(1),
        sample_count: 1,
        dimension: wgpu::TextureDimension::D2,
        format,
        usage: wgpu::TextureUsages::TEXTURE_BINDING | wgpu::TextureUsages::COPY_DST,
        view_formats: &[],
    });
    for (level, data) in reader.levels().enumerate() {
        let (width, height) = (
            (header.pixel_width >> level).max(1),
            (header.pixel_height >> level).max(1),
        );
        context.queue.write_texture(
            wgpu::TexelCopyTextureInfo {
                texture: &texture,
                mip_level: level as u32,
                origin: wgpu::Origin3d::ZERO,
                aspect: wgpu::TextureAspect::All,
            },
            data.data,
            wgpu::TexelCopyBufferLayout {
                offset: 0,
                bytes_per_row: Some(width * texel_bytes),
                rows_per_image: Some(height),
            },
            wgpu::Extent3d {
                width,
                height,
                depth_or_array_layers: layers,
            },
        );
    }
    texture
}

/// Renders `source` (a snippet inside [`snippet_harness`]) at `size` x `size` with the texture
/// at binding 0 and, where the snippet declares one, a mipmapped repeating sampler at 1.
fn render_snippet(
    context: &GpuContext,
    source: String,
    texture: &wgpu::Texture,
    with_sampler: bool,
    size: u32,
) -> shadingmap::LinearImage {
    let device = &context.device;
    let view = texture.create_view(&wgpu::TextureViewDescriptor {
        dimension: Some(wgpu::TextureViewDimension::D2Array),
        ..Default::default()
    });
    let sampler = device.create_sampler(&wgpu::SamplerDescriptor {
        address_mode_u: wgpu::AddressMode::Repeat,
        address_mode_v: wgpu::AddressMode::Repeat,
        mag_filter: wgpu::FilterMode::Linear,
        min_filter: wgpu::FilterMode::Linear,
        mipmap_filter: wgpu::MipmapFilterMode::Linear,
        ..Default::default()
    });
    let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
        label: Some("snippet"),
        source: wgpu::ShaderSource::Wgsl(source.into()),
    });
    let format = context.linear_format;
    let pipeline = device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
        label: Some("snippet"),
        layout: None,
        vertex: wgpu::VertexState {
            module: &module,
            entry_point: Some("vertex"),
            compilation_options: Default::default(),
            buffers: &[],
        },
        fragment: Some(wgpu::FragmentState {
            module: &module,
            entry_point: Some("fragment"),
            compilation_options: Default::default(),
            targets: &[Some(format.into())],
        }),
        primitive: wgpu::PrimitiveState::default(),
        depth_stencil: None,
        multisample: wgpu::MultisampleState::default(),
        multiview_mask: None,
        cache: None,
    });
    let mut entries = vec![wgpu::BindGroupEntry {
        binding: 0,
        resource: wgpu::BindingResource::TextureView(&view),
    }];
    if with_sampler {
        entries.push(wgpu::BindGroupEntry {
            binding: 1,
            resource: wgpu::BindingResource::Sampler(&sampler),
        });
    }
    let bind_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
        label: Some("snippet"),
        layout: &pipeline.get_bind_group_layout(0),
        entries: &entries,
    });
    let target = device.create_texture(&wgpu::TextureDescriptor {
        label: Some("snippet target"),
        size: wgpu::Extent3d {
            width: size,
            height: size,
            depth_or_array_layers: 1,
        },
        mip_level_count: 1,
        sample_count: 1,
        dimension: wgpu::TextureDimension::D2,
        format,
        usage: wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::COPY_SRC,
        view_formats: &[],
    });
    let target_view = target.create_view(&Default::default());
    let mut encoder = device.create_command_encoder(&Default::default());
    {
        let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
            label: Some("snippet"),
            color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                view: &target_view,
                depth_slice: None,
                resolve_target: None,
                ops: wgpu::Operations {
                    load: wgpu::LoadOp::Clear(wgpu::Color::BLACK),
                    store: wgpu::StoreOp::Store,
                },
            })],
            ..Default::default()
        });
        pass.set_pipeline(&pipeline);
        pass.set_bind_group(0, &bind_group, &[]);
        pass.draw(0..3, 0..1);
    }
    context.queue.submit([encoder.finish()]);
    let bytes = context.read_texture(&target).unwrap();
    let texels: Vec<f32> = match format {
        wgpu::TextureFormat::Rgba32Float => bytes
            .chunks_exact(4)
            .map(|b| f32::from_le_bytes([b[0], b[1], b[2], b[3]]))
            .collect(),
        _ => bytes
            .chunks_exact(2)
            .map(|b| half::f16::from_le_bytes([b[0], b[1]]).to_f32())
            .collect(),
    };
    shadingmap::LinearImage {
        width: size,
        height: size,
        pixels: texels
            .chunks_exact(4)
            .map(|p| glam::Vec3::new(p[0], p[1], p[2]))
            .collect(),
    }
}

/// (mean, 99th percentile) of the sRGB differences over the pixels whose neighbours hit the
/// sphere too. At the silhouette the renderer reads level 0 (its footprint needs three hits)
/// where the hardware's derivatives of a 2x2 quad that leaves the sphere pick a coarse level;
/// inside, both take the same footprint.
fn differences_inside(settings: &RenderSettings, a: &[u8], b: &[u8]) -> (f64, u8) {
    let size = settings.width;
    let pixel = 2.0 * settings.camera.half_extent / size as f32;
    let inside: Vec<usize> = (0..(size * size) as usize)
        .filter(|&index| {
            let (x, y) = ((index as u32 % size) as f32, (index as u32 / size) as f32);
            let offset = glam::Vec2::new(x + 0.5, y + 0.5) - glam::Vec2::splat(size as f32 / 2.0);
            (offset * pixel).length() + 3.0 * pixel < 1.0
        })
        .collect();
    assert!(inside.len() > (size * size / 2) as usize);
    let pick = |image: &[u8]| -> Vec<u8> {
        inside
            .iter()
            .flat_map(|&index| image[index * 3..index * 3 + 3].to_vec())
            .collect()
    };
    differences(&pick(a), &pick(b))
}

/// The WGSL snippet of `source` inside [`snippet_harness`], rendered at the settings' size from
/// `ktx2` (the exported file's bytes).
fn render_exported(
    context: &GpuContext,
    source: shadingmap::export::snippet::SnippetSource<'_>,
    ktx2: &[u8],
    settings: &RenderSettings,
) -> shadingmap::LinearImage {
    use shadingmap::export::snippet::{shader_snippet, ShaderLanguage, SnippetSource};
    let texture = upload_ktx2(context, ktx2);
    let snippet = shader_snippet(source, &settings.brdf, None, 1.0, ShaderLanguage::Wgsl);
    let harness = snippet_harness(
        &snippet,
        settings.width,
        settings.camera.half_extent,
        default_light(settings),
    );
    // Only the full map's snippet samples (with mipmaps); the compressed one loads texels.
    let with_sampler = matches!(source, SnippetSource::Full(_));
    render_snippet(context, harness, &texture, with_sampler, settings.width)
}

fn snippet_settings(mipmaps: bool) -> RenderSettings {
    RenderSettings {
        width: 128,
        height: 128,
        samples_per_pixel: 1,
        mipmaps,
        background: glam::Vec3::ZERO,
        brdf: "phong:exponent=30,diffuse=0.5,specular=0.5"
            .parse()
            .unwrap(),
        ..RenderSettings::default()
    }
}

fn default_light(settings: &RenderSettings) -> glam::Vec3 {
    match settings.lights[0] {
        Light::Directional { direction, .. } => direction,
        Light::Point { .. } => unreachable!("the default light is distant"),
    }
}

#[test]
#[ignore = "slow tier: cargo test -- --include-ignored"]
fn the_exported_wgsl_snippet_renders_the_exported_ktx2_as_the_gpu_renderer_does() {
    use shadingmap::export::snippet::SnippetSource;
    use shadingmap::export::{map_texture, MapEncoding, Supercompression};
    let Some(context) = context() else {
        return;
    };
    let map =
        shadingmap::shading_map::as_stored(&sample_map(64), shadingmap::SamplePrecision::Half);
    let settings = snippet_settings(true);
    let bytes = map_texture(&map, MapEncoding::HalfFloat)
        .unwrap()
        .encode(Supercompression::None)
        .unwrap();
    let pasted = render_exported(&context, SnippetSource::Full(&map), &bytes, &settings);
    let tone = ToneMapping::default();
    let renderer = tone.to_srgb8(&render_on_gpu(&context, &map, &settings).unwrap());
    let (mean, p99) = differences_inside(&settings, &renderer, &tone.to_srgb8(&pasted));
    eprintln!("full map: the snippet against the renderer, inside the silhouette: mean {mean:.3}/255, p99 {p99}/255");
    assert!(mean <= 1.0 && p99 <= 4, "mean {mean:.3}/255, p99 {p99}/255");
}

#[test]
#[ignore = "slow tier: cargo test -- --include-ignored"]
fn the_compressed_snippets_decode_the_exported_parameters_as_the_gpu_renderer_does() {
    use shadingmap::export::snippet::SnippetSource;
    use shadingmap::export::{parameter_texture, Supercompression};
    use shadingmap::render::gpu::GpuRenderer;
    use shadingmap::{CompressionModel, Precision};
    let Some(context) = context() else {
        return;
    };
    let map =
        shadingmap::shading_map::as_stored(&sample_map(64), shadingmap::SamplePrecision::Half);
    let settings = snippet_settings(false);
    let renderer = GpuRenderer::new(&context).unwrap();
    let tone = ToneMapping::default();
    for (model, precision) in [
        (CompressionModel::Power, Precision::F16),
        (CompressionModel::Quadratic, Precision::U8),
        (CompressionModel::Pca { components: 3 }, Precision::U8),
    ] {
        let compressed = common::compress_one(&map, model, precision).unwrap();
        let bytes = parameter_texture(&compressed)
            .encode(Supercompression::None)
            .unwrap();
        let source = SnippetSource::Compressed(&compressed);
        let pasted = render_exported(&context, source, &bytes, &settings);
        let material = renderer.upload_compressed(&compressed).unwrap();
        let reference = tone.to_srgb8(&renderer.render(&material, &settings).unwrap());
        let (mean, p99) = differences_inside(&settings, &reference, &tone.to_srgb8(&pasted));
        eprintln!("{model} {precision}: the snippet against the renderer: mean {mean:.3}/255, p99 {p99}/255");
        assert!(
            mean <= 1.0 && p99 <= 4,
            "{model} {precision}: mean {mean:.3}/255, p99 {p99}/255"
        );
    }
}
