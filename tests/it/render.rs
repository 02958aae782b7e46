//! The CPU reference renderer: a golden image of the bundled sample on a sphere, determinism
//! for any thread count, and every technique, scene and camera staying finite.

use crate::common;

use std::path::PathBuf;

use shadingmap::brdf::BrdfModel;
use shadingmap::pipeline::BuildOptions;
use shadingmap::render::scene::{Camera, Light, Projection};
use shadingmap::{render, RenderSettings, SceneKind, ShadingMap, Technique, ToneMapping};

fn sample_map() -> ShadingMap {
    let options = BuildOptions {
        size: Some(128),
        ..BuildOptions::default()
    };
    common::one_map(&common::bundled_sample(), &options, &|_| {})
        .unwrap()
        .0
}

fn settings(size: u32) -> RenderSettings {
    RenderSettings {
        width: size,
        height: size,
        ..RenderSettings::default()
    }
}

/// Compares 8-bit RGB with a tolerance: mean absolute difference at most 0.5/255 and no more
/// than 0.1% of channels off by more than 2/255. On failure writes the actual image and a
/// difference image (x8) beside the target folder. `UPDATE_SNAPSHOTS=1`, the variable that makes
/// egui_kittest rewrite the editor's snapshots, rewrites the reference too.
fn assert_matches_golden(name: &str, width: u32, height: u32, actual: &[u8]) {
    let golden = common::root()
        .join("tests/golden")
        .join(format!("{name}.png"));
    if std::env::var("UPDATE_SNAPSHOTS").is_ok_and(|value| value != "0" && value != "false") {
        shadingmap::io::png_image::write_png_rgb8(&golden, width, height, actual).unwrap();
        eprintln!("updated {}", golden.display());
        return;
    }
    let expected = image::open(&golden)
        .unwrap_or_else(|e| panic!("cannot read {}: {e}", golden.display()))
        .to_rgb8();
    assert_eq!((expected.width(), expected.height()), (width, height));
    let differences: Vec<u8> = expected
        .as_raw()
        .iter()
        .zip(actual)
        .map(|(&e, &a)| e.abs_diff(a))
        .collect();
    let mean = differences.iter().map(|&d| d as f64).sum::<f64>() / differences.len() as f64;
    let far = differences.iter().filter(|&&d| d > 2).count() as f64 / differences.len() as f64;
    if mean > 0.5 || far > 0.001 {
        let folder = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("golden-failures");
        std::fs::create_dir_all(&folder).unwrap();
        let write = |suffix: &str, bytes: &[u8]| {
            let path = folder.join(format!("{name}-{suffix}.png"));
            shadingmap::io::png_image::write_png_rgb8(&path, width, height, bytes).unwrap();
            path
        };
        let actual_path = write("actual", actual);
        let amplified: Vec<u8> = differences.iter().map(|&d| d.saturating_mul(8)).collect();
        let diff_path = write("diff", &amplified);
        panic!(
            "{name}: mean difference {mean:.3}/255, {:.3}% of channels off by more than 2/255; \
             wrote {} and {}",
            far * 100.0,
            actual_path.display(),
            diff_path.display()
        );
    }
}

#[test]
fn the_sample_sphere_matches_its_golden_image() {
    let map = sample_map();
    let image = render(&map, &settings(160)).unwrap();
    let bytes = ToneMapping::default().to_srgb8(&image);
    assert_matches_golden("weave_sphere", 160, 160, &bytes);
}

#[test]
fn the_same_settings_give_the_same_image_on_any_thread_count() {
    let map = sample_map();
    let settings = RenderSettings {
        samples_per_pixel: 5,
        ..settings(97)
    };
    let render_on = |threads: usize| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap()
            .install(|| render(&map, &settings).unwrap())
    };
    let one = render_on(1);
    assert_eq!(one, render_on(2));
    assert_eq!(one, render_on(7));
}

#[test]
fn every_technique_scene_and_camera_renders_finite_radiance() {
    let map = sample_map();
    for scene in [SceneKind::Sphere, SceneKind::Plane] {
        for projection in [
            Projection::Orthographic,
            Projection::Perspective {
                vertical_fov_deg: 40.0,
            },
        ] {
            for technique in Technique::ALL {
                for brdf in [
                    "lambert",
                    "phong:exponent=60",
                    "blinn-phong",
                    "ggx:roughness=0.2",
                ] {
                    let settings = RenderSettings {
                        scene,
                        technique,
                        brdf: brdf.parse::<BrdfModel>().unwrap(),
                        camera: Camera {
                            projection,
                            ..Camera::for_scene(scene)
                        },
                        lights: vec![
                            Light::directional(5.0, -10.0),
                            Light::Point {
                                position: glam::Vec3::new(0.0, 3.0, 2.0),
                                intensity: glam::Vec3::new(4.0, 3.0, 2.0),
                            },
                        ],
                        samples_per_pixel: 1,
                        ..settings(31)
                    };
                    let image = render(&map, &settings).unwrap();
                    assert!(image
                        .pixels
                        .iter()
                        .all(|p| p.is_finite() && p.min_element() >= 0.0));
                    let lit = image
                        .pixels
                        .iter()
                        .filter(|p| p.max_element() > 0.05)
                        .count();
                    assert!(
                        lit > 20,
                        "{scene:?} {technique:?} {brdf}: only {lit} lit pixels"
                    );
                }
            }
        }
    }
}

#[test]
fn impossible_settings_are_refused() {
    let map = sample_map();
    for bad in [
        RenderSettings {
            width: 0,
            ..settings(8)
        },
        RenderSettings {
            samples_per_pixel: 0,
            ..settings(8)
        },
        RenderSettings {
            uv_repeat: f32::NAN,
            ..settings(8)
        },
        RenderSettings {
            rho: Some(-1.0),
            ..settings(8)
        },
        RenderSettings {
            lights: vec![],
            ..settings(8)
        },
    ] {
        let message = render(&map, &bad).unwrap_err().to_string();
        assert!(message.contains("expected"), "{message}");
    }
}

#[test]
fn a_grazing_light_and_a_tiny_odd_image_stay_finite() {
    let map = sample_map();
    let settings = RenderSettings {
        lights: vec![Light::directional(0.5, -1.0)],
        brdf: "phong:exponent=1000,diffuse=0,specular=1".parse().unwrap(),
        ..settings(3)
    };
    let image = render(&map, &settings).unwrap();
    assert!(image.pixels.iter().all(|p| p.is_finite()));
}
