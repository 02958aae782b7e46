//! Scoring a patch's candidate origins (DESIGN section 2's matching step): each candidate's
//! overlap error on every written texel plus its balance cost, by partial distance search.
//! A candidate's squared error only grows as its runs of texels are added, so once its
//! partial score passes what the choice could still take (the best so far, widened by the
//! choice's tolerance), it cannot be chosen nor drawn and its sum stops there. Candidates
//! scored to the end get exactly the score a full sum gives, so the choice, the draw among
//! near-best candidates and an audit's optimum are those of scoring every texel of every
//! candidate, on any thread count; only how much work the losers cost varies.

use std::sync::atomic::{AtomicU64, Ordering};

use rayon::prelude::*;

use super::appearance::AppearanceImage;
use super::balance::{Balance, BALANCE_WEIGHT};
use super::search::OverlapQuery;

/// What the candidates of one placement are scored against.
pub(super) struct ScoredQuery<'a> {
    pub exemplar: &'a AppearanceImage,
    /// The exemplar's mean square appearance: a squared error over it and the query's texel
    /// count is the matching term.
    pub appearance_variance: f64,
    pub query: &'a OverlapQuery,
    /// The footprint's width and height, for the balance's rectangle.
    pub footprint: (usize, usize),
    pub balance: &'a Balance,
    pub desired: &'a [f64],
}

impl ScoredQuery<'_> {
    /// The score of each of `candidates`, in their order, or infinity for one whose sum was
    /// stopped: only ever one that cannot be within `tolerance` (a share, as `draw_near_best`
    /// takes it) of the lowest score, nor below `bound` (a score some candidate is known to
    /// reach; infinity where none is). Which of those are stopped depends on the order they
    /// are scored in; the finite scores are exact.
    pub(super) fn scores(&self, candidates: &[(u32, u32)], tolerance: f64, bound: f64) -> Vec<f64> {
        let normalization = self.query.texels().max(1) as f64 * self.appearance_variance;
        let (width, height) = self.footprint;
        // Scores are never negative, and non-negative f64s order as their bits do.
        let best = AtomicU64::new(bound.max(0.0).to_bits());
        candidates
            .par_iter()
            .with_min_len(64)
            .map(|&(x, y)| {
                let lowest = f64::from_bits(best.load(Ordering::Relaxed));
                let threshold = if tolerance > 0.0 {
                    lowest + lowest * tolerance
                } else {
                    lowest
                };
                let balancing =
                    BALANCE_WEIGHT * self.balance.cost(x, y, width, height, self.desired);
                let score = |total: f32| total as f64 / normalization + balancing;
                let Some(total) = self
                    .query
                    .squared_error_unless(self.exemplar, x, y, |partial| {
                        score(partial) > threshold
                    })
                else {
                    return f64::INFINITY;
                };
                let score = score(total);
                best.fetch_min(score.to_bits(), Ordering::Relaxed);
                score
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn stopped_sums_are_never_the_ones_the_choice_could_take_and_the_rest_are_exact() {
        let exemplar = crate::synth::appearance::test_image(24, 20, 3);
        let brightness: Vec<f32> = exemplar.values.iter().step_by(3).copied().collect();
        let balance = Balance::new(&[brightness], exemplar.width, exemplar.height);
        let desired = balance.desired();
        // An 8x8 footprint's left and top 3 texels, written from a noisy copy of (5, 7).
        let mut query = OverlapQuery::new(3);
        for v in 0..8u32 {
            for u in 0..8u32 {
                if u < 3 || v < 3 {
                    let texel = exemplar.texel(5 + u, 7 + v);
                    let noisy: Vec<f32> = texel.iter().map(|t| t * 0.9 + 0.05).collect();
                    query.push(u, v, &noisy);
                }
            }
        }
        let scored = ScoredQuery {
            exemplar: &exemplar,
            appearance_variance: 0.3,
            query: &query,
            footprint: (8, 8),
            balance: &balance,
            desired: &desired,
        };
        let candidates: Vec<(u32, u32)> = (0..=12)
            .flat_map(|y| (0..=16).map(move |x| (x, y)))
            .collect();
        let full: Vec<f64> = candidates
            .iter()
            .map(|&(x, y)| {
                query.squared_error(&exemplar, x, y) as f64 / (query.texels() as f64 * 0.3)
                    + BALANCE_WEIGHT * balance.cost(x, y, 8, 8, &desired)
            })
            .collect();
        let best = full.iter().copied().fold(f64::INFINITY, f64::min);
        let mut stopped_on_one_thread = 0;
        for tolerance in [0.0, 0.05, 0.5] {
            for bound in [f64::INFINITY, full[100], best] {
                for threads in [1, 3] {
                    let scores = rayon::ThreadPoolBuilder::new()
                        .num_threads(threads)
                        .build()
                        .unwrap()
                        .install(|| scored.scores(&candidates, tolerance, bound));
                    let within = best + best * tolerance;
                    for (score, exact) in scores.iter().zip(&full) {
                        if *exact <= within {
                            assert_eq!(score.to_bits(), exact.to_bits());
                        } else {
                            assert!(*score == f64::INFINITY || score == exact);
                        }
                    }
                    if threads == 1 && tolerance == 0.0 {
                        stopped_on_one_thread += scores.iter().filter(|s| s.is_infinite()).count();
                    }
                }
            }
        }
        // The losers' sums did stop: that is the point.
        assert!(
            stopped_on_one_thread > candidates.len(),
            "{stopped_on_one_thread}"
        );
    }
}
