//! `shadingmap synth`: a map made tileable at any size by joint patch-based synthesis (DESIGN
//! section 3's synth stage), with its side outputs: the source map and a 2x2 tiled preview.

use std::time::Instant;

use anyhow::Result;
use indicatif::{ProgressBar, ProgressStyle};

use shadingmap::io::atomic::replace_folder_atomically;
use shadingmap::shading_map::slice_images::{holds_only_slice_pngs, write_slice_pngs};
use shadingmap::shading_map::{gathered_file_bytes, write_gathered_map};
use shadingmap::synth::metrics::gathered_seam_scores;
use shadingmap::synth::plan_synthesis;
use shadingmap::{
    parse_size, read_shading_map, tile_map, CancelToken, SamplePrecision, SourceMask,
    SynthesisOptions,
};

use crate::args::SynthArgs;
use crate::output::say;
use crate::outputs::Outputs;

pub fn synth(args: SynthArgs) -> Result<()> {
    Outputs::default()
        .reading(&args.map)
        .reading_if(args.mask.as_deref())
        .file("--output", &args.output, &["exr"])
        .file("--source-map", &args.source_map, &["png"])
        .folder_of(
            "--tiled-preview",
            &args.tiled_preview,
            holds_only_slice_pngs,
            "slice PNGs",
        )
        .write(|| synth_checked(args))
}

fn synth_checked(args: SynthArgs) -> Result<()> {
    let sectors = read_shading_map(&args.map)?;
    let exemplar = sectors.first();
    let (width, height) = match (&args.size, args.same_size) {
        (Some(size), _) => parse_size(size)?,
        _ => (exemplar.width(), exemplar.height()),
    };
    let mask = args
        .mask
        .as_deref()
        .map(|path| SourceMask::read(path, exemplar.width(), exemplar.height()))
        .transpose()?;
    let options = SynthesisOptions {
        patch: args.patch,
        overlap: args.overlap,
        seed: args.seed,
        seams: args.seams,
        search: args.search,
        choice_tolerance: args.tolerance,
        ..SynthesisOptions::new(width, height)
    };
    let started = Instant::now();
    let bar = crate::quiet_if_asked(ProgressBar::new(1));
    bar.set_style(
        ProgressStyle::with_template("{bar:40} {pos}/{len} patches {elapsed}")
            .expect("static template"),
    );
    let progress = |done: usize, total: usize| {
        bar.set_length(total as u64);
        bar.set_position(done as u64);
    };
    // The plan alone, then the file gathered from the exemplar: a 4096x4096 output is never
    // held as floats, only as the file's half floats (checked against memory with the plan's
    // index per texel before any work).
    let (_, file_bytes) = gathered_file_bytes(&sectors, (width, height), SamplePrecision::Half);
    shadingmap::memory_budget::check_fits(
        format_args!(
            "a {width}x{height} synthesis of {} slices",
            sectors.count() * exemplar.slice_count()
        ),
        file_bytes.saturating_add(shadingmap::memory_budget::grid_bytes(width, height, 1, 4)),
    )?;
    let outcome = plan_synthesis(
        &sectors,
        &options,
        mask.as_ref(),
        &progress,
        &CancelToken::default(),
    );
    bar.finish_and_clear();
    let plan = outcome?;
    let placing = started.elapsed().as_secs_f64();
    let size = (plan.width, plan.height);
    // Gathering a large tile from the source and compressing its file takes seconds at 4096
    // (the whole command 16 s there): said, not left silent.
    let bar = crate::spinner("gathering the tile from the source and writing it");
    let written = write_gathered_map(
        &args.output,
        &sectors,
        &plan.source,
        size,
        SamplePrecision::Half,
    );
    bar.finish_and_clear();
    written?;
    let seconds = started.elapsed().as_secs_f64();
    let seams: Vec<String> = gathered_seam_scores(exemplar, &plan.source, size)
        .iter()
        .map(|s| format!("{s:.2}"))
        .collect();
    let sectors_note = match sectors.count() {
        1 => String::new(),
        count => format!(" (all {count} azimuth sectors jointly; the first's seams)"),
    };
    say!(
        "synthesized {width}x{height} from {}x{}{sectors_note} (patch {}, overlap {}) in \
         {seconds:.2} s ({placing:.2} s placing patches); wrap seam scores per slice {}; wrote {}",
        exemplar.width(),
        exemplar.height(),
        plan.patch,
        plan.overlap,
        seams.join(" "),
        args.output.display()
    );
    if let Some(path) = &args.source_map {
        shadingmap::synth::write_source_map(
            path,
            &plan.source,
            size,
            (exemplar.width(), exemplar.height()),
        )?;
        say!("wrote the source map {}", path.display());
    }
    let repetition =
        shadingmap::synth::Repetition::of(&plan.source, exemplar.width(), exemplar.height());
    say!("{}", repetition.describe());
    if repetition.repeats() {
        crate::output::warning!("the tile repeats one motif or leaves much of the source out");
    }
    if let Some(folder) = &args.tiled_preview {
        let tiled = plan
            .gather(&sectors)?
            .map_each(|map| Ok(tile_map(map, 2, 2)))?;
        let files = replace_folder_atomically(
            folder,
            (&holds_only_slice_pngs, "slice PNGs"),
            |temporary| write_slice_pngs(&tiled, temporary, 1.0),
        )?;
        let per_sector = match sectors.count() {
            1 => String::new(),
            count => format!(" (a folder per sector of {count})"),
        };
        say!(
            "wrote {} tiled slices into {}{per_sector}",
            files.len(),
            folder.display()
        );
    }
    Ok(())
}
