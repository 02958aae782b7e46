//! What the editor keeps between sessions in eframe's storage: the last project, the recent
//! captures, and the step and view each recent project was left on.

use std::path::PathBuf;

use super::steps::{self, Step};

/// What eframe keeps between sessions.
#[derive(serde::Serialize, serde::Deserialize, Default)]
#[serde(default)]
pub(super) struct Remembered {
    pub(super) last_project: Option<PathBuf>,
    pub(super) recent_captures: Vec<PathBuf>,
    /// Where each recent project was left: reopening it returns there.
    pub(super) views: Vec<(PathBuf, RememberedView)>,
}

/// The step and view a project was left on (not part of the document: moving between steps
/// is no edit).
#[derive(serde::Serialize, serde::Deserialize, Clone, Debug, PartialEq)]
#[serde(default)]
pub struct RememberedView {
    /// The step's name.
    pub step: String,
    pub split: bool,
    /// The split view's second BRDF, as `--brdf` writes it.
    pub second_brdf: String,
    pub slice: usize,
    pub sector: usize,
}

impl Default for RememberedView {
    /// Where a project never opened before starts: the views' defaults.
    fn default() -> Self {
        let views = steps::Views::default();
        Self {
            step: Step::Import.name().into(),
            split: views.preview.split,
            second_brdf: views.preview.second_brdf.to_string(),
            slice: views.slice,
            sector: views.sector,
        }
    }
}

/// How many projects' views are remembered.
pub(super) const REMEMBERED_VIEWS: usize = 16;

pub(super) const STORAGE_KEY: &str = "shadingmap-editor";
