//! Capture import (paper section 3.1): a folder of images of a flat material, one camera looking
//! straight down, a distant light at several elevations, described by an RTI light file
//! (`dirs.lp`) or by `capture.json`.

pub mod arc;
pub mod crop;
pub mod description;
pub mod light;
pub mod light_file;
pub mod stack;

use std::path::{Path, PathBuf};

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

impl CaptureOptions {
    /// Checks the arc's azimuth and tolerance and the overrides' angles, where the options are
    /// built or read.
    pub fn validate(&self) -> Result<()> {
        if let LightSelection::Arc {
            azimuth_deg,
            tolerance_deg,
        } = self.selection
        {
            if let Some(azimuth) = azimuth_deg {
                crate::values::check_azimuth("arc azimuth", azimuth)?;
            }
            crate::values::check_arc_tolerance(tolerance_deg)?;
        }
        for (index, correction) in self.overrides.iter().enumerate() {
            if self.overrides[..index]
                .iter()
                .any(|o| o.file == correction.file)
            {
                return Err(Error::parameter(
                    "image overrides",
                    correction.file.display(),
                    "each image once (it has two overrides, which would contradict each other)",
                ));
            }
            if let Some(elevation) = correction.elevation_deg {
                crate::values::check_elevation("image override elevation_deg", elevation)?;
            }
            if let Some(azimuth) = correction.azimuth_deg {
                crate::values::check_azimuth("image override azimuth_deg", azimuth)?;
            }
        }
        Ok(())
    }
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

/// One image of a capture, as its light description names it: the file and its light. Its
/// pixels are decoded only when the stack is cropped and resampled ([`stack`]).
#[derive(Debug, Clone, PartialEq)]
pub struct CaptureImage {
    pub path: PathBuf,
    pub light: LightDirection,
}

/// One image of a capture with its light, decoded to linear radiance.
#[derive(Debug, Clone)]
pub struct CapturedImage {
    pub path: PathBuf,
    pub light: LightDirection,
    pub image: LinearImage,
}

/// A loaded capture: the chosen images sorted by light elevation, all of one size (read from
/// their headers; no pixels are held).
#[derive(Debug, Clone)]
pub struct Capture {
    pub folder: PathBuf,
    /// `dirs.lp` or `capture.json`.
    pub light_source: PathBuf,
    pub images: Vec<CaptureImage>,
    /// How the images' codes map to radiance.
    pub encoding: Encoding,
    /// Width and height shared by every image.
    pub image_size: (u32, u32),
    pub selection: SelectionSummary,
    pub warnings: Vec<String>,
}

impl Capture {
    /// Width and height shared by every image.
    pub fn size(&self) -> (u32, u32) {
        self.image_size
    }
}

/// Record of one source image, as `material.json` lists it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SourceImageRecord {
    pub file: PathBuf,
    pub elevation_deg: f32,
    pub azimuth_deg: f32,
}

/// Refuses a light description that names one photograph twice, however it is spelt
/// (`./a.png`, `sub/../a.png`, an absolute path, a link or a hard link to it): by the files'
/// device and inode. It would weigh one photograph twice, as two lights.
fn refuse_one_image_twice(folder: &Path, light_source: &Path, files: &[PathBuf]) -> Result<()> {
    let mut seen: Vec<(_, &PathBuf)> = Vec::with_capacity(files.len());
    for file in files {
        let Some(identity) = crate::io::same_path::file_identity(&folder.join(file)) else {
            continue;
        };
        if let Some((_, first)) = seen.iter().find(|(other, _)| *other == identity) {
            return Err(Error::Capture {
                path: light_source.to_path_buf(),
                message: format!(
                    "it names one image twice, as {} and {}: expected each photograph once \
                     (one light per photograph)",
                    first.display(),
                    file.display()
                ),
            });
        }
        seen.push((identity, file));
    }
    Ok(())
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
    options.validate()?;
    let (light_source, mut files, mut lights, mut warnings, encoding) =
        read_lights(folder, options)?;
    apply_overrides(&light_source, &options.overrides, &mut files, &mut lights)?;
    // One rule for every command and selection: a row naming a missing image leaves that
    // image out, said by name; the capture stays valid while two images are left.
    let mut index = 0;
    while index < files.len() {
        if folder.join(&files[index]).exists() {
            index += 1;
            continue;
        }
        warnings.push(format!(
            "{} names {}, which does not exist: left out",
            light_source.display(),
            files[index].display()
        ));
        files.remove(index);
        lights.remove(index);
    }
    refuse_one_image_twice(folder, &light_source, &files)?;
    let selection = arc::select_lights(&lights, options.selection);
    if lights.len() < 2 {
        return Err(capture_error(format!(
            "{} lists {} images (after the overrides); a shading map needs at least 2 images",
            light_source.display(),
            lights.len()
        )));
    }
    let above_horizon = lights.iter().filter(|l| l.elevation_deg > 0.0).count();
    if above_horizon < 2 {
        return Err(capture_error(format!(
            "only {above_horizon} of {} lights in {} lie above the horizon (elevation above 0): \
             a shading map needs at least 2 images lit from above; check the light directions \
             (their z component points toward the camera)",
            lights.len(),
            light_source.display()
        )));
    }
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

    let mut images = Vec::with_capacity(selection.chosen.len());
    let mut first: Option<(PathBuf, (u32, u32))> = None;
    for &index in &selection.chosen {
        let path = folder.join(&files[index]);
        if !path.exists() {
            return Err(capture_error(format!(
                "{} names {}, which does not exist",
                light_source.display(),
                files[index].display()
            )));
        }
        let size = crate::io::image_file::image_dimensions(&path)?;
        match &first {
            None => first = Some((path.clone(), size)),
            Some((first_path, first_size)) if size != *first_size => {
                return Err(Error::SizeMismatch {
                    path,
                    found_width: size.0,
                    found_height: size.1,
                    first_path: first_path.clone(),
                    expected_width: first_size.0,
                    expected_height: first_size.1,
                })
            }
            Some(_) => {}
        }
        images.push(CaptureImage {
            path,
            light: lights[index],
        });
    }
    let image_size = first.map(|(_, size)| size).unwrap_or((0, 0));
    let below_horizon = files.len() - above_horizon;
    if below_horizon > 0 {
        warnings.push(format!(
            "{below_horizon} images are lit from at or below the horizon and are not used"
        ));
    }
    let off_arc = above_horizon - images.len();
    if off_arc > 0 && selection.mode == SelectionMode::Arc {
        warnings.push(format!(
            "{off_arc} images lie off the chosen arc and are not used"
        ));
    }
    Ok(Capture {
        folder: folder.to_path_buf(),
        light_source,
        images,
        encoding,
        image_size,
        selection,
        warnings,
    })
}

/// Applies the per-image overrides (validated with the options) to the light list: each must
/// name a listed image.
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
                // An override that only leaves the image out is the CLI's --exclude.
                let only_excludes = correction.exclude
                    && correction.elevation_deg.is_none()
                    && correction.azimuth_deg.is_none();
                let what = if only_excludes {
                    "image to exclude"
                } else {
                    "image override"
                };
                Error::parameter(
                    what,
                    correction.file.display(),
                    format!("an image that {} lists", light_source.display()),
                )
            })?;
        if let Some(elevation) = correction.elevation_deg {
            lights[index].elevation_deg = elevation;
        }
        if let Some(azimuth) = correction.azimuth_deg {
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
    // There but perhaps not a file (a FIFO, a folder): its reader says what it is.
    if description_path.symlink_metadata().is_ok() {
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
    } else if light_file_path.symlink_metadata().is_ok() {
        // There but perhaps not a file (a FIFO, a folder): the reader says what it is.
        let light_file = light_file::read_light_file(&light_file_path)?;
        let (files, lights) = light_file
            .entries
            .iter()
            .map(|entry| (entry.file.clone(), entry.light))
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
