//! The choice among a patch's candidates (Efros and Freeman 2001, section 2.1: a block is drawn
//! at random among those within a tolerance of the best match, not the best itself). Taking the
//! single best makes the same source region win wherever the overlap looks alike; the
//! occurrence cost (`occurrence.rs`) penalizes regions copied often, and this draw, where asked
//! for, breaks the ties that remain. The draw uses the placement's own seeded
//! generator over the candidates in their fixed order, so any thread count draws the same.

use rand::Rng;
use rand_chacha::ChaCha8Rng;

/// The default of [`super::SynthesisOptions::choice_tolerance`]: the best match, no draw.
/// Measured 256 -> 512, seeds 1 to 3, on the shared captures and both samples (docs/tiling.md):
/// drawing within 3% of the best moves the share of the source used by -2 to +4 points and each
/// input's worst seam by -4 to +5%, but it breaks the threads of the regular weave where a
/// shifted near-best patch lands off its period (at 10%, a slice's mean radiance on realrti-item1
/// strays past 2%). So the draw is an option (`synth --tolerance`) for irregular materials.
pub(super) const DEFAULT_CHOICE_TOLERANCE: f64 = 0.0;

/// The lowest of `scores`, and the index of the candidate taken: drawn uniformly with `rng`
/// among those within `tolerance` (a share of the lowest) of the lowest, or, without a
/// generator or with a tolerance of 0, the first lowest. `None` for no finite score.
pub(super) fn draw_near_best(
    scores: &[f64],
    tolerance: f64,
    rng: Option<&mut ChaCha8Rng>,
) -> Option<(f64, usize)> {
    let (first_best, best) = scores
        .iter()
        .copied()
        .enumerate()
        .filter(|(_, score)| score.is_finite())
        .min_by(|a, b| a.1.total_cmp(&b.1).then(a.0.cmp(&b.0)))?;
    let Some(rng) = rng.filter(|_| tolerance > 0.0) else {
        return Some((best, first_best));
    };
    // Scores are non-negative; a best of 0 draws among the ties at 0.
    let within = best + best.abs() * tolerance;
    let near: Vec<usize> = scores
        .iter()
        .enumerate()
        .filter(|(_, &score)| score <= within)
        .map(|(i, _)| i)
        .collect();
    Some((best, near[rng.random_range(0..near.len())]))
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;

    #[test]
    fn without_a_generator_the_first_best_is_taken() {
        assert_eq!(
            draw_near_best(&[3.0, 1.0, 1.0, 2.0], 0.5, None),
            Some((1.0, 1))
        );
        assert_eq!(draw_near_best(&[], 0.5, None), None);
        assert_eq!(draw_near_best(&[f64::NAN, f64::INFINITY], 0.5, None), None);
    }

    #[test]
    fn only_candidates_within_the_tolerance_are_drawn_and_each_of_them_is() {
        let scores = [2.0, 1.0, 1.02, f64::NAN, 1.04, 1.025, 5.0];
        let mut drawn = [0usize; 7];
        let mut rng = ChaCha8Rng::seed_from_u64(7);
        for _ in 0..3000 {
            let (best, index) = draw_near_best(&scores, 0.03, Some(&mut rng)).unwrap();
            assert_eq!(best, 1.0);
            drawn[index] += 1;
        }
        // Within 3% of the best: 1.0, 1.02 and 1.025; 1.04, 2, 5 and NaN never are.
        assert_eq!(drawn[0] + drawn[3] + drawn[4] + drawn[6], 0, "{drawn:?}");
        for index in [1, 2, 5] {
            assert!((800..1200).contains(&drawn[index]), "{drawn:?}");
        }
    }

    #[test]
    fn a_perfect_match_draws_among_its_ties_only() {
        let mut rng = ChaCha8Rng::seed_from_u64(1);
        for _ in 0..100 {
            let (_, index) =
                draw_near_best(&[0.5, 0.0, 1e-300, 0.0], 0.03, Some(&mut rng)).unwrap();
            assert!(index == 1 || index == 3, "{index}");
        }
    }

    #[test]
    fn a_tolerance_of_zero_takes_the_first_best_match() {
        let mut rng = ChaCha8Rng::seed_from_u64(2);
        for _ in 0..100 {
            let drawn = draw_near_best(&[1.0, 1.0 + 1e-9, 1.0], 0.0, Some(&mut rng));
            assert_eq!(drawn, Some((1.0, 0)));
        }
    }

    #[test]
    fn the_same_seed_draws_the_same() {
        let scores: Vec<f64> = (0..50).map(|i| 1.0 + (i % 7) as f64 * 0.01).collect();
        let draw = |seed| draw_near_best(&scores, 0.03, Some(&mut ChaCha8Rng::seed_from_u64(seed)));
        assert_eq!(draw(3), draw(3));
    }
}
