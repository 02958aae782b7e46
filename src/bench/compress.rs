//! `shadingmap bench compress`: every compression model at every precision on each input, with
//! fit time, error and storage, and which model is most accurate at each size.

use rayon::prelude::*;
use serde::Serialize;

use super::{median_seconds, BenchInput};
use crate::compress::{fit, fit_errors, CompressionModel, Precision};
use crate::error::Result;

/// One measured (input, model, precision).
#[derive(Debug, Clone, Serialize)]
pub struct CompressRow {
    pub input: String,
    pub model: String,
    pub precision: String,
    pub width: u32,
    pub height: u32,
    pub slices: usize,
    /// Median over the runs of fitting and quantizing.
    pub seconds: f64,
    pub rms: f64,
    pub max_error: f64,
    pub psnr_db: f64,
    pub bytes_per_texel: usize,
}

impl CompressRow {
    /// The terminal table's header, aligned with [`console_line`](Self::console_line).
    pub fn console_header() -> String {
        format!(
            "{:<16} {:<11} {:<4} {:>9} {:>10} {:>10} {:>8} {:>6}",
            "input", "model", "prec", "seconds", "rms", "max err", "PSNR dB", "B/tex"
        )
    }

    /// The row as the terminal table shows it while the bench runs.
    pub fn console_line(&self) -> String {
        format!(
            "{:<16} {:<11} {:<4} {:>9.4} {:>10.6} {:>10.6} {:>8.2} {:>6}",
            self.input,
            self.model,
            self.precision,
            self.seconds,
            self.rms,
            self.max_error,
            self.psnr_db,
            self.bytes_per_texel
        )
    }
}

/// The most accurate model at one storage size for one input.
#[derive(Debug, Clone, Serialize)]
pub struct BestAtSize {
    pub input: String,
    pub bytes_per_texel: usize,
    pub model: String,
    pub precision: String,
    pub rms: f64,
}

/// The memory-bandwidth floor: reading every sample of a map once.
#[derive(Debug, Clone, Serialize)]
pub struct ReadOnce {
    pub input: String,
    pub bytes: usize,
    pub seconds: f64,
}

impl BestAtSize {
    /// One line for the terminal.
    pub fn describe(&self) -> String {
        format!(
            "{}: at {} bytes per texel, {} {} is most accurate (rms {:.6})",
            self.input, self.bytes_per_texel, self.model, self.precision, self.rms
        )
    }
}

impl ReadOnce {
    /// One line for the terminal.
    pub fn describe(&self) -> String {
        format!(
            "{}: reading the map once ({} MB) takes {:.4} s",
            self.input,
            self.bytes / 1_000_000,
            self.seconds
        )
    }
}

/// The whole report, as `--json` writes it.
#[derive(Debug, Clone, Serialize)]
pub struct CompressReport {
    pub suite: String,
    pub rows: Vec<CompressRow>,
    pub best: Vec<BestAtSize>,
    pub read_once: Vec<ReadOnce>,
    pub threads: usize,
    /// The models that could not run on an input, and why.
    pub skipped: Vec<String>,
}

/// Runs the suite; `progress` hears each row as it is measured.
pub fn bench_compress(
    inputs: &[BenchInput],
    models: &[CompressionModel],
    runs: usize,
    progress: &dyn Fn(&CompressRow),
) -> Result<CompressReport> {
    let mut rows = Vec::new();
    let mut read_once = Vec::new();
    let mut skipped = Vec::new();
    for input in inputs {
        let map = &input.map;
        let bytes = map.slices.len() * map.slices[0].pixels.len() * 12;
        let (seconds, _) = median_seconds(runs.max(5), || {
            map.slices
                .par_iter()
                .map(|slice| slice.pixels.iter().map(|p| p.x + p.y + p.z).sum::<f32>())
                .sum::<f32>()
        });
        read_once.push(ReadOnce {
            input: input.name.clone(),
            bytes,
            seconds,
        });
        for &model in models {
            if let CompressionModel::Pca { components } = model {
                if components > map.slice_count() {
                    skipped.push(format!(
                        "{model} cannot run on {}: it needs at least {components} slices, the \
                         map has {}",
                        input.name,
                        map.slice_count()
                    ));
                    continue;
                }
            }
            let (fit_seconds, fitted) = median_seconds(runs, || fit(map, model));
            let fitted = fitted?;
            for precision in Precision::ALL {
                let (quantize_seconds, compressed) =
                    median_seconds(runs, || fitted.quantize(precision));
                let error = fit_errors(map, &compressed).total;
                let row = CompressRow {
                    input: input.name.clone(),
                    model: model.to_string(),
                    precision: precision.to_string(),
                    width: map.width(),
                    height: map.height(),
                    slices: map.slice_count(),
                    seconds: fit_seconds + quantize_seconds,
                    rms: error.rms,
                    max_error: error.max_error,
                    psnr_db: error.psnr_db,
                    bytes_per_texel: compressed.bytes_per_texel(),
                };
                progress(&row);
                rows.push(row);
            }
        }
    }
    if rows.is_empty() {
        return Err(crate::error::Error::parameter(
            "bench models",
            models
                .iter()
                .map(|m| m.to_string())
                .collect::<Vec<_>>()
                .join(","),
            format!(
                "a model that can run on the inputs ({})",
                skipped.join("; ")
            ),
        ));
    }
    let best = best_at_each_size(&rows);
    Ok(CompressReport {
        suite: "compress".into(),
        rows,
        best,
        read_once,
        threads: rayon::current_num_threads(),
        skipped,
    })
}

fn best_at_each_size(rows: &[CompressRow]) -> Vec<BestAtSize> {
    let mut best: Vec<BestAtSize> = Vec::new();
    for row in rows {
        match best
            .iter_mut()
            .find(|b| b.input == row.input && b.bytes_per_texel == row.bytes_per_texel)
        {
            Some(entry) if entry.rms <= row.rms => {}
            Some(entry) => {
                entry.model = row.model.clone();
                entry.precision = row.precision.clone();
                entry.rms = row.rms;
            }
            None => best.push(BestAtSize {
                input: row.input.clone(),
                bytes_per_texel: row.bytes_per_texel,
                model: row.model.clone(),
                precision: row.precision.clone(),
                rms: row.rms,
            }),
        }
    }
    best.sort_by(|a, b| {
        a.input
            .cmp(&b.input)
            .then(a.bytes_per_texel.cmp(&b.bytes_per_texel))
    });
    best
}

impl CompressReport {
    /// The report as Markdown tables: every row, then the most accurate model at each size.
    pub fn markdown(&self) -> String {
        let mut text = String::from(
            "| input | model | precision | seconds | rms | max error | PSNR (dB) | bytes/texel |\n\
             | --- | --- | --- | ---: | ---: | ---: | ---: | ---: |\n",
        );
        for row in &self.rows {
            text.push_str(&format!(
                "| {} | {} | {} | {:.4} | {:.6} | {:.6} | {:.2} | {} |\n",
                row.input,
                row.model,
                row.precision,
                row.seconds,
                row.rms,
                row.max_error,
                row.psnr_db,
                row.bytes_per_texel
            ));
        }
        text.push_str(
            "\n| input | bytes/texel | most accurate | rms |\n| --- | ---: | --- | ---: |\n",
        );
        for best in &self.best {
            text.push_str(&format!(
                "| {} | {} | {} {} | {:.6} |\n",
                best.input, best.bytes_per_texel, best.model, best.precision, best.rms
            ));
        }
        text
    }
}
