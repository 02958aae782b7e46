//! Relight as photographed: a material built without one of its photographs, rendered from
//! straight above under that photograph's light (its `dirs.lp` angles as given) with the
//! capture's own BRDF, is lit from the same side and is as bright as the photograph.

use shadingmap::capture::{load_capture, CapturedImage, ImageOverride};
use shadingmap::pipeline::resample_capture;
use shadingmap::shading_map::ShadingSource;
use shadingmap::{
    make_material, render, write_sample_capture, BrdfChoice, BuildOptions, Camera, CaptureOptions,
    LightSelection, LinearImage, Material, RenderSettings, SampleKind, SampleLighting, SceneKind,
    SectorCount,
};

const SIZE: u32 = 64;

/// A dome of the procedural stone and the photograph to hold out (one high on a ring, well
/// inside the dome, so every sector count has lights around it), resampled as the build does.
fn dome_and_held_out(folder: &std::path::Path) -> (std::path::PathBuf, CapturedImage) {
    let capture = folder.join("dome");
    write_sample_capture(SampleKind::Stone, SIZE, SampleLighting::Dome, &capture).unwrap();
    let options = CaptureOptions {
        selection: LightSelection::All,
        ..CaptureOptions::default()
    };
    let loaded = load_capture(&capture, &options).unwrap();
    let images = resample_capture(&loaded, None, Some(SIZE)).unwrap().images;
    let held_out = images
        .iter()
        .filter(|i| (30.0..50.0).contains(&i.light.elevation_deg))
        .max_by(|a, b| {
            // Off the arc (azimuth 0), so a light turned wrong would show.
            let away = |i: &CapturedImage| (i.light.azimuth_deg - 100.0).abs();
            away(b).total_cmp(&away(a))
        })
        .unwrap()
        .clone();
    (capture, held_out)
}

/// The material built from every photograph but `held_out`, with `sectors`.
fn built_without(
    capture: &std::path::Path,
    held_out: &CapturedImage,
    sectors: SectorCount,
) -> Material {
    let options = BuildOptions {
        capture: CaptureOptions {
            selection: LightSelection::All,
            overrides: vec![ImageOverride {
                file: held_out.path.file_name().unwrap().into(),
                exclude: true,
                elevation_deg: None,
                azimuth_deg: None,
            }],
            ..CaptureOptions::default()
        },
        size: Some(SIZE),
        azimuth_sectors: sectors,
        ..BuildOptions::default()
    };
    Material::Full(make_material(capture, &options).unwrap().material)
}

/// The plane seen from straight above, filling the picture texel for texel, under a light of
/// `azimuth_deg` at the held-out photograph's elevation, with the capture's BRDF and rho.
fn seen_from_above(material: &Material, elevation_deg: f32, azimuth_deg: f32) -> RenderSettings {
    let (brdf, rho, light_azimuth_gains) = BrdfChoice::Capture.resolve(material).unwrap();
    RenderSettings {
        width: SIZE,
        height: SIZE,
        samples_per_pixel: 1,
        scene: SceneKind::Plane,
        camera: Camera {
            elevation_deg: 90.0,
            half_extent: 1.0,
            ..Camera::for_scene(SceneKind::Plane)
        },
        lights: vec![shadingmap::Light::directional(elevation_deg, azimuth_deg)],
        brdf,
        rho,
        light_azimuth_gains,
        uv_repeat: 1.0,
        ..RenderSettings::default()
    }
}

/// Pearson correlation of the luminance of two images.
fn correlation(a: &LinearImage, b: &LinearImage) -> f64 {
    let luminance = |image: &LinearImage| -> Vec<f64> {
        image
            .pixels
            .iter()
            .map(|p| (p.x + p.y + p.z) as f64 / 3.0)
            .collect()
    };
    let (a, b) = (luminance(a), luminance(b));
    let mean = |v: &[f64]| v.iter().sum::<f64>() / v.len() as f64;
    let (ma, mb) = (mean(&a), mean(&b));
    let (mut ab, mut aa, mut bb) = (0.0, 0.0, 0.0);
    for (x, y) in a.iter().zip(&b) {
        ab += (x - ma) * (y - mb);
        aa += (x - ma) * (x - ma);
        bb += (y - mb) * (y - mb);
    }
    ab / (aa * bb).sqrt()
}

/// RMS of `render - photograph` as it is, and after the one scale that fits it best.
fn raw_and_rescaled_rms(render: &LinearImage, photograph: &LinearImage) -> (f64, f64) {
    let pairs: Vec<(f64, f64)> = render
        .pixels
        .iter()
        .zip(&photograph.pixels)
        .flat_map(|(r, p)| (0..3).map(move |c| (r[c] as f64, p[c] as f64)))
        .collect();
    let count = pairs.len() as f64;
    let rms = |scale: f64| {
        (pairs
            .iter()
            .map(|(r, p)| (scale * r - p).powi(2))
            .sum::<f64>()
            / count)
            .sqrt()
    };
    let scale = pairs.iter().map(|(r, p)| r * p).sum::<f64>()
        / pairs.iter().map(|(r, _)| r * r).sum::<f64>();
    (rms(1.0), rms(scale))
}

/// The two checks of a render against the photograph it stands for, and the same light
/// turned by 90 degrees: lit from the photograph's side (where the material reads the light's
/// azimuth: the paper's one map cannot) and as bright as it.
fn assert_relit_as_photographed(
    label: &str,
    render_with: impl Fn(&RenderSettings) -> LinearImage,
    material: &Material,
    held_out: &CapturedImage,
) {
    let light = held_out.light;
    let photograph = &held_out.image;
    let as_given = render_with(&seen_from_above(
        material,
        light.elevation_deg,
        light.azimuth_deg,
    ));
    let turned = render_with(&seen_from_above(
        material,
        light.elevation_deg,
        light.azimuth_deg + 90.0,
    ));
    let (same_side, turned_side) = (
        correlation(&as_given, photograph),
        correlation(&turned, photograph),
    );
    let (raw, rescaled) = raw_and_rescaled_rms(&as_given, photograph);
    eprintln!(
        "{label}: correlation {same_side:.3} (turned 90 degrees: {turned_side:.3}); RMS raw \
         {raw:.5}, rescaled {rescaled:.5}"
    );
    assert!(
        same_side > 0.5 && (!material.reads_azimuth() || same_side > turned_side + 0.1),
        "{label}: lit from another side: correlation {same_side:.3}, turned {turned_side:.3}"
    );
    assert!(
        raw <= 1.3 * rescaled,
        "{label}: wrong brightness: raw RMS {raw:.5} against {rescaled:.5} after rescaling"
    );
}

#[test]
fn a_render_under_a_left_out_photographs_light_is_lit_and_bright_as_it() {
    let folder = tempfile::tempdir().unwrap();
    let (capture, held_out) = dome_and_held_out(folder.path());
    for sectors in [SectorCount::One, SectorCount::Fixed(8)] {
        let material = built_without(&capture, &held_out, sectors);
        assert_relit_as_photographed(
            &format!("{sectors} sectors, CPU"),
            |settings| render(&material, settings).unwrap(),
            &material,
            &held_out,
        );
    }
}

#[test]
#[ignore = "slow tier: cargo test -- --include-ignored"]
fn the_gpu_relights_as_photographed_too() {
    let folder = tempfile::tempdir().unwrap();
    let (capture, held_out) = dome_and_held_out(folder.path());
    let material = built_without(&capture, &held_out, SectorCount::Fixed(8));
    let Some(_) = shadingmap::render::gpu::render_material_headless(
        &material,
        &seen_from_above(&material, 45.0, 0.0),
    )
    .unwrap() else {
        if std::env::var_os("SHADINGMAP_CI").is_some() {
            panic!("no GPU adapter: CI installs Mesa's lavapipe, so one must exist");
        }
        eprintln!("SKIPPED: no GPU adapter (install mesa-vulkan-drivers for lavapipe)");
        return;
    };
    assert_relit_as_photographed(
        "8 sectors, GPU",
        |settings| {
            shadingmap::render::gpu::render_material_headless(&material, settings)
                .unwrap()
                .unwrap()
                .0
        },
        &material,
        &held_out,
    );
}
