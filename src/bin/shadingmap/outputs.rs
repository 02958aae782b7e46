//! Every output of a command checked before its work, and written all or none: a side output
//! (`--error-map`, `--tiled-preview`, `--save-project`) that cannot be written, or a standard
//! output that fails, leaves no output of the command behind.

use std::path::{Path, PathBuf};

use anyhow::{bail, Result};
use shadingmap::io::atomic::{
    all_or_none_announced, check_replaceable_folder, refuse_folder_holding_input,
    refuse_one_path_for_two_outputs, refuse_overwriting_input,
};
use shadingmap::io::output_path::{
    check_extension, check_output_file, check_output_folder, destination, real_folder, Destination,
};

/// Whether a folder is one this tool wrote (and may replace), or why not.
type IsOurs = fn(&Path) -> std::result::Result<(), String>;

pub use shadingmap::pipeline::MATERIAL_WORDS;

/// A command's outputs: files and folders, each named by its option for messages.
#[derive(Default)]
pub struct Outputs {
    inputs: Vec<PathBuf>,
    files: Vec<(&'static str, PathBuf, &'static [&'static str])>,
    folders: Vec<(&'static str, PathBuf)>,
    /// What each folder that is replaced as a whole must be if it is there and not empty.
    ours: Vec<(PathBuf, IsOurs, &'static str)>,
}

impl Outputs {
    /// An input file no output may be (by any path).
    pub fn reading(mut self, input: &Path) -> Self {
        self.inputs.push(input.to_path_buf());
        self
    }

    /// An optional input file.
    pub fn reading_if(self, input: Option<&Path>) -> Self {
        match input {
            Some(input) => self.reading(input),
            None => self,
        }
    }

    /// Every file in an input folder (a capture: its images, `dirs.lp`, `capture.json`).
    pub fn reading_folder(mut self, folder: &Path) -> Self {
        self.inputs.push(folder.to_path_buf());
        if let Ok(entries) = std::fs::read_dir(folder) {
            self.inputs.extend(
                entries
                    .flatten()
                    .map(|entry| entry.path())
                    .filter(|p| p.is_file()),
            );
        }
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

    /// A folder output that replaces only a folder `is_ours` takes (`ours` says what it holds),
    /// checked before the work as the write checks it after.
    pub fn folder_of<'a>(
        mut self,
        option: &'static str,
        path: impl Into<Option<&'a PathBuf>>,
        is_ours: IsOurs,
        ours: &'static str,
    ) -> Self {
        if let Some(path) = path.into() {
            self.ours.push((path.clone(), is_ours, ours));
            self = self.folder(option, path);
        }
        self
    }

    /// Checks every output, then runs `work` with its writes held back until it succeeds;
    /// the lines it says (`wrote ...`) wait until every output is made, and are said before
    /// the renames that put them in place, so a standard output that fails leaves none.
    pub fn write<T>(self, work: impl FnOnce() -> Result<T>) -> Result<T> {
        self.check()?;
        crate::output::hold_lines();
        let outcome = all_or_none_announced(work, |_| {
            crate::output::release_lines(true).map_err(Into::into)
        });
        // Dropped where the work failed: they would name outputs that were not made.
        crate::output::release_lines(false)?;
        outcome
    }

    /// Checks every output, then runs `work` writing as it goes: for work that reads back
    /// files it writes on the way (the benches' scratch captures and projects, which the
    /// editor's bench hands to child processes), whose one output is its report at the end.
    #[cfg(feature = "lab")]
    pub fn check_then<T>(self, work: impl FnOnce() -> Result<T>) -> Result<T> {
        self.check()?;
        work()
    }

    /// The outputs against the inputs and each other first (the most telling refusal), then
    /// each on its own.
    fn check(&self) -> Result<()> {
        for input in &self.inputs {
            // What the command says goes to standard output: not into one of its inputs
            // (`compress m.exr -o c.exr 1<>m.exr`).
            if crate::output::words_go_to_standard_output()
                && !input.is_dir()
                && shadingmap::io::atomic::same_path(input, Path::new("-"))
            {
                bail!(
                    "standard output is the input {}: what the command says would overwrite \
                     it; expected standard output elsewhere (or -q, to say nothing)",
                    input.display()
                );
            }
            for (_, file, _) in &self.files {
                if !input.is_dir() {
                    refuse_overwriting_input(input, file)?;
                }
            }
            for (_, folder) in &self.folders {
                refuse_folder_holding_input(input, folder)?;
            }
        }
        self.check_relations()?;
        for (_, file, extensions) in &self.files {
            check_extension(file, extensions)?;
            check_output_file(file)?;
            if let Ok(Destination::Replaced(real)) = destination(file) {
                refuse_replacing_part_of_a_material(file, &real)?;
            }
        }
        for (_, folder) in &self.folders {
            check_output_folder(folder)?;
            if let Ok(real) = real_folder(folder) {
                refuse_inside_material(folder, &real)?;
            }
        }
        for (folder, is_ours, ours) in &self.ours {
            check_replaceable_folder(folder, (is_ours, ours))?;
        }
        // After the outputs: one of them may be standard output, which the words then leave.
        crate::output::check_words_have_somewhere_to_go()?;
        Ok(())
    }

    fn check_relations(&self) -> Result<()> {
        let to_standard_output: Vec<&str> = self
            .files
            .iter()
            .filter(|(_, path, _)| matches!(destination(path), Ok(Destination::StandardOutput)))
            .map(|(option, _, _)| *option)
            .collect();
        if let [first, second, ..] = to_standard_output[..] {
            bail!(
                "invalid {second}: {first} already goes to standard output, and two outputs \
                 there would run into each other; expected another file for one of them"
            );
        }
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
    // Through links and `..`, the missing part of a path taken as written.
    match (real_folder(path).ok(), real_folder(folder).ok()) {
        (Some(path), Some(folder)) => path != folder && path.starts_with(folder),
        _ => false,
    }
}

/// Refuses a file output that is a part of a material folder: its record (`--save-project
/// MATERIAL/material.json`) or a file the record lists (`compress -o MATERIAL/shading_map.exr`
/// from another map), but for the run's steps that a command makes again by hand
/// (`compress -o MATERIAL/compressed.exr`, `render -o MATERIAL/render.png`). Any other file
/// may go there too; the next build into the folder keeps it. Only a record of this tool's
/// makes a folder a material.
fn refuse_replacing_part_of_a_material(named: &Path, real: &Path) -> Result<()> {
    const REMADE_BY_HAND: [&str; 2] = ["compressed.exr", "render.png"];
    for material in real.ancestors().skip(1) {
        let Ok(relative) = real.strip_prefix(material) else {
            continue;
        };
        let remade = REMADE_BY_HAND
            .iter()
            .any(|file| relative == Path::new(file));
        let listed = shadingmap::pipeline::listed_files(material);
        if !remade && listed.is_some_and(|listed| listed.contains(relative)) {
            bail!(
                "cannot write {}: it is a part of the material {} (its record lists it), which \
                 another command's output would corrupt; choose a file outside it",
                named.display(),
                material.display()
            );
        }
    }
    Ok(())
}

/// Refuses an output folder inside a material folder (one holding `material.json`), `real`
/// being where it lands: the next build there replaces the material folder as a whole and the
/// output with it, and the output can replace a part of the material (`synth --tiled-preview
/// MATERIAL/slices`).
fn refuse_inside_material(named: &Path, real: &Path) -> Result<()> {
    for ancestor in real.ancestors().skip(1) {
        if ancestor.join("material.json").is_file() {
            bail!(
                "cannot write {}: it lies inside the material folder {}, which a build replaces \
                 as a whole (and whose files it would replace); choose a place outside it",
                named.display(),
                ancestor.display()
            );
        }
    }
    Ok(())
}
