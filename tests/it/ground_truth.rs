//! The ground truth: procedural materials whose BTF is rendered with self-shadowing and masking.
//! Checked against what can be worked out by hand: a flat surface is its BRDF, a wall casts a
//! shadow of the length its height gives, a slanted view sees the wall in front of a texel, the
//! true render agrees with the capture, and every material tiles.

use glam::{Vec2, Vec3};
use shadingmap::brdf::{BrdfModel, Lambert, ModifiedPhong};
use shadingmap::capture::LightDirection;
use shadingmap::ground_truth::photograph::{dome_lights, photograph};
use shadingmap::ground_truth::truth_render::render_truth;
use shadingmap::ground_truth::{Mesostructure, ProceduralMaterial, SampleKind};
use shadingmap::{Camera, Light, Projection, RenderSettings, SceneKind};

fn direction(elevation_deg: f32, azimuth_deg: f32) -> Vec3 {
    LightDirection {
        elevation_deg,
        azimuth_deg,
    }
    .to_vector()
}

/// A surface of one height, albedo and gloss everywhere but where `wall` says otherwise.
fn surface(size: u32, wall: impl Fn(u32, u32) -> Option<f32>) -> Mesostructure {
    Mesostructure::from_texels(size, |x, y| {
        let height = wall(x, y).unwrap_or(0.0);
        (height, Vec3::new(0.5, 0.4, 0.3), 1.0)
    })
}

#[test]
fn a_flat_surface_reflects_exactly_its_brdf() {
    let phong = BrdfModel::ModifiedPhong(ModifiedPhong {
        diffuse: 0.6,
        specular: 0.4,
        exponent: 20.0,
    });
    let flat = ProceduralMaterial::new(surface(8, |_, _| None), phong);
    for (view, light) in [
        (direction(90.0, 0.0), direction(40.0, 0.0)),
        (direction(35.0, 180.0), direction(35.0, 0.0)),
        (direction(5.0, 90.0), direction(70.0, 200.0)),
    ] {
        let lobes = phong.lobes(view, light);
        let expected =
            (Vec3::new(0.5, 0.4, 0.3) * lobes.diffuse + Vec3::splat(lobes.specular)) * light.z;
        let actual = flat.texel_radiance(3, 5, view, light);
        assert!(
            (actual - expected).abs().max_element() < 1e-5 * expected.max_element().max(1.0),
            "{actual} vs {expected}"
        );
    }
    // Below the horizon, either way: black, not negative.
    assert_eq!(
        flat.texel_radiance(0, 0, direction(-10.0, 0.0), direction(40.0, 0.0)),
        Vec3::ZERO
    );
}

#[test]
fn a_wall_casts_a_shadow_as_long_as_its_height_gives() {
    // A wall 8 texels high across columns 30..32; light from +x (azimuth 0) at 45 degrees
    // shades the 8 texels on the wall's far side from the light, and no others.
    let material = ProceduralMaterial::new(
        surface(64, |x, _| (30..32).contains(&x).then_some(8.0)),
        BrdfModel::Lambert(Lambert::default()),
    );
    let image = photograph(
        &material,
        LightDirection {
            elevation_deg: 45.0,
            azimuth_deg: 0.0,
        },
        1.0,
    );
    let at = |x: u32| image.pixels[(20 * 64 + x) as usize].x;
    for x in 23..29 {
        assert_eq!(at(x), 0.0, "column {x} is within the wall's shadow");
    }
    for x in [10, 19, 40, 60] {
        assert!(at(x) > 0.1, "column {x} is lit: {}", at(x));
    }
}

#[test]
fn a_slanted_view_sees_the_wall_in_front_of_a_texel() {
    // A wall 12 texels high across columns 30..34, light from +x (azimuth 0) at 60 degrees:
    // column 26 lies in the wall's shadow, seen from above. Seen from 20 degrees above the
    // horizon on the light's side, the wall stands between the viewer and column 26, which then
    // shows the wall's lit face instead.
    let material = ProceduralMaterial::new(
        surface(64, |x, _| (30..34).contains(&x).then_some(12.0)),
        BrdfModel::Lambert(Lambert::default()),
    );
    let light = direction(60.0, 0.0);
    let from_above = material.texel_radiance(26, 10, direction(90.0, 0.0), light);
    let slanted = material.texel_radiance(26, 10, direction(20.0, 0.0), light);
    let open_floor = material.texel_radiance(50, 10, direction(20.0, 0.0), light);
    assert_eq!(from_above, Vec3::ZERO, "column 26 is in the wall's shadow");
    assert!(slanted.x > 0.05, "the wall's lit face: {slanted}");
    assert!(
        (slanted - open_floor).length() > 1e-3,
        "column 26 shows the open floor: masking changed nothing"
    );
}

#[test]
fn the_true_render_from_above_is_the_capture() {
    let material = SampleKind::Leather.material(32);
    let light = LightDirection {
        elevation_deg: 50.0,
        azimuth_deg: 0.0,
    };
    let capture = photograph(&material, light, 1.0);
    // The plane seen straight down fills 32 x 32 pixels, one per texel: pixel centres fall on
    // texel centres. The plane's frame turns the light's azimuth 0 to world +x.
    let mut settings = RenderSettings {
        width: 32,
        height: 32,
        scene: SceneKind::Plane,
        uv_repeat: 1.0,
        ..RenderSettings::default()
    };
    settings.camera = Camera {
        projection: Projection::Orthographic,
        elevation_deg: 90.0,
        azimuth_deg: 0.0,
        half_extent: 1.0,
    };
    settings.lights = vec![Light::Directional {
        direction: Vec3::new(
            light.to_vector().x,
            light.to_vector().z,
            -light.to_vector().y,
        ),
        radiance: Vec3::ONE,
    }];
    settings.samples_per_pixel = 1;
    let render = render_truth(&material, &settings).unwrap();
    let mut largest: f32 = 0.0;
    for (rendered, captured) in render.pixels.iter().zip(&capture.pixels) {
        largest = largest.max((*rendered - *captured).abs().max_element());
    }
    assert!(largest < 1e-3, "largest difference {largest}");
}

#[test]
fn every_material_tiles_and_stays_finite() {
    for kind in SampleKind::ALL {
        let surface = kind.mesostructure(96);
        let size = surface.width as i64;
        // Steps across the wrap-around seam are no larger than steps inside the tile.
        let step =
            |x0: i64, x1: i64, y: i64| (surface.height_at(x0, y) - surface.height_at(x1, y)).abs();
        // Mean steps: a surface that does not wrap jumps all along the seam.
        let column_step = |x: i64| (0..size).map(|y| step(x, x + 1, y)).sum::<f32>() / size as f32;
        let inside = (0..size - 1).map(column_step).sum::<f32>() / (size - 1) as f32;
        let seam = column_step(size - 1);
        assert!(
            seam <= inside * 2.0 + 1e-3,
            "{}: seam step {seam}, inside {inside}",
            kind.name()
        );
        let material = kind.material(48);
        for light in dome_lights(3, 4) {
            let image = photograph(&material, light, 1.0);
            assert!(
                image
                    .pixels
                    .iter()
                    .all(|p| p.is_finite() && p.min_element() >= 0.0),
                "{} under {light:?}",
                kind.name()
            );
        }
        let grazing = material.radiance_at(
            Vec2::new(0.3, 0.6),
            direction(2.0, 180.0),
            direction(3.0, 0.0),
        );
        assert!(grazing.is_finite() && grazing.min_element() >= 0.0);
    }
}

#[test]
fn a_dome_has_its_rings_and_azimuths() {
    let lights = dome_lights(4, 6);
    assert_eq!(lights.len(), 24);
    assert!((lights[0].elevation_deg - 10.0).abs() < 1e-5);
    assert!((lights[23].elevation_deg - 80.0).abs() < 1e-5);
    assert!(
        (lights[6].azimuth_deg - 30.0).abs() < 1e-4,
        "odd rings turn by half a step"
    );
}
