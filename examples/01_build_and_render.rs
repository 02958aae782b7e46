//! Build a shading map from the bundled sample and render it with two BRDFs, through the
//! library API: `cargo run --release --example 01_build_and_render`.

use std::path::Path;

use shadingmap::{
    make_material, render, write_png_rgb8, BrdfModel, BuildOptions, RenderSettings, ToneMapping,
};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let capture = Path::new(env!("CARGO_MANIFEST_DIR")).join("assets/captures/weave");
    let options = BuildOptions {
        size: Some(256),
        ..BuildOptions::default()
    };
    // The paper's material: one sector (the map renders the same whatever the light's azimuth).
    let (map, report) = make_material(&capture, &options, &|_| {})?;
    println!("{}; a_max {:.4}", report.selection.describe(), report.a_max);

    let output = Path::new("out/examples");
    std::fs::create_dir_all(output)?;
    for brdf in ["phong:exponent=5", "ggx:roughness=0.25,f0=0.04"] {
        let settings = RenderSettings {
            width: 320,
            height: 320,
            brdf: brdf.parse::<BrdfModel>()?,
            ..RenderSettings::default()
        };
        let image = render(&map, &settings)?;
        let name = brdf.split(':').next().unwrap_or("render");
        let path = output.join(format!("{name}.png"));
        write_png_rgb8(
            &path,
            image.width,
            image.height,
            &ToneMapping::default().to_srgb8(&image),
        )?;
        println!("wrote {}", path.display());
    }
    Ok(())
}
