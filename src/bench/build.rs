//! `shadingmap bench build`: builds from generated camera-sized captures (10 or 60 images of up
//! to 6000x4000, 8-bit JPEG or 16-bit PNG, into 512x512 or 2048x2048 maps), their seconds and
//! peak memory, beside the floor of decoding the same files alone in the same run. The capture is decoded, cropped and downscaled one image at a
//! time (`capture::stack`), so peak memory should follow the output stack, not the camera.

use std::path::Path;

use rayon::prelude::*;
use serde::Serialize;

use super::median_seconds;
use super::memory::{megabytes, peak_memory, release_free_memory, reset_peak_memory};
use crate::capture::description::{CaptureDescription, DescribedImage};
use crate::error::{Error, Result};
use crate::io::image_file::DecodedImage;
use crate::pipeline::BuildOptions;
use crate::project::build_material;

/// The format of a generated capture's files.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum CaptureFormat {
    Jpeg8,
    Png16,
}

impl CaptureFormat {
    fn extension(self) -> &'static str {
        match self {
            CaptureFormat::Jpeg8 => "jpg",
            CaptureFormat::Png16 => "png",
        }
    }

    fn describe(self) -> &'static str {
        match self {
            CaptureFormat::Jpeg8 => "JPEG",
            CaptureFormat::Png16 => "16-bit PNG",
        }
    }
}

/// One capture the suite generates: how many images, their size and format; and the map sizes
/// it is built into.
#[derive(Debug, Clone, Copy)]
pub struct BenchCapture {
    pub images: usize,
    pub width: u32,
    pub height: u32,
    pub format: CaptureFormat,
    pub outputs: &'static [u32],
}

/// The captures of the suite: 10 JPEGs at three camera sizes into 512x512 maps, and 24
/// megapixels, 10 and 60 images, JPEG and 16-bit PNG, into 512x512 and 2048x2048 maps.
pub const CAPTURES: [BenchCapture; 6] = [
    BenchCapture {
        images: 10,
        width: 1500,
        height: 1000,
        format: CaptureFormat::Jpeg8,
        outputs: &[512],
    },
    BenchCapture {
        images: 10,
        width: 3000,
        height: 2000,
        format: CaptureFormat::Jpeg8,
        outputs: &[512],
    },
    BenchCapture {
        images: 10,
        width: 6000,
        height: 4000,
        format: CaptureFormat::Jpeg8,
        outputs: &[512, 2048],
    },
    BenchCapture {
        images: 60,
        width: 6000,
        height: 4000,
        format: CaptureFormat::Jpeg8,
        outputs: &[512, 2048],
    },
    BenchCapture {
        images: 10,
        width: 6000,
        height: 4000,
        format: CaptureFormat::Png16,
        outputs: &[512, 2048],
    },
    BenchCapture {
        images: 60,
        width: 6000,
        height: 4000,
        format: CaptureFormat::Png16,
        outputs: &[512, 2048],
    },
];

/// One measured capture size.
#[derive(Debug, Clone, Serialize)]
pub struct BuildRow {
    pub images: usize,
    pub format: CaptureFormat,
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
            "{:<28} {:>11} {:>9} {:>9} {:>11} {:>14}",
            "capture", "output", "seconds", "decode s", "peak MB", "as floats MB"
        )
    }

    /// The row as the terminal table (and docs/errors.md's table) shows it.
    pub fn console_line(&self) -> String {
        format!(
            "{:<28} {:>11} {:>9.3} {:>9.3} {:>11} {:>14}",
            format!(
                "{} x {}x{} {}",
                self.images,
                self.image_width,
                self.image_height,
                self.format.describe()
            ),
            format!("{}x{}x{}", self.output[0], self.output[1], self.slices),
            self.seconds,
            self.decode_seconds,
            megabytes(self.peak_bytes, "n/a"),
            megabytes(Some(self.capture_float_bytes), "")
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
    captures: &[BenchCapture],
    runs: usize,
    progress: &dyn Fn(&BuildRow),
) -> Result<BuildReport> {
    let mut rows = Vec::new();
    for capture in captures {
        let (width, height) = (capture.width, capture.height);
        let folder = scratch.join(format!(
            "capture-{}x{width}x{height}-{}",
            capture.images,
            capture.format.extension()
        ));
        let files = write_camera_capture(&folder, capture)?;
        let (decode_seconds, _) = median_seconds(runs, || {
            files
                .par_iter()
                .map(|file| DecodedImage::read(file).map(|image| image.dimensions()))
                .collect::<Result<Vec<_>>>()
        });
        for &size in capture.outputs {
            let options = BuildOptions {
                size: Some(size),
                preview_size: 0,
                ..BuildOptions::default()
            };
            let output = scratch.join(format!("material-{width}x{height}-{size}"));
            let mut peak = None;
            let (seconds, report) = median_seconds(runs, || {
                release_free_memory();
                reset_peak_memory();
                let report = build_material(&folder, &output, &options, &|_| {});
                peak = peak_memory().max(peak);
                report
            });
            let report = report?;
            let row = BuildRow {
                images: capture.images,
                format: capture.format,
                image_width: width,
                image_height: height,
                output: report.size,
                slices: report.slices,
                seconds,
                decode_seconds,
                peak_bytes: peak,
                capture_float_bytes: capture.images as u64 * width as u64 * height as u64 * 12,
            };
            progress(&row);
            rows.push(row);
            let _ = std::fs::remove_dir_all(&output);
        }
        let _ = std::fs::remove_dir_all(&folder);
    }
    Ok(BuildReport {
        suite: "build".into(),
        rows,
        threads: rayon::current_num_threads(),
    })
}

/// Writes the capture's images of a procedural bumpy material lit from rising elevations
/// (evenly from 10 to 85 degrees), and their `capture.json`; returns the image paths. The
/// images are written in parallel, a few at a time.
fn write_camera_capture(folder: &Path, capture: &BenchCapture) -> Result<Vec<std::path::PathBuf>> {
    let (width, height) = (capture.width, capture.height);
    let write_error = |message: String| Error::Write {
        path: folder.to_path_buf(),
        message,
    };
    std::fs::create_dir_all(folder).map_err(|e| write_error(e.to_string()))?;
    let count = capture.images;
    let elevations: Vec<f32> = (0..count)
        .map(|i| 10.0 + 75.0 * i as f32 / (count.max(2) - 1) as f32)
        .collect();
    let written: Vec<(std::path::PathBuf, DescribedImage)> = elevations
        .par_iter()
        .with_max_len(1)
        .enumerate()
        .map(|(index, &elevation_deg)| {
            let file = format!("photo_{index:02}.{}", capture.format.extension());
            let path = folder.join(&file);
            write_bench_image(&path, width, height, elevation_deg, capture.format)
                .map_err(|e| write_error(e.to_string()))?;
            Ok((
                path,
                DescribedImage {
                    file: file.into(),
                    elevation_deg,
                    azimuth_deg: 0.0,
                },
            ))
        })
        .collect::<Result<_>>()?;
    let (files, described): (Vec<_>, Vec<_>) = written.into_iter().unzip();
    let description = CaptureDescription {
        material: "generated camera-sized bench capture".into(),
        linear: false,
        images: described,
    };
    let json = serde_json::to_string_pretty(&description).expect("plain data serializes");
    std::fs::write(folder.join("capture.json"), json).map_err(|e| write_error(e.to_string()))?;
    Ok(files)
}

/// One image of the generated capture: bumps whose slope faces the light brighten as it rises.
fn write_bench_image(
    path: &Path,
    width: u32,
    height: u32,
    elevation_deg: f32,
    format: CaptureFormat,
) -> std::result::Result<(), image::ImageError> {
    let light = elevation_deg.to_radians();
    let shade = |x: usize, y: usize| {
        let slope = ((x as f32 * 0.05).sin() + (y as f32 * 0.07).cos()) * 0.4;
        (light.sin() + slope * light.cos()).clamp(0.0, 1.0)
    };
    let row_length = width as usize * 3;
    match format {
        CaptureFormat::Jpeg8 => {
            let mut pixels = vec![0u8; row_length * height as usize];
            pixels
                .par_chunks_mut(row_length)
                .enumerate()
                .for_each(|(y, row)| {
                    for (x, texel) in row.chunks_exact_mut(3).enumerate() {
                        let value = (40.0 + 200.0 * shade(x, y)) as u8;
                        texel.copy_from_slice(&[value, (value as f32 * 0.85) as u8, value / 2]);
                    }
                });
            image::save_buffer_with_format(
                path,
                &pixels,
                width,
                height,
                image::ExtendedColorType::Rgb8,
                image::ImageFormat::Jpeg,
            )
        }
        CaptureFormat::Png16 => {
            let mut pixels = vec![0u16; row_length * height as usize];
            pixels
                .par_chunks_mut(row_length)
                .enumerate()
                .for_each(|(y, row)| {
                    for (x, texel) in row.chunks_exact_mut(3).enumerate() {
                        let value = 10_000.0 + 50_000.0 * shade(x, y);
                        texel.copy_from_slice(&[
                            value as u16,
                            (value * 0.85) as u16,
                            (value * 0.5) as u16,
                        ]);
                    }
                });
            image::ImageBuffer::<image::Rgb<u16>, Vec<u16>>::from_raw(width, height, pixels)
                .expect("the buffer holds width x height pixels")
                .save_with_format(path, image::ImageFormat::Png)
        }
    }
}
