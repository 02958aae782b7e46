//! `shadingmap compress`: the power function of Eq. 4 (or a better fit) per texel and channel,
//! written as parameter maps, with what it costs in error (and `--json`, a report of it).

use std::time::Instant;

use anyhow::Result;
use serde::Serialize;

use shadingmap::{
    error_heat_map, fit_errors, read_shading_map, smallest_model, write_compressed_map,
    write_png_rgb8, ShadingSource,
};

use crate::args::{CompressArgs, ModelChoiceArg};
use crate::output::{say, write_json_if};
use crate::outputs::Outputs;
use crate::spinner;

/// What `compress --json` reports.
#[derive(Serialize)]
struct CompressReport {
    model: String,
    precision: String,
    sectors: usize,
    bytes_per_texel: usize,
    /// The full map's, at f16.
    full_map_bytes_per_texel: usize,
    rms: f64,
    max_error: f64,
    psnr_db: f64,
    seconds: f64,
    output: std::path::PathBuf,
    error_map: Option<std::path::PathBuf>,
    /// The error map's white: the per-texel RMS it is scaled to.
    error_map_white: Option<f64>,
}

pub fn compress(args: CompressArgs) -> Result<()> {
    Outputs::default()
        .reading(&args.map)
        .file("--output", &args.output, &["exr"])
        .file("--error-map", &args.error_map, &["png"])
        .file("--json", &args.report.json, &["json"])
        .write(|| compress_checked(args))
}

fn compress_checked(args: CompressArgs) -> Result<()> {
    let material = read_shading_map(&args.map)?;
    let sectors = material.count();
    let started = Instant::now();
    let compressed = match (args.model, args.max_error) {
        (ModelChoiceArg::Model(model), None) => {
            let bar = spinner(&match sectors {
                1 => format!("fitting {model}"),
                _ => format!("fitting {model} to {sectors} sectors"),
            });
            let compressed = shadingmap::compress(&material, model, args.precision);
            bar.finish_and_clear();
            compressed?
        }
        (ModelChoiceArg::Auto, Some(max_rms)) => {
            let bar = spinner("trying models from the smallest");
            let chosen = smallest_model(&material, max_rms);
            bar.finish_and_clear();
            let shadingmap::SmallestModel { compressed, choice } = chosen?;
            say!(
                "{} at {}: the smallest within RMS {max_rms} (tried {})",
                choice.model,
                choice.precision,
                choice
                    .tried
                    .iter()
                    .map(|(name, bytes, rms)| format!("{name} ({bytes} B): {rms:.6}"))
                    .collect::<Vec<_>>()
                    .join(", ")
            );
            compressed
        }
        (ModelChoiceArg::Auto, None) => {
            anyhow::bail!("--model auto needs --max-error E, the RMS the compressed map may stray")
        }
        (ModelChoiceArg::Model(_), Some(_)) => {
            anyhow::bail!("--max-error goes with --model auto; a chosen model needs none")
        }
    };
    let first = compressed.first();
    let (model, precision) = (first.metadata.model, first.metadata.precision);
    let seconds = started.elapsed().as_secs_f64();
    let errors = fit_errors(&material, &compressed);
    // The side output only once the main one is in place.
    write_compressed_map(&args.output, &compressed)?;
    let heat_map = match &args.error_map {
        Some(path) => {
            let (heat, scale) = error_heat_map(&errors.per_texel);
            let (width, height) = material.size();
            write_png_rgb8(path, width, height, &heat)?;
            Some((path, scale))
        }
        None => None,
    };
    let per_sector = match sectors {
        1 => String::new(),
        count => format!(" per sector, {count} sectors fitted alone"),
    };
    say!(
        "{model} at {precision}: {} bytes per texel{per_sector} (full map at f16: {}), rms {:.6}, \
         max error {:.6}, PSNR {:.2} dB, fitted in {seconds:.3} s; wrote {}",
        first.bytes_per_texel(),
        material.slice_count() * 3 * 2,
        errors.total.rms,
        errors.total.max_error,
        errors.total.psnr_db,
        args.output.display()
    );
    if let Some((path, scale)) = heat_map {
        let over = if sectors > 1 {
            " over every sector"
        } else {
            ""
        };
        say!("wrote {} (white at RMS {scale:.5}{over})", path.display());
    }
    let report = CompressReport {
        model: model.to_string(),
        precision: precision.to_string(),
        sectors,
        bytes_per_texel: first.bytes_per_texel(),
        full_map_bytes_per_texel: material.slice_count() * 3 * 2,
        rms: errors.total.rms,
        max_error: errors.total.max_error,
        psnr_db: errors.total.psnr_db,
        seconds,
        output: args.output.clone(),
        error_map: heat_map.map(|(path, _)| path.clone()),
        error_map_white: heat_map.map(|(_, scale)| scale as f64),
    };
    write_json_if(args.report.json.as_deref(), &report)
}
