//! The project file: every setting of one material's pipeline (DESIGN section 3's data flow,
//! capture to render) in one versioned JSON document, which the CLI (`run`, `build
//! --save-project`) and the editor read and write alike.
//!
//! Paths in the file are relative to the file's folder where they can be, so a project moves
//! with its capture; in memory they are resolved, usable from the working directory.

use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use crate::compress::{CompressionModel, Precision};
use crate::error::{Error, Result};
use crate::io::atomic::write_bytes_atomically;
use crate::pipeline::BuildOptions;
use crate::render::{RenderSettings, ToneMapping};
use crate::synth::MaskSource;

/// The version this library writes. Version 1 files (whose camera azimuth counted from the
/// sphere's front, 90 degrees from the capture's convention) still read, converted.
pub const PROJECT_VERSION: u32 = 2;

/// One material's whole pipeline.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Project {
    /// [`PROJECT_VERSION`].
    pub version: u32,
    /// The capture folder (images and `dirs.lp` or `capture.json`).
    pub capture: PathBuf,
    /// Light selection and per-image overrides, crop, size, slices, tiling and its mask.
    pub build: BuildOptions,
    /// How the map is compressed; `None` keeps the full map.
    pub compression: Option<CompressionSettings>,
    /// The preview: scene, camera, lights, BRDF, technique, rho. It renders the compressed map
    /// where there is one, as `compress` then `render` would.
    pub render: RenderSettings,
    /// Exposure and tone curve of the rendered picture.
    pub tone: ToneMapping,
}

/// A compression model and the precision its parameters are stored at.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct CompressionSettings {
    #[serde(with = "crate::serde_text")]
    pub model: CompressionModel,
    pub precision: Precision,
}

impl Default for CompressionSettings {
    /// What `shadingmap compress` does without options: the paper's model, fitted fast, at f16.
    fn default() -> Self {
        Self {
            model: CompressionModel::Power,
            precision: Precision::F16,
        }
    }
}

impl Default for Project {
    fn default() -> Self {
        Self {
            version: PROJECT_VERSION,
            capture: PathBuf::new(),
            build: BuildOptions::default(),
            compression: Some(CompressionSettings::default()),
            render: RenderSettings::default(),
            tone: ToneMapping::default(),
        }
    }
}

/// An error in the project's settings: which setting, what it held and what works.
fn setting_error(field: &str, error: Error) -> Error {
    Error::Project {
        path: None,
        message: format!("{field}: {error}"),
    }
}

impl Project {
    /// A project for a capture folder, with every other setting at its default.
    pub fn for_capture(capture: impl Into<PathBuf>) -> Self {
        Self {
            capture: capture.into(),
            ..Self::default()
        }
    }

    /// Checks every setting once; the error names the setting (`build.slices`, `render`, ...)
    /// and what works.
    pub fn validate(&self) -> Result<()> {
        if self.version != PROJECT_VERSION {
            return Err(Error::Project {
                path: None,
                message: format!(
                    "version {} is not one this build reads: expected {PROJECT_VERSION}",
                    self.version
                ),
            });
        }
        if self.capture.as_os_str().is_empty() {
            return Err(Error::Project {
                path: None,
                message: "capture: no capture folder: expected the path of a folder of images"
                    .into(),
            });
        }
        self.build
            .validate()
            .map_err(|e| setting_error("build", e))?;
        if let Some(compression) = self.compression {
            // A count that a budget picks is known only once built; compressing says then.
            if let (CompressionModel::Pca { components }, Some(slices)) =
                (compression.model, self.build.slices.fixed())
            {
                if components > slices {
                    return Err(setting_error(
                        "compression.model",
                        Error::parameter(
                            "PCA components",
                            components,
                            format!("1 to the slice count ({slices})"),
                        ),
                    ));
                }
            }
        }
        self.render
            .validate()
            .map_err(|e| setting_error("render", e))?;
        self.tone.validate().map_err(|e| setting_error("tone", e))
    }

    /// Reads and checks a project file; relative paths in it are taken from its folder.
    pub fn read(path: &Path) -> Result<Self> {
        let text = crate::io::input_file::read_text_file(path, "a project file (JSON)")?;
        let in_file = |message: String| Error::Project {
            path: Some(path.to_path_buf()),
            message,
        };
        let mut project: Project = serde_json::from_str(text.trim_start_matches('\u{feff}'))
            .map_err(|e| {
                in_file(format!(
                    "{}; expected a shadingmap project (JSON with \"version\": {PROJECT_VERSION})",
                    crate::io::json_words::json_error_words(&e)
                ))
            })?;
        if project.version == 1 {
            project.upgrade_from_version_1(&text);
        }
        project.validate().map_err(|error| match error {
            Error::Project {
                path: None,
                message,
            } => in_file(message),
            other => other,
        })?;
        let folder = path.parent().unwrap_or(Path::new(""));
        project.map_paths(|p| join_lexically(folder, p));
        Ok(project)
    }

    /// A version 1 file's camera counted its azimuth from +z (the sphere's front); version 2
    /// counts every angle as the capture does (see
    /// [`direction_from_angles`](crate::render::scene::direction_from_angles)), where the front
    /// is -90. Lights were stored as vectors and need nothing. A camera the file left out took
    /// the default, which is already in the new convention.
    fn upgrade_from_version_1(&mut self, text: &str) {
        let file: serde_json::Value =
            serde_json::from_str(text.trim_start_matches('\u{feff}')).unwrap_or_default();
        if file.pointer("/render/camera/azimuth_deg").is_some() {
            self.render.camera.azimuth_deg += crate::render::scene::FRONT_AZIMUTH_DEG;
        }
        self.version = PROJECT_VERSION;
    }

    /// Writes the project, atomically, with its paths relative to the file's folder where
    /// they can be.
    pub fn write(&self, path: &Path) -> Result<()> {
        self.validate()?;
        let folder = absolute(path.parent().unwrap_or(Path::new("")));
        let mut relative = self.clone();
        relative.map_paths(|p| {
            let target = absolute(p);
            pathdiff::diff_paths(&target, &folder).unwrap_or(target)
        });
        let json = serde_json::to_string_pretty(&relative).expect("plain data serializes");
        write_bytes_atomically(path, json.as_bytes())
    }

    /// Applies `change` to every path the project holds.
    fn map_paths(&mut self, change: impl Fn(&Path) -> PathBuf) {
        self.capture = change(&self.capture);
        if let Some(MaskSource::File(mask)) = &mut self.build.tile_mask {
            *mask = change(mask);
        }
    }
}

/// `relative` taken from `base`, with `..` and `.` folded away where they can be (without
/// reading the file system): `projects/../masks/a.json` is `masks/a.json`. An absolute
/// `relative` stays as it is.
fn join_lexically(base: &Path, relative: &Path) -> PathBuf {
    use std::path::Component;
    let mut joined = PathBuf::new();
    for component in base.join(relative).components() {
        match component {
            Component::CurDir => {}
            Component::ParentDir
                if matches!(joined.components().next_back(), Some(Component::Normal(_))) =>
            {
                joined.pop();
            }
            other => joined.push(other),
        }
    }
    if joined.as_os_str().is_empty() {
        joined.push(".");
    }
    joined
}

/// The path from the working directory (no symlinks resolved, nothing read), or the path
/// itself where there is no working directory.
fn absolute(path: &Path) -> PathBuf {
    let path = if path.as_os_str().is_empty() {
        Path::new(".")
    } else {
        path
    };
    std::path::absolute(path).unwrap_or_else(|_| path.to_path_buf())
}
