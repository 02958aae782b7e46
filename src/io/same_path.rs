//! Whether an output is an input, or another output, by any path: a command that would write
//! over what it reads, or two outputs onto one file, is refused before any work.

use std::path::Path;

use crate::error::{Error, Result};

/// Whether two paths name one file: by device and inode where both exist (a link, `./`, `..`),
/// else by their absolute paths (an output not written yet). Only the files' metadata is read:
/// nothing is opened, so a FIFO cannot block the check.
///
/// `-` is standard output, whatever file that is (`1<>map.exr`); a path that does not exist
/// yet, or a link that names nothing yet, is where the write would land (the end of the chain
/// of links, its folder resolved), so a dangling `heat.png -> out.exr` is `out.exr`.
pub fn same_path(a: &Path, b: &Path) -> bool {
    match (file_identity(a), file_identity(b)) {
        (Some(a), Some(b)) => a == b,
        _ => match (landing(a), landing(b)) {
            (Some(a), Some(b)) => a == b,
            _ => false,
        },
    }
}

/// Where a write to `path` lands, as an absolute path: through links, even dangling ones,
/// and the real folder it lies in.
fn landing(path: &Path) -> Option<std::path::PathBuf> {
    if let Ok(real) = std::fs::canonicalize(path) {
        return Some(real);
    }
    let end = super::output_path::dangling_link_target(path).ok()?;
    let folder = super::output_path::real_folder(&super::output_path::folder_of(&end)).ok()?;
    Some(folder.join(end.file_name()?))
}

/// The device and inode of the file `path` names (through links; `-`: standard output's),
/// without opening it.
#[cfg(unix)]
pub fn file_identity(path: &Path) -> Option<(u64, u64)> {
    use std::os::unix::fs::MetadataExt;
    if path.as_os_str() == "-" {
        return super::output_path::standard_output_handle()
            .ok()
            .and_then(|file| file.metadata().ok())
            .map(|m| (m.dev(), m.ino()));
    }
    std::fs::metadata(path).ok().map(|m| (m.dev(), m.ino()))
}

#[cfg(not(unix))]
pub fn file_identity(path: &Path) -> Option<std::path::PathBuf> {
    std::fs::canonicalize(path).ok()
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
