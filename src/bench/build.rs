//! `shadingmap bench build`: a build from generated camera-sized captures (10 JPEGs of up to
//! 6000x4000), its seconds and its peak memory against the capture's size, beside the floor of
//! decoding the same files alone. The capture is decoded, cropped and downscaled one image at a
//! time (`capture::stack`), so peak memory should follow the output stack, not the camera.

use std::path::Path;

use rayon::prelude::*;
use serde::Serialize;

use super::median_seconds;
use crate::capture::description::{CaptureDescription, DescribedImage};
use crate::error::{Error, Result};
use crate::io::image_file::DecodedImage;
use crate::pipeline::{build_material, BuildOptions};

/// The capture sizes the suite builds from, in pixels.
pub const CAPTURE_SIZES: [(u32, u32); 3] = [(1500, 1000), (3000, 2000), (6000, 4000)];
/// Images per capture, as the paper takes about ten.
pub const IMAGES: usize = 10;

/// One measured capture size.
#[derive(Debug, Clone, Serialize)]
pub struct BuildRow {
    pub images: usize,
    pub image_width: u32,
    pub image_height: u32,
    pub output: [u32; 2],
    pub slices: usize,
    /// The build, capture folder to material folder (median).
    pub seconds: f64,
    /// Decoding the same files alone, in parallel (median): the floor a build cannot beat.
    pub decode_seconds: f64,
    /// The process's peak resident memory during the build (Linux `VmHWM`, reset before it).
    pub peak_bytes: Option<u64>,
    /// What the whole capture would take as 32-bit float RGB.
    pub capture_float_bytes: u64,
}

impl BuildRow {
    /// The terminal table's header, aligned with [`console_line`](Self::console_line).
    pub fn console_header() -> String {
        format!(
            "{:<22} {:>9} {:>9} {:>9} {:>11} {:>14}",
            "capture", "output", "seconds", "decode s", "peak MB", "as floats MB"
        )
    }

    /// The row as the terminal table (and the README's table) shows it.
    pub fn console_line(&self) -> String {
        format!(
            "{:<22} {:>9} {:>9.3} {:>9.3} {:>11} {:>14}",
            format!(
                "{} x {}x{} JPEG",
                self.images, self.image_width, self.image_height
            ),
            format!("{}x{}x{}", self.output[0], self.output[1], self.slices),
            self.seconds,
            self.decode_seconds,
            self.peak_bytes
                .map(|b| format!("{:.0}", b as f64 / 1e6))
                .unwrap_or_else(|| "n/a".into()),
            format!("{:.0}", self.capture_float_bytes as f64 / 1e6)
        )
    }
}

/// The report, as `--json` writes it.
#[derive(Debug, Clone, Serialize)]
pub struct BuildReport {
    pub suite: String,
    pub rows: Vec<BuildRow>,
    pub threads: usize,
}

/// Runs the suite in `scratch` (captures are generated there, then removed); `progress` hears
/// each row.
pub fn bench_build(
    scratch: &Path,
    sizes: &[(u32, u32)],
    runs: usize,
    progress: &dyn Fn(&BuildRow),
) -> Result<BuildReport> {
    let mut rows = Vec::new();
    for &(width, height) in sizes {
        let capture = scratch.join(format!("capture-{width}x{height}"));
        let files = write_camera_capture(&capture, width, height)?;
        let (decode_seconds, _) = median_seconds(runs, || {
            files
                .par_iter()
                .map(|file| DecodedImage::read(file).map(|image| image.dimensions()))
                .collect::<Result<Vec<_>>>()
        });
        let options = BuildOptions {
            size: Some(512),
            preview_size: 0,
            ..BuildOptions::default()
        };
        let output = scratch.join(format!("material-{width}x{height}"));
        let mut peak = None;
        let (seconds, report) = median_seconds(runs, || {
            reset_peak_memory();
            let report = build_material(&capture, &output, &options, &|_| {});
            peak = peak_memory().max(peak);
            report
        });
        let report = report?;
        let row = BuildRow {
            images: IMAGES,
            image_width: width,
            image_height: height,
            output: report.size,
            slices: report.slices,
            seconds,
            decode_seconds,
            peak_bytes: peak,
            capture_float_bytes: IMAGES as u64 * width as u64 * height as u64 * 12,
        };
        progress(&row);
        rows.push(row);
        let _ = std::fs::remove_dir_all(&capture);
        let _ = std::fs::remove_dir_all(&output);
    }
    Ok(BuildReport {
        suite: "build".into(),
        rows,
        threads: rayon::current_num_threads(),
    })
}

/// Writes `IMAGES` JPEGs of a procedural bumpy material lit from rising elevations, and their
/// `capture.json`; returns the image paths.
fn write_camera_capture(folder: &Path, width: u32, height: u32) -> Result<Vec<std::path::PathBuf>> {
    let write_error = |message: String| Error::Write {
        path: folder.to_path_buf(),
        message,
    };
    std::fs::create_dir_all(folder).map_err(|e| write_error(e.to_string()))?;
    let elevations = crate::sample::capture_elevations_deg();
    let mut described = Vec::new();
    let mut files = Vec::new();
    for (index, &elevation_deg) in elevations.iter().enumerate() {
        let file = format!("photo_{index:02}.jpg");
        let light = elevation_deg.to_radians();
        let mut pixels = vec![0u8; width as usize * height as usize * 3];
        pixels
            .par_chunks_mut(width as usize * 3)
            .enumerate()
            .for_each(|(y, row)| {
                for (x, texel) in row.chunks_exact_mut(3).enumerate() {
                    // Bumps whose slope faces the light brighten as it rises.
                    let slope = ((x as f32 * 0.05).sin() + (y as f32 * 0.07).cos()) * 0.4;
                    let shade = (light.sin() + slope * light.cos()).clamp(0.0, 1.0);
                    let value = (40.0 + 200.0 * shade) as u8;
                    texel.copy_from_slice(&[value, (value as f32 * 0.85) as u8, value / 2]);
                }
            });
        let path = folder.join(&file);
        image::save_buffer_with_format(
            &path,
            &pixels,
            width,
            height,
            image::ExtendedColorType::Rgb8,
            image::ImageFormat::Jpeg,
        )
        .map_err(|e| write_error(e.to_string()))?;
        files.push(path);
        described.push(DescribedImage {
            file: file.into(),
            elevation_deg,
            azimuth_deg: 0.0,
        });
    }
    let description = CaptureDescription {
        material: "generated camera-sized bench capture".into(),
        linear: false,
        images: described,
    };
    let json = serde_json::to_string_pretty(&description).expect("plain data serializes");
    std::fs::write(folder.join("capture.json"), json).map_err(|e| write_error(e.to_string()))?;
    Ok(files)
}

/// Resets the process's peak resident memory to its current size (Linux 4.0 and later).
fn reset_peak_memory() {
    let _ = std::fs::write("/proc/self/clear_refs", "5");
}

/// The process's peak resident memory since the last reset, where the system tells it.
fn peak_memory() -> Option<u64> {
    let status = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = status.lines().find_map(|l| l.strip_prefix("VmHWM:"))?;
    let kilobytes: u64 = line.trim().trim_end_matches("kB").trim().parse().ok()?;
    Some(kilobytes * 1024)
}
