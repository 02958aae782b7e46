//! The `shadingmap` command line: a thin shell over the library. It parses arguments, calls
//! the library and prints what came back; the editor is the other shell over the same calls.

mod args;
mod bench;
mod commands;
mod edit;

use std::path::Path;
use std::time::Duration;

use anyhow::Result;
use clap::Parser;
use indicatif::{ProgressBar, ProgressStyle};

use args::{Cli, Command};

fn main() {
    let cli = Cli::parse();
    let outcome = match cli
        .command
        .unwrap_or_else(|| Command::Edit(Default::default()))
    {
        Command::Edit(args) => edit::edit(args),
        Command::Build(args) => commands::build(args),
        Command::Run(args) => commands::run(args),
        Command::Render(args) => commands::render(args),
        Command::Info(args) => commands::info(args),
        Command::Generate(args) => commands::generate(args),
        Command::Compress(args) => commands::compress(args),
        Command::Bench(args) => bench::bench(args),
        Command::Synth(args) => commands::synth(args),
    };
    if let Err(error) = outcome {
        eprintln!("error: {error:#}");
        std::process::exit(1);
    }
}

/// A spinner with a message and the time elapsed, for work without a known length.
fn spinner(message: &str) -> ProgressBar {
    let bar = ProgressBar::new_spinner();
    bar.set_style(
        ProgressStyle::with_template("{spinner} {msg} {elapsed}").expect("static template"),
    );
    bar.enable_steady_tick(Duration::from_millis(100));
    bar.set_message(message.to_string());
    bar
}

/// Writes a report as pretty JSON, atomically, and says so.
fn write_json(path: &Path, report: &impl serde::Serialize) -> Result<()> {
    let json = serde_json::to_string_pretty(report)?;
    shadingmap::io::atomic::write_bytes_atomically(path, json.as_bytes())?;
    println!("wrote {}", path.display());
    Ok(())
}
