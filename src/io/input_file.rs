//! Every input is a regular file, checked before it is opened: opening a FIFO for reading
//! waits for a writer that may never come (the CLI, the editor's loading and its Cancel would
//! hang), and a device such as `/dev/zero` never ends.

use std::path::Path;

use crate::error::{Error, Result};

/// Refuses `path` unless it is a regular file (through links); `what` names what was expected
/// ("an image file", "a light file"), for the message.
pub fn check_input_file(path: &Path, what: &str) -> Result<()> {
    let metadata = std::fs::metadata(path).map_err(|source| Error::Read {
        path: path.to_path_buf(),
        source,
    })?;
    if metadata.is_file() {
        return Ok(());
    }
    let found = if metadata.is_dir() {
        "a folder,"
    } else {
        special_kind(&metadata)
    };
    Err(Error::Input {
        path: path.to_path_buf(),
        message: format!("it is {found} not a regular file: expected {what}"),
    })
}

/// Reads a text input (a light file, a project, a mask's polygons) once it is checked to be a
/// regular file.
pub fn read_text_file(path: &Path, what: &str) -> Result<String> {
    check_input_file(path, what)?;
    std::fs::read_to_string(path).map_err(|source| match source.kind() {
        std::io::ErrorKind::InvalidData => Error::Input {
            path: path.to_path_buf(),
            message: format!("it is not text (not UTF-8): expected {what}"),
        },
        _ => Error::Read {
            path: path.to_path_buf(),
            source,
        },
    })
}

#[cfg(unix)]
fn special_kind(metadata: &std::fs::Metadata) -> &'static str {
    use std::os::unix::fs::FileTypeExt;
    let kind = metadata.file_type();
    if kind.is_fifo() {
        "a named pipe (FIFO), whose read would wait for a writer,"
    } else if kind.is_char_device() || kind.is_block_device() {
        "a device,"
    } else if kind.is_socket() {
        "a socket,"
    } else {
        "a special file,"
    }
}

#[cfg(not(unix))]
fn special_kind(_: &std::fs::Metadata) -> &'static str {
    "a special file,"
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn only_regular_files_are_read() {
        let folder = tempfile::tempdir().unwrap();
        let file = folder.path().join("dirs.lp");
        std::fs::write(&file, "1\n").unwrap();
        check_input_file(&file, "a light file").unwrap();
        let message = check_input_file(Path::new("/dev/zero"), "an image file")
            .unwrap_err()
            .to_string();
        assert!(
            message.contains("a device, not a regular file"),
            "{message}"
        );
        let message = check_input_file(folder.path(), "a light file")
            .unwrap_err()
            .to_string();
        assert!(message.contains("a folder"), "{message}");
        let fifo = folder.path().join("pipe.png");
        let made = std::process::Command::new("mkfifo").arg(&fifo).status();
        if made.is_ok_and(|status| status.success()) {
            let message = check_input_file(&fifo, "an image file")
                .unwrap_err()
                .to_string();
            assert!(message.contains("FIFO"), "{message}");
        }
    }
}
