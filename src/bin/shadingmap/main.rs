//! The `shadingmap` command line: a thin shell over the library. It parses arguments, calls
//! the library and prints what came back; the editor is the other shell over the same calls.

mod args;
#[cfg(feature = "lab")]
mod bench;
mod commands;
mod compress_command;
mod edit;
#[cfg(feature = "lab")]
mod eval;
mod export;
mod output;
mod outputs;
mod shell_help;
mod synth_command;

use std::time::Duration;

use clap::Parser;
use indicatif::{ProgressBar, ProgressStyle};

use args::{Cli, Command};
use output::StdoutError;

/// Rust's runtime opens /dev/null over a standard output that was closed when the process
/// started (`>&-`), so `-o -` would write into nothing and succeed: this runs before the
/// runtime does (an ELF constructor, in `.init_array`) and tells the library.
#[cfg(target_os = "linux")]
#[used]
#[link_section = ".init_array"]
static NOTE_CLOSED_STANDARD_OUTPUT: extern "C" fn() = note_closed_standard_output;

#[cfg(target_os = "linux")]
extern "C" fn note_closed_standard_output() {
    // SAFETY: descriptor 1 is only asked for its flags, never read, written or closed here.
    let standard_output = unsafe { rustix::fd::BorrowedFd::borrow_raw(1) };
    if rustix::io::fcntl_getfd(standard_output).is_err() {
        shadingmap::io::output_path::standard_output_was_closed();
    }
}

fn main() {
    // An interrupted write removes its temporaries (files and whole output folders) first.
    let _ = ctrlc::set_handler(|| shadingmap::io::atomic::remove_temporaries_and_exit(130));
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        // Help and version as clap prints them, where they can be written; its errors
        // shortened as ours are.
        Err(error) if !error.use_stderr() => print_help_or_version(&error),
        Err(error) => {
            output::stderr_text(&error.render().to_string());
            std::process::exit(error.exit_code());
        }
    };
    output::set_quiet(cli.quiet);
    let outcome = match cli
        .command
        .unwrap_or_else(|| Command::Edit(Default::default()))
    {
        Command::Completions(args) => shell_help::completions(args.shell),
        Command::Man => shell_help::man_page(),
        Command::Edit(args) => edit::edit(args),
        Command::Build(args) => commands::build(args),
        Command::Run(args) => commands::run(args),
        Command::Render(args) => commands::render(args),
        Command::Info(args) => commands::info(args),
        Command::Generate(args) => commands::generate(args),
        Command::Compress(args) => compress_command::compress(args),
        #[cfg(feature = "lab")]
        Command::Bench(args) => bench::bench(args),
        Command::Synth(args) => synth_command::synth(args),
        #[cfg(feature = "lab")]
        Command::Eval(args) => eval::eval(args),
        Command::Export(args) => export::export(args),
    };
    if outcome.is_ok() && output::pipe_closed() {
        // As `cat` or `seq` end when their reader goes: quietly, with SIGPIPE's status.
        std::process::exit(141);
    }
    if let Err(error) = outcome {
        if StdoutError::is_closed_pipe(&error) {
            // As `cat` or `seq` end when their reader goes: quietly, with SIGPIPE's status.
            std::process::exit(141);
        }
        output::labelled_line(false, format_args!("{}", one_line(&error)));
        std::process::exit(1);
    }
}

/// `--help` or `--version` on standard output, as clap prints them: a standard output that is
/// closed (`>&-`) or full, or whose reader went away, is said, not taken for success.
fn print_help_or_version(help: &clap::Error) -> ! {
    use std::io::Write;
    let printed = shadingmap::io::output_path::standard_output_handle()
        .map_err(std::io::Error::other)
        .and_then(|_| help.print())
        .and_then(|()| std::io::stdout().flush());
    match printed {
        Ok(()) => std::process::exit(0),
        Err(error) if error.kind() == std::io::ErrorKind::BrokenPipe => std::process::exit(141),
        Err(error) => {
            output::labelled_line(
                false,
                format_args!("cannot write to standard output: {error}"),
            );
            std::process::exit(1)
        }
    }
}

/// The error and its causes on one line, each said once: a context that already quotes its
/// cause's text (as a library error wrapped twice would) does not repeat it.
fn one_line(error: &anyhow::Error) -> String {
    let mut line = String::new();
    for cause in error.chain() {
        let text = cause.to_string();
        if !line.contains(&text) {
            if !line.is_empty() {
                line.push_str(": ");
            }
            line.push_str(&text);
        }
    }
    line
}

/// `bar`, drawn nowhere with `-q` (which says nothing but what went wrong, on a terminal too).
fn quiet_if_asked(bar: ProgressBar) -> ProgressBar {
    if output::is_quiet() {
        bar.set_draw_target(indicatif::ProgressDrawTarget::hidden());
    }
    bar
}

/// A spinner with a message and the time elapsed, for work without a known length.
fn spinner(message: &str) -> ProgressBar {
    let bar = quiet_if_asked(ProgressBar::new_spinner());
    bar.set_style(
        ProgressStyle::with_template("{spinner} {msg} {elapsed}").expect("static template"),
    );
    bar.enable_steady_tick(Duration::from_millis(100));
    bar.set_message(message.to_string());
    bar
}
