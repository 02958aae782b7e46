//! Export for an engine (DESIGN, "export"): the map as a KTX2 texture array, a layered OpenEXR
//! and PNGs, its compressed parameters beside it, shader snippets in WGSL and GLSL that look it
//! up, and a manifest that lists every file. `cargo run --release --example 06_export_for_an_engine`.
//!
//! The same with the command line:
//!
//! ```sh
//! shadingmap build assets/captures/weave -o out/weave --size 256
//! shadingmap export out/weave/shading_map.exr -o out/weave-engine --model pca:3 --precision f16
//! ```

use std::path::Path;

use shadingmap::{
    compress, export_material, make_material, BrdfModel, BuildOptions, CompressionModel,
    ExportOptions, Precision,
};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let capture = Path::new(env!("CARGO_MANIFEST_DIR")).join("assets/captures/weave");
    let options = BuildOptions {
        size: Some(256),
        ..BuildOptions::default()
    };
    let material = make_material(&capture, &options)?.material;
    // Three principal curves per texel: nine values where the full map holds 24.
    let compressed = compress(
        &material,
        CompressionModel::Pca { components: 3 },
        Precision::F16,
    )?;

    let export = ExportOptions {
        // The BRDF the snippets evaluate: the engine's material parameters start here.
        brdf: "phong:exponent=30".parse::<BrdfModel>()?,
        ..ExportOptions::default()
    };
    let folder = Path::new("out/examples/weave-engine");
    let manifest = export_material(&material, Some(&compressed), &export, folder)?;
    for file in &manifest.files {
        println!(
            "{:>9} bytes  {}: {}",
            file.bytes,
            file.file.display(),
            file.holds
        );
    }
    Ok(())
}
