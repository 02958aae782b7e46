//! What makes a folder a material folder this tool may replace as a whole (a build's, a
//! project run's, an export's): its record, `material.json`, written by this tool. A file the
//! record does not list is the user's (notes, a Photoshop file dropped beside the slices, a
//! `compressed.exr` made by hand, an engine's `.meta`): a rebuild carries it into the new
//! folder (a hard link, else a copy) and says so, so replacing the folder loses none of it. A
//! folder with no record of ours is never replaced.

use std::collections::HashSet;
use std::path::{Path, PathBuf};

use crate::error::{Error, Result};
use crate::io::atomic::replace_folder_atomically;

/// The file that marks a folder as a material folder this tool wrote (and may replace).
pub const MATERIAL_RECORD: &str = "material.json";

/// What a material folder holds, for the message that refuses another folder.
pub const MATERIAL_WORDS: &str = "a material (its material.json written by shadingmap)";

/// The deepest a material folder's files lie (`slices/sector_00/slice_00.png`), with room.
const DEEPEST: usize = 4;

/// Whether `folder` is a material folder (`Ok`): its record is this tool's, and every file it
/// does not list can be carried over (a regular file or a link, not too deep). Else what says
/// otherwise.
pub fn is_material_folder(folder: &Path) -> std::result::Result<(), String> {
    let listed = listed_files(folder)
        .ok_or_else(|| format!("it has no {MATERIAL_RECORD} written by this tool"))?;
    unlisted_files(folder, &listed).map(|_| ())
}

/// Replaces the material folder `output_folder` as a whole (see
/// [`replace_folder_atomically`]): the files its old record does not list are put into the
/// new folder first, then `fill` writes the material (over any of them at a path it writes: a
/// file the material makes again). Returns `fill`'s value and the files kept.
pub fn replace_material_folder_keeping<T>(
    output_folder: &Path,
    fill: impl FnOnce(&Path) -> Result<T>,
) -> Result<(T, Vec<PathBuf>)> {
    let old = crate::io::output_path::real_folder(output_folder).ok();
    let kept = match old
        .as_deref()
        .and_then(|old| Some((old, listed_files(old)?)))
    {
        Some((old, listed)) => {
            let files = unlisted_files(old, &listed).map_err(|message| Error::Write {
                path: output_folder.to_path_buf(),
                message,
            })?;
            Some((old.to_path_buf(), files))
        }
        None => None,
    };
    replace_folder_atomically(
        output_folder,
        (&is_material_folder, MATERIAL_WORDS),
        |made| {
            let mut carried = Vec::new();
            if let Some((old, files)) = &kept {
                for file in files {
                    carry(&old.join(file), &made.join(file)).map_err(|e| Error::Write {
                        path: output_folder.join(file),
                        message: format!("cannot keep it in the new folder: {e}"),
                    })?;
                    carried.push(file.clone());
                }
            }
            let value = fill(made)?;
            // Those the material wrote again are its own now.
            let kept = carried
                .into_iter()
                .filter(|file| {
                    kept.as_ref().is_some_and(|(old, _)| {
                        crate::io::same_path::same_path(&old.join(file), &made.join(file))
                    })
                })
                .collect();
            Ok((value, kept))
        },
    )
}

/// Puts the file (or link) `from` at `to`: a hard link where the file system makes one (the
/// two folders are siblings), else a copy; a link is made again.
fn carry(from: &Path, to: &Path) -> std::io::Result<()> {
    if let Some(parent) = to.parent() {
        std::fs::create_dir_all(parent)?;
    }
    let metadata = from.symlink_metadata()?;
    if metadata.file_type().is_symlink() {
        #[cfg(unix)]
        return std::os::unix::fs::symlink(std::fs::read_link(from)?, to);
        #[cfg(not(unix))]
        return std::fs::copy(from, to).map(|_| ());
    }
    std::fs::hard_link(from, to).or_else(|_| std::fs::copy(from, to).map(|_| ()))
}

/// What a material folder's files are: the kinds a build, a run and an export write. A record
/// that lists anything else (`docs/thesis.txt`) is not one of ours.
const MATERIAL_EXTENSIONS: [&str; 6] = ["exr", "png", "ktx2", "wgsl", "glsl", "json"];

/// The files the record of `folder` lists (a build's `files` names, an export's
/// `files[].file`), itself included; `None` where there is no readable record of ours: written
/// by this tool (its `tool` says so) and listing only files of the kinds a material holds,
/// inside it.
pub fn listed_files(folder: &Path) -> Option<HashSet<PathBuf>> {
    let record = folder.join(MATERIAL_RECORD);
    // A record is small; anything else there (a FIFO, a huge file) is not one.
    let metadata = record.symlink_metadata().ok()?;
    if !metadata.is_file() || metadata.len() > 64 << 20 {
        return None;
    }
    let json: serde_json::Value = serde_json::from_slice(&std::fs::read(&record).ok()?).ok()?;
    if !json.get("tool")?.as_str()?.starts_with("shadingmap") {
        return None;
    }
    let mut listed = HashSet::new();
    for entry in json.get("files")?.as_array()? {
        let file = PathBuf::from(entry.as_str().or_else(|| entry.get("file")?.as_str())?);
        let inside = file
            .components()
            .all(|part| matches!(part, std::path::Component::Normal(_)));
        let kind = file.extension().and_then(|e| e.to_str());
        if !inside || !kind.is_some_and(|kind| MATERIAL_EXTENSIONS.contains(&kind)) {
            return None;
        }
        listed.insert(file);
    }
    listed.insert(PathBuf::from(MATERIAL_RECORD));
    Some(listed)
}

/// The files in `folder` its record does not list (`listed`), relative to it: the user's, to
/// carry over. A browser's litter and temporaries of ours are not among them. One that cannot
/// be carried (a FIFO, a device, a folder deeper than a material's, one that cannot be read)
/// makes the folder not ours (`Err`, naming it).
fn unlisted_files(
    folder: &Path,
    listed: &HashSet<PathBuf>,
) -> std::result::Result<Vec<PathBuf>, String> {
    let mut found = Vec::new();
    let mut pending = vec![(PathBuf::new(), 0)];
    while let Some((relative, depth)) = pending.pop() {
        let entries = std::fs::read_dir(folder.join(&relative))
            .map_err(|e| format!("its folder {} cannot be read ({e})", relative.display()))?;
        for entry in entries.flatten() {
            let name = entry.file_name();
            let path = relative.join(&name);
            let kind = entry.file_type().map_err(|e| e.to_string())?;
            if kind.is_dir() {
                if depth >= DEEPEST {
                    return Err(format!(
                        "it holds {}, deeper than a material",
                        path.display()
                    ));
                }
                pending.push((path, depth + 1));
                continue;
            }
            let text = name.to_string_lossy();
            if listed.contains(&path)
                || crate::io::atomic::is_browser_litter(&text)
                || crate::io::leftovers::is_ours_by_name(&text)
            {
                continue;
            }
            if !(kind.is_file() || kind.is_symlink()) {
                return Err(format!(
                    "it holds {}, which is not a file (a FIFO, a device or a socket) and could \
                     not be kept",
                    path.display()
                ));
            }
            found.push(path);
        }
    }
    found.sort();
    Ok(found)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_folder_with_a_file_its_record_does_not_list_is_not_ours() {
        let folder = tempfile::tempdir().unwrap();
        let root = folder.path();
        assert!(is_material_folder(root).is_err(), "no record");
        std::fs::create_dir(root.join("slices")).unwrap();
        std::fs::write(root.join("slices/slice_00.png"), b"png").unwrap();
        std::fs::write(root.join("shading_map.exr"), b"exr").unwrap();
        std::fs::write(
            root.join(MATERIAL_RECORD),
            r#"{"tool": "shadingmap 0.1.0",
                "files": ["shading_map.exr", "slices/slice_00.png", "material.json"]}"#,
        )
        .unwrap();
        assert_eq!(is_material_folder(root), Ok(()));
        std::fs::write(root.join(".DS_Store"), b"x").unwrap();
        assert_eq!(is_material_folder(root), Ok(()), "a browser's litter");

        // A file the record does not list is the user's: kept over a rebuild, so the folder is
        // still ours to replace; one that cannot be kept (a FIFO) is not.
        std::fs::write(root.join("slices/retouched.psd"), b"the artist's").unwrap();
        assert_eq!(is_material_folder(root), Ok(()));
        let listed = listed_files(root).unwrap();
        assert_eq!(
            unlisted_files(root, &listed).unwrap(),
            [PathBuf::from("slices/retouched.psd")]
        );
        std::fs::remove_file(root.join("slices/retouched.psd")).unwrap();
        #[cfg(unix)]
        {
            let fifo = root.join("pipe");
            assert!(std::process::Command::new("mkfifo")
                .arg(&fifo)
                .status()
                .unwrap()
                .success());
            assert!(is_material_folder(root).unwrap_err().contains("not a file"));
            std::fs::remove_file(&fifo).unwrap();
        }

        // An export's record lists objects with a `file`.
        std::fs::write(
            root.join(MATERIAL_RECORD),
            r#"{"tool": "shadingmap 0.1.0",
                "files": [{"file": "shading_map.exr"}, {"file": "slices/slice_00.png"}]}"#,
        )
        .unwrap();
        assert_eq!(is_material_folder(root), Ok(()));
        // A record of someone else's, or one listing what no material holds, is not ours.
        std::fs::write(
            root.join(MATERIAL_RECORD),
            r#"{"files": ["shading_map.exr", "slices/slice_00.png"]}"#,
        )
        .unwrap();
        assert!(
            is_material_folder(root).is_err(),
            "no tool of ours wrote it"
        );
        std::fs::write(root.join("thesis.txt"), b"years").unwrap();
        std::fs::write(
            root.join(MATERIAL_RECORD),
            r#"{"tool": "shadingmap", "files": ["shading_map.exr", "slices/slice_00.png",
                "thesis.txt"]}"#,
        )
        .unwrap();
        assert!(
            is_material_folder(root).is_err(),
            "a thesis is no material's"
        );
        std::fs::write(root.join(MATERIAL_RECORD), "not json").unwrap();
        assert!(
            is_material_folder(root).is_err(),
            "a record that does not parse"
        );
    }
}
