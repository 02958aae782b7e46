//! The names of this tool's temporaries, and reclaiming those a killed run left behind.
//!
//! A run killed outright (SIGKILL, SIGXFSZ at a file-size limit, a power cut) cannot remove its
//! temporaries; a 2048 build leaves about 95 MB hidden in the output's folder. Every later
//! write into a folder removes the temporaries there whose name is ours, whose owner is this
//! user and whose process no longer runs. Names stay short (`.smtmp-PID-N.ext`), so an output
//! name of up to 255 bytes still has a temporary the file system takes.

use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};

/// Tells temporaries of one process apart.
static SERIAL: AtomicU64 = AtomicU64::new(0);

/// The longest extension a temporary keeps (codecs that look at the name still see theirs).
const LONGEST_KEPT_EXTENSION: usize = 16;

/// What a temporary is for: a file or folder being written, or an old folder moved aside.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum TemporaryKind {
    Written,
    MovedAside,
}

impl TemporaryKind {
    fn prefix(self) -> &'static str {
        match self {
            Self::Written => ".smtmp-",
            Self::MovedAside => ".smold-",
        }
    }
}

/// A new temporary's path in `folder` for an output named like `target`: the target's
/// extension last, nothing else of its name.
pub fn temporary_in(folder: &Path, target: &Path, kind: TemporaryKind) -> PathBuf {
    let serial = SERIAL.fetch_add(1, Ordering::Relaxed);
    let extension = target
        .extension()
        .map(|e| e.to_string_lossy().into_owned())
        .filter(|e| e.len() <= LONGEST_KEPT_EXTENSION && !e.is_empty())
        .map(|e| format!(".{e}"))
        .unwrap_or_default();
    folder.join(format!(
        "{}{}-{serial}{extension}",
        kind.prefix(),
        std::process::id()
    ))
}

/// Whether `name` is a temporary's of this tool (of any process).
pub fn is_ours_by_name(name: &str) -> bool {
    owner_process(name).is_some()
}

/// The process that made a temporary named `name`, if the name is one of ours (today's
/// `.smtmp-PID-N...` and `.smold-PID-N`, or the longer `.tmp-PID-N-NAME` of earlier versions).
fn owner_process(name: &str) -> Option<u32> {
    let rest = [".smtmp-", ".smold-", ".tmp-", ".old-"]
        .iter()
        .find_map(|prefix| name.strip_prefix(prefix))?;
    let (pid, rest) = rest.split_once('-')?;
    let serial_end = rest
        .find(|c: char| !c.is_ascii_digit())
        .unwrap_or(rest.len());
    let after_serial = &rest[serial_end..];
    let legacy = name.starts_with(".tmp-") || name.starts_with(".old-");
    // Today's names end after the serial or in the target's extension (no dot in it, at most
    // LONGEST_KEPT_EXTENSION bytes); the earlier ones went on with "-NAME".
    let extension_only = after_serial.strip_prefix('.').is_some_and(|extension| {
        !extension.is_empty()
            && extension.len() <= LONGEST_KEPT_EXTENSION
            && !extension.contains('.')
    });
    let well_formed = serial_end > 0
        && (after_serial.is_empty()
            || !legacy && extension_only
            || legacy && after_serial.starts_with('-'));
    if !well_formed || pid.is_empty() || !pid.bytes().all(|b| b.is_ascii_digit()) {
        return None;
    }
    // Process 0 is the kernel's: never a run of ours.
    pid.parse().ok().filter(|&pid| pid > 0)
}

/// Whether process `pid` runs: it is there and not a zombie, a killed run whose parent has not
/// yet asked for its status (a shell's `kill -9 PID; shadingmap ...` sees that for a moment).
#[cfg(target_os = "linux")]
fn is_running(pid: u32) -> bool {
    let Ok(stat) = std::fs::read_to_string(format!("/proc/{pid}/stat")) else {
        return false;
    };
    // "PID (COMMAND) STATE ...": the command may hold spaces and parentheses.
    let state = stat
        .rsplit_once(')')
        .and_then(|(_, rest)| rest.split_whitespace().next());
    !matches!(state, Some("Z" | "X" | "x"))
}

/// Removes from `folder` the temporaries of runs that no longer run and were this user's.
/// Anything else (another user's file, a live run's temporary, a name not quite ours) stays.
/// Returns how many were removed.
pub fn reclaim_leftovers(folder: &Path) -> usize {
    #[cfg(target_os = "linux")]
    {
        use std::os::unix::fs::MetadataExt;
        let Ok(me) = std::fs::metadata("/proc/self") else {
            return 0;
        };
        let Ok(entries) = std::fs::read_dir(folder) else {
            return 0;
        };
        let mut removed = 0;
        for entry in entries.flatten() {
            let name = entry.file_name();
            let Some(pid) = owner_process(&name.to_string_lossy()) else {
                continue;
            };
            let alive = is_running(pid);
            let Ok(metadata) = entry.path().symlink_metadata() else {
                continue;
            };
            if alive || pid == std::process::id() || metadata.uid() != me.uid() {
                continue;
            }
            let gone = if metadata.is_dir() {
                std::fs::remove_dir_all(entry.path())
            } else {
                std::fs::remove_file(entry.path())
            };
            removed += usize::from(gone.is_ok());
        }
        removed
    }
    #[cfg(not(target_os = "linux"))]
    {
        let _ = folder;
        0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn only_our_names_are_taken_for_temporaries() {
        assert_eq!(owner_process(".smtmp-123-4.exr"), Some(123));
        assert_eq!(owner_process(".smtmp-123-4"), Some(123));
        assert_eq!(owner_process(".smold-9-0"), Some(9));
        assert_eq!(owner_process(".tmp-77-1-shading_map.exr"), Some(77));
        assert_eq!(owner_process(".old-77-1-material"), Some(77));
        for theirs in [
            ".smtmp--4.exr",
            ".smtmp-12a-4.exr",
            ".smtmp-12-.exr",
            ".smtmp-12-4x",
            ".tmp-12",
            "smtmp-12-4.exr",
            ".tmp-12-4x-name",
            ".smtmp-12-4.exr.keep",
            ".smtmp-0-0.exr",
            "notes.txt",
        ] {
            assert_eq!(owner_process(theirs), None, "{theirs}");
        }
    }

    #[test]
    fn a_temporary_name_is_short_whatever_the_output_name() {
        let long = "a".repeat(250) + ".exr";
        let path = temporary_in(Path::new("/x"), Path::new(&long), TemporaryKind::Written);
        let name = path.file_name().unwrap().to_string_lossy().into_owned();
        assert!(name.len() < 48 && name.ends_with(".exr"), "{name}");
        assert_eq!(owner_process(&name), Some(std::process::id()));
    }

    #[cfg(target_os = "linux")]
    #[test]
    fn a_dead_runs_temporaries_are_reclaimed_and_a_live_ones_kept() {
        let folder = tempfile::tempdir().unwrap();
        // A process that has ended: its pid is free (until reused, when it is kept: safe).
        let mut child = std::process::Command::new("true").spawn().unwrap();
        let dead = child.id();
        child.wait().unwrap();
        let live = std::process::id();
        let dead_file = folder.path().join(format!(".smtmp-{dead}-0.exr"));
        let dead_folder = folder.path().join(format!(".tmp-{dead}-3-material"));
        let live_file = folder.path().join(format!(".smtmp-{live}-0.exr"));
        let user_file = folder.path().join("keep.exr");
        std::fs::write(&dead_file, b"half").unwrap();
        std::fs::create_dir(&dead_folder).unwrap();
        std::fs::write(dead_folder.join("slice_00.png"), b"x").unwrap();
        std::fs::write(&live_file, b"mine").unwrap();
        std::fs::write(&user_file, b"theirs").unwrap();
        if Path::new(&format!("/proc/{dead}")).exists() {
            return; // the pid was reused at once: nothing to learn
        }
        assert_eq!(reclaim_leftovers(folder.path()), 2);
        assert!(!dead_file.exists() && !dead_folder.exists());
        assert!(live_file.exists() && user_file.exists());
    }
}
