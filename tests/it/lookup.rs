//! The lookup S(s, t, r) and the four techniques of the paper's Figure 6.

use glam::{Vec2, Vec3};
use shadingmap::brdf::{BrdfModel, Lambert, ModifiedPhong};
use shadingmap::lookup::{lookup, shade, AboveMax, ShadingPoint, Technique};
use shadingmap::shading_map::{ShadingMap, ShadingMapMetadata};
use shadingmap::LinearImage;
use shadingmap::ShadingSource;

/// A 4x3 map of 5 slices; slice i texel (x, y) holds i^2 * (1 + x + 10 y) * (1, 2, 3) / 1000:
/// not linear in i, as real texels are not.
fn test_map() -> ShadingMap {
    let (width, height, slices) = (4u32, 3u32, 5usize);
    let slices: Vec<LinearImage> = (0..slices)
        .map(|i| LinearImage {
            width,
            height,
            pixels: (0..width * height)
                .map(|t| {
                    let (x, y) = (t % width, t / width);
                    Vec3::new(1.0, 2.0, 3.0) * ((i * i) as f32 * (1 + x + 10 * y) as f32 / 1000.0)
                })
                .collect(),
        })
        .collect();
    let a_max = slices[4].average_radiance();
    ShadingMap {
        metadata: ShadingMapMetadata {
            a_max,
            slice_radiances: (0..5).map(|i| i as f64 * a_max / 4.0).collect(),
            source_elevations_deg: vec![],

            source_azimuths_deg: vec![],
            source_radiances: vec![],
            rho: 1.0,
        },
        slices,
    }
}

/// The texture coordinates of texel (x, y)'s centre.
fn centre(map: &ShadingMap, x: u32, y: u32) -> Vec2 {
    Vec2::new(
        (x as f32 + 0.5) / map.width() as f32,
        (y as f32 + 0.5) / map.height() as f32,
    )
}

#[test]
fn integer_layers_return_each_slice_exactly() {
    let map = test_map();
    let a_max = map.a_max();
    for slice in 0..5 {
        for (x, y) in [(0, 0), (3, 2), (1, 1)] {
            let r = slice as f32 * a_max / 4.0;
            let value = lookup(&map, centre(&map, x, y), r, AboveMax::Clamp);
            let expected = map.texel(slice, x, y);
            assert!(
                (value - expected).length() <= 1e-6 * (1.0 + expected.length()),
                "{value} {expected}"
            );
        }
    }
}

#[test]
fn between_layers_and_texels_the_lookup_interpolates() {
    let map = test_map();
    let uv = centre(&map, 1, 1);
    let halfway = lookup(&map, uv, 2.5 * map.a_max() / 4.0, AboveMax::Clamp);
    let expected = (map.texel(2, 1, 1) + map.texel(3, 1, 1)) * 0.5;
    assert!((halfway - expected).length() < 1e-5);
    // Halfway between texel (1, 1) and (2, 1) in s.
    let between = map.sample_layer(Vec2::new(2.0 / 4.0, uv.y), 4.0);
    let expected = (map.texel(4, 1, 1) + map.texel(4, 2, 1)) * 0.5;
    assert!((between - expected).length() < 1e-5);
}

#[test]
fn the_lookup_wraps_at_the_edges() {
    let map = test_map();
    // Exactly on the seam between the last and the first column: their average.
    let seam = map.sample_layer(Vec2::new(0.0, centre(&map, 0, 0).y), 4.0);
    let expected = (map.texel(4, 0, 0) + map.texel(4, 3, 0)) * 0.5;
    assert!((seam - expected).length() < 1e-5);
    // Whole tiles away, the same texel.
    let far = map.sample_layer(centre(&map, 2, 1) + Vec2::new(7.0, -3.0), 3.0);
    assert!((far - map.texel(3, 2, 1)).length() < 1e-4);
}

#[test]
fn above_a_max_clamp_holds_and_scale_rises() {
    let map = test_map();
    let uv = centre(&map, 2, 2);
    let top = map.texel(4, 2, 2);
    let r = 3.0 * map.a_max();
    assert!((lookup(&map, uv, r, AboveMax::Clamp) - top).length() < 1e-6);
    assert!((lookup(&map, uv, r, AboveMax::Scale) - top * 3.0).length() < 1e-5);
    // At and below zero, and for NaN, the lookup is black; for infinity it stays finite when
    // clamped.
    assert_eq!(lookup(&map, uv, 0.0, AboveMax::Scale), Vec3::ZERO);
    assert_eq!(lookup(&map, uv, -1.0, AboveMax::Scale), Vec3::ZERO);
    assert_eq!(lookup(&map, uv, f32::NAN, AboveMax::Scale), Vec3::ZERO);
    assert!(lookup(&map, uv, f32::INFINITY, AboveMax::Clamp).is_finite());
}

fn point(light_theta_deg: f32, intensity: f32) -> ShadingPoint {
    let theta = light_theta_deg.to_radians();
    ShadingPoint {
        uv: Vec2::new(0.4, 0.6),
        view: Vec3::Z,
        light: Vec3::new(theta.sin(), 0.0, theta.cos()),
        incident: Vec3::splat(intensity),
    }
}

#[test]
fn the_techniques_agree_where_the_paper_says_they_should_and_differ_where_it_says_not() {
    let map = test_map();
    let lambert = BrdfModel::Lambert(Lambert { albedo: 1.0 });
    let rho = map.a_max() * std::f32::consts::PI;
    let run = |technique, p: &ShadingPoint, brdf: &BrdfModel| {
        shade(
            &map,
            technique,
            brdf,
            &shadingmap::lookup::Response::rho(rho),
            AboveMax::Scale,
            p,
        )
    };
    // Head-on light on a white Lambertian surface with this rho: r = a_max, all four
    // techniques read the top slice.
    let head_on = point(0.0, 1.0);
    let top = map.sample_layer(head_on.uv, 4.0);
    for technique in Technique::ALL {
        let value = run(technique, &head_on, &lambert);
        assert!(
            (value - top).length() < 1e-4 * top.length(),
            "{technique:?}: {value} vs {top}"
        );
    }
    // Lookup with L_i depends on the light's intensity beyond linear scaling; lookup with r
    // does not (paper section 6).
    let dim = point(60.0, 0.5);
    let bright = point(60.0, 1.0);
    let with_r = run(Technique::LookupWithR, &bright, &lambert) * 0.5;
    assert!((run(Technique::LookupWithR, &dim, &lambert) - with_r).length() < 1e-6);
    let with_li = run(Technique::LookupWithLi, &bright, &lambert) * 0.5;
    assert!((run(Technique::LookupWithLi, &dim, &lambert) - with_li).length() > 1e-4);
    // A grazing light with a shiny BRDF seen at the mirror angle: r is far above a_max, so the
    // lookup with r reads the (scaled) top slice; the angular lookup picks a layer below 1.
    let shiny = BrdfModel::ModifiedPhong(ModifiedPhong {
        diffuse: 0.0,
        specular: 1.0,
        exponent: 60.0,
    });
    let theta = 80f32.to_radians();
    let grazing = ShadingPoint {
        uv: Vec2::new(0.4, 0.6),
        view: Vec3::new(-theta.sin(), 0.0, theta.cos()),
        light: Vec3::new(theta.sin(), 0.0, theta.cos()),
        incident: Vec3::ONE,
    };
    let highlight = run(Technique::LookupWithR, &grazing, &shiny);
    let r = rho * shiny.evaluate(grazing.view, grazing.light) * grazing.light.z;
    assert!(r > map.a_max());
    let top = map.sample_layer(grazing.uv, 4.0);
    assert!((highlight - top * (r / map.a_max())).length() < 1e-4 * highlight.length());
    let angular = run(Technique::Angular, &grazing, &shiny);
    let layer_one = map.sample_layer(grazing.uv, 1.0) * (4.0 / map.a_max()) * r;
    assert!((angular - layer_one).length() < 1e-4 * angular.length());
    for technique in Technique::ALL {
        let value = run(technique, &grazing, &shiny);
        assert!(
            value.is_finite() && value.min_element() >= 0.0,
            "{technique:?}"
        );
    }
    // Below the horizon every technique is black.
    for technique in Technique::ALL {
        assert_eq!(run(technique, &point(95.0, 1.0), &lambert), Vec3::ZERO);
    }
}
