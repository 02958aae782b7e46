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
        error.chain().any(|cause| {
            cause
                .downcast_ref::<StdoutError>()
                .is_some_and(|e| e.0.kind() == std::io::ErrorKind::BrokenPipe)
                || matches!(
                    cause.downcast_ref::<shadingmap::Error>(),
                    Some(shadingmap::Error::ReaderGone { .. })
                )
        })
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
        for text in lines {
            emit(&text)?;
        }
    }
    Ok(())
}

/// Whether the lines a command says go to standard output (not `-q`, and no output is
/// standard output, which sends them to standard error).
pub fn words_go_to_standard_output() -> bool {
    !QUIET.load(std::sync::atomic::Ordering::Relaxed)
        && !shadingmap::io::output_path::standard_output_is_an_output()
}

/// Whether `-q` was given.
pub fn is_quiet() -> bool {
    QUIET.load(std::sync::atomic::Ordering::Relaxed)
}

/// Refuses, before any work, a standard output closed at start (`>&-`) where lines are to
/// be said there: else the work would be done and then found to have no voice.
pub fn check_words_have_somewhere_to_go() -> Result<(), StdoutError> {
    if !words_go_to_standard_output() {
        return Ok(());
    }
    match shadingmap::io::output_path::standard_output_handle() {
        Ok(_) => Ok(()),
        Err(message) => Err(StdoutError(std::io::Error::other(format!(
            "{message}; or -q to say nothing"
        )))),
    }
}

/// One line on standard output (none with `--quiet`). What it quotes cannot forge lines or
/// colours: control characters (a newline in a file name) are shown escaped, but where
/// `keep_lines` (a table of several lines, made here).
pub fn stdout_line(line: fmt::Arguments, keep_lines: bool) -> Result<(), StdoutError> {
    if QUIET.load(std::sync::atomic::Ordering::Relaxed) {
        return Ok(());
    }
    let text = plain(&shorten_long_words(&line.to_string()), keep_lines);
    if let Some(held) = HELD_LINES
        .lock()
        .unwrap_or_else(|e| e.into_inner())
        .as_mut()
    {
        held.push(text);
        return Ok(());
    }
    emit(&text)
}

/// Writes a line made by [`stdout_line`].
fn emit(text: &str) -> Result<(), StdoutError> {
    if shadingmap::io::output_path::standard_output_is_an_output() {
        // The data goes to standard output (`-o -`, `-o /dev/stdout`): the words go aside.
        let _ = writeln!(std::io::stderr(), "{text}");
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
    match writeln!(stdout, "{text}").and_then(|()| stdout.flush()) {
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
    let _ = stdout_line(format_args!("{line}"), false);
}

/// `error:` or `warning:` to start a line on standard error: bold red or yellow on a terminal
/// (the convention of cargo and ripgrep), plain where standard error is a file or a pipe, or
/// where `NO_COLOR` is set (no-color.org) or the terminal is dumb.
pub fn label(warning: bool) -> &'static str {
    use std::io::IsTerminal;
    let coloured = std::io::stderr().is_terminal()
        && std::env::var_os("NO_COLOR").is_none_or(|value| value.is_empty())
        && std::env::var_os("TERM").is_none_or(|term| term != "dumb");
    match (coloured, warning) {
        (false, false) => "error:",
        (false, true) => "warning:",
        (true, false) => "\x1b[1;31merror:\x1b[0m",
        (true, true) => "\x1b[1;33mwarning:\x1b[0m",
    }
}

/// One line on standard error, where a failure to write it has nowhere else to go. What it
/// quotes cannot forge lines or colours (control characters, a newline in a file name, are
/// shown escaped), and a 100 KB name shows its start and end.
pub fn stderr_line(line: fmt::Arguments) {
    let line = plain(&shorten_long_words(&line.to_string()), false);
    let _ = writeln!(std::io::stderr(), "{line}");
}

/// `error: ...` (`warning`: `warning: ...`) on standard error, its label coloured on a
/// terminal ([`label`]), the rest shown as [`stderr_line`] shows a line.
pub fn labelled_line(warning: bool, line: fmt::Arguments) {
    let line = plain(&shorten_long_words(&line.to_string()), false);
    let _ = writeln!(std::io::stderr(), "{} {line}", label(warning));
}

/// A message of several lines (the argument parser's, with its usage) on standard error, each
/// line as [`stderr_line`] shows one; a leading `error:` labelled as ours are ([`label`]).
pub fn stderr_text(text: &str) {
    let text = plain(&shorten_long_words(text), true);
    let text = match text.strip_prefix("error:") {
        Some(rest) => format!("{}{rest}", label(false)),
        None => text,
    };
    let _ = writeln!(std::io::stderr(), "{text}");
}

/// The longest word (a path, a value) an error repeats whole.
const LONGEST_WORD: usize = 512;

/// An error that quotes a 50 MB file name or value shows its start and end, and how much it
/// left out, so the message still fits a terminal.
pub fn shorten_long_words(line: &str) -> String {
    line.split(' ')
        .map(|word| {
            let chars: Vec<char> = word.chars().collect();
            if word.len() <= LONGEST_WORD || chars.len() <= 200 {
                return word.to_string();
            }
            let head: String = chars[..120].iter().collect();
            let tail: String = chars[chars.len() - 60..].iter().collect();
            let left_out = word.len() - head.len() - tail.len();
            format!("{head}...[{left_out} bytes left out]...{tail}")
        })
        .collect::<Vec<_>>()
        .join(" ")
}

/// The text with control characters (an escape sequence, a newline inside a file name) shown
/// as escapes, so a crafted name cannot forge lines or colours. `lines` keeps the newlines of
/// a message that has several (clap's usage); ours are one line.
pub fn plain(text: &str, lines: bool) -> String {
    text.trim_end_matches('\n')
        .chars()
        .map(|c| match c {
            '\n' if lines => "\n".to_string(),
            '\t' => "\t".to_string(),
            c if c.is_control() => c.escape_default().collect(),
            c => c.to_string(),
        })
        .collect()
}

/// `say!(...)`: a line on standard output, returning from the function when it fails.
macro_rules! say {
    ($($argument:tt)*) => {
        $crate::output::stdout_line(format_args!($($argument)*), false)?
    };
}

/// `say_text!(...)`: lines on standard output (a table), as [`say`] says one.
macro_rules! say_text {
    ($($argument:tt)*) => {
        $crate::output::stdout_line(format_args!($($argument)*), true)?
    };
}

/// `tell!(...)`: a line on standard error.
macro_rules! tell {
    ($($argument:tt)*) => {
        $crate::output::stderr_line(format_args!($($argument)*))
    };
}

/// `warning!(...)`: a `warning:` line on standard error.
macro_rules! warning {
    ($($argument:tt)*) => {
        $crate::output::labelled_line(true, format_args!($($argument)*))
    };
}

pub(crate) use {say, say_text, tell, warning};

/// Writes a report as pretty JSON (`--json`), atomically, and says so unless it goes to
/// standard output, where it is all that goes.
pub fn write_json(path: &std::path::Path, report: &impl serde::Serialize) -> anyhow::Result<()> {
    let mut json = serde_json::to_string_pretty(report)?;
    json.push('\n');
    shadingmap::io::atomic::write_bytes_atomically(path, json.as_bytes())?;
    if !matches!(
        shadingmap::io::output_path::destination(path),
        Ok(shadingmap::io::output_path::Destination::StandardOutput)
    ) {
        say!("wrote {}", path.display());
    }
    Ok(())
}

/// [`write_json`] where `--json` was given.
pub fn write_json_if(
    path: Option<&std::path::Path>,
    report: &impl serde::Serialize,
) -> anyhow::Result<()> {
    match path {
        Some(path) => write_json(path, report),
        None => Ok(()),
    }
}
