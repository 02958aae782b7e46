//! Writing files and folders so that a failure loses nothing: write beside the target, then
//! rename. Temporaries are registered while they exist, so an interrupted process (the CLI's
//! SIGINT/SIGTERM handler) can remove them: nothing half-written is ever left behind. Inside
//! [`all_or_none`], the renames wait until every output of a command is made, so a command
//! that fails on one output leaves none of them.
//!
//! Where an output lands (a link's target, a FIFO or device written through) is
//! [`super::output_path`]'s; the temporaries' names and reclaiming a killed run's are
//! [`super::leftovers`]'.

use std::cell::RefCell;
use std::path::{Path, PathBuf};
use std::sync::Mutex;

use super::leftovers::{reclaim_leftovers, temporary_in, TemporaryKind};
use super::output_path::{
    destination, folder_of, real_folder, write_through, Destination, READER_GONE,
};
pub use super::same_path::{
    refuse_folder_holding_input, refuse_one_path_for_two_outputs, refuse_overwriting_input,
    same_path,
};
use crate::error::{Error, Result};

/// Temporary files and folders now being written.
static TEMPORARIES: Mutex<Vec<Registered>> = Mutex::new(Vec::new());

/// Held while [`all_or_none`] renames its outputs into place: an interrupt waits for the last
/// rename, so a command ends with all of its outputs or none of them.
static COMMITTING: Mutex<()> = Mutex::new(());

/// A temporary in the registry, and the folders made for it (the missing parents of an output
/// folder), which go with it when it is not put in place.
struct Registered {
    path: PathBuf,
    made_folders: Vec<PathBuf>,
}

impl Registered {
    fn remove(&self) {
        remove_path(&self.path);
        // Deepest first; a folder that now holds something else stays.
        for folder in self.made_folders.iter().rev() {
            let _ = std::fs::remove_dir(folder);
        }
    }
}

thread_local! {
    /// The outputs made inside [`all_or_none`] on this thread, waiting to be put in place.
    static DEFERRED: RefCell<Option<Vec<Commit>>> = const { RefCell::new(None) };
}

/// A finished temporary and how it takes its place.
struct Commit {
    temporary: Temporary,
    /// The path the user named, for messages.
    named: PathBuf,
    placement: Placement,
}

enum Placement {
    /// Renamed over this file.
    Rename(PathBuf),
    /// Copied into this special file (a FIFO, a device; `None`: standard output).
    WriteThrough(Option<PathBuf>),
    /// Swapped with this folder, whose old contents go if the test still takes them (see
    /// [`replace_folder_checked`]): the work may have been long, and a file saved into the
    /// folder meanwhile is no output of ours.
    SwapFolder(PathBuf, Box<StillOurs>),
}

/// Runs `work`, holding back every output it writes on this thread until it succeeds; then
/// puts them all in place. If it fails, no output is changed and every temporary goes.
pub fn all_or_none<T, E: From<Error>>(
    work: impl FnOnce() -> std::result::Result<T, E>,
) -> std::result::Result<T, E> {
    all_or_none_announced(work, |_| Ok(()))
}

/// [`all_or_none`], with `announce` called once the work succeeded and what is written
/// through is written, before any file is renamed into place: a report of what was written
/// (the CLI's `wrote ...` lines) that fails (a full standard output) still leaves no output,
/// and no line names an output before it is made.
pub fn all_or_none_announced<T, E: From<Error>>(
    work: impl FnOnce() -> std::result::Result<T, E>,
    announce: impl FnOnce(&T) -> std::result::Result<(), E>,
) -> std::result::Result<T, E> {
    let outermost = DEFERRED.with(|deferred| {
        let mut deferred = deferred.borrow_mut();
        let outermost = deferred.is_none();
        if outermost {
            *deferred = Some(Vec::new());
        }
        outermost
    });
    if !outermost {
        let value = work()?;
        announce(&value)?;
        return Ok(value);
    }
    // Whichever way `work` ends, a panic included, its held-back outputs leave the thread's
    // list: dropped there, their temporaries go.
    let held = HeldBack;
    let outcome = work();
    let commits = held.take();
    let value = outcome?;
    // What is written through (a FIFO, a device, standard output) fails most often (a full
    // device, a reader gone) and cannot be taken back: first, before any file is renamed.
    let (through, renamed): (Vec<_>, Vec<_>) = commits
        .into_iter()
        .partition(|commit| matches!(commit.placement, Placement::WriteThrough(_)));
    for commit in through {
        commit.apply()?;
    }
    // A folder that changed during the work is refused before any output is put in place
    // (the swap checks it again, for what comes in the last moment).
    for commit in &renamed {
        commit.still_ours_in_place()?;
    }
    announce(&value)?;
    let _committing = COMMITTING.lock().unwrap_or_else(|e| e.into_inner());
    for commit in renamed {
        commit.apply()?;
    }
    Ok(value)
}

/// The outermost [`all_or_none`]'s claim on this thread's held-back outputs.
struct HeldBack;

impl HeldBack {
    fn take(self) -> Vec<Commit> {
        DEFERRED.with(|deferred| deferred.borrow_mut().take().unwrap_or_default())
    }
}

impl Drop for HeldBack {
    fn drop(&mut self) {
        // After `take` the list is gone already; on a panic its temporaries are removed here.
        let commits = DEFERRED.with(|deferred| deferred.borrow_mut().take());
        drop(commits);
    }
}

/// Puts `commit` in place now, or holds it back inside [`all_or_none`] (unless it is written
/// into another temporary, which takes its own place as a whole).
fn finish(commit: Commit) -> Result<()> {
    let inside_temporary = is_inside_temporary(commit.placement.target());
    let held = DEFERRED.with(|deferred| match deferred.borrow_mut().as_mut() {
        Some(commits) if !inside_temporary => {
            commits.push(commit);
            None
        }
        _ => Some(commit),
    });
    match held {
        Some(commit) => commit.apply(),
        None => Ok(()),
    }
}

fn is_inside_temporary(path: &Path) -> bool {
    TEMPORARIES
        .lock()
        .unwrap_or_else(|e| e.into_inner())
        .iter()
        .any(|temporary| path.starts_with(&temporary.path))
}

impl Placement {
    fn target(&self) -> &Path {
        match self {
            Self::Rename(path) | Self::SwapFolder(path, _) => path,
            Self::WriteThrough(path) => path.as_deref().unwrap_or(Path::new("-")),
        }
    }
}

impl Commit {
    /// For a folder swap: whether the folder in place may still be replaced by the one made.
    fn still_ours_in_place(&self) -> Result<()> {
        let Placement::SwapFolder(target, still_ours) = &self.placement else {
            return Ok(());
        };
        if !target.is_dir() {
            return Ok(());
        }
        recheck(still_ours, target, self.temporary.path()).map_err(|why| Error::Write {
            path: self.named.clone(),
            message: folder_changed(&why),
        })
    }

    fn apply(self) -> Result<()> {
        let outcome = match &self.placement {
            Placement::Rename(target) => std::fs::rename(self.temporary.path(), target)
                .map_err(|e| format!("cannot rename into place: {e}")),
            Placement::WriteThrough(target) => {
                write_through(self.temporary.path(), target.as_deref())
            }
            Placement::SwapFolder(target, still_ours) => {
                swap_folder(self.temporary.path(), target, still_ours)
            }
        };
        outcome.map_err(|message| match message == READER_GONE {
            true => Error::ReaderGone {
                path: self.named.clone(),
            },
            false => Error::Write {
                path: self.named.clone(),
                message,
            },
        })
    }
}

/// Calls `write` with a temporary path, then puts it in place of `path`: renamed over a
/// regular file (through a link, over the file it names), copied into a FIFO or a device.
/// On any error the temporary file is removed and `path` is untouched.
pub fn write_atomically(
    path: &Path,
    write: impl FnOnce(&Path) -> std::result::Result<(), String>,
) -> Result<()> {
    let error = |message: String| Error::Write {
        path: path.to_path_buf(),
        message,
    };
    let destination = destination(path).map_err(error)?;
    let (folder, target) = match &destination {
        Destination::Replaced(file) => (folder_of(file), file.clone()),
        Destination::WrittenThrough(special) => (std::env::temp_dir(), special.clone()),
        // The name keeps the extension the codec may look at.
        Destination::StandardOutput => (std::env::temp_dir(), path.to_path_buf()),
    };
    if !is_inside_temporary(&target) {
        reclaim_leftovers(&folder);
    }
    let temporary = Temporary::register(temporary_in(&folder, &target, TemporaryKind::Written));
    write(temporary.path()).map_err(error)?;
    finish(Commit {
        temporary,
        named: path.to_path_buf(),
        placement: match destination {
            Destination::Replaced(file) => Placement::Rename(file),
            Destination::WrittenThrough(special) => Placement::WriteThrough(Some(special)),
            Destination::StandardOutput => Placement::WriteThrough(None),
        },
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
/// Through a symbolic link, the folder it names is replaced and the link stays.
///
/// An existing `path` is replaced only if it is empty or `is_ours` says this tool wrote it (its
/// `material.json` lists every file in it, say): a folder of the user's own files is never
/// deleted. `ours` names what such a folder holds, for the message. `is_ours` is asked again
/// when the new folder is put in place.
pub fn replace_folder_atomically<T>(
    path: &Path,
    (is_ours, ours): (&'static Ownership, &str),
    fill: impl FnOnce(&Path) -> Result<T>,
) -> Result<T> {
    replace_folder_checked(path, (is_ours, ours), Box::new(|old, _| is_ours(old)), fill)
}

/// Whether the old folder (first) may still go for the new one (second), asked when the new
/// one is put in place: `Err` says what in the old folder is the user's now.
pub type StillOurs = dyn Fn(&Path, &Path) -> std::result::Result<(), String>;

/// [`replace_folder_atomically`], with the test asked at the swap given apart: `still_ours`
/// sees the old folder and the new one (a material folder checks that every file of the
/// user's in the old one is in the new one, unchanged).
pub fn replace_folder_checked<T>(
    path: &Path,
    (is_ours, ours): (&Ownership, &str),
    still_ours: Box<StillOurs>,
    fill: impl FnOnce(&Path) -> Result<T>,
) -> Result<T> {
    let write_error = |message: String| Error::Write {
        path: path.to_path_buf(),
        message,
    };
    let real = check_replaceable_folder(path, (is_ours, ours))?;
    let parent = folder_of(&real);
    let made_folders = make_missing_folders(&parent).map_err(|e| write_error(e.to_string()))?;
    if !is_inside_temporary(&real) {
        reclaim_leftovers(&parent);
    }
    let temporary = Temporary::register_with(
        temporary_in(&parent, &real, TemporaryKind::Written),
        made_folders,
    );
    std::fs::create_dir(temporary.path()).map_err(|e| write_error(e.to_string()))?;
    let value = fill(temporary.path())?;
    finish(Commit {
        temporary,
        named: path.to_path_buf(),
        placement: Placement::SwapFolder(real, still_ours),
    })?;
    Ok(value)
}

/// The first folder in `folder` (itself included, `depth` levels down) whose entries this user
/// cannot remove: replacing `folder` as a whole would leave its old contents behind.
#[cfg(unix)]
fn read_only_folder_within(folder: &Path, depth: usize) -> Option<PathBuf> {
    use rustix::fs::{access, Access};
    if access(folder, Access::WRITE_OK | Access::EXEC_OK).is_err() {
        return Some(folder.to_path_buf());
    }
    if depth == 0 {
        return None;
    }
    std::fs::read_dir(folder)
        .ok()?
        .flatten()
        .filter(|entry| entry.file_type().is_ok_and(|kind| kind.is_dir()))
        .find_map(|entry| read_only_folder_within(&entry.path(), depth - 1))
}

#[cfg(not(unix))]
fn read_only_folder_within(_: &Path, _: usize) -> Option<PathBuf> {
    None
}

/// Runs `work` with the path of a new scratch file in `folder`, named like `like` (`.ext`
/// kept): registered while it runs, so an interrupt removes it too, and removed afterwards.
/// `work` makes the file (with `create_new`, so nothing someone left at the name is followed).
pub fn with_scratch_file<T>(folder: &Path, like: &Path, work: impl FnOnce(&Path) -> T) -> T {
    reclaim_leftovers(folder);
    let temporary = Temporary::register(temporary_in(folder, like, TemporaryKind::Written));
    work(temporary.path())
}

/// Makes `folder` and its missing parents; returns those it made, outermost first, so a failed
/// command can remove them again.
fn make_missing_folders(folder: &Path) -> std::io::Result<Vec<PathBuf>> {
    let mut missing: Vec<PathBuf> = folder
        .ancestors()
        .filter(|ancestor| !ancestor.as_os_str().is_empty())
        .take_while(|ancestor| ancestor.symlink_metadata().is_err())
        .map(Path::to_path_buf)
        .collect();
    missing.reverse();
    let mut made = Vec::new();
    for folder in missing {
        match std::fs::create_dir(&folder) {
            Ok(()) => made.push(folder),
            // Made meanwhile by another writer: theirs, not ours to remove.
            Err(error) if error.kind() == std::io::ErrorKind::AlreadyExists => {}
            Err(error) => {
                for folder in made.iter().rev() {
                    let _ = std::fs::remove_dir(folder);
                }
                return Err(error);
            }
        }
    }
    Ok(made)
}

/// Checks that the folder `path` may be replaced as a whole (see [`replace_folder_atomically`],
/// which checks it again when it writes; the CLI checks it before the work): it is not there,
/// empty, or one `is_ours` takes. Returns the folder it names (through links).
pub fn check_replaceable_folder(
    path: &Path,
    (is_ours, ours): (&Ownership, &str),
) -> Result<PathBuf> {
    let write_error = |message: String| Error::Write {
        path: path.to_path_buf(),
        message,
    };
    let real = real_folder(path).map_err(write_error)?;
    if real.symlink_metadata().is_ok() {
        if !real.is_dir() {
            return Err(write_error(
                "it exists and is not a folder: expected a folder to write the outputs into".into(),
            ));
        }
        let empty = std::fs::read_dir(&real)
            .map_err(|e| write_error(e.to_string()))?
            .next()
            .is_none();
        if !empty {
            is_ours(&real).map_err(|why| {
                write_error(format!(
                    "the folder is not one this tool wrote ({why}), and replacing it would lose \
                     what it holds: expected a folder of only {ours}, or a new or empty one \
                     (nothing was changed)"
                ))
            })?;
            // Only a folder that will be replaced, and is ours, is walked.
            if let Some(locked) = read_only_folder_within(&real, 4) {
                return Err(write_error(format!(
                    "{} is read-only, so the old folder could not be removed once the new one \
                     is in place (it would stay hidden beside it): expected a folder this user \
                     may change (chmod u+w), or another output",
                    locked.display()
                )));
            }
        }
    }
    Ok(real)
}

/// Puts the filled folder `made` in place of `target`. An old folder is exchanged with it in
/// one step where the system can (Linux's `RENAME_EXCHANGE`): a kill at any moment leaves
/// either the old folder or the new one in place, and the other under a temporary's name,
/// which later runs reclaim. Elsewhere the old folder is moved aside first. Once out of place,
/// the old folder is checked again with `still_ours` (a file may have been saved into it
/// during the work) and put back, with nothing replaced, where that fails.
fn swap_folder(
    made: &Path,
    target: &Path,
    still_ours: &StillOurs,
) -> std::result::Result<(), String> {
    // The swap holds the registry, so an interrupt cannot land between its steps.
    let mut registry = TEMPORARIES.lock().unwrap_or_else(|e| e.into_inner());
    let exists = target.symlink_metadata().is_ok();
    if exists && exchange(made, target).is_ok() {
        // `made` now holds the old contents and stays registered: dropping it removes them.
        let Err(why) = recheck(still_ours, made, target) else {
            return Ok(());
        };
        if exchange(made, target).is_ok() {
            // `made` holds the new outputs again, and goes with them.
            return Err(folder_changed(&why));
        }
        // The new folder stays in place; the old one must not be taken for a leftover.
        registry.retain(|p| p.path != made);
        return Err(kept_aside(
            made,
            target,
            &why,
            "the new outputs are in place",
        ));
    }
    let old = temporary_in(&folder_of(target), target, TemporaryKind::MovedAside);
    if exists {
        std::fs::rename(target, &old)
            .map_err(|e| format!("cannot move the old folder aside: {e}"))?;
        if let Err(why) = recheck(still_ours, &old, made) {
            if std::fs::rename(&old, target).is_ok() {
                return Err(folder_changed(&why));
            }
            return Err(kept_aside(&old, target, &why, "none of the new outputs is"));
        }
    }
    if let Err(error) = std::fs::rename(made, target) {
        if exists {
            let _ = std::fs::rename(&old, target);
        }
        return Err(format!("cannot rename into place: {error}"));
    }
    registry.retain(|p| p.path != made);
    drop(registry);
    if exists {
        let _ = std::fs::remove_dir_all(&old);
    }
    Ok(())
}

/// `still_ours` of the old folder against the new one; an old folder that holds nothing (or a
/// file browser's litter only) is anyone's, as before the work.
fn recheck(still_ours: &StillOurs, old: &Path, new: &Path) -> std::result::Result<(), String> {
    let only_litter = std::fs::read_dir(old).is_ok_and(|entries| {
        entries
            .flatten()
            .all(|entry| is_browser_litter(&entry.file_name().to_string_lossy()))
    });
    match only_litter {
        true => Ok(()),
        false => still_ours(old, new),
    }
}

fn folder_changed(why: &str) -> String {
    format!(
        "the folder changed while the outputs were made ({why}), so it was left as it was and \
         nothing was replaced: expected no new or changed files in it until the command ends \
         (run it again)"
    )
}

/// Where the old folder could not be put back: it is moved under a name that is no
/// temporary's (a later run would reclaim that), or left where it is, and named.
fn kept_aside(old: &Path, target: &Path, why: &str, outputs: &str) -> String {
    let name = target.file_name().unwrap_or_default().to_string_lossy();
    let kept = (1..100)
        .map(|n| folder_of(target).join(format!("{name}.kept-{n}")))
        .find(|candidate| candidate.symlink_metadata().is_err());
    let kept = match kept {
        Some(kept) if std::fs::rename(old, &kept).is_ok() => kept,
        _ => old.to_path_buf(),
    };
    format!(
        "the folder changed while the outputs were made ({why}) and could not be put back: \
         {outputs}, and the old folder, with what changed in it, is {}",
        kept.display()
    )
}

/// Exchanges two paths in one step.
#[cfg(any(target_os = "linux", target_os = "android"))]
fn exchange(first: &Path, second: &Path) -> std::io::Result<()> {
    use rustix::fs::{renameat_with, RenameFlags, CWD};
    renameat_with(CWD, first, CWD, second, RenameFlags::EXCHANGE).map_err(Into::into)
}

#[cfg(not(any(target_os = "linux", target_os = "android")))]
fn exchange(_: &Path, _: &Path) -> std::io::Result<()> {
    Err(std::io::ErrorKind::Unsupported.into())
}

/// Whether this tool wrote a folder (`Ok`), or what in it says otherwise (`Err`: "it holds
/// notes.txt"): the `is_ours` test of [`replace_folder_atomically`].
pub type Ownership = dyn Fn(&Path) -> std::result::Result<(), String>;

/// Whether `name` is a file a desktop's file browser leaves in folders it shows (`.DS_Store`,
/// `Thumbs.db`, `desktop.ini`): no one's work, so it does not make a folder the user's.
pub fn is_browser_litter(name: &str) -> bool {
    matches!(name, ".DS_Store" | "Thumbs.db" | "desktop.ini")
}

/// Whether every entry of `folder` has a name `accept` takes (or is a browser's litter), or
/// the first that has not: for the `is_ours` test of [`replace_folder_atomically`] on folders
/// of numbered outputs.
pub fn holds_only(folder: &Path, accept: impl Fn(&str) -> bool) -> std::result::Result<(), String> {
    let entries = std::fs::read_dir(folder).map_err(|e| format!("it cannot be listed ({e})"))?;
    for entry in entries.flatten() {
        let name = entry.file_name().to_string_lossy().into_owned();
        if !accept(&name) && !is_browser_litter(&name) {
            return Err(format!("it holds {name}"));
        }
    }
    Ok(())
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
    // Renames under way finish first (`all_or_none`): then nothing more is put in place.
    let _committing = COMMITTING.lock().unwrap_or_else(|e| e.into_inner());
    let mut registry = TEMPORARIES.lock().unwrap_or_else(|e| e.into_inner());
    for temporary in registry.drain(..) {
        temporary.remove();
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
        Self::register_with(path, Vec::new())
    }

    /// A temporary for which `made_folders` were made, which go with it unless it is put in
    /// place.
    fn register_with(path: PathBuf, made_folders: Vec<PathBuf>) -> Self {
        TEMPORARIES
            .lock()
            .unwrap_or_else(|e| e.into_inner())
            .push(Registered {
                path: path.clone(),
                made_folders,
            });
        Self(path)
    }

    fn path(&self) -> &Path {
        &self.0
    }
}

impl Drop for Temporary {
    fn drop(&mut self) {
        let mut registry = TEMPORARIES.lock().unwrap_or_else(|e| e.into_inner());
        if let Some(index) = registry.iter().position(|p| p.path == self.0) {
            registry.swap_remove(index).remove();
        }
    }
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
        let fill = |files: &'static [&'static str]| {
            move |folder: &Path| {
                for file in files {
                    std::fs::write(folder.join(file), file).unwrap();
                }
                Ok(())
            }
        };
        replace_folder_atomically(&target, marked(), fill(&["marker", "a", "b"])).unwrap();
        replace_folder_atomically(&target, marked(), fill(&["marker", "a"])).unwrap();
        let mut names: Vec<_> = std::fs::read_dir(&target)
            .unwrap()
            .map(|e| e.unwrap().file_name())
            .collect();
        names.sort();
        assert_eq!(names, ["a", "marker"], "the stale file b must be gone");

        let failed = replace_folder_atomically(&target, marked(), |folder| {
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
        assert!(replace_folder_atomically(&foreign, marked(), fill(&["marker"])).is_err());
        assert!(foreign.join("letter.txt").is_file());
    }

    /// Ours: a folder holding a marker and no letter.
    fn holds_a_marker(folder: &Path) -> std::result::Result<(), String> {
        let letter = folder.join("letter.txt").exists();
        match (folder.join("marker").is_file(), letter) {
            (true, false) => Ok(()),
            (false, _) => Err("it has no marker".to_string()),
            (true, true) => Err("it holds letter.txt".to_string()),
        }
    }

    fn marked() -> (&'static Ownership, &'static str) {
        (&holds_a_marker, "a marker")
    }

    fn takes_anything(_: &Path) -> std::result::Result<(), String> {
        Ok(())
    }

    fn anything() -> (&'static Ownership, &'static str) {
        (&takes_anything, "anything")
    }

    #[test]
    fn a_folder_that_changed_is_refused_before_any_output_is_put_in_place() {
        let parent = tempfile::tempdir().unwrap();
        let (file, target) = (parent.path().join("map.exr"), parent.path().join("slices"));
        std::fs::create_dir(&target).unwrap();
        std::fs::write(target.join("marker"), "old").unwrap();
        let outcome: Result<()> = all_or_none(|| {
            write_bytes_atomically(&file, b"map")?;
            replace_folder_atomically(&target, marked(), |made| {
                std::fs::write(made.join("marker"), "new").unwrap();
                std::fs::write(target.join("letter.txt"), "keep me").unwrap();
                Ok(())
            })
        });
        let message = outcome.unwrap_err().to_string();
        assert!(message.contains("the folder changed"), "{message}");
        assert!(!file.exists(), "no output put in place");
        assert_eq!(
            std::fs::read_to_string(target.join("marker")).unwrap(),
            "old"
        );
        assert!(target.join("letter.txt").is_file());
        assert_eq!(std::fs::read_dir(parent.path()).unwrap().count(), 1);
    }

    #[test]
    fn a_file_saved_into_the_old_folder_during_the_work_puts_it_back_unreplaced() {
        let parent = tempfile::tempdir().unwrap();
        let target = parent.path().join("material");
        std::fs::create_dir(&target).unwrap();
        std::fs::write(target.join("marker"), "old").unwrap();
        let saved = target.join("letter.txt");
        let outcome = replace_folder_atomically(&target, marked(), |made| {
            std::fs::write(made.join("marker"), "new").unwrap();
            // The user saves a letter into the folder while the outputs are made.
            std::fs::write(&saved, "keep me").unwrap();
            Ok(())
        });
        let message = outcome.unwrap_err().to_string();
        assert!(
            message.contains("the folder changed while the outputs were made"),
            "{message}"
        );
        assert_eq!(std::fs::read_to_string(&saved).unwrap(), "keep me");
        assert_eq!(
            std::fs::read_to_string(target.join("marker")).unwrap(),
            "old"
        );
        // Nothing else is left beside it: the new outputs went.
        assert_eq!(std::fs::read_dir(parent.path()).unwrap().count(), 1);
        // An empty folder stays anyone's to replace at the swap too.
        let empty = parent.path().join("empty");
        std::fs::create_dir(&empty).unwrap();
        replace_folder_atomically(&empty, marked(), |made| {
            std::fs::write(made.join("marker"), "new").unwrap();
            Ok(())
        })
        .unwrap();
    }

    #[test]
    fn outputs_of_a_failed_command_are_none_of_them() {
        let folder = tempfile::tempdir().unwrap();
        let first = folder.path().join("first.bin");
        let second = folder.path().join("second.bin");
        std::fs::write(&first, b"old").unwrap();
        let failed: Result<()> = all_or_none(|| {
            write_bytes_atomically(&first, b"new")?;
            write_bytes_atomically(&second, b"new")?;
            Err(Error::Cancelled)
        });
        assert!(failed.is_err());
        assert_eq!(std::fs::read(&first).unwrap(), b"old");
        assert!(!second.exists());
        assert_eq!(std::fs::read_dir(folder.path()).unwrap().count(), 1);

        let done: Result<()> = all_or_none(|| {
            write_bytes_atomically(&first, b"new")?;
            // Held back until the end: the old file is still there.
            assert_eq!(std::fs::read(&first).unwrap(), b"old");
            write_bytes_atomically(&second, b"new")
        });
        done.unwrap();
        assert_eq!(std::fs::read(&first).unwrap(), b"new");
        assert_eq!(std::fs::read(&second).unwrap(), b"new");
    }

    #[test]
    fn a_panic_inside_all_or_none_leaves_no_temporary() {
        let folder = tempfile::tempdir().unwrap();
        let target = folder.path().join("out.bin");
        let panicked = std::panic::catch_unwind(|| {
            let _: Result<()> = all_or_none(|| {
                write_bytes_atomically(&target, b"held back")?;
                panic!("a bug in the work");
            });
        });
        assert!(panicked.is_err());
        assert_eq!(std::fs::read_dir(folder.path()).unwrap().count(), 0);
        // The thread's list is gone with it: the next command starts afresh.
        let done: Result<()> = all_or_none(|| write_bytes_atomically(&target, b"next"));
        done.unwrap();
        assert_eq!(std::fs::read(&target).unwrap(), b"next");
    }

    #[test]
    fn a_failed_folder_write_removes_the_parents_it_made() {
        let parent = tempfile::tempdir().unwrap();
        let target = parent.path().join("made/for/it/material");
        let failed: Result<()> = all_or_none(|| {
            replace_folder_atomically(&target, anything(), |_| Ok(()))?;
            Err(Error::Cancelled)
        });
        assert!(failed.is_err());
        assert_eq!(std::fs::read_dir(parent.path()).unwrap().count(), 0);
        replace_folder_atomically(&target, anything(), |_| Ok(())).unwrap();
        assert!(target.is_dir(), "made where the write succeeds");
    }

    #[test]
    fn an_old_folder_is_exchanged_in_one_step() {
        let parent = tempfile::tempdir().unwrap();
        let (first, second) = (parent.path().join("first"), parent.path().join("second"));
        std::fs::create_dir(&first).unwrap();
        std::fs::write(first.join("one"), b"1").unwrap();
        std::fs::create_dir(&second).unwrap();
        // Linux's file systems for temporary folders (tmpfs, ext4, overlayfs) all take it;
        // elsewhere the swap moves the old folder aside instead.
        if cfg!(target_os = "linux") {
            exchange(&first, &second).unwrap();
            assert!(second.join("one").is_file() && !first.join("one").exists());
        }
    }

    #[test]
    fn a_link_stays_a_link_and_a_fifo_a_fifo() {
        let folder = tempfile::tempdir().unwrap();
        let real = folder.path().join("real.bin");
        let link = folder.path().join("link.bin");
        std::fs::write(&real, b"old").unwrap();
        std::os::unix::fs::symlink(&real, &link).unwrap();
        write_bytes_atomically(&link, b"new").unwrap();
        assert!(link.symlink_metadata().unwrap().file_type().is_symlink());
        assert_eq!(std::fs::read(&real).unwrap(), b"new");

        let real_folder = folder.path().join("material");
        let folder_link = folder.path().join("linked");
        std::fs::create_dir(&real_folder).unwrap();
        std::os::unix::fs::symlink(&real_folder, &folder_link).unwrap();
        replace_folder_atomically(&folder_link, anything(), |made| {
            std::fs::write(made.join("marker"), b"x").map_err(|e| Error::Write {
                path: made.to_path_buf(),
                message: e.to_string(),
            })
        })
        .unwrap();
        assert!(folder_link
            .symlink_metadata()
            .unwrap()
            .file_type()
            .is_symlink());
        assert!(real_folder.join("marker").is_file());

        write_bytes_atomically(Path::new("/dev/null"), b"into the void").unwrap();
        let null = std::fs::metadata("/dev/null").unwrap();
        assert!(!null.is_file(), "/dev/null must stay a device");
    }
}
