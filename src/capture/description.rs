//! `capture.json`: the project's own capture description, naming each image with its light.

use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use crate::error::{Error, Result};

/// The description of a capture: its images, each with the direction of its light.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CaptureDescription {
    /// What was captured (free text).
    #[serde(default)]
    pub material: String,
    /// True when 8/16-bit images already hold linear values rather than sRGB.
    #[serde(default)]
    pub linear: bool,
    pub images: Vec<DescribedImage>,
}

/// One image of a capture description.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DescribedImage {
    /// Path relative to the description's folder.
    pub file: PathBuf,
    pub elevation_deg: f32,
    #[serde(default)]
    pub azimuth_deg: f32,
}

/// Reads `capture.json`, checking that every angle is finite and every elevation is in [0, 90].
pub fn read_capture_description(path: &Path) -> Result<CaptureDescription> {
    let text = crate::io::input_file::read_text_file(path, "a capture description (capture.json)")?;
    let error = |message: String| Error::CaptureDescription {
        path: path.to_path_buf(),
        message,
    };
    let description: CaptureDescription = serde_json::from_str(&text).map_err(|e| {
        error(format!(
            "{}; expected {{\"images\": [{{\"file\": .., \"elevation_deg\": .., \"azimuth_deg\": ..}}]}}",
            crate::io::json_words::json_error_words(&e)
        ))
    })?;
    for image in &description.images {
        if !(0.0..=90.0).contains(&image.elevation_deg) || !image.azimuth_deg.is_finite() {
            return Err(error(format!(
                "{}: elevation {} and azimuth {}: expected an elevation in [0, 90] degrees and a \
                 finite azimuth",
                image.file.display(),
                image.elevation_deg,
                image.azimuth_deg
            )));
        }
    }
    Ok(description)
}
