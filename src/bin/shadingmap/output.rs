//! Standard output and error for a command line that cannot be crashed by where they go: a
//! pipe closed early (`shadingmap info MAP | head -0`) ends the command quietly, as other Unix
//! tools end; a full disk is an error that says so; a closed standard error loses only the
//! message.

use std::fmt;
use std::io::Write;

/// Writing to standard output failed.
#[derive(Debug)]
pub struct StdoutError(pub std::io::Error);

impl fmt::Display for StdoutError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "cannot write to standard output: {}", self.0)
    }
}

impl std::error::Error for StdoutError {}

impl StdoutError {
    /// A reader that went away (a closed pipe): not worth a message.
    pub fn is_closed_pipe(error: &anyhow::Error) -> bool {
        error
            .downcast_ref::<StdoutError>()
            .is_some_and(|e| e.0.kind() == std::io::ErrorKind::BrokenPipe)
    }
}

/// Set by `--quiet`: the lines that say what a command did go unsaid.
static QUIET: std::sync::atomic::AtomicBool = std::sync::atomic::AtomicBool::new(false);

/// `--quiet`, once, before the command runs.
pub fn set_quiet(quiet: bool) {
    QUIET.store(quiet, std::sync::atomic::Ordering::Relaxed);
}

/// The lines said while a command's outputs are held back (`Some` then): they say what was
/// written, so they wait until it was.
static HELD_LINES: std::sync::Mutex<Option<Vec<String>>> = std::sync::Mutex::new(None);

/// Holds every line said from now on until [`release_lines`].
pub fn hold_lines() {
    *HELD_LINES.lock().unwrap_or_else(|e| e.into_inner()) = Some(Vec::new());
}

/// Ends [`hold_lines`]: says the held lines where `say` (the outputs are made), else drops
/// them (they would name outputs that were not); nothing where none are held.
pub fn release_lines(say: bool) -> Result<(), StdoutError> {
    let lines = HELD_LINES
        .lock()
        .unwrap_or_else(|e| e.into_inner())
        .take()
        .unwrap_or_default();
    if say {
        for line in lines {
            stdout_line(format_args!("{line}"))?;
        }
    }
    Ok(())
}

/// Refuses, before any work, a standard output closed at start (`>&-`) where lines are to
/// be said there: else the work would be done and then found to have no voice.
pub fn check_words_have_somewhere_to_go() -> Result<(), StdoutError> {
    if QUIET.load(std::sync::atomic::Ordering::Relaxed)
        || shadingmap::io::output_path::standard_output_is_an_output()
    {
        return Ok(());
    }
    match shadingmap::io::output_path::standard_output_handle() {
        Ok(_) => Ok(()),
        Err(message) => Err(StdoutError(std::io::Error::other(format!(
            "{message}; or -q to say nothing"
        )))),
    }
}

/// One line on standard output (none with `--quiet`).
pub fn stdout_line(line: fmt::Arguments) -> Result<(), StdoutError> {
    if QUIET.load(std::sync::atomic::Ordering::Relaxed) {
        return Ok(());
    }
    if let Some(held) = HELD_LINES
        .lock()
        .unwrap_or_else(|e| e.into_inner())
        .as_mut()
    {
        held.push(line.to_string());
        return Ok(());
    }
    if shadingmap::io::output_path::standard_output_is_an_output() {
        // The data goes to standard output (`-o -`, `-o /dev/stdout`): the words go aside.
        stderr_line(line);
        return Ok(());
    }
    // Rust's standard output swallows writes to a closed descriptor (`>&-`): say so instead.
    if let Err(message) = shadingmap::io::output_path::standard_output_handle() {
        return Err(StdoutError(std::io::Error::other(message)));
    }
    if PIPE_CLOSED.load(std::sync::atomic::Ordering::Relaxed) {
        return Ok(());
    }
    let mut stdout = std::io::stdout().lock();
    match writeln!(stdout, "{line}").and_then(|()| stdout.flush()) {
        // The reader went away (`build ... | grep -q wrote`): the work goes on and its outputs
        // are kept; the command ends with SIGPIPE's status once done (`pipe_closed`).
        Err(error) if error.kind() == std::io::ErrorKind::BrokenPipe => {
            PIPE_CLOSED.store(true, std::sync::atomic::Ordering::Relaxed);
            Ok(())
        }
        outcome => outcome.map_err(StdoutError),
    }
}

/// Set when standard output's reader went away.
static PIPE_CLOSED: std::sync::atomic::AtomicBool = std::sync::atomic::AtomicBool::new(false);

/// Whether standard output's reader went away while the command ran.
pub fn pipe_closed() -> bool {
    PIPE_CLOSED.load(std::sync::atomic::Ordering::Relaxed)
}

/// A bench's progress row: a failure to show it is left for the next line outside the bench
/// (a `say!`) to report, so the measurement is not broken off.
#[cfg(feature = "lab")]
pub fn progress_line(line: String) {
    let _ = stdout_line(format_args!("{line}"));
}

/// One line on standard error, where a failure to write it has nowhere else to go.
pub fn stderr_line(line: fmt::Arguments) {
    let _ = writeln!(std::io::stderr(), "{line}");
}

/// `say!(...)`: a line on standard output, returning from the function when it fails.
macro_rules! say {
    ($($argument:tt)*) => {
        $crate::output::stdout_line(format_args!($($argument)*))?
    };
}

/// `tell!(...)`: a line on standard error.
macro_rules! tell {
    ($($argument:tt)*) => {
        $crate::output::stderr_line(format_args!($($argument)*))
    };
}

pub(crate) use {say, tell};

/// Writes a report as pretty JSON, atomically, and says so.
#[cfg(feature = "lab")]
pub fn write_json(path: &std::path::Path, report: &impl serde::Serialize) -> anyhow::Result<()> {
    let json = serde_json::to_string_pretty(report)?;
    shadingmap::io::atomic::write_bytes_atomically(path, json.as_bytes())?;
    say!("wrote {}", path.display());
    Ok(())
}
