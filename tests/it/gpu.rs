//! The wgpu preview against the CPU reference: for every technique and BRDF model, the sample
//! sphere at 256x256 matches within a mean absolute difference of 1/255 and a 99th percentile
//! of 4/255 on the sRGB output. Runs on any adapter (Mesa's lavapipe in CI); where there is none
//! it says so and skips, except under `.ci/run` (SHADINGMAP_CI), where that is a failure.

use crate::common;
mod snippets;

use shadingmap::brdf::BrdfModel;
use shadingmap::pipeline::BuildOptions;
use shadingmap::render::gpu::{render_on_gpu, GpuContext};
use shadingmap::render::scene::{Camera, Light, Projection};
use shadingmap::{render, RenderSettings, SceneKind, Technique, ToneMapping};

fn context() -> Option<GpuContext> {
    let context = GpuContext::headless().expect("a GPU device");
    if context.is_none() {
        if std::env::var_os("SHADINGMAP_CI").is_some() {
            panic!("no GPU adapter: CI installs Mesa's lavapipe (mesa-vulkan-drivers), so one must exist");
        }
        eprintln!("SKIPPED: no GPU adapter (install mesa-vulkan-drivers for lavapipe)");
    }
    context
}

/// The bundled sample built at `size` x `size`.
fn sample_map(size: u32) -> shadingmap::ShadingMap {
    let options = BuildOptions {
        size: Some(size),
        ..BuildOptions::default()
    };
    common::one_map(&common::bundled_sample(), &options, &|_| {})
        .unwrap()
        .0
}

/// (mean, 99th percentile) of the absolute differences of two sRGB images, in 1/255 units.
fn differences(a: &[u8], b: &[u8]) -> (f64, u8) {
    let mut all: Vec<u8> = a.iter().zip(b).map(|(x, y)| x.abs_diff(*y)).collect();
    let mean = all.iter().map(|&d| d as f64).sum::<f64>() / all.len() as f64;
    all.sort_unstable();
    (mean, all[(all.len() - 1) * 99 / 100])
}

#[test]
#[ignore = "slow tier: cargo test -- --include-ignored"]
fn every_technique_and_brdf_matches_the_cpu_reference() {
    let Some(context) = context() else {
        return;
    };
    eprintln!("adapter: {}", context.describe());
    let map = sample_map(128);
    let tone = ToneMapping::default();
    let mut worst = (0.0f64, 0u8);
    for technique in Technique::ALL {
        for brdf in [
            "lambert",
            "phong:exponent=60,diffuse=0.3,specular=0.7",
            "blinn-phong:exponent=40",
            "ggx:roughness=0.3",
        ] {
            let settings = RenderSettings {
                width: 256,
                height: 256,
                technique,
                brdf: brdf.parse::<BrdfModel>().unwrap(),
                ..RenderSettings::default()
            };
            let cpu = tone.to_srgb8(&render(&map, &settings).unwrap());
            let gpu = tone.to_srgb8(&render_on_gpu(&context, &map, &settings).unwrap());
            let (mean, p99) = differences(&cpu, &gpu);
            assert!(
                mean <= 1.0 && p99 <= 4,
                "{technique:?} {brdf}: mean {mean:.3}/255, p99 {p99}/255"
            );
            worst = (worst.0.max(mean), worst.1.max(p99));
        }
    }
    eprintln!("worst mean {:.3}/255, worst p99 {}/255", worst.0, worst.1);
}

#[test]
#[ignore = "slow tier: cargo test -- --include-ignored"]
fn the_plane_perspective_and_several_lights_match_too() {
    let Some(context) = context() else {
        return;
    };
    let map = sample_map(96);
    let settings = RenderSettings {
        width: 200,
        height: 120,
        samples_per_pixel: 5,
        scene: SceneKind::Plane,
        camera: Camera {
            projection: Projection::Perspective {
                vertical_fov_deg: 35.0,
            },
            ..Camera::for_scene(SceneKind::Plane)
        },
        lights: vec![
            Light::directional(25.0, -50.0),
            Light::Point {
                position: glam::Vec3::new(-1.5, 1.2, 1.0),
                intensity: glam::Vec3::new(3.0, 2.5, 2.0),
            },
        ],
        uv_repeat: 3.0,
        above_max: shadingmap::AboveMax::Clamp,
        ..RenderSettings::default()
    };
    let tone = ToneMapping::default();
    let cpu = tone.to_srgb8(&render(&map, &settings).unwrap());
    let gpu = tone.to_srgb8(&render_on_gpu(&context, &map, &settings).unwrap());
    let (mean, p99) = differences(&cpu, &gpu);
    assert!(mean <= 1.0 && p99 <= 4, "mean {mean:.3}/255, p99 {p99}/255");
    // More lights than the shader holds: a clear error.
    let too_many = RenderSettings {
        lights: vec![Light::directional(45.0, -90.0); 5],
        ..settings
    };
    assert!(render_on_gpu(&context, &map, &too_many)
        .unwrap_err()
        .to_string()
        .contains("at most"));
}

/// The capture's gains by light azimuth scale r by the light's azimuth in each point's tangent
/// frame on the GPU as on the CPU: on the sphere, lit from the side the gains favour and from
/// the other, and they do change the picture.
#[test]
#[ignore = "slow tier: cargo test -- --include-ignored"]
fn the_captures_gains_by_azimuth_match_the_cpu_reference() {
    let Some(context) = context() else {
        return;
    };
    let map = sample_map(64);
    let tone = ToneMapping::default();
    let gains = vec![1.8, 1.4, 1.0, 0.7, 0.5, 0.6, 0.9, 1.3];
    for azimuth in [-60.0, 0.0, 120.0, 200.0] {
        let settings = RenderSettings {
            width: 128,
            height: 128,
            lights: vec![Light::directional(35.0, azimuth)],
            light_azimuth_gains: gains.clone(),
            ..RenderSettings::default()
        };
        let cpu = tone.to_srgb8(&render(&map, &settings).unwrap());
        let gpu = tone.to_srgb8(&render_on_gpu(&context, &map, &settings).unwrap());
        let (mean, p99) = differences(&cpu, &gpu);
        assert!(
            mean <= 1.0 && p99 <= 4,
            "azimuth {azimuth}: mean {mean:.3}/255, p99 {p99}/255"
        );
        let without = RenderSettings {
            light_azimuth_gains: Vec::new(),
            ..settings
        };
        let plain = tone.to_srgb8(&render(&map, &without).unwrap());
        assert!(
            differences(&cpu, &plain).0 > 1.0,
            "azimuth {azimuth}: the gains changed nothing"
        );
    }
}

#[test]
#[ignore = "slow tier: cargo test -- --include-ignored"]
fn compressed_maps_match_the_cpu_reference() {
    let Some(context) = context() else {
        return;
    };
    let map = sample_map(96);
    let renderer = shadingmap::render::gpu::GpuRenderer::new(&context).unwrap();
    let tone = ToneMapping::default();
    let settings = RenderSettings {
        width: 256,
        height: 256,
        brdf: "phong:exponent=40,diffuse=0.4,specular=0.6"
            .parse()
            .unwrap(),
        ..RenderSettings::default()
    };
    for model in shadingmap::CompressionModel::all() {
        for (precision, texel_bytes) in [
            (shadingmap::Precision::F32, 16),
            (shadingmap::Precision::F16, 8),
            (shadingmap::Precision::U8, 4),
        ] {
            let compressed = shadingmap::compress(&map, model, precision).unwrap();
            let material = renderer
                .upload(&shadingmap::Material::Compressed(compressed.clone()))
                .unwrap();
            // Uploaded in the precision's own format: a layer per parameter, RGB in a
            // four-channel texel.
            assert_eq!(
                material.bytes,
                (96 * 96 * model.parameters_per_channel() * texel_bytes) as u64,
                "{model} {precision}"
            );
            let cpu = tone.to_srgb8(&render(&compressed, &settings).unwrap());
            let gpu = tone.to_srgb8(&renderer.render(&material, &settings).unwrap());
            let (mean, p99) = differences(&cpu, &gpu);
            assert!(
                mean <= 1.0 && p99 <= 4,
                "{model} {precision}: mean {mean:.3}/255, p99 {p99}/255"
            );
        }
    }
}

/// Mip chains made on the GPU filter a minified texture: a plane at a grazing angle with the
/// material repeated 24 times, one sample per pixel, is closer to a 64-sample CPU reference
/// with mipmaps than without.
#[test]
#[ignore = "slow tier: cargo test -- --include-ignored"]
fn mipmaps_reduce_aliasing_of_a_minified_material() {
    let Some(context) = context() else {
        return;
    };
    let map = sample_map(128);
    let base = RenderSettings {
        width: 160,
        height: 160,
        samples_per_pixel: 1,
        scene: SceneKind::Plane,
        camera: Camera {
            elevation_deg: 20.0,
            ..Camera::for_scene(SceneKind::Plane)
        },
        uv_repeat: 24.0,
        lights: vec![Light::directional(60.0, -70.0)],
        ..RenderSettings::default()
    };
    let reference = render(
        &map,
        &RenderSettings {
            samples_per_pixel: 64,
            ..base.clone()
        },
    )
    .unwrap();
    let renderer = shadingmap::render::gpu::GpuRenderer::new(&context).unwrap();
    let material = renderer.upload_full(&map).unwrap();
    let error = |mipmaps: bool| {
        let image = renderer
            .render(
                &material,
                &RenderSettings {
                    mipmaps,
                    ..base.clone()
                },
            )
            .unwrap();
        image
            .pixels
            .iter()
            .zip(&reference.pixels)
            .map(|(a, b)| (*a - *b).abs().element_sum() as f64)
            .sum::<f64>()
            / image.pixels.len() as f64
    };
    let (aliased, filtered) = (error(false), error(true));
    eprintln!("mean error against 64 spp: without mipmaps {aliased:.5}, with {filtered:.5}");
    assert!(
        filtered < aliased * 0.8,
        "without {aliased}, with {filtered}"
    );
}

/// Display output, tone-mapped and sRGB-encoded in the shader as the editor's viewport shows
/// it: into an sRGB target (the hardware encodes) and a plain Unorm one (the shader encodes), at
/// two exposures and both tone curves, it matches the CPU image put through the same
/// ToneMapping. Drawn inside a larger target at an offset through a viewport, as an editor
/// embeds it, it gives the same pixels there.
#[test]
#[ignore = "slow tier: cargo test -- --include-ignored"]
fn display_output_matches_the_cpu_tone_curve_and_embeds_at_an_offset() {
    let Some(context) = context() else {
        return;
    };
    use shadingmap::render::gpu::{GpuRenderer, Output};
    use shadingmap::render::ToneCurve;
    let map = sample_map(128);
    let renderer = GpuRenderer::new(&context).unwrap();
    let material = renderer.upload_full(&map).unwrap();
    let settings = RenderSettings {
        width: 192,
        height: 160,
        brdf: "ggx:roughness=0.3".parse::<BrdfModel>().unwrap(),
        ..RenderSettings::default()
    };
    let linear = render(&map, &settings).unwrap();
    let mut worst = (0.0f64, 0u8);
    for tone in [
        ToneMapping::default(),
        ToneMapping {
            exposure_stops: 1.5,
            curve: ToneCurve::Clamp,
        },
        ToneMapping {
            exposure_stops: -2.0,
            curve: ToneCurve::Filmic,
        },
    ] {
        let cpu = tone.to_srgb8(&linear);
        for format in [
            wgpu::TextureFormat::Rgba8UnormSrgb,
            wgpu::TextureFormat::Rgba8Unorm,
        ] {
            let gpu = renderer
                .render_display(&material, &settings, &tone, format)
                .unwrap();
            let (mean, p99) = differences(&cpu, &gpu);
            assert!(
                mean <= 1.0 && p99 <= 4,
                "{tone:?} {format:?}: mean {mean:.3}/255, p99 {p99}/255"
            );
            worst = (worst.0.max(mean), worst.1.max(p99));
        }
    }
    eprintln!(
        "display: worst mean {:.3}/255, worst p99 {}/255",
        worst.0, worst.1
    );

    // The same frame drawn at (37, 21) in a 256x224 target through a viewport.
    let tone = ToneMapping::default();
    let format = wgpu::TextureFormat::Rgba8UnormSrgb;
    let alone = renderer
        .render_display(&material, &settings, &tone, format)
        .unwrap();
    let (x0, y0, width, height) = (37u32, 21u32, 256u32, 224u32);
    let prepared = renderer
        .prepare(
            &material,
            &settings,
            Output::Display(format),
            &tone,
            [x0, y0],
        )
        .unwrap();
    let device = &context.device;
    let target = device.create_texture(&wgpu::TextureDescriptor {
        label: Some("editor frame"),
        size: wgpu::Extent3d {
            width,
            height,
            depth_or_array_layers: 1,
        },
        mip_level_count: 1,
        sample_count: 1,
        dimension: wgpu::TextureDimension::D2,
        format,
        usage: wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::COPY_SRC,
        view_formats: &[],
    });
    let view = target.create_view(&wgpu::TextureViewDescriptor::default());
    let mut encoder = device.create_command_encoder(&wgpu::CommandEncoderDescriptor::default());
    {
        let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
            label: Some("editor"),
            color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                view: &view,
                depth_slice: None,
                resolve_target: None,
                ops: wgpu::Operations {
                    load: wgpu::LoadOp::Clear(wgpu::Color::RED),
                    store: wgpu::StoreOp::Store,
                },
            })],
            ..Default::default()
        });
        pass.set_viewport(
            x0 as f32,
            y0 as f32,
            settings.width as f32,
            settings.height as f32,
            0.0,
            1.0,
        );
        renderer.paint(&prepared, &mut pass);
    }
    context.queue.submit([encoder.finish()]);
    let bytes = context.read_texture(&target).unwrap();
    let pixel = |x: u32, y: u32| &bytes[((y * width + x) * 4) as usize..][..3];
    for y in 0..settings.height {
        for x in 0..settings.width {
            let expected = &alone[((y * settings.width + x) * 3) as usize..][..3];
            assert_eq!(pixel(x0 + x, y0 + y), expected, "at ({x}, {y})");
        }
    }
    // Outside the viewport the target keeps its clear colour.
    assert_eq!(pixel(x0 - 1, y0), &[255, 0, 0]);
    assert_eq!(pixel(x0, y0 + settings.height), &[255, 0, 0]);
}
