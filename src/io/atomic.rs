//! Writing files and folders so that a failure loses nothing: write beside the target, then
//! rename. Temporaries are registered while they exist, so an interrupted process (the CLI's
//! SIGINT/SIGTERM handler) can remove them: nothing half-written is ever left behind.

use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::Mutex;

use crate::error::{Error, Result};

/// Temporary files and folders now being written.
static TEMPORARIES: Mutex<Vec<PathBuf>> = Mutex::new(Vec::new());
/// Tells temporaries of one process apart.
static SERIAL: AtomicU64 = AtomicU64::new(0);

/// Calls `write` with a temporary path in the target's folder, then renames it over `path`.
/// On any error the temporary file is removed and `path` is untouched.
pub fn write_atomically(
    path: &Path,
    write: impl FnOnce(&Path) -> std::result::Result<(), String>,
) -> Result<()> {
    let temporary = Temporary::register(temporary_sibling(path, "tmp"));
    let outcome = write(temporary.path()).and_then(|()| {
        std::fs::rename(temporary.path(), path)
            .map_err(|e| format!("cannot rename into place: {e}"))
    });
    outcome.map_err(|message| Error::Write {
        path: path.to_path_buf(),
        message,
    })
}

/// Writes bytes atomically.
pub fn write_bytes_atomically(path: &Path, bytes: &[u8]) -> Result<()> {
    write_atomically(path, |temporary| {
        std::fs::write(temporary, bytes).map_err(|e| e.to_string())
    })
}

/// Makes the folder `path` as a whole or not at all: `fill` writes into a new temporary folder
/// beside it, which then takes the place of the old folder (whose stale files go with it).
///
/// An existing `path` is replaced only if it is empty or `is_ours` says this tool wrote it (it
/// holds `material.json`, say): a folder of the user's own files is never deleted. `ours`
/// names what such a folder holds, for the message.
pub fn replace_folder_atomically<T>(
    path: &Path,
    (is_ours, ours): (&dyn Fn(&Path) -> bool, &str),
    fill: impl FnOnce(&Path) -> Result<T>,
) -> Result<T> {
    let write_error = |message: String| Error::Write {
        path: path.to_path_buf(),
        message,
    };
    let exists = path.symlink_metadata().is_ok();
    if exists {
        if !path.is_dir() {
            return Err(write_error(
                "it exists and is not a folder: expected a folder to write the outputs into".into(),
            ));
        }
        let empty = std::fs::read_dir(path)
            .map_err(|e| write_error(e.to_string()))?
            .next()
            .is_none();
        if !empty && !is_ours(path) {
            return Err(write_error(format!(
                "the folder holds other files than {ours}, so it is not an output of this tool: \
                 choose a new or empty folder (nothing was changed)"
            )));
        }
    }
    if let Some(parent) = path.parent().filter(|p| !p.as_os_str().is_empty()) {
        std::fs::create_dir_all(parent).map_err(|e| write_error(e.to_string()))?;
    }
    let temporary = Temporary::register(temporary_sibling(path, "tmp"));
    std::fs::create_dir(temporary.path()).map_err(|e| write_error(e.to_string()))?;
    let value = fill(temporary.path())?;

    // The swap holds the registry, so an interrupt cannot land between its two renames.
    let mut registry = TEMPORARIES.lock().unwrap_or_else(|e| e.into_inner());
    let old = temporary_sibling(path, "old");
    if exists {
        std::fs::rename(path, &old)
            .map_err(|e| write_error(format!("cannot move the old folder aside: {e}")))?;
    }
    if let Err(error) = std::fs::rename(temporary.path(), path) {
        if exists {
            let _ = std::fs::rename(&old, path);
        }
        return Err(write_error(format!("cannot rename into place: {error}")));
    }
    registry.retain(|p| p != temporary.path());
    drop(registry);
    if exists {
        let _ = std::fs::remove_dir_all(&old);
    }
    Ok(value)
}

/// Whether every entry of `folder` has a name `accept` takes: for the `is_ours` test of
/// [`replace_folder_atomically`] on folders of numbered outputs.
pub fn holds_only(folder: &Path, accept: impl Fn(&str) -> bool) -> bool {
    std::fs::read_dir(folder).is_ok_and(|entries| {
        entries
            .flatten()
            .all(|entry| accept(&entry.file_name().to_string_lossy()))
    })
}

/// Whether `name` is `prefix`, one or more digits, then `suffix` (`slice_07.png`).
pub fn is_numbered_name(name: &str, prefix: &str, suffix: &str) -> bool {
    name.strip_prefix(prefix)
        .and_then(|rest| rest.strip_suffix(suffix))
        .is_some_and(|number| !number.is_empty() && number.bytes().all(|b| b.is_ascii_digit()))
}

/// Removes every temporary file and folder now being written, then ends the process with
/// `code`: for a handler of SIGINT and SIGTERM. The registry stays locked until the end, so no
/// writer can start a new temporary in between.
pub fn remove_temporaries_and_exit(code: i32) -> ! {
    let mut registry = TEMPORARIES.lock().unwrap_or_else(|e| e.into_inner());
    for path in registry.drain(..) {
        remove_path(&path);
    }
    std::process::exit(code)
}

fn remove_path(path: &Path) {
    if path.is_dir() {
        // A writer may still be adding files; a few tries see it empty.
        for _ in 0..5 {
            if std::fs::remove_dir_all(path).is_ok() || !path.exists() {
                break;
            }
        }
    } else {
        let _ = std::fs::remove_file(path);
    }
}

/// A registered temporary path, removed (if still there) and unregistered when dropped.
struct Temporary(PathBuf);

impl Temporary {
    fn register(path: PathBuf) -> Self {
        TEMPORARIES
            .lock()
            .unwrap_or_else(|e| e.into_inner())
            .push(path.clone());
        Self(path)
    }

    fn path(&self) -> &Path {
        &self.0
    }
}

impl Drop for Temporary {
    fn drop(&mut self) {
        let mut registry = TEMPORARIES.lock().unwrap_or_else(|e| e.into_inner());
        if let Some(index) = registry.iter().position(|p| *p == self.0) {
            registry.swap_remove(index);
            remove_path(&self.0);
        }
    }
}

fn temporary_sibling(path: &Path, kind: &str) -> PathBuf {
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_else(|| "output".into());
    let serial = SERIAL.fetch_add(1, Ordering::Relaxed);
    // The extension stays last so codecs that look at it still see the right one.
    path.with_file_name(format!(".{kind}-{}-{serial}-{name}", std::process::id()))
}

/// Whether two paths name one file: by device and inode where both exist (a link, `./`, `..`),
/// else by their absolute paths (an output not written yet).
pub fn same_path(a: &Path, b: &Path) -> bool {
    match same_file::is_same_file(a, b) {
        Ok(same) => same,
        Err(_) => match (std::path::absolute(a), std::path::absolute(b)) {
            (Ok(a), Ok(b)) => a == b,
            _ => false,
        },
    }
}

/// Refuses to write `output` where it is `input` (by any path: see [`same_path`]): writing
/// would destroy the input with nothing to show for it.
pub fn refuse_overwriting_input(input: &Path, output: &Path) -> Result<()> {
    if same_path(input, output) {
        return Err(Error::Write {
            path: output.to_path_buf(),
            message: format!(
                "it is the input {}: refusing to overwrite it; choose another output",
                input.display()
            ),
        });
    }
    Ok(())
}

/// Refuses two outputs of one command on one path: the second would replace the first.
pub fn refuse_one_path_for_two_outputs(first: &Path, second: &Path) -> Result<()> {
    if same_path(first, second) {
        return Err(Error::Write {
            path: second.to_path_buf(),
            message: format!(
                "it is also the output {}: refusing to write both to one file; choose another",
                first.display()
            ),
        });
    }
    Ok(())
}

/// Refuses an output folder that is, or holds, the input folder: replacing it as a whole
/// would delete the input.
pub fn refuse_folder_holding_input(input: &Path, output_folder: &Path) -> Result<()> {
    let (Ok(input), Ok(output)) = (input.canonicalize(), output_folder.canonicalize()) else {
        return Ok(());
    };
    if input.starts_with(&output) {
        return Err(Error::Write {
            path: output_folder.to_path_buf(),
            message: format!(
                "it is or holds the input {}: writing the outputs there would replace it; \
                 choose another folder",
                input.display()
            ),
        });
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_failed_write_leaves_no_file_behind() {
        let folder = tempfile::tempdir().unwrap();
        let target = folder.path().join("out.bin");
        let result = write_atomically(&target, |temporary| {
            std::fs::write(temporary, b"half").unwrap();
            Err("codec failed".into())
        });
        assert!(result.is_err());
        assert_eq!(std::fs::read_dir(folder.path()).unwrap().count(), 0);
    }

    #[test]
    fn a_folder_changes_as_a_whole_or_not_at_all() {
        let parent = tempfile::tempdir().unwrap();
        let target = parent.path().join("material");
        let marked = |folder: &Path| folder.join("marker").is_file();
        let ours: (&dyn Fn(&Path) -> bool, &str) = (&marked, "a marker");
        let fill = |files: &'static [&'static str]| {
            move |folder: &Path| {
                for file in files {
                    std::fs::write(folder.join(file), file).unwrap();
                }
                Ok(())
            }
        };
        replace_folder_atomically(&target, ours, fill(&["marker", "a", "b"])).unwrap();
        replace_folder_atomically(&target, ours, fill(&["marker", "a"])).unwrap();
        let mut names: Vec<_> = std::fs::read_dir(&target)
            .unwrap()
            .map(|e| e.unwrap().file_name())
            .collect();
        names.sort();
        assert_eq!(names, ["a", "marker"], "the stale file b must be gone");

        let failed = replace_folder_atomically(&target, ours, |folder| {
            std::fs::write(folder.join("marker"), "new").unwrap();
            Err::<(), _>(Error::Cancelled)
        });
        assert!(failed.is_err());
        assert_eq!(
            std::fs::read_to_string(target.join("marker")).unwrap(),
            "marker"
        );
        assert_eq!(std::fs::read_dir(parent.path()).unwrap().count(), 1);

        let foreign = parent.path().join("documents");
        std::fs::create_dir(&foreign).unwrap();
        std::fs::write(foreign.join("letter.txt"), "keep me").unwrap();
        assert!(replace_folder_atomically(&foreign, ours, fill(&["marker"])).is_err());
        assert!(foreign.join("letter.txt").is_file());
    }
}
