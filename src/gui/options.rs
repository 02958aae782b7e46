//! How the editor starts (`shadingmap edit`'s options), checked before its window opens.

use std::path::{Path, PathBuf};

use super::steps::Step;

/// How the editor starts.
#[derive(Debug, Clone, Default)]
pub struct EditorOptions {
    /// A project file or a capture folder (None: the last project, or the bundled sample).
    pub open: Option<PathBuf>,
    /// Close after this many frames (the smoke test).
    pub quit_after_frames: Option<u64>,
    /// Write frame-time statistics here at exit.
    pub frame_report: Option<PathBuf>,
    /// The step to show first.
    pub step: Option<Step>,
    /// The Crop view's zoom at start (1: the image fits; `bench editor` measures it at the
    /// most).
    pub crop_zoom: Option<f32>,
}

impl EditorOptions {
    /// Refuses a frame report the editor could not write at exit, or whose writing would
    /// replace what it edits: a folder, a missing folder, the project it opens, a file in the
    /// capture folder it opens (the captures are never written). Checked before the window
    /// opens, as the CLI checks its outputs before the work.
    pub fn check(&self) -> crate::Result<()> {
        let Some(report) = &self.frame_report else {
            return Ok(());
        };
        let refuse = |message: String| {
            Err(crate::Error::Write {
                path: report.clone(),
                message,
            })
        };
        if report.is_dir() {
            return refuse(
                "it is a folder: expected the path of a JSON file for the frame times".into(),
            );
        }
        let parent = match report.parent() {
            Some(parent) if !parent.as_os_str().is_empty() => parent,
            _ => Path::new("."),
        };
        if !parent.is_dir() {
            return refuse(format!(
                "its folder {} does not exist: expected a file in an existing folder",
                parent.display()
            ));
        }
        if let Some(open) = &self.open {
            crate::io::atomic::refuse_overwriting_input(open, report)?;
            if let (true, Ok(capture), Ok(folder)) =
                (open.is_dir(), open.canonicalize(), parent.canonicalize())
            {
                if folder.starts_with(&capture) {
                    return refuse(format!(
                        "it lies in the capture folder {} that the editor opens; the captures \
                         are never written: choose a file elsewhere",
                        open.display()
                    ));
                }
            }
        }
        Ok(())
    }
}
