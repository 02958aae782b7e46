//! Sectors on the GPU: the preview blends and decodes them as the CPU renderer does.

use super::*;
use shadingmap::render::gpu::{GpuContext, GpuRenderer};

/// The headless device, or None (with a message) where no adapter exists; under CI
/// (`SHADINGMAP_CI`), where lavapipe is installed, a missing one fails the test.
fn gpu_context() -> Option<GpuContext> {
    let context = GpuContext::headless().expect("a GPU device");
    if context.is_none() {
        if std::env::var_os("SHADINGMAP_CI").is_some() {
            panic!("no GPU adapter: CI installs Mesa's lavapipe, so one must exist");
        }
        eprintln!("SKIPPED: no GPU adapter (install mesa-vulkan-drivers for lavapipe)");
    }
    context
}

#[test]
#[ignore = "slow tier: cargo test -- --include-ignored"]
fn the_gpu_preview_blends_sectors_as_the_cpu_does() {
    let Some(context) = gpu_context() else {
        return;
    };
    let sectors = built(4, 64);
    let renderer = GpuRenderer::new(&context).unwrap();
    let material = renderer.upload_full(&sectors).unwrap();
    // Every compressed model, each sector decoded in the shader with its own scales and basis.
    let compressed: Vec<_> = ["power", "quadratic", "pca:3"]
        .iter()
        .map(|model| {
            let model = model.parse::<CompressionModel>().unwrap();
            let sectors = compress(&sectors, model, Precision::U8).unwrap();
            let material = renderer.upload_compressed(&sectors).unwrap();
            (sectors, material)
        })
        .collect();
    let tone = shadingmap::ToneMapping::default();
    let cases = [20.0, 75.0, 135.0, 200.0, 250.0, 330.0].map(|azimuth| (azimuth, None));
    let compressed_cases = [(75.0, Some(0)), (200.0, Some(1)), (300.0, Some(2))];
    for (azimuth, model) in cases.into_iter().chain(compressed_cases) {
        let settings = RenderSettings {
            width: 160,
            height: 160,
            lights: vec![shadingmap::Light::directional(35.0, azimuth)],
            ..RenderSettings::default()
        };
        let (cpu, gpu) = match model {
            Some(index) => {
                let (sectors, material) = &compressed[index];
                (
                    render(sectors, &settings),
                    renderer.render(material, &settings),
                )
            }
            None => (
                render(&sectors, &settings),
                renderer.render(&material, &settings),
            ),
        };
        let (cpu, gpu) = (tone.to_srgb8(&cpu.unwrap()), tone.to_srgb8(&gpu.unwrap()));
        let mut differences: Vec<u8> = cpu.iter().zip(&gpu).map(|(a, b)| a.abs_diff(*b)).collect();
        let mean = differences.iter().map(|&d| d as f64).sum::<f64>() / differences.len() as f64;
        differences.sort_unstable();
        let p99 = differences[(differences.len() - 1) * 99 / 100];
        assert!(
            mean <= 1.0 && p99 <= 4,
            "light azimuth {azimuth} (compressed model {model:?}): mean {mean:.3}/255, p99 {p99}/255"
        );
    }
}

/// A compressed material of 24 sectors of PCA with 3 components (72 parameter layers, a basis
/// of 24 x 3 x 8 values) renders on the GPU as on the CPU: its decoding tables are sized from
/// the material and the adapter, not from constants of the shader.
#[test]
#[ignore = "slow tier: cargo test -- --include-ignored"]
fn a_compressed_map_of_24_sectors_renders_on_the_gpu_as_on_the_cpu() {
    let Some(context) = gpu_context() else {
        return;
    };
    let sectors = built(24, 24);
    assert_eq!(sectors.count(), 24);
    let compressed = compress(&sectors, "pca:3".parse().unwrap(), Precision::F16).unwrap();
    let renderer = GpuRenderer::new(&context).unwrap();
    let material = renderer
        .upload(&Material::Compressed(compressed.clone()))
        .unwrap();
    let tone = shadingmap::ToneMapping::default();
    for azimuth in [10.0, 100.0, 190.0, 280.0] {
        let settings = RenderSettings {
            width: 96,
            height: 96,
            lights: vec![shadingmap::Light::directional(35.0, azimuth)],
            ..RenderSettings::default()
        };
        let cpu = tone.to_srgb8(&render(&compressed, &settings).unwrap());
        let gpu = tone.to_srgb8(&renderer.render(&material, &settings).unwrap());
        let mean = cpu
            .iter()
            .zip(&gpu)
            .map(|(a, b)| a.abs_diff(*b) as f64)
            .sum::<f64>()
            / cpu.len() as f64;
        assert!(mean <= 1.0, "light azimuth {azimuth}: mean {mean:.3}/255");
    }
}
