//! The wgpu preview renderer without a window (DESIGN, "render"): the same sphere on the GPU
//! and on the CPU reference renderer, and how far apart they are. Runs on any adapter (Mesa's
//! lavapipe too); says so where there is none.
//! `cargo run --release --features gpu --example 05_headless_gpu_render`.
//!
//! The same with the command line:
//!
//! ```sh
//! shadingmap build assets/captures/weave -o out/weave --size 256
//! shadingmap render out/weave/shading_map.exr -o out/gpu.png --gpu --size 256
//! shadingmap render out/weave/shading_map.exr -o out/cpu.png --size 256
//! ```

use std::path::Path;

use shadingmap::{
    make_material, render, write_png_rgb8, BuildOptions, GpuContext, GpuRenderer, Material,
    RenderSettings, ToneMapping,
};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let capture = Path::new(env!("CARGO_MANIFEST_DIR")).join("assets/captures/weave");
    let options = BuildOptions {
        size: Some(256),
        ..BuildOptions::default()
    };
    let material = Material::Full(make_material(&capture, &options)?.material);

    let Some(context) = GpuContext::headless()? else {
        println!("no GPU adapter here (for a software one: apt-get install mesa-vulkan-drivers)");
        return Ok(());
    };
    println!("rendering on {}", context.describe());
    let renderer = GpuRenderer::new(&context)?;
    // Upload once; every frame after that is a draw with new settings.
    let uploaded = renderer.upload(&material)?;
    let settings = RenderSettings {
        width: 256,
        height: 256,
        ..RenderSettings::default()
    };
    let on_gpu = renderer.render(&uploaded, &settings)?;
    let on_cpu = render(&material, &settings)?;

    let tone = ToneMapping::default();
    let (gpu_pixels, cpu_pixels) = (tone.to_srgb8(&on_gpu), tone.to_srgb8(&on_cpu));
    let mean_difference = gpu_pixels
        .iter()
        .zip(&cpu_pixels)
        .map(|(&a, &b)| a.abs_diff(b) as f64)
        .sum::<f64>()
        / gpu_pixels.len() as f64;
    println!("GPU against CPU: a mean difference of {mean_difference:.3}/255 per channel");

    let output = Path::new("out/examples");
    std::fs::create_dir_all(output)?;
    write_png_rgb8(&output.join("gpu.png"), 256, 256, &gpu_pixels)?;
    println!("wrote {}", output.join("gpu.png").display());
    Ok(())
}
