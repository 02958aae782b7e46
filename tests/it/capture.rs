//! Capture import: the image codecs (8/16-bit PNG, JPEG, EXR), sRGB decoding, light files from
//! real domes with their quirks, and the arc choice.

use crate::common;

use std::path::Path;

use shadingmap::capture::{load_capture, CaptureOptions, LightSelection};
use shadingmap::color::srgb_to_linear;
use shadingmap::io::image_file::{read_linear_image, Encoding};

fn save(path: &Path, buffer: image::DynamicImage) {
    buffer.save(path).unwrap();
}

#[test]
fn sixteen_bit_png_is_decoded_with_the_srgb_curve_or_as_linear() {
    let folder = tempfile::tempdir().unwrap();
    let path = folder.path().join("sixteen.png");
    let mut buffer = image::ImageBuffer::<image::Rgb<u16>, Vec<u16>>::new(3, 2);
    buffer.put_pixel(0, 0, image::Rgb([0, 32768, 65535]));
    save(&path, image::DynamicImage::ImageRgb16(buffer));
    let srgb = read_linear_image(&path, Encoding::Srgb).unwrap();
    let expected = srgb_to_linear(32768.0 / 65535.0);
    assert!((srgb.pixels[0].y - expected).abs() < 1e-6);
    assert_eq!(srgb.pixels[0].x, 0.0);
    assert!((srgb.pixels[0].z - 1.0).abs() < 1e-6);
    let linear = read_linear_image(&path, Encoding::Linear).unwrap();
    assert!((linear.pixels[0].y - 32768.0 / 65535.0).abs() < 1e-6);
}

#[test]
fn eight_bit_png_and_jpeg_decode_to_linear_radiance() {
    let folder = tempfile::tempdir().unwrap();
    let mut buffer = image::RgbImage::new(16, 16);
    for pixel in buffer.pixels_mut() {
        *pixel = image::Rgb([128, 128, 128]);
    }
    let png = folder.path().join("grey.png");
    let jpeg = folder.path().join("grey.jpg");
    save(&png, image::DynamicImage::ImageRgb8(buffer.clone()));
    save(&jpeg, image::DynamicImage::ImageRgb8(buffer));
    let expected = srgb_to_linear(128.0 / 255.0);
    for path in [png, jpeg] {
        let image = read_linear_image(&path, Encoding::Srgb).unwrap();
        assert!(
            (image.average_radiance() - expected as f64).abs() < 0.01,
            "{}",
            path.display()
        );
    }
}

#[test]
fn a_capture_loads_sorted_by_elevation() {
    let folder = tempfile::tempdir().unwrap();
    common::write_lp_capture(folder.path(), &common::ten_levels(), (12, 9));
    let capture = load_capture(folder.path(), &CaptureOptions::default()).unwrap();
    assert_eq!(capture.images.len(), 10);
    assert_eq!(capture.size(), (12, 9));
    let elevations: Vec<f32> = capture
        .images
        .iter()
        .map(|i| i.light.elevation_deg)
        .collect();
    assert!(elevations.windows(2).all(|w| w[0] <= w[1]));
    assert!((elevations[0] - 10.0).abs() < 1e-3);
}

#[test]
#[ignore = "slow tier: cargo test -- --include-ignored"]
fn the_painted_icon_dome_parses_despite_trailing_spaces_and_blank_lines() {
    let Some(folder) = common::shared_capture("realrti-item4") else {
        return;
    };
    let arc = load_capture(&folder, &CaptureOptions::default()).unwrap();
    let azimuth = arc.selection.azimuth_deg.unwrap();
    for image in &arc.images {
        let difference =
            shadingmap::capture::light::azimuth_difference_deg(image.light.azimuth_deg, azimuth);
        assert!(difference <= 15.0 || image.light.elevation_deg >= 89.0);
    }
    assert!(arc.images.len() >= 5);
    let all = load_capture(
        &folder,
        &CaptureOptions {
            selection: LightSelection::All,
            ..CaptureOptions::default()
        },
    )
    .unwrap();
    assert_eq!(all.images.len(), 63);
    assert_eq!(all.size(), (438, 357));
}

#[test]
#[ignore = "slow tier: cargo test -- --include-ignored"]
fn a_chosen_azimuth_is_honoured_and_an_empty_arc_is_a_clear_error() {
    let Some(folder) = common::shared_capture("realrti-item1") else {
        return;
    };
    let options = |azimuth_deg: f32, tolerance_deg: f32| CaptureOptions {
        selection: LightSelection::Arc {
            azimuth_deg: Some(azimuth_deg),
            tolerance_deg,
        },
        ..CaptureOptions::default()
    };
    let arc = load_capture(&folder, &options(-90.0, 10.0)).unwrap();
    assert!(arc.images.len() >= 3);
    let message = load_capture(&folder, &options(-90.0, 0.01))
        .unwrap_err()
        .to_string();
    assert!(message.contains("at least 2 images"), "{message}");
}
