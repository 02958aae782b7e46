//! What makes a folder a material folder this tool may replace as a whole (a build's, a
//! project run's, an export's): its record, `material.json`, lists every file in it. A file the
//! record does not list is the user's (notes, a Photoshop file dropped beside the slices), and
//! replacing the folder would delete it: such a folder is not replaced.

use std::collections::HashSet;
use std::path::{Path, PathBuf};

/// The file that marks a folder as a material folder this tool wrote (and may replace).
pub const MATERIAL_RECORD: &str = "material.json";

/// What a material folder holds, for the message that refuses another folder.
pub const MATERIAL_WORDS: &str = "a material (material.json and the files it lists)";

/// The deepest a material folder's files lie (`slices/sector_00/slice_00.png`), with room.
const DEEPEST: usize = 4;

/// Whether `folder` is a material folder (`Ok`): its record is there and lists every file in
/// it. Else what says otherwise: no record, or the first file it does not list.
pub fn is_material_folder(folder: &Path) -> Result<(), String> {
    let listed = listed_files(folder)
        .ok_or_else(|| format!("it has no {MATERIAL_RECORD} of this tool's listing its files"))?;
    match unlisted_file(folder, Path::new(""), &listed, 0) {
        None => Ok(()),
        Some(file) => Err(format!(
            "it holds {}, which its {MATERIAL_RECORD} does not list",
            file.display()
        )),
    }
}

/// What a material folder's files are: the kinds a build, a run and an export write. A record
/// that lists anything else (`docs/thesis.txt`) is not one of ours.
const MATERIAL_EXTENSIONS: [&str; 6] = ["exr", "png", "ktx2", "wgsl", "glsl", "json"];

/// The files `material.json` lists (a build's `files` names, an export's `files[].file`),
/// itself included; `None` where there is no readable record of ours: written by this tool
/// (its `tool` says so) and listing only files of the kinds a material holds, inside it.
fn listed_files(folder: &Path) -> Option<HashSet<PathBuf>> {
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

/// The first file under `folder/relative` the record does not list (a folder too deep, or
/// one that cannot be read, counts as one).
fn unlisted_file(
    folder: &Path,
    relative: &Path,
    listed: &HashSet<PathBuf>,
    depth: usize,
) -> Option<PathBuf> {
    let Ok(entries) = std::fs::read_dir(folder.join(relative)) else {
        return Some(relative.to_path_buf());
    };
    for entry in entries.flatten() {
        let name = entry.file_name();
        let path = relative.join(&name);
        let unlisted = if entry.file_type().is_ok_and(|kind| kind.is_dir()) {
            match depth < DEEPEST {
                true => unlisted_file(folder, &path, listed, depth + 1),
                false => Some(path),
            }
        } else {
            let name = name.to_string_lossy();
            let litter = crate::io::atomic::is_browser_litter(&name)
                || crate::io::leftovers::is_ours_by_name(&name);
            (!listed.contains(&path) && !litter).then_some(path)
        };
        if unlisted.is_some() {
            return unlisted;
        }
    }
    None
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

        std::fs::write(root.join("slices/retouched.psd"), b"the artist's").unwrap();
        assert_eq!(
            is_material_folder(root),
            Err("it holds slices/retouched.psd, which its material.json does not list".into())
        );
        std::fs::remove_file(root.join("slices/retouched.psd")).unwrap();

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
