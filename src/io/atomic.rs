//! Writing files so that a failure loses nothing: write beside the target, then rename.

use std::path::{Path, PathBuf};

use crate::error::{Error, Result};

/// Calls `write` with a temporary path in the target's folder, then renames it over `path`.
/// On any error the temporary file is removed and `path` is untouched.
pub fn write_atomically(
    path: &Path,
    write: impl FnOnce(&Path) -> std::result::Result<(), String>,
) -> Result<()> {
    let temporary = temporary_sibling(path);
    let outcome = write(&temporary).and_then(|()| {
        std::fs::rename(&temporary, path).map_err(|e| format!("cannot rename into place: {e}"))
    });
    outcome.map_err(|message| {
        let _ = std::fs::remove_file(&temporary);
        Error::Write {
            path: path.to_path_buf(),
            message,
        }
    })
}

/// Writes bytes atomically.
pub fn write_bytes_atomically(path: &Path, bytes: &[u8]) -> Result<()> {
    write_atomically(path, |temporary| {
        std::fs::write(temporary, bytes).map_err(|e| e.to_string())
    })
}

fn temporary_sibling(path: &Path) -> PathBuf {
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_else(|| "output".into());
    // The extension stays last so codecs that look at it still see the right one.
    path.with_file_name(format!(".tmp-{}-{name}", std::process::id()))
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
}
