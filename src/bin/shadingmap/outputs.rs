//! Every output of a command checked before its work, and written all or none: a side output
//! (`--error-map`, `--tiled-preview`, `--save-project`) that cannot be written, or a standard
//! output that fails, leaves no output of the command behind.

use std::path::{Path, PathBuf};

use anyhow::{bail, Result};
use shadingmap::io::atomic::{
    all_or_none, refuse_folder_holding_input, refuse_one_path_for_two_outputs,
    refuse_overwriting_input,
};
use shadingmap::io::output_path::{
    check_extension, check_output_file, check_output_folder, real_folder,
};

/// A command's outputs: files and folders, each named by its option for messages.
#[derive(Default)]
pub struct Outputs {
    inputs: Vec<PathBuf>,
    files: Vec<(&'static str, PathBuf, &'static [&'static str])>,
    folders: Vec<(&'static str, PathBuf)>,
}

impl Outputs {
    /// An input file no output may be (by any path).
    pub fn reading(mut self, input: &Path) -> Self {
        self.inputs.push(input.to_path_buf());
        self
    }

    /// A file output of one of the formats `extensions` names (`["exr"]`).
    pub fn file<'a>(
        mut self,
        option: &'static str,
        path: impl Into<Option<&'a PathBuf>>,
        extensions: &'static [&'static str],
    ) -> Self {
        if let Some(path) = path.into() {
            self.files.push((option, path.clone(), extensions));
        }
        self
    }

    pub fn folder<'a>(
        mut self,
        option: &'static str,
        path: impl Into<Option<&'a PathBuf>>,
    ) -> Self {
        if let Some(path) = path.into() {
            self.folders.push((option, path.clone()));
        }
        self
    }

    /// Checks every output, then runs `work` with its writes held back until it succeeds.
    pub fn write<T>(self, work: impl FnOnce() -> Result<T>) -> Result<T> {
        self.check()?;
        all_or_none(work)
    }

    /// The outputs against the inputs and each other first (the most telling refusal), then
    /// each on its own.
    fn check(&self) -> Result<()> {
        for input in &self.inputs {
            for (_, file, _) in &self.files {
                refuse_overwriting_input(input, file)?;
            }
            for (_, folder) in &self.folders {
                refuse_folder_holding_input(input, folder)?;
            }
        }
        self.check_relations()?;
        for (_, file, extensions) in &self.files {
            check_extension(file, extensions)?;
            check_output_file(file)?;
        }
        for (_, folder) in &self.folders {
            check_output_folder(folder)?;
            refuse_inside_material(folder)?;
        }
        Ok(())
    }

    fn check_relations(&self) -> Result<()> {
        let all: Vec<(&str, &PathBuf)> = self
            .files
            .iter()
            .map(|(option, path, _)| (*option, path))
            .chain(self.folders.iter().map(|(option, path)| (*option, path)))
            .collect();
        for (index, (_, first)) in all.iter().enumerate() {
            for (_, second) in &all[index + 1..] {
                refuse_one_path_for_two_outputs(first, second)?;
            }
        }
        for (file_option, file, _) in &self.files {
            for (folder_option, folder) in &self.folders {
                if lies_inside(file, folder) {
                    bail!(
                        "invalid {file_option} {}: it lies inside the {folder_option} folder {}, \
                         which is replaced as a whole; expected a file outside it",
                        file.display(),
                        folder.display()
                    );
                }
            }
        }
        for (inner_option, inner) in &self.folders {
            for (outer_option, outer) in &self.folders {
                if !std::ptr::eq(inner, outer) && lies_inside(inner, outer) {
                    bail!(
                        "invalid {inner_option} {}: it lies inside the {outer_option} folder {}, \
                         which is replaced as a whole; expected a folder outside it",
                        inner.display(),
                        outer.display()
                    );
                }
            }
        }
        Ok(())
    }
}

/// Whether `path` lies strictly inside `folder`, through links and `..`.
fn lies_inside(path: &Path, folder: &Path) -> bool {
    let absolute = |p: &Path| {
        real_folder(p)
            .ok()
            .and_then(|p| std::path::absolute(p).ok())
    };
    match (absolute(path), absolute(folder)) {
        (Some(path), Some(folder)) => path != folder && path.starts_with(folder),
        _ => false,
    }
}

/// Refuses an output folder inside a material folder (one holding `material.json`): the next
/// build there replaces the material folder as a whole and the output with it, and the output
/// can replace a part of the material (`synth --tiled-preview MATERIAL/slices`).
fn refuse_inside_material(folder: &Path) -> Result<()> {
    let Ok(real) =
        real_folder(folder).and_then(|p| std::path::absolute(p).map_err(|e| e.to_string()))
    else {
        return Ok(());
    };
    for ancestor in real.ancestors().skip(1) {
        if ancestor.join("material.json").is_file() {
            bail!(
                "cannot write {}: it lies inside the material folder {}, which a build replaces \
                 as a whole (and whose files it would replace); choose a folder outside it",
                folder.display(),
                ancestor.display()
            );
        }
    }
    Ok(())
}
