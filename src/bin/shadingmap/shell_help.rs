//! What shells and `man` read about the command line: completions (clap_complete) and the man
//! page (clap_mangen), both made from the same argument definitions as `--help`.

use anyhow::Result;
use clap::CommandFactory;

use crate::args::Cli;

/// `shadingmap completions SHELL`: the script a shell sources for tab completion.
pub fn completions(shell: clap_complete::Shell) -> Result<()> {
    let mut command = Cli::command();
    let mut script = Vec::new();
    clap_complete::generate(shell, &mut command, "shadingmap", &mut script);
    write_stdout(&script)
}

/// `shadingmap man`: the man page in roff.
pub fn man_page() -> Result<()> {
    let mut page = Vec::new();
    clap_mangen::Man::new(Cli::command()).render(&mut page)?;
    write_stdout(&page)
}

/// Writes all of `bytes` to standard output: a closed one (`>&-`), a full one or a reader that
/// went away is an error (the last one ends quietly with SIGPIPE's status).
fn write_stdout(bytes: &[u8]) -> Result<()> {
    use std::io::Write;
    let mut stdout = shadingmap::io::output_path::standard_output_handle()
        .map_err(|message| crate::output::StdoutError(std::io::Error::other(message)))?;
    stdout
        .write_all(bytes)
        .and_then(|()| stdout.flush())
        .map_err(|e| crate::output::StdoutError(e).into())
}
