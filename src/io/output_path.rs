//! Where an output really goes, checked before any work: a symbolic link is kept and the file
//! it names is written; a FIFO, a device or standard output (`-`) is written through, never
//! replaced by a regular file; a folder where a file is expected, or a folder that cannot be
//! written, is refused before the work starts.

use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};

use crate::error::{Error, Result};

/// Set once an output is this process's standard output: the CLI then says what it did on
/// standard error, so the data on standard output stays clean.
static STANDARD_OUTPUT_IS_AN_OUTPUT: AtomicBool = AtomicBool::new(false);

/// How deep a chain of links may go (Linux's own limit).
const MOST_LINKS: usize = 40;

/// Where a write to an output path lands.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Destination {
    /// A regular file (there or not yet): written beside it and renamed over it. Through a
    /// link, this is the file the link names, so the link stays.
    Replaced(PathBuf),
    /// A FIFO, a character or block device or a socket: written through, after the whole
    /// output was made in a temporary file.
    WrittenThrough(PathBuf),
    /// This process's standard output (`-`, `/dev/stdout` or the file it goes to): written at
    /// its current offset, as a shell's `>>` or `{ ...; } > file` expects, never replaced.
    StandardOutput,
}

/// The longest name of one path component most file systems take.
const LONGEST_NAME: usize = 255;

/// Refuses a file name the write could only fail on after the work: one ending in `/`, or a
/// component longer than the file system takes.
fn check_name(path: &Path) -> std::result::Result<(), String> {
    if path.as_os_str().as_encoded_bytes().ends_with(b"/") {
        return Err("it ends with /: expected a file name, not a folder".into());
    }
    check_component_lengths(path)
}

fn check_component_lengths(path: &Path) -> std::result::Result<(), String> {
    if let Some(long) = path
        .components()
        .map(|c| c.as_os_str().len())
        .find(|&length| length > LONGEST_NAME)
    {
        return Err(format!(
            "a name in it is {long} bytes long: expected names of at most {LONGEST_NAME} bytes"
        ));
    }
    Ok(())
}

/// Whether an output is this process's standard output (so messages go to standard error).
pub fn standard_output_is_an_output() -> bool {
    STANDARD_OUTPUT_IS_AN_OUTPUT.load(Ordering::Relaxed)
}

/// Resolves where a write to `path` lands; refuses a folder.
pub fn destination(path: &Path) -> std::result::Result<Destination, String> {
    if path.as_os_str() == "-" || is_standard_output(path) {
        standard_output_handle()?;
        STANDARD_OUTPUT_IS_AN_OUTPUT.store(true, Ordering::Relaxed);
        return Ok(Destination::StandardOutput);
    }
    check_name(path)?;
    match std::fs::metadata(path) {
        Ok(metadata) if metadata.is_dir() => {
            Err("it is a folder: expected a file name to write".into())
        }
        Ok(metadata) if metadata.is_file() => {
            // Through any links (`/proc/self/fd/1` onto a file included) to the file itself.
            let real = std::fs::canonicalize(path).map_err(|e| e.to_string())?;
            Ok(Destination::Replaced(real))
        }
        Ok(metadata) if is_socket(&metadata) => {
            Err("it is a socket, which no file can be written into: expected a file name".into())
        }
        Ok(_) => Ok(Destination::WrittenThrough(path.to_path_buf())),
        Err(error) if error.kind() == std::io::ErrorKind::NotFound => {
            Ok(Destination::Replaced(dangling_link_target(path)?))
        }
        Err(error) => Err(error.to_string()),
    }
}

/// Set by [`standard_output_was_closed`].
static STANDARD_OUTPUT_CLOSED: std::sync::atomic::AtomicBool =
    std::sync::atomic::AtomicBool::new(false);

/// Tells the library that standard output was closed when the process started (`>&-`). Rust's
/// runtime then opens /dev/null in its place, where data would vanish without a word; the
/// binary finds it out before the runtime starts (an ELF constructor) and says so here.
pub fn standard_output_was_closed() {
    STANDARD_OUTPUT_CLOSED.store(true, std::sync::atomic::Ordering::Relaxed);
}

/// This process's standard output as a file of its own (a duplicate descriptor, sharing the
/// offset), or why there is none: a closed standard output (`>&-`) is an error, not a sink.
#[cfg(unix)]
pub fn standard_output_handle() -> std::result::Result<std::fs::File, String> {
    use std::os::fd::AsFd;
    if STANDARD_OUTPUT_CLOSED.load(std::sync::atomic::Ordering::Relaxed) {
        return Err(
            "standard output is closed (>&-): expected somewhere to write (a file, a pipe, or \
             > /dev/null to discard it)"
                .into(),
        );
    }
    std::io::stdout()
        .as_fd()
        .try_clone_to_owned()
        .map(std::fs::File::from)
        .map_err(|e| format!("standard output is closed ({e}): expected somewhere to write"))
}

#[cfg(not(unix))]
pub fn standard_output_handle() -> std::result::Result<std::fs::File, String> {
    Err("writing to standard output needs a Unix system here".into())
}

/// Whether `path` is the file this process's standard output goes to (its device and inode;
/// neither is opened).
#[cfg(unix)]
fn is_standard_output(path: &Path) -> bool {
    use std::os::unix::fs::MetadataExt;
    let Ok(metadata) =
        standard_output_handle().and_then(|f| f.metadata().map_err(|e| e.to_string()))
    else {
        return false;
    };
    // A terminal or /dev/null shared by many processes is still "a device" to write through.
    metadata.is_file()
        && super::same_path::file_identity(path) == Some((metadata.dev(), metadata.ino()))
        || path == Path::new("/dev/stdout")
}

#[cfg(not(unix))]
fn is_standard_output(_: &Path) -> bool {
    false
}

/// A path that does not exist, or a chain of links ending where nothing exists yet: the path
/// the chain ends at, which the write creates (the links stay and then name it).
pub(super) fn dangling_link_target(path: &Path) -> std::result::Result<PathBuf, String> {
    let mut current = path.to_path_buf();
    for _ in 0..MOST_LINKS {
        match current.symlink_metadata() {
            Ok(metadata) if metadata.file_type().is_symlink() => {
                let target = std::fs::read_link(&current).map_err(|e| e.to_string())?;
                current = match current.parent() {
                    Some(parent) if target.is_relative() => parent.join(target),
                    _ => target,
                };
            }
            _ => return Ok(current),
        }
    }
    Err(format!(
        "it is a chain of more than {MOST_LINKS} symbolic links: expected a file name"
    ))
}

/// What [`write_through`] says when standard output's reader went away (a closed pipe).
pub const READER_GONE: &str = "standard output's reader went away";

/// Copies the finished temporary `made` into the special file `target` (`None`: standard
/// output), which stays what it is (a FIFO, a device): opened for writing, never truncated or
/// replaced.
pub fn write_through(made: &Path, target: Option<&Path>) -> std::result::Result<(), String> {
    use std::io::Write;
    let mut source = std::fs::File::open(made).map_err(|e| e.to_string())?;
    let mut sink = match target {
        Some(target) => std::fs::OpenOptions::new()
            .write(true)
            .open(target)
            .map_err(|e| e.to_string())?,
        None => standard_output_handle()?,
    };
    let copied = std::io::copy(&mut source, &mut sink).and_then(|_| sink.flush());
    copied.map_err(|e| match (target, e.kind()) {
        (None, std::io::ErrorKind::BrokenPipe) => READER_GONE.to_string(),
        _ => e.to_string(),
    })
}

/// Refuses an output name whose extension says another format than the one written (`compress
/// -o out.png` would write an EXR under a PNG's name). A name without an extension (`-`,
/// `/dev/stdout`) is taken.
pub fn check_extension(path: &Path, written: &[&str]) -> Result<()> {
    let Some(extension) = path.extension().map(|e| e.to_string_lossy()) else {
        return Ok(());
    };
    if written.iter().any(|w| extension.eq_ignore_ascii_case(w)) {
        return Ok(());
    }
    let names: Vec<String> = written.iter().map(|w| format!(".{w}")).collect();
    Err(Error::Write {
        path: path.to_path_buf(),
        message: format!(
            "its extension .{extension} names another format: expected a {} file name",
            names.join(" or ")
        ),
    })
}

/// Checks, before any work, that a file can be written at `path`: not a folder, its folder
/// there and writable (a probe file is made and removed), or a special file to write through.
pub fn check_output_file(path: &Path) -> Result<()> {
    let error = |message: String| Error::Write {
        path: path.to_path_buf(),
        message,
    };
    let Destination::Replaced(file) = destination(path).map_err(error)? else {
        return Ok(());
    };
    check_component_lengths(&file).map_err(error)?;
    let folder = folder_of(&file);
    if !folder.is_dir() {
        return Err(error(format!(
            "its folder {} does not exist: expected an existing folder (make it first)",
            folder.display()
        )));
    }
    check_writable(&folder, &file).map_err(error)
}

/// Checks, before any work, that the folder `path` can be made or replaced: not a file, and
/// its parent writable (or made, as the write would make it).
pub fn check_output_folder(path: &Path) -> Result<()> {
    let error = |message: String| Error::Write {
        path: path.to_path_buf(),
        message,
    };
    if path.as_os_str() == "-" {
        return Err(error(
            "- means standard output, which cannot hold a folder: expected a folder name".into(),
        ));
    }
    check_component_lengths(path).map_err(error)?;
    let real = real_folder(path).map_err(error)?;
    check_component_lengths(&real).map_err(error)?;
    if let Ok(working) = std::env::current_dir().and_then(std::fs::canonicalize) {
        if real.is_dir() && working.starts_with(&real) {
            return Err(error(format!(
                "it is {}, the working folder or a folder holding it: replacing it as a whole \
                 would pull the floor away; expected a new folder",
                real.display()
            )));
        }
    }
    if is_mount_point(&real) {
        return Err(error(
            "it is a mount point, which cannot be replaced as a whole: expected a folder inside \
             it"
            .into(),
        ));
    }
    if real.exists() && !real.is_dir() {
        return Err(error(
            "it exists and is not a folder: expected a folder to write the outputs into".into(),
        ));
    }
    let mut parent = folder_of(&real);
    // The write makes missing parents; the first one there must take them.
    while !parent.exists() {
        match parent.parent() {
            Some(up) if !up.as_os_str().is_empty() => parent = up.to_path_buf(),
            _ => parent = PathBuf::from("."),
        }
    }
    if !parent.is_dir() {
        return Err(error(format!(
            "{} is not a folder: expected a folder to make the output in",
            parent.display()
        )));
    }
    check_writable(&parent, &real).map_err(error)
}

/// The folder a file at `file` lies in (`.` for a bare name).
pub fn folder_of(file: &Path) -> PathBuf {
    match file.parent() {
        Some(parent) if !parent.as_os_str().is_empty() => parent.to_path_buf(),
        _ => PathBuf::from("."),
    }
}

/// The folder a write to `path` replaces: through a symbolic link to the folder it names, so
/// the link stays.
pub fn real_folder(path: &Path) -> std::result::Result<PathBuf, String> {
    if path.is_dir() {
        return std::fs::canonicalize(path).map_err(|e| e.to_string());
    }
    let target = dangling_link_target(path)?;
    Ok(lexically_resolved(&target))
}

/// A path that does not exist yet, with its deepest existing ancestor made canonical and the
/// rest taken as written, `..` and `.` applied: `sub/../new/..` is the working folder.
fn lexically_resolved(path: &Path) -> PathBuf {
    let Ok(absolute) = std::path::absolute(path) else {
        return path.to_path_buf();
    };
    let mut rest = Vec::new();
    let mut existing = absolute.as_path();
    let base = loop {
        if let Ok(real) = std::fs::canonicalize(existing) {
            break real;
        }
        match existing.parent() {
            Some(parent) => {
                rest.push(existing.components().next_back());
                existing = parent;
            }
            None => return absolute,
        }
    };
    rest.into_iter()
        .rev()
        .flatten()
        .fold(base, |mut path, component| {
            match component {
                std::path::Component::ParentDir => {
                    path.pop();
                }
                std::path::Component::CurDir => {}
                other => path.push(other),
            }
            path
        })
}

#[cfg(unix)]
fn is_socket(metadata: &std::fs::Metadata) -> bool {
    use std::os::unix::fs::FileTypeExt;
    metadata.file_type().is_socket()
}

#[cfg(not(unix))]
fn is_socket(_: &std::fs::Metadata) -> bool {
    false
}

/// Whether the folder `path` is a mount point: on another device than its parent.
#[cfg(unix)]
fn is_mount_point(path: &Path) -> bool {
    use std::os::unix::fs::MetadataExt;
    let (Ok(folder), Some(parent)) = (std::fs::metadata(path), path.parent()) else {
        return false;
    };
    std::fs::metadata(parent).is_ok_and(|parent| folder.is_dir() && parent.dev() != folder.dev())
}

#[cfg(not(unix))]
fn is_mount_point(_: &Path) -> bool {
    false
}

fn check_writable(folder: &Path, target: &Path) -> std::result::Result<(), String> {
    let probe =
        super::leftovers::temporary_in(folder, target, super::leftovers::TemporaryKind::Written);
    match std::fs::OpenOptions::new()
        .write(true)
        .create_new(true)
        .open(&probe)
    {
        Ok(_) => {
            let _ = std::fs::remove_file(&probe);
            Ok(())
        }
        Err(e) => Err(format!(
            "cannot write into its folder {}: {e}",
            folder.display()
        )),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_link_is_kept_and_its_target_written() {
        let folder = tempfile::tempdir().unwrap();
        let target = folder.path().join("real.exr");
        let link = folder.path().join("link.exr");
        std::os::unix::fs::symlink("real.exr", &link).unwrap();
        // Dangling: the write makes the file the link names.
        assert_eq!(
            destination(&link),
            Ok(Destination::Replaced(target.clone()))
        );
        std::fs::write(&target, b"old").unwrap();
        let real = std::fs::canonicalize(&target).unwrap();
        assert_eq!(destination(&link), Ok(Destination::Replaced(real)));
    }

    #[test]
    fn special_files_are_written_through_and_folders_refused() {
        let folder = tempfile::tempdir().unwrap();
        assert_eq!(
            destination(Path::new("/dev/null")),
            Ok(Destination::WrittenThrough("/dev/null".into()))
        );
        assert!(destination(folder.path()).unwrap_err().contains("folder"));
        let missing = folder.path().join("no/such/out.png");
        let message = check_output_file(&missing).unwrap_err().to_string();
        assert!(message.contains("does not exist"), "{message}");
        let here = folder.path().join("out.png");
        check_output_file(&here).unwrap();
        assert_eq!(std::fs::read_dir(folder.path()).unwrap().count(), 0);
    }
}
