//! How often each exemplar texel has been copied so far (issue 28; the occurrence map of Kaspar
//! et al. 2015, "Self tuning texture optimization"): a patch's cost grows with how much more
//! than a uniform spread its source rectangle has already been copied. Without it every
//! placement takes the single best match, the same regions win again and again, and the tile
//! shows a lattice of one motif. The counts change only between waves of placements (the
//! patches of one wave are chosen in parallel against the same state), so any thread count
//! chooses the same.

/// Weight of the occurrence cost against the overlap match and the brightness balance (all
/// normalized to about 1 for a poor match). Measured on realrti-item1 and -item4 and the weave
/// and leather samples, 256 -> 512, seeds 1 to 3 (docs/tiling.md's repetition figures): at 0.5 the
/// door's worst block is still 2.7 times a uniform spread; at 1 every worst block is within 2.1
/// times with 84 to 90% of the source used; at 2 within 2.1 times with 86 to 91%, the seams a
/// few percent above none's (the seeds' own spread), so 2.
pub(super) const OCCURRENCE_WEIGHT: f64 = 2.0;

/// Copies per exemplar texel, and a summed-area table of them rebuilt after every wave.
pub(super) struct Occurrence {
    width: usize,
    height: usize,
    counts: Vec<u32>,
    /// (width + 1) x (height + 1), as of the last [`Occurrence::end_wave`].
    sums: Vec<f64>,
    /// The copies the table holds, over the exemplar's texels: a uniform spread's per texel.
    uniform: f64,
}

impl Occurrence {
    pub(super) fn new(width: u32, height: u32) -> Self {
        let (width, height) = (width as usize, height as usize);
        Self {
            width,
            height,
            counts: vec![0; width * height],
            sums: vec![0.0; (width + 1) * (height + 1)],
            uniform: 0.0,
        }
    }

    /// Exemplar texel `from` is copied into an output texel that held `previous`.
    pub(super) fn write(&mut self, previous: Option<usize>, from: usize) {
        if let Some(previous) = previous {
            self.counts[previous] = self.counts[previous].saturating_sub(1);
        }
        self.counts[from] += 1;
    }

    /// Makes the copies written so far the ones the next wave's choices see.
    pub(super) fn end_wave(&mut self) {
        let stride = self.width + 1;
        let mut total = 0u64;
        for y in 0..self.height {
            let mut row = 0.0;
            for x in 0..self.width {
                let count = self.counts[y * self.width + x];
                total += count as u64;
                row += count as f64;
                self.sums[(y + 1) * stride + x + 1] = self.sums[y * stride + x + 1] + row;
            }
        }
        self.uniform = total as f64 / (self.width * self.height).max(1) as f64;
    }

    /// The w x h rectangle at (x, y)'s mean copies over a uniform spread's (0 before anything
    /// is written; 1 for an even spread), times [`OCCURRENCE_WEIGHT`].
    pub(super) fn cost(&self, x: u32, y: u32, w: usize, h: usize) -> f64 {
        if self.uniform <= 0.0 {
            return 0.0;
        }
        let stride = self.width + 1;
        let (x0, y0) = (x as usize, y as usize);
        let (x1, y1) = ((x0 + w).min(self.width), (y0 + h).min(self.height));
        let sum = self.sums[y1 * stride + x1] + self.sums[y0 * stride + x0]
            - self.sums[y0 * stride + x1]
            - self.sums[y1 * stride + x0];
        let area = ((x1 - x0) * (y1 - y0)).max(1) as f64;
        OCCURRENCE_WEIGHT * sum / area / self.uniform
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_copied_region_costs_more_than_an_unused_one_after_the_wave() {
        let mut occurrence = Occurrence::new(8, 8);
        assert_eq!(occurrence.cost(0, 0, 4, 4), 0.0);
        for y in 0..4 {
            for x in 0..4 {
                occurrence.write(None, y * 8 + x);
            }
        }
        // Not seen until the wave ends.
        assert_eq!(occurrence.cost(0, 0, 4, 4), 0.0);
        occurrence.end_wave();
        let used = occurrence.cost(0, 0, 4, 4);
        let unused = occurrence.cost(4, 4, 4, 4);
        // 16 copies over 64 texels: the used quarter holds 4 times the uniform share.
        assert!((used - 4.0 * OCCURRENCE_WEIGHT).abs() < 1e-12, "{used}");
        assert_eq!(unused, 0.0);
        // Overwriting moves the copy.
        occurrence.write(Some(0), 63);
        occurrence.end_wave();
        assert!(occurrence.cost(0, 0, 4, 4) < used);
    }
}
