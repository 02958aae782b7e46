//! Build a shading map from the bundled sample and render it with two BRDFs (paper sections 3
//! and 4): `cargo run --release --example 01_build_and_render`.
//!
//! The same with the command line:
//!
//! ```sh
//! shadingmap build assets/captures/weave -o out/weave --size 256
//! shadingmap render out/weave/shading_map.exr -o out/phong.png --size 320 --brdf phong:exponent=5
//! shadingmap render out/weave/shading_map.exr -o out/ggx.png --size 320 \
//!   --brdf ggx:roughness=0.25,f0=0.04
//! ```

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
    // The paper's material: one sector (it renders the same whatever the light's azimuth).
    let made = make_material(&capture, &options)?;
    println!(
        "{}; a_max {:.4}",
        made.report.selection.describe(),
        made.report.a_max
    );

    let output = Path::new("out/examples");
    std::fs::create_dir_all(output)?;
    for brdf in ["phong:exponent=5", "ggx:roughness=0.25,f0=0.04"] {
        let settings = RenderSettings {
            width: 320,
            height: 320,
            brdf: brdf.parse::<BrdfModel>()?,
            ..RenderSettings::default()
        };
        let image = render(&made.material, &settings)?;
        let name = brdf.split(':').next().unwrap_or("render");
        let path = output.join(format!("{name}.png"));
        let pixels = ToneMapping::default().to_srgb8(&image);
        write_png_rgb8(&path, image.width, image.height, &pixels)?;
        println!("wrote {}", path.display());
    }
    Ok(())
}
