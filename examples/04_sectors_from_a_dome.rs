//! Maps per sector of light azimuth from a dome capture (beyond the paper, DESIGN "what we
//! add"): the paper's one map reads the same whatever side the light comes from, sectors let
//! the shadows turn with it. `cargo run --release --example 04_sectors_from_a_dome`.
//!
//! The same with the command line:
//!
//! ```sh
//! shadingmap generate weave -o out/weave-dome --size 96 --dome
//! shadingmap build out/weave-dome -o out/weave-sectors --size 96 --azimuth-sectors 4
//! shadingmap render out/weave-sectors/shading_map.exr -o out/from-east.png --scene plane \
//!   --view-elevation 90 --brdf lambert --light-elevation 35 --light-azimuth 0
//! shadingmap render out/weave-sectors/shading_map.exr -o out/from-west.png --scene plane \
//!   --view-elevation 90 --brdf lambert --light-elevation 35 --light-azimuth 180
//! ```

use std::path::Path;

use shadingmap::{
    make_material, render, write_sample_capture, BrdfModel, BuildOptions, Camera, CaptureOptions,
    Lambert, Light, LightSelection, RenderSettings, SampleKind, SampleLighting, SceneKind,
    SectorCount,
};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    // A procedural weave photographed from 82 lights: the paper's arc and six rings around it.
    let dome = Path::new("out/examples/weave-dome");
    write_sample_capture(SampleKind::Weave, 96, SampleLighting::Dome, dome)?;

    let sectors = BuildOptions {
        // Sectors take every light above the horizon, not one arc.
        capture: CaptureOptions {
            selection: LightSelection::All,
            ..CaptureOptions::default()
        },
        size: Some(96),
        azimuth_sectors: SectorCount::Fixed(4),
        ..BuildOptions::default()
    };
    let one_arc = BuildOptions {
        size: Some(96),
        ..BuildOptions::default()
    };

    for (name, options) in [("the paper's one map", one_arc), ("4 sectors", sectors)] {
        let material = make_material(dome, &options)?.material;
        // The material seen from straight above under a light 35 degrees high, from the east
        // and then from the west: with one map the two are the same picture.
        let lit_from = |azimuth_deg: f32| {
            render(
                &material,
                &RenderSettings {
                    width: 96,
                    height: 96,
                    scene: SceneKind::Plane,
                    camera: Camera {
                        elevation_deg: 90.0,
                        ..Camera::for_scene(SceneKind::Plane)
                    },
                    brdf: BrdfModel::Lambert(Lambert { albedo: 1.0 }),
                    lights: vec![Light::directional(35.0, azimuth_deg)],
                    ..RenderSettings::default()
                },
            )
        };
        let (east, west) = (lit_from(0.0)?, lit_from(180.0)?);
        let difference = east
            .pixels
            .iter()
            .zip(&west.pixels)
            .map(|(a, b)| (*a - *b).abs().element_sum() / 3.0)
            .sum::<f32>()
            / east.pixels.len() as f32;
        println!(
            "{name}: {} sector(s); turning the light half a circle changes the radiance by a \
             mean {difference:.4}",
            material.count()
        );
    }
    Ok(())
}
