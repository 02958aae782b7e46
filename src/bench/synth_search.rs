//! `shadingmap bench synth-search`: how close the coarse-to-fine patch search comes to the
//! exhaustive one (DESIGN section 2, the matching step), measured placement by placement with
//! the [`SearchAudit`](crate::synth::SearchAudit), against what each search breadth costs.
//! Comparing two syntheses' seams and coherence mixes the search's loss with quilting's own
//! seed-to-seed spread; the audit scores both searches on the same canvas instead.

use serde::Serialize;

use super::{median_seconds, BenchInput};
use crate::error::Result;
use crate::synth::{
    audit_search, plan_synthesis_with_breadth, SearchAuditSummary, SearchBreadth, SynthesisOptions,
};

/// Seeds of the audit: each placement's pick is scored against the optimum on the same
/// canvas, so there is no spread to average away; three seeds show the figures hold across
/// outputs.
pub const AUDIT_SEEDS: [u64; 3] = [1, 2, 3];

/// The breadths swept (kept per block level, refined at the last), the default first, then
/// the default before the audit (64 / 16) and wider ones. Each costs an audit per input and
/// seed (an exhaustive synthesis's time) and two timed syntheses per input.
pub const SWEPT_BREADTHS: [(usize, usize); 4] = [(128, 16), (64, 16), (128, 32), (128, 64)];

/// The output side of the audited syntheses.
pub const AUDITED_SIDE: u32 = 512;

/// One input's search audit at one breadth.
#[derive(Debug, Clone, Serialize)]
pub struct AuditRow {
    pub input: String,
    pub input_width: u32,
    pub out_width: u32,
    pub breadth: SearchBreadth,
    pub seeds: usize,
    /// Placements audited, over all seeds.
    pub placements: usize,
    /// The picks' objective summed over the optima's, the mean over the seeds.
    pub objective_ratio: f64,
    /// The largest of the seeds' objective ratios.
    pub worst_objective_ratio: f64,
    /// Share of placements whose pick is the exhaustive optimum, the mean over the seeds.
    pub optimal_share: f64,
    /// The 95th percentile of a placement's pick over its optimum, the mean over the seeds.
    pub ratio_p95: f64,
    /// Seconds of a synthesis at this breadth to 512x512 and to 4096x4096 (median of the
    /// bench's runs, seed 1).
    pub seconds_512: f64,
    pub seconds_4096: f64,
}

impl AuditRow {
    pub fn console_line(&self) -> String {
        format!(
            "{} {}x{} to {}: breadth {} / {}: objective {:.4} (worst seed {:.4}), optimum at \
             {:.1}% of {} placements, p95 {:.3}; {:.3} s to 512, {:.2} s to 4096",
            self.input,
            self.input_width,
            self.input_width,
            self.out_width,
            self.breadth.kept_per_level,
            self.breadth.refined,
            self.objective_ratio,
            self.worst_objective_ratio,
            self.optimal_share * 100.0,
            self.placements,
            self.ratio_p95,
            self.seconds_512,
            self.seconds_4096,
        )
    }

    fn markdown_line(&self) -> String {
        format!(
            "| {} | {}x{} | {} / {} | {:.4} | {:.4} | {:.1}% | {:.3} | {:.3} | {:.2} |",
            self.input,
            self.input_width,
            self.input_width,
            self.breadth.kept_per_level,
            self.breadth.refined,
            self.objective_ratio,
            self.worst_objective_ratio,
            self.optimal_share * 100.0,
            self.ratio_p95,
            self.seconds_512,
            self.seconds_4096,
        )
    }
}

/// The report, as `--json` writes it.
#[derive(Debug, Clone, Serialize)]
pub struct SearchReport {
    pub suite: String,
    pub threads: usize,
    pub seeds: Vec<u64>,
    pub rows: Vec<AuditRow>,
}

impl SearchReport {
    pub fn markdown(&self) -> String {
        let mut text = String::from(
            "| input | from | breadth | objective, fast / optimum | worst seed | optimum found | \
             p95 placement | seconds to 512 | seconds to 4096 |\n\
             | --- | --- | --- | ---: | ---: | ---: | ---: | ---: | ---: |\n",
        );
        for row in &self.rows {
            text.push_str(&row.markdown_line());
            text.push('\n');
        }
        text
    }
}

/// Audits `input` at `breadth` over [`AUDIT_SEEDS`] and times the breadth.
fn audit_row(input: &BenchInput, breadth: SearchBreadth, runs: usize) -> Result<AuditRow> {
    let summaries = AUDIT_SEEDS
        .iter()
        .map(|&seed| {
            let options = SynthesisOptions {
                seed,
                ..SynthesisOptions::new(AUDITED_SIDE, AUDITED_SIDE)
            };
            audit_search(&input.map, &options, breadth).map(|(_, summary)| summary)
        })
        .collect::<Result<Vec<_>>>()?;
    let mean = |value: &dyn Fn(&SearchAuditSummary) -> f64| {
        summaries.iter().map(value).sum::<f64>() / summaries.len() as f64
    };
    let timed = |side: u32| -> Result<f64> {
        let (seconds, plan) = median_seconds(runs, || {
            plan_synthesis_with_breadth(
                &input.map,
                &SynthesisOptions::new(side, side),
                breadth,
                None,
            )
        });
        plan.map(|_| seconds)
    };
    Ok(AuditRow {
        input: input.name.clone(),
        input_width: input.map.width(),
        out_width: AUDITED_SIDE,
        breadth,
        seeds: summaries.len(),
        placements: summaries.iter().map(|s| s.placements).sum(),
        objective_ratio: mean(&|s| s.objective_ratio),
        worst_objective_ratio: summaries
            .iter()
            .map(|s| s.objective_ratio)
            .fold(1.0, f64::max),
        optimal_share: mean(&|s| s.optimal_share),
        ratio_p95: mean(&|s| s.ratio_p95),
        seconds_512: timed(512)?,
        seconds_4096: timed(4096)?,
    })
}

/// Runs the suite: the default breadth on the `small` inputs (256x256), every breadth of
/// [`SWEPT_BREADTHS`] on the `medium` ones (512x512), where the search has the most to miss.
pub fn bench_synth_search(
    small: &[BenchInput],
    medium: &[BenchInput],
    runs: usize,
    progress: &dyn Fn(&AuditRow),
) -> Result<SearchReport> {
    let mut rows = Vec::new();
    let cases = small
        .iter()
        .map(|input| (input, &SWEPT_BREADTHS[..1]))
        .chain(medium.iter().map(|input| (input, &SWEPT_BREADTHS[..])));
    for (input, breadths) in cases {
        for &(kept_per_level, refined) in breadths {
            let breadth = SearchBreadth {
                kept_per_level,
                refined,
            };
            let row = audit_row(input, breadth, runs)?;
            progress(&row);
            rows.push(row);
        }
    }
    Ok(SearchReport {
        suite: "synth-search".into(),
        threads: rayon::current_num_threads(),
        seeds: AUDIT_SEEDS.to_vec(),
        rows,
    })
}
