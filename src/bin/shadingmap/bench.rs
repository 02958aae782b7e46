//! `shadingmap bench SUITE`: runs a library suite and prints its rows as they come.

use std::path::Path;

use anyhow::Result;

use crate::output::{progress_line, say, tell, write_json};

use shadingmap::bench::compress::{bench_compress, CompressRow};
use shadingmap::bench::synth::{bench_synth, find_peer, SynthRow};
use shadingmap::bench::{default_inputs, BenchInput};
use shadingmap::{CompressionModel, SampleKind};

use crate::args::{BenchArgs, Suite};
use crate::outputs::Outputs;
use crate::spinner;

pub fn bench(args: BenchArgs) -> Result<()> {
    if args.frames.is_some() && !matches!(args.suite, Suite::Editor) {
        anyhow::bail!(
            "--frames counts the editor's frames: it serves `bench editor` only, not this suite"
        );
    }
    let outputs = Outputs::default()
        .file("--json", &args.report.json, &["json"])
        .file("--markdown", &args.markdown, &["md"])
        .file("--plot", &args.plot, &["png"]);
    outputs.check_then(|| match args.suite {
        Suite::Compress => compress(args),
        Suite::Synth => synth(args),
        Suite::SynthSizes => synth_sizes(args),
        Suite::SynthSearch => synth_search(args),
        Suite::Render => render(args),
        Suite::Build => build(args),
        Suite::Editor => editor(args),
    })
}

#[cfg(feature = "gui")]
fn editor(args: BenchArgs) -> Result<()> {
    use shadingmap::bench::editor::{bench_editor, EditorRow};
    let scratch = tempfile_folder()?;
    let exe = std::env::current_exe()?;
    say!("{}", EditorRow::console_header());
    // 300 frames a window by default: the worker's build at start takes some, the step the
    // rest.
    let frames = args
        .frames
        .unwrap_or((100 * args.runs.max(1) as u64).max(100));
    let report = bench_editor(&exe, &scratch, frames, &|row| {
        progress_line(row.console_line())
    });
    let _ = std::fs::remove_dir_all(&scratch);
    let report = report?;
    say!(
        "steps within {}x of the bare window: {}; worker frames within {}x: {}",
        shadingmap::bench::editor::STEP_MEDIAN_TARGET,
        report.steps_within_target,
        shadingmap::bench::editor::WORKER_MAX_TARGET,
        report.worker_within_target
    );
    if let Some(path) = &args.report.json {
        write_json(path, &report)?;
    }
    Ok(())
}

#[cfg(not(feature = "gui"))]
fn editor(_: BenchArgs) -> Result<()> {
    anyhow::bail!("bench editor needs the editor: build with the `gui` feature")
}

fn build(args: BenchArgs) -> Result<()> {
    use shadingmap::bench::build::{bench_build, BuildRow, CAPTURES};
    let scratch = tempfile_folder()?;
    say!("{}", BuildRow::console_header());
    let report = bench_build(&scratch, &CAPTURES, args.runs, &|row| {
        progress_line(row.console_line())
    });
    let _ = std::fs::remove_dir_all(&scratch);
    let report = report?;
    if let Some(path) = &args.report.json {
        write_json(path, &report)?;
    }
    Ok(())
}

/// A fresh folder under the system's temporary folder for a suite's generated inputs.
fn tempfile_folder() -> Result<std::path::PathBuf> {
    let folder = std::env::temp_dir().join(format!("shadingmap-bench-{}", std::process::id()));
    std::fs::create_dir_all(&folder)?;
    Ok(folder)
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
        tell!("note: {note}");
    }
    Ok(inputs)
}

fn compress(args: BenchArgs) -> Result<()> {
    if args.runs < 3 {
        crate::output::warning!("medians of fewer than 3 runs are noisy");
    }
    let models = args.models.clone().unwrap_or_else(CompressionModel::all);
    crate::args::refuse_repeats("--models", &models, |m| m.to_string())?;
    let inputs = inputs(&args, 512, &[SampleKind::Weave])?;
    say!("{}", CompressRow::console_header());
    let report = bench_compress(&inputs, &models, args.runs, &|row| {
        progress_line(row.console_line())
    })?;
    for note in &report.skipped {
        tell!("note: {note}");
    }
    for read in &report.read_once {
        say!("{}", read.describe());
    }
    for best in &report.best {
        say!("{}", best.describe());
    }
    if let Some(path) = &args.report.json {
        write_json(path, &report)?;
    }
    if let Some(path) = &args.markdown {
        shadingmap::io::atomic::write_bytes_atomically(path, report.markdown().as_bytes())?;
        say!("wrote {}", path.display());
    }
    if let Some(path) = &args.plot {
        shadingmap::bench::plot::plot_error_against_time(&report.rows, path)?;
        say!("wrote {}", path.display());
    }
    Ok(())
}

fn synth(args: BenchArgs) -> Result<()> {
    let inputs = inputs(&args, 256, &[SampleKind::Weave, SampleKind::Leather])?;
    let peer = find_peer(args.peer.as_deref());
    say!("{}", SynthRow::console_header());
    let report = bench_synth(&inputs, args.runs, peer.as_deref(), &|row| {
        progress_line(row.console_line())
    })?;
    for note in &report.notes {
        say!("note: {note}");
    }
    if let Some(path) = &args.report.json {
        write_json(path, &report)?;
    }
    if let Some(path) = &args.markdown {
        shadingmap::io::atomic::write_bytes_atomically(path, report.markdown().as_bytes())?;
        say!("wrote {}", path.display());
    }
    Ok(())
}

fn synth_sizes(args: BenchArgs) -> Result<()> {
    use shadingmap::bench::synth_sizes::{bench_synth_sizes, SizeRow};
    let samples = [SampleKind::Weave, SampleKind::Leather];
    let small = inputs(&args, 256, &samples)?;
    let medium = inputs(&args, 512, &samples)?;
    // Only the real captures have more than 512x512 pixels to build from.
    let large = if args.map.is_some() {
        Vec::new()
    } else {
        inputs(&args, 1024, &[])?
    };
    say!("{}", SizeRow::console_header());
    let report = bench_synth_sizes(&small, &medium, &large, args.runs, &|row| {
        progress_line(row.console_line())
    })?;
    for ratio in &report.quality_ratios {
        let (seam, coherence) = ratio.describe();
        say!(
            "{} {} to {}: fast over exhaustive ({} seeds), seam {seam}, coherence {coherence}",
            ratio.input,
            ratio.input_width,
            ratio.out_width,
            ratio.seeds
        );
    }
    if let Some(path) = &args.report.json {
        write_json(path, &report)?;
    }
    if let Some(path) = &args.markdown {
        shadingmap::io::atomic::write_bytes_atomically(path, report.markdown().as_bytes())?;
    }
    if let Some(path) = &args.plot {
        shadingmap::bench::plot::plot_seconds_against_texels(&report.rows, path)?;
    }
    Ok(())
}

fn synth_search(args: BenchArgs) -> Result<()> {
    use shadingmap::bench::synth_search::bench_synth_search;
    let samples = [SampleKind::Weave, SampleKind::Leather];
    let small = inputs(&args, 256, &samples)?;
    let medium = inputs(&args, 512, &samples)?;
    let report = bench_synth_search(&small, &medium, args.runs, &|row| {
        progress_line(row.console_line())
    })?;
    if let Some(path) = &args.report.json {
        write_json(path, &report)?;
    }
    if let Some(path) = &args.markdown {
        shadingmap::io::atomic::write_bytes_atomically(path, report.markdown().as_bytes())?;
    }
    Ok(())
}

fn render(args: BenchArgs) -> Result<()> {
    let inputs = inputs(&args, 512, &[SampleKind::Weave])?;
    let mut report = shadingmap::bench::render::bench_render(&inputs[0], 100, &|row| {
        progress_line(row.console_line())
    })?;
    // Maps per sector of light azimuth, from the weave generated over a dome.
    let scratch = tempfile_folder()?;
    let dome = scratch.join("weave-dome");
    let bar = spinner("photographing the weave over a dome");
    let written = shadingmap::write_sample_capture(
        SampleKind::Weave,
        512,
        shadingmap::SampleLighting::Dome,
        &dome,
    );
    bar.finish_and_clear();
    written?;
    let sectors = shadingmap::bench::render::bench_sectors(
        &dome,
        512,
        &shadingmap::bench::render::SECTOR_COUNTS,
        100,
        &|row| progress_line(row.console_line()),
    );
    let _ = std::fs::remove_dir_all(&scratch);
    report.sectors = sectors?;
    for memory in &report.texture_memory {
        say!("{:<44} {:>10} bytes", memory.material, memory.bytes);
    }
    for note in &report.notes {
        say!("note: {note}");
    }
    if let Some(path) = &args.report.json {
        write_json(path, &report)?;
    }
    Ok(())
}
