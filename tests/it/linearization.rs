//! Linearization (Eq. 1): slice averages rise linearly, on the bundled sample, on a real dome
//! capture, and on the hard cases (ties, disorder, one bright image, black texels).

use crate::common;

use glam::Vec3;
use shadingmap::capture::{CapturedImage, LightDirection};
use shadingmap::pipeline::BuildOptions;
use shadingmap::shading_map::linearize;
use shadingmap::{Error, LinearImage, ShadingMap};

/// Every slice's measured average radiance is within 0.5% of a_max of i * a_max / (N - 1).
fn assert_linear(map: &ShadingMap) {
    let a_max = map.metadata.a_max;
    let n = map.slice_count();
    for (i, measured) in map.measured_slice_radiances().iter().enumerate() {
        let target = i as f64 * a_max / (n - 1) as f64;
        assert!(
            (measured - target).abs() <= 0.005 * a_max,
            "slice {i}: average {measured:.6}, expected {target:.6} (a_max {a_max:.6})"
        );
        assert!((map.metadata.slice_radiances[i] - target).abs() < 1e-12);
    }
    assert!(map.slices[0].pixels.iter().all(|p| *p == Vec3::ZERO));
}

fn captured(level_pattern: &[f32], elevations: &[f32]) -> Vec<CapturedImage> {
    level_pattern
        .iter()
        .zip(elevations)
        .map(|(&level, &elevation_deg)| CapturedImage {
            path: format!("{elevation_deg}.png").into(),
            light: LightDirection {
                elevation_deg,
                azimuth_deg: 0.0,
            },
            image: common::patterned_image(9, 7, level),
        })
        .collect()
}

#[test]
fn the_bundled_sample_linearizes() {
    let options = BuildOptions {
        size: Some(128),
        ..BuildOptions::default()
    };
    let (map, report) = common::one_map(&common::bundled_sample(), &options, &|_| {}).unwrap();
    assert_eq!(report.source_images.len(), 10);
    assert_eq!(map.slice_count(), 8);
    assert_linear(&map);
}

#[test]
fn the_leather_sample_linearizes() {
    let folder = common::root().join("assets/captures/leather");
    let options = BuildOptions {
        size: Some(96),
        ..BuildOptions::default()
    };
    let (map, report) = common::one_map(&folder, &options, &|_| {}).unwrap();
    assert_eq!(report.source_images.len(), 10);
    assert_linear(&map);
}

#[test]
#[ignore = "slow tier: cargo test -- --include-ignored"]
fn a_real_dome_capture_linearizes_along_one_arc() {
    let Some(folder) = common::shared_capture("realrti-item1") else {
        return;
    };
    let options = BuildOptions {
        size: Some(128),
        ..BuildOptions::default()
    };
    let (map, report) = common::one_map(&folder, &options, &|_| {}).unwrap();
    assert_eq!(
        report.selection.mode,
        shadingmap::capture::SelectionMode::Arc
    );
    assert!(report.source_images.len() >= 5 && report.source_images.len() < 60);
    assert_linear(&map);
    for slices in [2, 5, 16] {
        let options = BuildOptions {
            slices: shadingmap::SliceCount::Fixed(slices),
            ..options.clone()
        };
        let (map, _) = common::one_map(&folder, &options, &|_| {}).unwrap();
        assert_eq!(map.slice_count(), slices);
        assert_linear(&map);
    }
}

#[test]
fn images_out_of_elevation_order_are_sorted_by_radiance_with_a_warning() {
    let images = captured(&[0.2, 0.6, 0.4, 1.0], &[10.0, 30.0, 50.0, 70.0]);
    let result = linearize(&images, 8).unwrap();
    assert_eq!(result.warnings.len(), 1, "{:?}", result.warnings);
    assert_linear(&result.map);
}

#[test]
fn equal_radiances_do_not_divide_by_zero() {
    let images = captured(&[0.5, 0.5, 0.5, 0.5], &[10.0, 20.0, 30.0, 40.0]);
    let result = linearize(&images, 8).unwrap();
    assert_linear(&result.map);
    for slice in &result.map.slices {
        assert!(slice.pixels.iter().all(|p| p.is_finite()));
    }
    // The top slice is the (shared) brightest image itself.
    assert_eq!(result.map.slices[7], images[0].image);
}

#[test]
fn a_single_bright_image_spreads_over_the_slices_as_a_ramp_from_black() {
    let images = captured(&[0.0, 0.0, 0.0, 1.0], &[10.0, 20.0, 30.0, 40.0]);
    let result = linearize(&images, 5).unwrap();
    assert_linear(&result.map);
    let bright = &images[3].image;
    for (i, slice) in result.map.slices.iter().enumerate() {
        let expected = bright.pixels[17] * (i as f32 / 4.0);
        assert!((slice.pixels[17] - expected).length() < 1e-5);
    }
}

#[test]
fn black_texels_stay_black_and_huge_dynamic_range_stays_finite() {
    let mut images = captured(&[1e-6, 1.0, 1e5], &[10.0, 45.0, 80.0]);
    for image in &mut images {
        image.image.pixels[0] = Vec3::ZERO;
    }
    let result = linearize(&images, 8).unwrap();
    assert_linear(&result.map);
    for slice in &result.map.slices {
        assert_eq!(slice.pixels[0], Vec3::ZERO);
        assert!(slice.pixels.iter().all(|p| p.is_finite()));
    }
}

#[test]
fn impossible_slice_counts_and_black_captures_are_refused() {
    let images = captured(&[0.2, 1.0], &[10.0, 80.0]);
    for slices in [0, 1, 100_000] {
        let message = linearize(&images, slices).unwrap_err().to_string();
        assert!(message.contains("expected"), "{message}");
    }
    let black = captured(&[0.0, 0.0], &[10.0, 80.0]);
    assert!(matches!(
        linearize(&black, 8),
        Err(Error::BlackCapture { .. })
    ));
    let tiny = vec![CapturedImage {
        path: "one.png".into(),
        light: LightDirection {
            elevation_deg: 45.0,
            azimuth_deg: 0.0,
        },
        image: LinearImage {
            width: 1,
            height: 1,
            pixels: vec![Vec3::splat(0.3)],
        },
    }];
    let one_texel = linearize(&tiny, 2).unwrap();
    assert_linear(&one_texel.map);
}
