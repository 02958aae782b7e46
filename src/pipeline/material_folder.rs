//! What makes a folder a material folder this tool may replace as a whole (a build's, a
//! project run's, an export's): its record, `material.json`, written by this tool. A file the
//! record does not list is the user's (notes, a Photoshop file dropped beside the slices, a
//! `compressed.exr` made by hand, an engine's `.meta`): a rebuild carries it into the new
//! folder (a hard link, else a copy) and says so, so replacing the folder loses none of it. A
//! folder with no record of ours is never replaced.

use std::collections::HashSet;
use std::path::{Path, PathBuf};
use std::sync::{Arc, Mutex};

use crate::error::{Error, Result};
use crate::io::atomic::replace_folder_checked;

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
/// [`crate::io::atomic::replace_folder_atomically`]): the files its old record does not list
/// are put into the new folder first, then `fill` writes the material (over any of them at a
/// path it writes: a file the material makes again). Returns `fill`'s value and the files
/// kept.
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
    // The files kept are those there before the work. One saved into the old folder during it,
    // or one kept that changed there since (an editor's save by rename makes a new file, not
    // the one linked into the new folder), would go with the old folder: the swap then puts the
    // old folder back instead.
    let known: HashSet<PathBuf> = kept
        .as_ref()
        .map(|(_, files)| files.iter().cloned().collect())
        .unwrap_or_default();
    let carried_over: Arc<Mutex<HashSet<PathBuf>>> = Arc::default();
    let carried_now = Arc::clone(&carried_over);
    let still_ours = move |old: &Path, new: &Path| {
        is_material_folder(old)?;
        let listed = listed_files(old).unwrap_or_default();
        let carried = carried_now.lock().unwrap_or_else(|e| e.into_inner());
        for file in unlisted_files(old, &listed)? {
            if !known.contains(&file) {
                return Err(format!("{} appeared in it", file.display()));
            }
            if carried.contains(&file) && !same_contents(&old.join(&file), &new.join(&file)) {
                return Err(format!("{} changed in it", file.display()));
            }
        }
        Ok(())
    };
    replace_folder_checked(
        output_folder,
        (&is_material_folder, MATERIAL_WORDS),
        Box::new(still_ours),
        |made| {
            // Each file carried, with the new folder's entry for it as carried.
            let mut carried = Vec::new();
            if let Some((old, files)) = &kept {
                for file in files {
                    carry(&old.join(file), &made.join(file)).map_err(|e| Error::Write {
                        path: output_folder.join(file),
                        message: format!("cannot keep it in the new folder: {e}"),
                    })?;
                    carried.push((file.clone(), entry_identity(&made.join(file))));
                }
            }
            let value = fill(made)?;
            // Those the material wrote again (another entry there now) are its own.
            let kept: Vec<PathBuf> = carried
                .into_iter()
                .filter(|(file, carried)| {
                    carried.is_some() && entry_identity(&made.join(file)) == *carried
                })
                .map(|(file, _)| file)
                .collect();
            *carried_over.lock().unwrap_or_else(|e| e.into_inner()) =
                kept.iter().cloned().collect();
            Ok((value, kept))
        },
    )
}

/// What tells one directory entry from another put at its path: its device and inode (a link
/// itself, not what it names), or elsewhere its length and modification time.
fn entry_identity(path: &Path) -> Option<(u64, u64)> {
    let metadata = path.symlink_metadata().ok()?;
    #[cfg(unix)]
    {
        use std::os::unix::fs::MetadataExt;
        Some((metadata.dev(), metadata.ino()))
    }
    #[cfg(not(unix))]
    {
        let modified = metadata
            .modified()
            .ok()?
            .duration_since(std::time::UNIX_EPOCH)
            .ok()?;
        Some((metadata.len(), modified.as_nanos() as u64))
    }
}

/// Whether `first` and `second` hold the same: one file (a hard link), the same link, or the
/// same bytes (a copy).
fn same_contents(first: &Path, second: &Path) -> bool {
    if crate::io::same_path::same_path(first, second) {
        return true;
    }
    match (first.symlink_metadata(), second.symlink_metadata()) {
        (Ok(a), Ok(b)) if a.file_type().is_symlink() && b.file_type().is_symlink() => {
            std::fs::read_link(first).ok() == std::fs::read_link(second).ok()
        }
        (Ok(a), Ok(b)) if a.is_file() && b.is_file() && a.len() == b.len() => {
            matches!((std::fs::read(first), std::fs::read(second)), (Ok(x), Ok(y)) if x == y)
        }
        _ => false,
    }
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

    #[test]
    fn a_file_saved_into_the_material_during_a_rebuild_keeps_the_old_folder() {
        let parent = tempfile::tempdir().unwrap();
        let folder = parent.path().join("material");
        let write_material = |into: &Path, exr: &[u8]| {
            std::fs::write(into.join("shading_map.exr"), exr).unwrap();
            std::fs::write(
                into.join(MATERIAL_RECORD),
                r#"{"tool": "shadingmap", "files": ["shading_map.exr", "material.json"]}"#,
            )
            .unwrap();
        };
        std::fs::create_dir(&folder).unwrap();
        write_material(&folder, b"old");
        std::fs::write(folder.join("notes.txt"), b"kept").unwrap();
        // A file there before the work is carried over.
        let (_, kept) = replace_material_folder_keeping(&folder, |made| {
            write_material(made, b"new");
            Ok(())
        })
        .unwrap();
        assert_eq!(kept, [PathBuf::from("notes.txt")]);
        assert_eq!(std::fs::read(folder.join("notes.txt")).unwrap(), b"kept");
        // One saved during the work would go with the old folder: the rebuild is refused and
        // the old folder stays, the save in it.
        let outcome = replace_material_folder_keeping(&folder, |made| {
            write_material(made, b"newer");
            std::fs::write(folder.join("retouched.psd"), b"an hour's work").unwrap();
            Ok(())
        });
        let message = outcome.unwrap_err().to_string();
        assert!(
            message.contains("retouched.psd appeared in it"),
            "{message}"
        );
        assert_eq!(
            std::fs::read(folder.join("retouched.psd")).unwrap(),
            b"an hour's work"
        );
        assert_eq!(
            std::fs::read(folder.join("shading_map.exr")).unwrap(),
            b"new"
        );
        assert_eq!(std::fs::read_dir(parent.path()).unwrap().count(), 1);
        std::fs::remove_file(folder.join("retouched.psd")).unwrap();
        // A kept file edited during the work, saved as editors do (a new file renamed over
        // the old), is no longer the one carried over: the old folder stays too.
        let outcome = replace_material_folder_keeping(&folder, |made| {
            write_material(made, b"newer");
            std::fs::write(folder.join("notes.new"), b"edited").unwrap();
            std::fs::rename(folder.join("notes.new"), folder.join("notes.txt")).unwrap();
            Ok(())
        });
        let message = outcome.unwrap_err().to_string();
        assert!(message.contains("notes.txt changed in it"), "{message}");
        assert_eq!(std::fs::read(folder.join("notes.txt")).unwrap(), b"edited");
        assert_eq!(std::fs::read_dir(parent.path()).unwrap().count(), 1);
    }
}
