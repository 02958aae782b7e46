//! Capture import (paper section 3.1): a folder of images of a flat material, one camera looking
//! straight down, a distant light at several elevations, described by an RTI light file
//! (`dirs.lp`) or by `capture.json`.

pub mod arc;
pub mod crop;
pub mod description;
pub mod light;
pub mod light_file;

use std::path::{Path, PathBuf};

use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use crate::error::{Error, Result};
pub use crate::io::image_file::Encoding;
use crate::linear_image::LinearImage;
pub use arc::{LightSelection, SelectionMode, SelectionSummary};
pub use light::LightDirection;

/// How to read a capture.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct CaptureOptions {
    pub encoding: Encoding,
    pub selection: LightSelection,
    /// Corrections to single images of the light file: leave one out, or give its light's true
    /// angles (a mis-measured dome position, say). Applied before the lights are selected.
    pub overrides: Vec<ImageOverride>,
}

/// A correction to one image of a capture, named by its file as the light file names it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ImageOverride {
    pub file: PathBuf,
    /// Leave the image out.
    #[serde(default)]
    pub exclude: bool,
    #[serde(default)]
    pub elevation_deg: Option<f32>,
    #[serde(default)]
    pub azimuth_deg: Option<f32>,
}

/// One image of a capture with its light, decoded to linear radiance.
#[derive(Debug, Clone)]
pub struct CapturedImage {
    pub path: PathBuf,
    pub light: LightDirection,
    pub image: LinearImage,
}

/// A loaded capture: the chosen images sorted by light elevation, all of one size.
#[derive(Debug, Clone)]
pub struct Capture {
    pub folder: PathBuf,
    /// `dirs.lp` or `capture.json`.
    pub light_source: PathBuf,
    pub images: Vec<CapturedImage>,
    pub selection: SelectionSummary,
    pub warnings: Vec<String>,
}

impl Capture {
    /// Width and height shared by every image.
    pub fn size(&self) -> (u32, u32) {
        (self.images[0].image.width, self.images[0].image.height)
    }
}

/// Record of one source image, as `material.json` lists it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SourceImageRecord {
    pub file: PathBuf,
    pub elevation_deg: f32,
    pub azimuth_deg: f32,
}

/// Loads a capture folder: its light file, the selected images, checked for one shared size.
pub fn load_capture(folder: &Path, options: &CaptureOptions) -> Result<Capture> {
    let capture_error = |message: String| Error::Capture {
        path: folder.to_path_buf(),
        message,
    };
    if !folder.is_dir() {
        return Err(capture_error(
            "not a folder: expected a folder holding images and a dirs.lp or capture.json".into(),
        ));
    }
    let (light_source, mut files, mut lights, mut warnings, encoding) =
        read_lights(folder, options)?;
    apply_overrides(&light_source, &options.overrides, &mut files, &mut lights)?;
    let selection = arc::select_lights(&lights, options.selection);
    if selection.chosen.len() < 2 {
        return Err(capture_error(format!(
            "{}; a shading map needs at least 2 images{}",
            selection.describe(),
            if selection.mode == SelectionMode::Arc {
                " (use all images, or widen the arc's tolerance)"
            } else {
                ""
            }
        )));
    }

    let images: Vec<CapturedImage> = selection
        .chosen
        .par_iter()
        .map(|&index| {
            let path = folder.join(&files[index]);
            if !path.is_file() {
                return Err(capture_error(format!(
                    "{} names {}, which does not exist",
                    light_source.display(),
                    files[index].display()
                )));
            }
            Ok(CapturedImage {
                image: crate::io::image_file::read_linear_image(&path, encoding)?,
                path,
                light: lights[index],
            })
        })
        .collect::<Result<_>>()?;

    let first = &images[0];
    for other in &images[1..] {
        if (other.image.width, other.image.height) != (first.image.width, first.image.height) {
            return Err(Error::SizeMismatch {
                path: other.path.clone(),
                found_width: other.image.width,
                found_height: other.image.height,
                first_path: first.path.clone(),
                expected_width: first.image.width,
                expected_height: first.image.height,
            });
        }
    }
    let unused = files.len() - images.len();
    if unused > 0 && selection.mode == SelectionMode::Arc {
        warnings.push(format!(
            "{unused} images lie off the chosen arc and are not used"
        ));
    }
    Ok(Capture {
        folder: folder.to_path_buf(),
        light_source,
        images,
        selection,
        warnings,
    })
}

/// Applies the per-image overrides to the light list: each must name a listed image and hold
/// angles a light can have.
fn apply_overrides(
    light_source: &Path,
    overrides: &[ImageOverride],
    files: &mut Vec<PathBuf>,
    lights: &mut Vec<LightDirection>,
) -> Result<()> {
    let mut excluded = vec![false; files.len()];
    for correction in overrides {
        let index = files
            .iter()
            .position(|file| *file == correction.file)
            .ok_or_else(|| {
                Error::parameter(
                    "image override",
                    correction.file.display(),
                    format!("an image that {} lists", light_source.display()),
                )
            })?;
        if let Some(elevation) = correction.elevation_deg {
            if !(elevation.is_finite() && (-90.0..=90.0).contains(&elevation)) {
                return Err(Error::parameter(
                    "image override elevation_deg",
                    elevation,
                    "-90 to 90 degrees",
                ));
            }
            lights[index].elevation_deg = elevation;
        }
        if let Some(azimuth) = correction.azimuth_deg {
            if !azimuth.is_finite() {
                return Err(Error::parameter(
                    "image override azimuth_deg",
                    azimuth,
                    "a finite angle in degrees",
                ));
            }
            lights[index].azimuth_deg = azimuth;
        }
        excluded[index] |= correction.exclude;
    }
    let mut kept = excluded.iter().map(|&out| !out);
    files.retain(|_| kept.next().unwrap_or(true));
    let mut kept = excluded.iter().map(|&out| !out);
    lights.retain(|_| kept.next().unwrap_or(true));
    Ok(())
}

type LightList = (
    PathBuf,
    Vec<PathBuf>,
    Vec<LightDirection>,
    Vec<String>,
    Encoding,
);

/// Finds and reads the folder's light description: `capture.json` first, then `dirs.lp`.
fn read_lights(folder: &Path, options: &CaptureOptions) -> Result<LightList> {
    let description_path = folder.join("capture.json");
    let light_file_path = folder.join("dirs.lp");
    if description_path.is_file() {
        let description = description::read_capture_description(&description_path)?;
        let encoding = if description.linear {
            Encoding::Linear
        } else {
            options.encoding
        };
        let (files, lights) = description
            .images
            .iter()
            .map(|image| {
                (
                    image.file.clone(),
                    LightDirection {
                        elevation_deg: image.elevation_deg,
                        azimuth_deg: image.azimuth_deg,
                    },
                )
            })
            .unzip();
        Ok((description_path, files, lights, Vec::new(), encoding))
    } else if light_file_path.is_file() {
        let light_file = light_file::read_light_file(&light_file_path)?;
        let (files, lights) = light_file
            .entries
            .iter()
            .map(|entry| {
                let light = LightDirection::from_vector(entry.direction)
                    .expect("light file rows are checked to be non-zero");
                (entry.file.clone(), light)
            })
            .unzip();
        Ok((
            light_file_path,
            files,
            lights,
            light_file.warnings,
            options.encoding,
        ))
    } else {
        Err(Error::Capture {
            path: folder.to_path_buf(),
            message: "no capture.json or dirs.lp: expected a light description naming each image"
                .into(),
        })
    }
}
