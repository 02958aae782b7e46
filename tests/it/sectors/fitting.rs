//! The least-squares sector fit on hard captures, and the sector count picked by leave-one-out.

use super::*;

/// One captured image of `width` x `height` texels lit from (`azimuth_deg`, `elevation_deg`),
/// its texels `value(x, y)`.
fn captured(
    azimuth_deg: f32,
    elevation_deg: f32,
    (width, height): (u32, u32),
    value: impl Fn(u32, u32) -> f32,
) -> CapturedImage {
    let mut image = LinearImage::new(width, height);
    for y in 0..height {
        for x in 0..width {
            image.pixels[(y * width + x) as usize] = glam::Vec3::splat(value(x, y));
        }
    }
    CapturedImage {
        path: format!("{azimuth_deg}-{elevation_deg}.exr").into(),
        light: LightDirection {
            elevation_deg,
            azimuth_deg,
        },
        image,
    }
}

/// Least-squares sectors on the hard cases: every texel finite and never negative, every
/// slice at its target average (where the fit's undershoot is clamped, scaled back to it),
/// whatever the lights leave empty, for 2 and 64 slices, up to 64 sectors, 1x1 to odd sizes.
#[test]
fn fitted_sectors_stay_finite_and_keep_their_targets_on_hard_captures() {
    let ring = |size: (u32, u32), value: &dyn Fn(usize, u32, u32) -> f32| -> Vec<CapturedImage> {
        (0..12)
            .map(|index| {
                let (azimuth, elevation) = (index as f32 * 30.0, 15.0 + (index % 4) as f32 * 20.0);
                captured(azimuth, elevation, size, |x, y| value(index, x, y))
            })
            .collect()
    };
    let shadowed = |index: usize, x: u32, y: u32| {
        let lit = !(x + y + index as u32).is_multiple_of(3);
        (0.1 + 0.05 * (index % 4) as f32) * if lit { 1.0 } else { 0.02 }
    };
    let cases: Vec<(&str, Vec<CapturedImage>)> = vec![
        ("a shadowed ring", ring((5, 3), &shadowed)),
        ("an all-black image", {
            let mut images = ring((4, 4), &shadowed);
            images[5] = captured(150.0, 35.0, (4, 4), |_, _| 0.0);
            images
        }),
        ("one image 500 times brighter", {
            let mut images = ring((4, 4), &shadowed);
            images[7] = captured(210.0, 75.0, (4, 4), |x, y| 50.0 * (1 + (x + y) % 2) as f32);
            images
        }),
        (
            "HDR from 1e-6 to 1e5",
            ring((3, 5), &|index, x, y| {
                if (x + y + index as u32).is_multiple_of(2) {
                    1e5
                } else {
                    1e-6
                }
            }),
        ),
        (
            "1x1 texels",
            ring((1, 1), &|index, _, _| 0.1 + index as f32 * 0.01),
        ),
        (
            "lights on one half of the circle",
            ring((4, 2), &shadowed)
                .into_iter()
                .filter(|image| image.light.azimuth_deg < 180.0)
                .collect(),
        ),
        (
            "a single arc",
            (0..5)
                .map(|index| {
                    captured(40.0, 10.0 + index as f32 * 18.0, (3, 3), |x, _| {
                        (index + 1) as f32 * 0.1 * (1 + x) as f32
                    })
                })
                .collect(),
        ),
    ];
    for (case, images) in &cases {
        let references: Vec<&CapturedImage> = images.iter().collect();
        for (slices, sectors) in [(2, 8), (8, 3), (64, 16), (8, 64)] {
            let fitted =
                linearize_sectors(&references, slices, sectors, 0.0, SectorFit::LeastSquares)
                    .unwrap_or_else(|error| panic!("{case}: {error}"));
            let a_max = fitted.a_max() as f64;
            for (sector, map) in fitted.maps().iter().enumerate() {
                for slice in &map.slices {
                    assert!(
                        slice
                            .pixels
                            .iter()
                            .all(|p| p.is_finite() && p.min_element() >= 0.0),
                        "{case}, {slices} slices, sector {sector}: {:?}",
                        slice.pixels
                    );
                }
                for (measured, target) in map
                    .measured_slice_radiances()
                    .iter()
                    .zip(&map.metadata.slice_radiances)
                {
                    assert!(
                        (measured - target).abs() <= 1e-4 * a_max,
                        "{case}, {slices} slices, {sectors} sectors, sector {sector}: slice \
                         average {measured} against {target}"
                    );
                }
            }
        }
    }
    // Nothing lit: the fit refuses it as Eq. 1 does.
    let black: Vec<CapturedImage> = (0..4)
        .map(|index| captured(index as f32 * 90.0, 40.0, (2, 2), |_, _| 0.0))
        .collect();
    let references: Vec<&CapturedImage> = black.iter().collect();
    let refused = linearize_sectors(&references, 8, 4, 0.0, SectorFit::LeastSquares)
        .unwrap_err()
        .to_string();
    assert!(refused.contains("black"), "{refused}");
}

/// `build --azimuth-sectors auto` picks the count of the least leave-one-out error, says so,
/// records every candidate's score in material.json and makes that many sectors; it takes
/// the least-squares fit only, and the editor's project does the same.
#[test]
fn the_sector_count_is_picked_by_leave_one_out() {
    let folder = tempfile::tempdir().unwrap();
    let capture = dome_capture(folder.path(), 24);
    let out = folder.path().join("auto");
    let (ok, stdout, stderr) = common::shadingmap(&[
        "build",
        capture.to_str().unwrap(),
        "-o",
        out.to_str().unwrap(),
        "--size",
        "24",
        "--azimuth-sectors",
        "auto",
    ]);
    assert!(ok, "{stderr}");
    let record: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("material.json")).unwrap()).unwrap();
    let choice = &record["sector_count_choice"];
    let scores = choice["scores"].as_array().unwrap();
    assert_eq!(scores.len(), 5, "{choice}");
    let value = |s: &serde_json::Value, key: &str| s[key].as_f64().unwrap();
    let best = scores
        .iter()
        .min_by(|a, b| value(a, "leave_one_out_rms").total_cmp(&value(b, "leave_one_out_rms")))
        .unwrap();
    let least = choice["least_error_count"].as_u64().unwrap();
    assert_eq!(best["count"].as_u64().unwrap(), least);
    // The pick: the smallest count no worse than the least one's beyond the noise.
    let within_noise = scores
        .iter()
        .filter(|s| s["count"].as_u64().unwrap() <= least)
        .filter(|s| value(s, "excess_over_least") <= value(s, "noise"))
        .map(|s| s["count"].as_u64().unwrap())
        .min()
        .unwrap();
    let count = choice["count"].as_u64().unwrap() as usize;
    assert_eq!(within_noise as usize, count, "{choice}");
    assert_eq!(value(best, "excess_over_least"), 0.0);
    assert!(
        stdout.contains(&format!("picked {count} azimuth sectors")),
        "{stdout}"
    );
    let sectors = read_shading_map(&out.join("shading_map.exr")).unwrap();
    assert_eq!(sectors.count(), count);
    assert_eq!(record["azimuth_sectors"].as_array().unwrap().len(), count);

    let (ok, _, stderr) = common::shadingmap(&[
        "build",
        capture.to_str().unwrap(),
        "-o",
        folder.path().join("refused").to_str().unwrap(),
        "--azimuth-sectors",
        "auto",
        "--sector-fit",
        "per-sector",
    ]);
    assert!(
        !ok && stderr.contains("least-squares to pick the sector count"),
        "{stderr}"
    );
    assert!(!folder.path().join("refused").exists());

    let options = BuildOptions {
        azimuth_sectors: shadingmap::SectorCount::Auto,
        ..sector_options(1, 24)
    };
    let made = make_material(&capture, &options).unwrap();
    assert_eq!(made.material.count(), count);
    assert_eq!(made.report.sector_count_choice.unwrap().count, count);
}
