//! Make a material tile: patch-based synthesis of every slice at once (DESIGN, "synthesize"),
//! then the tile repeated 2x2 on a plane, where a seam would show:
//! `cargo run --release --example 02_make_it_tile`.
//!
//! The same with the command line:
//!
//! ```sh
//! shadingmap build assets/captures/leather -o out/leather --size 128 --tile --tile-size 256
//! shadingmap render out/leather/shading_map.exr -o out/leather-2x2.png --scene plane \
//!   --view-elevation 90 --repeat 2 --size 512
//! ```

use std::path::Path;

use shadingmap::{
    make_material, make_tileable, render, write_png_rgb8, write_shading_map, BuildOptions, Camera,
    RenderSettings, SamplePrecision, SceneKind, SynthesisOptions, ToneMapping,
};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let capture = Path::new(env!("CARGO_MANIFEST_DIR")).join("assets/captures/leather");
    let options = BuildOptions {
        size: Some(128),
        ..BuildOptions::default()
    };
    let exemplar = make_material(&capture, &options)?.material;

    // Twice the exemplar's size; the patch and overlap default to the paper-sized capture's.
    let tile = make_tileable(&exemplar, &SynthesisOptions::new(256, 256))?;
    println!(
        "tiled {}x{} with {}-texel patches overlapping by {}",
        tile.material.size().0,
        tile.material.size().1,
        tile.patch,
        tile.overlap
    );

    let output = Path::new("out/examples");
    std::fs::create_dir_all(output)?;
    write_shading_map(
        &output.join("leather-tile.exr"),
        &tile.material,
        SamplePrecision::Half,
    )?;
    // The plane seen from straight above, its texture repeated twice each way.
    let settings = RenderSettings {
        width: 512,
        height: 512,
        scene: SceneKind::Plane,
        camera: Camera {
            elevation_deg: 90.0,
            ..Camera::for_scene(SceneKind::Plane)
        },
        uv_repeat: 2.0,
        ..RenderSettings::default()
    };
    let image = render(&tile.material, &settings)?;
    let path = output.join("leather-2x2.png");
    let pixels = ToneMapping::default().to_srgb8(&image);
    write_png_rgb8(&path, image.width, image.height, &pixels)?;
    println!("wrote {}", path.display());
    Ok(())
}
