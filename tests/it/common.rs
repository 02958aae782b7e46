//! Helpers shared by the integration tests: small captures written to temporary folders.

#![allow(dead_code)]

use std::path::{Path, PathBuf};

use glam::Vec3;
use shadingmap::color::encode_srgb_u8;
use shadingmap::io::png_image::write_png_rgb8;
use shadingmap::LinearImage;

/// The repository's root.
pub fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// Runs the `shadingmap` binary: whether it succeeded, its stdout and its stderr.
pub fn shadingmap(arguments: &[&str]) -> (bool, String, String) {
    let output = std::process::Command::new(env!("CARGO_BIN_EXE_shadingmap"))
        .args(arguments)
        .output()
        .unwrap();
    (
        output.status.success(),
        String::from_utf8_lossy(&output.stdout).into_owned(),
        String::from_utf8_lossy(&output.stderr).into_owned(),
    )
}

/// The bundled procedural capture.
pub fn bundled_sample() -> PathBuf {
    root().join("assets/captures/weave")
}

/// A folder of `../shared/data`, or None with a message saying why the test is skipped. Under
/// CI (`SHADINGMAP_CI` set by `.ci/run`), where the data is always laid beside the clone, a
/// missing folder fails the test instead of skipping it.
pub fn shared_capture(name: &str) -> Option<PathBuf> {
    let path = root().join("../shared/data").join(name);
    if path.join("dirs.lp").is_file() {
        Some(path)
    } else if std::env::var_os("SHADINGMAP_CI").is_some() {
        panic!(
            "shared capture {name} is absent (expected {})",
            path.display()
        );
    } else {
        eprintln!(
            "SKIPPED: shared capture {} is absent (expected {})",
            name,
            path.display()
        );
        None
    }
}

/// Writes a linear image as an 8-bit sRGB PNG.
pub fn write_png(path: &Path, image: &LinearImage) {
    let bytes: Vec<u8> = image
        .pixels
        .iter()
        .flat_map(|p| p.to_array().map(encode_srgb_u8))
        .collect();
    write_png_rgb8(path, image.width, image.height, &bytes).unwrap();
}

/// An image whose texels are `level` times a fixed pattern (varied, never above 1).
pub fn patterned_image(width: u32, height: u32, level: f32) -> LinearImage {
    let mut image = LinearImage::new(width, height);
    for (index, pixel) in image.pixels.iter_mut().enumerate() {
        let x = index as u32 % width;
        let y = index as u32 / width;
        let pattern = 0.5 + 0.5 * (((x * 7 + y * 13) % 11) as f32 / 10.0);
        *pixel = Vec3::new(pattern, pattern * 0.8, pattern * 0.6) * level;
    }
    image
}

/// Writes a capture with a `dirs.lp`: one PNG per level, lit from the given elevations.
pub fn write_lp_capture(folder: &Path, levels_and_elevations: &[(f32, f32)], size: (u32, u32)) {
    std::fs::create_dir_all(folder).unwrap();
    let mut light_file = format!("{}\n", levels_and_elevations.len());
    for (index, &(level, elevation_deg)) in levels_and_elevations.iter().enumerate() {
        let name = format!("image{index:02}.png");
        write_png(&folder.join(&name), &patterned_image(size.0, size.1, level));
        let e = elevation_deg.to_radians();
        light_file.push_str(&format!("{name} {} 0 {}\n", e.cos(), e.sin()));
    }
    std::fs::write(folder.join("dirs.lp"), light_file).unwrap();
}

/// Ten images from 10 to 90 degrees, brighter as the light rises.
pub fn ten_levels() -> Vec<(f32, f32)> {
    (0..10)
        .map(|i| (0.1 + 0.09 * i as f32, 10.0 + 80.0 * i as f32 / 9.0))
        .collect()
}

/// Every file under a folder, recursively.
pub fn files_under(folder: &Path) -> Vec<PathBuf> {
    let mut found = Vec::new();
    if let Ok(entries) = std::fs::read_dir(folder) {
        for entry in entries.flatten() {
            let path = entry.path();
            if path.is_dir() {
                found.extend(files_under(&path));
            } else {
                found.push(path);
            }
        }
    }
    found
}

/// Writes a capture of the ten levels as `image00.EXT`... with a `capture.json`: PNG, JPEG
/// (`jpg`) or EXR.
pub fn write_capture_as(folder: &Path, extension: &str) {
    std::fs::create_dir_all(folder).unwrap();
    let mut images = Vec::new();
    for (index, (level, elevation)) in ten_levels().into_iter().enumerate() {
        let name = format!("image{index:02}.{extension}");
        let image = patterned_image(32, 32, level);
        let path = folder.join(&name);
        match extension {
            "exr" => shadingmap::write_exr_rgb(&path, &image).unwrap(),
            "png" => write_png(&path, &image),
            _ => {
                let bytes: Vec<u8> = image
                    .pixels
                    .iter()
                    .flat_map(|p| p.to_array().map(encode_srgb_u8))
                    .collect();
                image::save_buffer_with_format(
                    &path,
                    &bytes,
                    32,
                    32,
                    image::ExtendedColorType::Rgb8,
                    image::ImageFormat::Jpeg,
                )
                .unwrap();
            }
        }
        images.push(format!(
            "{{\"file\": \"{name}\", \"elevation_deg\": {elevation}}}"
        ));
    }
    let description = format!("{{\"images\": [{}]}}", images.join(","));
    std::fs::write(folder.join("capture.json"), description).unwrap();
}

/// Writes an HDR capture of three EXR images whose brightest texel is `level`.
pub fn write_exr_capture(folder: &Path, level: f32) {
    std::fs::create_dir_all(folder).unwrap();
    let mut images = Vec::new();
    for (index, elevation) in [20.0f32, 50.0, 80.0].into_iter().enumerate() {
        let name = format!("light{index}.exr");
        let mut image = patterned_image(16, 16, level * (0.2 + 0.4 * index as f32));
        image.pixels[0] = Vec3::splat(level);
        shadingmap::write_exr_rgb(&folder.join(&name), &image).unwrap();
        images.push(format!(
            "{{\"file\": \"{name}\", \"elevation_deg\": {elevation}}}"
        ));
    }
    let description = format!("{{\"images\": [{}]}}", images.join(","));
    std::fs::write(folder.join("capture.json"), description).unwrap();
}

/// The paper's one map of a capture, built with `options` (one sector): what most tests look
/// at, through the library's one `make_material`.
pub fn one_map(
    capture_folder: &Path,
    options: &shadingmap::BuildOptions,
    progress: &dyn Fn(shadingmap::Progress),
) -> shadingmap::Result<(shadingmap::ShadingMap, shadingmap::BuildReport)> {
    let made = shadingmap::make_material_with_progress(capture_folder, options, progress)?;
    Ok((made.material.into_one("a test of one map")?, made.report))
}

/// One map compressed: the one sector of `shadingmap::compress`'s material.
pub fn compress_one(
    map: &shadingmap::ShadingMap,
    model: shadingmap::CompressionModel,
    precision: shadingmap::Precision,
) -> shadingmap::Result<shadingmap::CompressedMap> {
    shadingmap::compress(map, model, precision)?.into_one("a test of one map")
}
