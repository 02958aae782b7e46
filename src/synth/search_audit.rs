//! How close the coarse-to-fine search comes to the exhaustive one, placement by placement
//! (DESIGN section 2's matching step). Two syntheses with different searches part ways at
//! their first different pick, so comparing their outputs' seams and coherence mixes the
//! search's loss with the seed-to-seed spread of quilting itself (3 to 12% per seed from a
//! 512x512 exemplar). The audit instead scores, at every placement of one synthesis, the
//! fast search's pick and the exhaustive search's best against the same written overlap and
//! balance: the objective both minimize, on the same canvas, with no spread between runs.

use std::sync::Mutex;

use serde::Serialize;

/// The scores of each placement, gathered while a synthesis runs (placements of one wave
/// arrive in any order; the summary sorts them, so any thread count gives the same figures).
#[derive(Debug, Default)]
pub struct SearchAudit {
    placements: Mutex<Vec<PlacementScore>>,
}

#[derive(Debug, Clone, Copy)]
struct PlacementScore {
    index: usize,
    chosen: f64,
    optimum: f64,
}

/// What the audit found over a synthesis's matched placements (the first patch, placed at
/// random, has nothing to match and is left out).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct SearchAuditSummary {
    pub placements: usize,
    /// The chosen picks' objective summed over the placements, over the exhaustive optima's
    /// sum: 1.0 when every pick is the optimum.
    pub objective_ratio: f64,
    /// Share of placements whose pick scores no worse than the exhaustive optimum.
    pub optimal_share: f64,
    /// The 95th percentile of a placement's pick over its optimum.
    pub ratio_p95: f64,
}

impl SearchAudit {
    pub(super) fn record(&self, index: usize, chosen: f64, optimum: f64) {
        // A poisoned lock means a placement panicked; its scores are still whole.
        let mut placements = self.placements.lock().unwrap_or_else(|e| e.into_inner());
        placements.push(PlacementScore {
            index,
            chosen,
            optimum,
        });
    }

    pub fn summary(&self) -> SearchAuditSummary {
        let mut placements = self
            .placements
            .lock()
            .unwrap_or_else(|e| e.into_inner())
            .clone();
        placements.sort_by_key(|p| p.index);
        summarize(&placements)
    }
}

fn summarize(placements: &[PlacementScore]) -> SearchAuditSummary {
    let count = placements.len();
    let chosen: f64 = placements.iter().map(|p| p.chosen).sum();
    let optimum: f64 = placements.iter().map(|p| p.optimum).sum();
    // The fast pick is one of the exhaustive search's candidates, so it can never score
    // below the optimum; equal scores (to rounding) are the optimum found.
    let optimal = placements
        .iter()
        .filter(|p| p.chosen <= p.optimum * (1.0 + 1e-9) + 1e-12)
        .count();
    let mut ratios: Vec<f64> = placements
        .iter()
        .map(|p| {
            if p.optimum > 0.0 {
                p.chosen / p.optimum
            } else if p.chosen > 0.0 {
                f64::INFINITY
            } else {
                1.0
            }
        })
        .collect();
    ratios.sort_by(f64::total_cmp);
    let ratio_p95 = match ratios.len() {
        0 => 1.0,
        n => ratios[((n - 1) as f64 * 0.95).round() as usize],
    };
    SearchAuditSummary {
        placements: count,
        objective_ratio: if optimum > 0.0 { chosen / optimum } else { 1.0 },
        optimal_share: if count == 0 {
            1.0
        } else {
            optimal as f64 / count as f64
        },
        ratio_p95,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_summary_weighs_every_placement() {
        let audit = SearchAudit::default();
        // Arriving out of order, as a wave's placements do.
        audit.record(2, 3.0, 2.0);
        audit.record(0, 1.0, 1.0);
        audit.record(1, 0.0, 0.0);
        let summary = audit.summary();
        assert_eq!(summary.placements, 3);
        assert!((summary.objective_ratio - 4.0 / 3.0).abs() < 1e-12);
        assert!((summary.optimal_share - 2.0 / 3.0).abs() < 1e-12);
        assert_eq!(summary.ratio_p95, 1.5);
    }

    #[test]
    fn nothing_audited_is_the_optimum() {
        let summary = SearchAudit::default().summary();
        assert_eq!(summary.placements, 0);
        assert_eq!(summary.objective_ratio, 1.0);
        assert_eq!(summary.optimal_share, 1.0);
    }
}
