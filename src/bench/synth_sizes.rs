//! `shadingmap bench synth-sizes`: tileable synthesis at production sizes (DESIGN section 2, the
//! cost of patch matching): seconds, peak memory and the quality metrics for 256 -> 512,
//! 512 -> 2048, 512 -> 4096, 1024 -> 4096 and a non-square output; the coarse-to-fine search
//! against the exhaustive reference on the same inputs and seeds; one thread against all; and
//! seconds against output texels for both searches, for the log-log plot.

use serde::Serialize;

use super::memory::{
    megabytes, peak_memory, release_free_memory, reset_peak_memory, resident_memory,
};
use super::{median_seconds, BenchInput};
use crate::error::Result;
use crate::synth::metrics::measure;
use crate::synth::{make_tileable, PatchSearch, SynthesisOptions};

/// Seeds over which the searches' quality is compared: one seed's seam and coherence move by
/// about 10% from seed to seed, more than the searches differ, so each ratio comes with its
/// standard error.
pub const QUALITY_SEEDS: [u64; 6] = [1, 2, 3, 4, 5, 6];

/// One measured case.
#[derive(Debug, Clone, Serialize)]
pub struct SizeRow {
    pub input: String,
    pub input_width: u32,
    pub input_height: u32,
    pub out_width: u32,
    pub out_height: u32,
    pub search: String,
    pub threads: usize,
    /// The median over the runs of the first seed and one run of each other seed.
    pub seconds: f64,
    /// Peak resident memory above what was resident before the row (Linux `VmHWM`).
    pub peak_bytes: Option<u64>,
    /// The worst slice's wrap seam score, the mean over the seeds measured.
    pub seam_score: f64,
    /// The coherence energy, the mean over the seeds measured.
    pub coherence: f64,
    /// The worst slice's relative radiance error, the mean over the seeds measured.
    pub radiance_error: f64,
    pub seeds: usize,
    /// The seed-to-seed standard deviations of the seam score and the coherence (0 for one
    /// seed).
    pub seam_deviation: f64,
    pub coherence_deviation: f64,
}

impl SizeRow {
    /// The terminal table's header, aligned with [`console_line`](Self::console_line).
    pub fn console_header() -> String {
        format!(
            "{:<16} {:>9} {:>11} {:<15} {:>7} {:>8} {:>8} {:>6} {:>9} {:>8}",
            "input",
            "from",
            "to",
            "search",
            "threads",
            "seconds",
            "peak MB",
            "seam",
            "coherence",
            "radiance"
        )
    }

    pub fn console_line(&self) -> String {
        format!(
            "{:<16} {:>9} {:>11} {:<15} {:>7} {:>8.3} {:>8} {:>6.3} {:>9.3} {:>8.4}",
            self.input,
            format!("{}x{}", self.input_width, self.input_height),
            format!("{}x{}", self.out_width, self.out_height),
            self.search,
            self.threads,
            self.seconds,
            megabytes(self.peak_bytes, "n/a"),
            self.seam_score,
            self.coherence,
            self.radiance_error
        )
    }

    fn markdown_line(&self) -> String {
        format!(
            "| {} | {}x{} | {}x{} | {} | {} | {:.3} | {} | {:.3} | {:.3} | {:.4} |",
            self.input,
            self.input_width,
            self.input_height,
            self.out_width,
            self.out_height,
            self.search,
            self.threads,
            self.seconds,
            megabytes(self.peak_bytes, "-"),
            self.seam_score,
            self.coherence,
            self.radiance_error
        )
    }
}

/// The report, as `--json` writes it.
#[derive(Debug, Clone, Serialize)]
pub struct SizeReport {
    pub suite: String,
    pub threads: usize,
    pub rows: Vec<SizeRow>,
    /// Per input compared: the coarse-to-fine search's seam and coherence over the exhaustive
    /// search's (means over [`QUALITY_SEEDS`]; 1.02 is the rule's limit).
    pub quality_ratios: Vec<QualityRatio>,
}

#[derive(Debug, Clone, Serialize)]
pub struct QualityRatio {
    pub input: String,
    pub input_width: u32,
    pub out_width: u32,
    pub seam: f64,
    pub coherence: f64,
    /// The ratios' standard errors, from both searches' seed-to-seed deviations.
    pub seam_standard_error: f64,
    pub coherence_standard_error: f64,
    pub seeds: usize,
}

impl QualityRatio {
    /// The fast search's row over the exhaustive one's, on the same input and seeds.
    fn of(ours: &SizeRow, reference: &SizeRow) -> Self {
        // The standard error of a ratio of two independent means, to first order.
        let error =
            |ratio: f64, (mean, deviation): (f64, f64), (base, base_deviation): (f64, f64)| {
                let seeds = ours.seeds.max(1) as f64;
                ratio
                    * ((deviation / mean).powi(2) / seeds + (base_deviation / base).powi(2) / seeds)
                        .sqrt()
            };
        let seam = ours.seam_score / reference.seam_score;
        let coherence = ours.coherence / reference.coherence;
        Self {
            input: ours.input.clone(),
            input_width: ours.input_width,
            out_width: ours.out_width,
            seam,
            coherence,
            seam_standard_error: error(
                seam,
                (ours.seam_score, ours.seam_deviation),
                (reference.seam_score, reference.seam_deviation),
            ),
            coherence_standard_error: error(
                coherence,
                (ours.coherence, ours.coherence_deviation),
                (reference.coherence, reference.coherence_deviation),
            ),
            seeds: ours.seeds,
        }
    }

    /// `ratio ± standard error` for the seam and the coherence.
    pub fn describe(&self) -> (String, String) {
        (
            format!("{:.3} ± {:.3}", self.seam, self.seam_standard_error),
            format!(
                "{:.3} ± {:.3}",
                self.coherence, self.coherence_standard_error
            ),
        )
    }
}

impl SizeReport {
    /// The rows and the quality ratios as Markdown tables.
    pub fn markdown(&self) -> String {
        let mut text = String::from(
            "| input | from | to | search | threads | seconds | peak MB | seam | coherence | radiance error |\n\
             | --- | --- | --- | --- | ---: | ---: | ---: | ---: | ---: | ---: |\n",
        );
        for row in &self.rows {
            text.push_str(&row.markdown_line());
            text.push('\n');
        }
        text.push_str(
            "\n| input | from | to | seeds | seam, fast / exhaustive | coherence, fast / exhaustive |\n\
             | --- | --- | --- | ---: | ---: | ---: |\n",
        );
        for ratio in &self.quality_ratios {
            let (seam, coherence) = ratio.describe();
            text.push_str(&format!(
                "| {} | {}x{} | {}x{} | {} | {seam} | {coherence} |\n",
                ratio.input,
                ratio.input_width,
                ratio.input_width,
                ratio.out_width,
                ratio.out_width,
                ratio.seeds,
            ));
        }
        text
    }
}

/// One case to measure.
struct Case<'a> {
    input: &'a BenchInput,
    width: u32,
    height: u32,
    search: PatchSearch,
    threads: usize,
    runs: usize,
    seeds: &'a [u64],
}

fn measure_case(case: &Case) -> Result<SizeRow> {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(case.threads)
        .build()
        .map_err(|e| crate::error::Error::parameter("thread pool", e, "a pool of threads"))?;
    let map = &case.input.map;
    let options = |seed: u64| SynthesisOptions {
        search: case.search,
        seed,
        ..SynthesisOptions::new(case.width, case.height)
    };
    release_free_memory();
    let before = resident_memory();
    reset_peak_memory();
    let (seconds, first) =
        pool.install(|| median_seconds(case.runs, || make_tileable(map, &options(case.seeds[0]))));
    let peak_bytes = peak_memory()
        .zip(before)
        .map(|(peak, before)| peak.saturating_sub(before));
    let mut syntheses = vec![first?];
    // Every other seed runs once, and its time counts too: a row of one run per seed (the
    // quality comparison's) then reports the median of all seeds, not one cold run.
    let mut times = vec![seconds];
    for &seed in &case.seeds[1..] {
        let (seed_seconds, synthesis) =
            pool.install(|| median_seconds(1, || make_tileable(map, &options(seed))));
        times.push(seed_seconds);
        syntheses.push(synthesis?);
    }
    times.sort_by(f64::total_cmp);
    let seconds = times[times.len() / 2];
    let metrics: Vec<_> = syntheses
        .iter()
        .map(|s| measure(map, s.material.first(), &s.source, 11))
        .collect();
    let mean = |value: &dyn Fn(&crate::synth::SynthesisMetrics) -> f64| {
        metrics.iter().map(value).sum::<f64>() / metrics.len() as f64
    };
    let deviation = |value: &dyn Fn(&crate::synth::SynthesisMetrics) -> f64| {
        if metrics.len() < 2 {
            return 0.0;
        }
        let average = mean(value);
        let squares: f64 = metrics.iter().map(|m| (value(m) - average).powi(2)).sum();
        (squares / (metrics.len() - 1) as f64).sqrt()
    };
    Ok(SizeRow {
        input: case.input.name.clone(),
        input_width: map.width(),
        input_height: map.height(),
        out_width: case.width,
        out_height: case.height,
        search: case.search.describe().into(),
        threads: case.threads,
        seconds,
        peak_bytes,
        seam_score: mean(&|m| m.worst_seam()),
        coherence: mean(&|m| m.coherence),
        radiance_error: mean(&|m| m.worst_radiance_error()),
        seeds: metrics.len(),
        seam_deviation: deviation(&|m| m.worst_seam()),
        coherence_deviation: deviation(&|m| m.coherence),
    })
}

/// Runs the suite: `small` are inputs of 256x256, `medium` of 512x512, `large` of 1024x1024
/// (any may be empty). Exhaustive rows run once per seed (they take minutes at 512x512).
pub fn bench_synth_sizes(
    small: &[BenchInput],
    medium: &[BenchInput],
    large: &[BenchInput],
    runs: usize,
    progress: &dyn Fn(&SizeRow),
) -> Result<SizeReport> {
    let all = rayon::current_num_threads();
    let mut rows = Vec::new();
    let mut quality_ratios = Vec::new();
    let mut push = |row: SizeRow| {
        progress(&row);
        rows.push(row);
    };
    let fast = |input, width, height, threads| Case {
        input,
        width,
        height,
        search: PatchSearch::CoarseToFine,
        threads,
        runs,
        seeds: &QUALITY_SEEDS[..1],
    };
    // The quality rule: fast against exhaustive on the same inputs and seeds.
    for (inputs, size) in [(small, 512), (medium, 512)] {
        for input in inputs {
            let compared = |search| Case {
                search,
                runs: 1,
                seeds: &QUALITY_SEEDS,
                ..fast(input, size, size, all)
            };
            let reference = measure_case(&compared(PatchSearch::Exhaustive))?;
            let ours = measure_case(&compared(PatchSearch::CoarseToFine))?;
            quality_ratios.push(QualityRatio::of(&ours, &reference));
            push(reference);
            push(ours);
        }
    }
    // Production sizes.
    for input in medium {
        for (width, height) in [(2048, 2048), (4096, 4096)] {
            push(measure_case(&fast(input, width, height, all))?);
        }
    }
    if let Some(input) = medium.first() {
        push(measure_case(&fast(input, 2048, 1024, all))?);
    }
    for input in large {
        push(measure_case(&fast(input, 4096, 4096, all))?);
    }
    // Seconds against output texels from one input: both searches, one thread and all.
    if let Some(input) = small.first() {
        for side in [128, 256, 512, 1024, 2048, 4096] {
            for threads in [1, all] {
                push(measure_case(&fast(input, side, side, threads))?);
            }
            if side <= 512 {
                push(measure_case(&Case {
                    search: PatchSearch::Exhaustive,
                    runs: 1,
                    ..fast(input, side, side, all)
                })?);
            }
        }
    }
    Ok(SizeReport {
        suite: "synth-sizes".into(),
        threads: all,
        rows,
        quality_ratios,
    })
}
