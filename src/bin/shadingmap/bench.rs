//! `shadingmap bench SUITE`: runs a library suite and prints its rows as they come.

use std::path::Path;

use anyhow::Result;

use shadingmap::bench::compress::{bench_compress, CompressRow};
use shadingmap::bench::synth::{bench_synth, find_peer, SynthRow};
use shadingmap::bench::{default_inputs, BenchInput};
use shadingmap::{CompressionModel, SampleKind};

use crate::args::{BenchArgs, Suite};
use crate::{spinner, write_json};

pub fn bench(args: BenchArgs) -> Result<()> {
    match args.suite {
        Suite::Compress => compress(args),
        Suite::Synth => synth(args),
        Suite::Render => render(args),
    }
}

/// The bench's inputs, built at `size` (with a spinner): `--map`, or the bundled `samples` and
/// the shared captures found under `--data`. Run from the repository's root, where assets/ and
/// ../shared/data are. Notes (inputs not found) go to stderr.
fn inputs(args: &BenchArgs, size: u32, samples: &[SampleKind]) -> Result<Vec<BenchInput>> {
    let bar = spinner("building inputs");
    let outcome = default_inputs(
        Path::new("."),
        &args.data,
        args.map.as_deref(),
        size,
        samples,
    );
    bar.finish_and_clear();
    let (inputs, notes) = outcome?;
    for note in &notes {
        eprintln!("note: {note}");
    }
    Ok(inputs)
}

fn compress(args: BenchArgs) -> Result<()> {
    if args.runs < 3 {
        eprintln!("warning: medians of fewer than 3 runs are noisy");
    }
    let models = args.models.clone().unwrap_or_else(CompressionModel::all);
    let inputs = inputs(&args, 512, &[SampleKind::Weave])?;
    println!("{}", CompressRow::console_header());
    let report = bench_compress(&inputs, &models, args.runs, &|row| {
        println!("{}", row.console_line())
    })?;
    for read in &report.read_once {
        println!("{}", read.describe());
    }
    for best in &report.best {
        println!("{}", best.describe());
    }
    if let Some(path) = &args.json {
        write_json(path, &report)?;
    }
    if let Some(path) = &args.markdown {
        shadingmap::io::atomic::write_bytes_atomically(path, report.markdown().as_bytes())?;
        println!("wrote {}", path.display());
    }
    if let Some(path) = &args.plot {
        shadingmap::bench::plot::plot_error_against_time(&report.rows, path)?;
        println!("wrote {}", path.display());
    }
    Ok(())
}

fn synth(args: BenchArgs) -> Result<()> {
    let inputs = inputs(&args, 256, &[SampleKind::Weave, SampleKind::Leather])?;
    let peer = find_peer(args.peer.as_deref());
    println!("{}", SynthRow::console_header());
    let report = bench_synth(&inputs, args.runs, peer.as_deref(), &|row| {
        println!("{}", row.console_line())
    })?;
    for note in &report.notes {
        println!("note: {note}");
    }
    if let Some(path) = &args.json {
        write_json(path, &report)?;
    }
    Ok(())
}

fn render(args: BenchArgs) -> Result<()> {
    let inputs = inputs(&args, 512, &[SampleKind::Weave])?;
    let report = shadingmap::bench::render::bench_render(&inputs[0], 100, &|row| {
        println!("{}", row.console_line())
    })?;
    for memory in &report.texture_memory {
        println!("{:<44} {:>10} bytes", memory.material, memory.bytes);
    }
    for note in &report.notes {
        println!("note: {note}");
    }
    if let Some(path) = &args.json {
        write_json(path, &report)?;
    }
    Ok(())
}
