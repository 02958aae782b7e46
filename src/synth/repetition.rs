//! How evenly a synthesis spreads its copies over the source (DESIGN section 2: "spreads its
//! copies over the source, so no motif repeats on a grid"). Seam and coherence scores do not see
//! a wallpaper lattice; where each output texel came from does: cut the exemplar into blocks,
//! count the output texels copied from each, and compare with a uniform spread, where every
//! exemplar texel is copied output / exemplar times. A block copied 5 times as often as that is
//! a motif the eye finds repeating; a source never copied is variety the tile threw away.

use serde::Serialize;

/// The side of the blocks copies are counted in (issue 28 measures 32x32 blocks).
pub const REPETITION_BLOCK: u32 = 32;

/// Above this many times a uniform spread, a block's motif repeats where an artist sees it.
pub const REPEATED_BLOCK_WARNING: f64 = 2.5;
/// Below this share of the source used, the tile leaves much of the photograph out.
pub const SOURCE_USED_WARNING: f64 = 0.9;

/// Copies per source block relative to a uniform spread, and the share of the source used.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Repetition {
    /// The blocks' side in exemplar texels (smaller where the exemplar is).
    pub block: u32,
    /// The most copied block's copies over a uniform spread's (1: even).
    pub worst_block: f64,
    /// The 95th percentile of the blocks' ratio.
    pub p95_block: f64,
    /// The share of the exemplar's texels copied at least once, 0 to 1.
    pub source_used: f64,
}

impl Repetition {
    /// Measures `source` (output texel -> exemplar texel index, as [`super::Synthesis`] holds
    /// it) over an exemplar of `width` x `height` texels.
    pub fn of(source: &[u32], width: u32, height: u32) -> Self {
        let texels = (width as usize * height as usize).max(1);
        let mut used = vec![false; texels];
        let block = REPETITION_BLOCK.min(width).min(height).max(1);
        let (across, down) = (width.div_ceil(block), height.div_ceil(block));
        let mut copies = vec![0u64; (across * down) as usize];
        for &index in source {
            let index = index as usize;
            if index >= texels {
                continue;
            }
            used[index] = true;
            let (x, y) = (index as u32 % width, index as u32 / width);
            copies[((y / block) * across + x / block) as usize] += 1;
        }
        // A uniform spread copies each exemplar texel output / exemplar times; a block's share
        // is its area's (edge blocks are smaller).
        let per_texel = source.len() as f64 / texels as f64;
        let mut ratios: Vec<f64> = copies
            .iter()
            .enumerate()
            .map(|(index, &count)| {
                let (bx, by) = (index as u32 % across, index as u32 / across);
                let area = (block.min(width - bx * block) * block.min(height - by * block)) as f64;
                count as f64 / (area * per_texel).max(f64::MIN_POSITIVE)
            })
            .collect();
        ratios.sort_by(f64::total_cmp);
        let at = |q: f64| ratios[((ratios.len() - 1) as f64 * q).round() as usize];
        Self {
            block,
            worst_block: at(1.0),
            p95_block: at(0.95),
            source_used: used.iter().filter(|&&u| u).count() as f64 / texels as f64,
        }
    }

    /// Whether the tile repeats a motif or leaves much of the source out, by the warnings'
    /// thresholds.
    pub fn repeats(&self) -> bool {
        self.worst_block > REPEATED_BLOCK_WARNING || self.source_used < SOURCE_USED_WARNING
    }

    /// One line for a person.
    pub fn describe(&self) -> String {
        format!(
            "the most copied {b}x{b} block of the source is copied {:.1} times as often as a \
             uniform spread would (95th percentile {:.1}), and {:.0}% of the source is used",
            self.worst_block,
            self.p95_block,
            self.source_used * 100.0,
            b = self.block
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_straight_copy_is_even_and_uses_everything() {
        let source: Vec<u32> = (0..64 * 64).collect();
        let even = Repetition::of(&source, 64, 64);
        assert_eq!(even.block, 32);
        assert!((even.worst_block - 1.0).abs() < 1e-12, "{even:?}");
        assert!((even.source_used - 1.0).abs() < 1e-12);
        assert!(!even.repeats());
    }

    #[test]
    fn one_block_copied_everywhere_is_caught() {
        // A 64x64 output that copies the exemplar's top-left 32x32 block four times.
        let source: Vec<u32> = (0..64u32 * 64)
            .map(|i| {
                let (x, y) = (i % 64 % 32, i / 64 % 32);
                y * 64 + x
            })
            .collect();
        let lattice = Repetition::of(&source, 64, 64);
        assert!((lattice.worst_block - 4.0).abs() < 1e-12, "{lattice:?}");
        assert!((lattice.source_used - 0.25).abs() < 1e-12);
        assert!(lattice.repeats());
    }

    #[test]
    fn odd_and_tiny_exemplars_stay_finite() {
        for (width, height) in [(1, 1), (3, 40), (33, 17)] {
            let texels = width * height;
            let source: Vec<u32> = (0..500).map(|i| i % texels).collect();
            let measured = Repetition::of(&source, width, height);
            assert!(measured.worst_block.is_finite() && measured.worst_block >= 1.0);
            assert!((0.0..=1.0).contains(&measured.source_used));
        }
        let empty = Repetition::of(&[], 8, 8);
        assert_eq!(empty.source_used, 0.0);
        assert!(empty.worst_block.is_finite());
    }
}
