//! Hard cases across the whole pipeline (issue 12): each capture goes through linearization,
//! the slice budget, every compressed model at every precision, the four lookups and the
//! reference renderer, and every output must stay finite, or be refused with a clear error.

use crate::common;

use glam::{Vec2, Vec3};
use shadingmap::capture::{CapturedImage, LightDirection};
use shadingmap::lookup::{lookup, shade, ShadingPoint};
use shadingmap::shading_map::{fewest_slices, reproduction_error};
use shadingmap::{
    linearize, render, AboveMax, BrdfModel, Camera, CompressionModel, Light, LinearImage,
    Precision, Projection, RenderSettings, SceneKind, ShadingMap, ShadingSource, Technique,
};

/// Images of one pattern (varied per image by `shift`) at `levels`, lit from `elevations`.
fn captured(levels: &[f32], elevations: &[f32], size: (u32, u32)) -> Vec<CapturedImage> {
    levels
        .iter()
        .zip(elevations)
        .enumerate()
        .map(|(shift, (&level, &elevation_deg))| {
            let mut image = common::patterned_image(size.0, size.1, level);
            let texels = image.pixels.len();
            image.pixels.rotate_left(shift % texels);
            CapturedImage {
                path: format!("{elevation_deg}.png").into(),
                light: LightDirection {
                    elevation_deg,
                    azimuth_deg: 0.0,
                },
                image,
            }
        })
        .collect()
}

fn all_finite(image: &LinearImage, what: &str) {
    assert!(
        image
            .pixels
            .iter()
            .all(|p| p.is_finite() && p.min_element() >= 0.0),
        "{what}: a non-finite or negative value"
    );
}

/// Renders `source` with every technique on the sphere and on the plane seen almost edge-on;
/// an overflow must be refused with the advice, never returned.
fn renders_stay_finite(source: &dyn ShadingSource, what: &str) {
    for technique in Technique::ALL {
        for (scene, elevation_deg) in [(SceneKind::Sphere, 0.0), (SceneKind::Plane, 1.0)] {
            let settings = RenderSettings {
                width: 9,
                height: 7,
                samples_per_pixel: 2,
                scene,
                camera: Camera {
                    projection: Projection::Orthographic,
                    elevation_deg,
                    azimuth_deg: 0.0,
                    half_extent: 1.1,
                },
                lights: vec![
                    Light::directional(0.5, -70.0),
                    Light::directional(60.0, 110.0),
                ],
                technique,
                brdf: "phong:exponent=60".parse().unwrap(),
                ..RenderSettings::default()
            };
            match render(source, &settings) {
                Ok(image) => all_finite(&image, what),
                Err(error) => assert!(
                    error.to_string().contains("overflows"),
                    "{what}, {technique:?}: {error}"
                ),
            }
        }
    }
}

/// Linearizes at `slices`, then checks every later stage; returns the map.
fn through_the_pipeline(images: &[CapturedImage], slices: usize, what: &str) -> ShadingMap {
    let map = linearize(images, slices)
        .unwrap_or_else(|e| panic!("{what}: {e}"))
        .map;
    for slice in &map.slices {
        all_finite(slice, what);
    }
    assert!(reproduction_error(images, &map).is_finite(), "{what}");
    renders_stay_finite(&map, what);
    let mut models = vec![
        CompressionModel::Power,
        CompressionModel::PowerFree,
        CompressionModel::Quadratic,
    ];
    models.extend((1..=slices.min(4)).map(|components| CompressionModel::Pca { components }));
    for model in models {
        for precision in Precision::ALL {
            match shadingmap::compress(&map, model, precision).and_then(|c| c.into_one("one map")) {
                Ok(compressed) => {
                    for layer in [0.0, 0.5, (slices - 1) as f32] {
                        for texel in 0..(map.width() * map.height()) as usize {
                            for channel in 0..3 {
                                let value = compressed.decode(texel, channel, layer);
                                assert!(value.is_finite(), "{what}, {model} {precision}");
                            }
                        }
                    }
                    renders_stay_finite(&compressed, what);
                }
                // Only a precision too narrow for the parameters may be refused, saying so.
                Err(error) => assert!(
                    error.to_string().contains("wider precision"),
                    "{what}, {model} {precision}: {error}"
                ),
            }
        }
    }
    map
}

const FOUR: [f32; 4] = [10.0, 35.0, 60.0, 85.0];

#[test]
fn radiance_that_falls_as_the_light_rises_as_a_metal_does() {
    let images = captured(&[0.9, 0.6, 0.4, 0.2], &FOUR, (6, 5));
    let result = linearize(&images, 8).unwrap();
    assert!(result.warnings.iter().any(|w| w.contains("does not rise")));
    through_the_pipeline(&images, 8, "falling radiance");
    // And the ground-truth metal itself, whose highlights come and go along the arc.
    let metal = shadingmap::SampleKind::Metal.material(24);
    let arc: Vec<CapturedImage> = FOUR
        .iter()
        .map(|&elevation_deg| {
            let light = LightDirection {
                elevation_deg,
                azimuth_deg: 0.0,
            };
            CapturedImage {
                path: "metal".into(),
                light,
                image: shadingmap::ground_truth::photograph::photograph(&metal, light, 1.0),
            }
        })
        .collect();
    through_the_pipeline(&arc, 8, "metal");
}

#[test]
fn two_images_of_equal_average_radiance() {
    let images = captured(&[0.2, 0.5, 0.5, 0.9], &FOUR, (7, 5));
    through_the_pipeline(&images, 8, "equal averages");
}

#[test]
fn one_image_far_brighter_than_the_rest() {
    let images = captured(&[0.01, 0.02, 0.03, 500.0], &FOUR, (5, 5));
    let map = through_the_pipeline(&images, 8, "one far brighter");
    // The dim images all fall below slice 1: the lookup there is slice 1 scaled toward black.
    let r1 = map.metadata.slice_radiances[1] as f32;
    let uv = Vec2::new(0.5, 0.5);
    let at_tenth = lookup(&map, uv, r1 * 0.1, AboveMax::Scale);
    let at_one = lookup(&map, uv, r1, AboveMax::Scale);
    assert!((at_tenth - at_one * 0.1).abs().max_element() < 1e-6 * at_one.max_element().max(1.0));
}

#[test]
fn an_all_black_image_among_normal_ones() {
    let images = captured(&[0.3, 0.0, 0.6, 0.8], &FOUR, (6, 6));
    through_the_pipeline(&images, 6, "a black image");
}

#[test]
fn saturated_highlights_are_named_and_build() {
    // Most texels clipped at white in the two highest images: the import warns, the map builds.
    let folder = tempfile::tempdir().unwrap();
    common::write_lp_capture(
        folder.path(),
        &[(0.2, 10.0), (0.6, 35.0), (4.0, 60.0), (6.0, 85.0)],
        (16, 16),
    );
    let capture = shadingmap::load_capture(folder.path(), &Default::default()).unwrap();
    let resampled = shadingmap::capture::stack::resample_capture(&capture, None, Some(16)).unwrap();
    assert!(
        resampled.warnings.iter().any(|w| w.contains("clipped")),
        "{:?}",
        resampled.warnings
    );
    through_the_pipeline(&resampled.images, 8, "saturated");
}

#[test]
fn hdr_from_a_millionth_to_a_hundred_thousand() {
    let mut images = captured(&[1e-6, 1e-2, 10.0, 1e5], &FOUR, (5, 4));
    images[3].image.pixels[3] = Vec3::new(1e5, 1e-6, 0.0);
    through_the_pipeline(&images, 8, "huge dynamic range");
}

#[test]
fn grazing_light_and_grazing_view_give_finite_light() {
    let images = captured(&[0.1, 0.3, 0.5, 0.7], &FOUR, (4, 4));
    let map = linearize(&images, 8).unwrap().map;
    let brdf: BrdfModel = "phong:exponent=60".parse().unwrap();
    for (view_z, light_z) in [(1e-7f32, 1.0f32), (1.0, 1e-7), (1e-7, 1e-7), (0.0, 0.5)] {
        let view = Vec3::new((1.0 - view_z * view_z).sqrt(), 0.0, view_z);
        let light = Vec3::new(-(1.0 - light_z * light_z).sqrt(), 0.0, light_z);
        for technique in Technique::ALL {
            let value = shade(
                &map,
                technique,
                &brdf,
                &shadingmap::lookup::Response::rho(map.metadata.rho),
                AboveMax::Scale,
                &ShadingPoint {
                    uv: Vec2::new(0.3, 0.7),
                    view,
                    light,
                    incident: Vec3::ONE,
                },
            );
            assert!(
                value.is_finite() && value.min_element() >= 0.0,
                "{technique:?}: {value}"
            );
        }
    }
}

#[test]
fn rho_far_above_a_max() {
    let images = captured(&[1e-4, 2e-4, 5e-4, 1e-3], &FOUR, (4, 4));
    let map = linearize(&images, 8).unwrap().map;
    for above_max in [AboveMax::Clamp, AboveMax::Scale] {
        let settings = RenderSettings {
            width: 8,
            height: 8,
            rho: Some(shadingmap::render::scene::MAX_RHO),
            above_max,
            brdf: "phong:exponent=1000".parse().unwrap(),
            ..RenderSettings::default()
        };
        match render(&map, &settings) {
            Ok(image) => all_finite(&image, "rho far above a_max"),
            Err(error) => assert!(error.to_string().contains("lower rho"), "{error}"),
        }
    }
    // Clamped, the brightest a lookup can read is the top slice.
    let top = map.slices.last().unwrap().pixels[5];
    let uv = Vec2::new(1.5 / 4.0, 1.5 / 4.0);
    assert!((lookup(&map, uv, 1e6, AboveMax::Clamp) - top).length() < 1e-6);
}

#[test]
fn one_and_two_texel_maps() {
    for size in [(1, 1), (2, 2), (1, 3)] {
        let images = captured(&[0.1, 0.3, 0.5, 0.7], &FOUR, size);
        let what = format!("{}x{}", size.0, size.1);
        let map = through_the_pipeline(&images, 8, &what);
        let (auto, choice) = fewest_slices(&images, 0.5).unwrap();
        assert_eq!(auto.map.slice_count(), choice.slices);
        let tiled = shadingmap::tile_map(&map, 3, 2);
        assert_eq!(tiled.width(), 3 * size.0);
    }
}

#[test]
fn two_and_sixty_four_slices() {
    let images = captured(
        &[0.1, 0.25, 0.5, 0.55, 0.9],
        &[10.0, 30.0, 50.0, 70.0, 88.0],
        (5, 3),
    );
    for slices in [2, 64] {
        let map = through_the_pipeline(&images, slices, &format!("{slices} slices"));
        assert_eq!(map.slice_count(), slices);
    }
}
