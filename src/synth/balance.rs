//! The brightness balance of the quilting: while patches are chosen, the output's mean
//! brightness in every lit slice is kept near the exemplar's, so the slices' average radiances
//! stay on Eq. 1's line (a non-stationary exemplar otherwise drifts by 15% or more).

/// Weight of the brightness balance against the overlap match (both normalized by their
/// variances): without it, a non-stationary exemplar's brighter or darker parts can win most
/// patches and move the slices' average radiance by 15% or more.
pub(super) const BALANCE_WEIGHT: f64 = 1.0;
/// How strongly a new patch is asked to make up for the output's running brightness error.
const BALANCE_GAIN: f64 = 8.0;

/// Keeps the output's mean brightness in every lit slice near the exemplar's while patches are
/// chosen.
pub(super) struct Balance {
    /// A summed-area table of luminance, (width + 1) x (height + 1), the lit slices interleaved
    /// per entry so a rectangle's four corners are four reads, whatever the slice count.
    sums: Vec<f64>,
    slices: usize,
    stride: usize,
    targets: Vec<f64>,
    /// 1 / variance per lit slice: what normalizes the cost.
    inverse_variances: Vec<f64>,
    /// The lit slices' luminance texel by texel (`brightness[s][texel]` at `texel * slices +
    /// s`), so that a written texel's slices are one read, not one per slice (a material of 4
    /// sectors of 8 slices has 28 lit slices).
    by_texel: Vec<f32>,
    written_sums: Vec<f64>,
    written_count: f64,
    /// How often each exemplar texel has been copied: the cost that spreads the copies.
    occurrence: super::occurrence::Occurrence,
}

impl Balance {
    /// `brightness[s][texel]`: the luminance of lit slice s.
    pub(super) fn new(brightness: &[Vec<f32>], width: u32, height: u32) -> Self {
        let (w, h) = (width as usize, height as usize);
        let slices = brightness.len();
        let stride = w + 1;
        let count = (w * h) as f64;
        let mut sums = vec![0.0f64; stride * (h + 1) * slices];
        let mut targets = Vec::new();
        let mut inverse_variances = Vec::new();
        for (s, slice) in brightness.iter().enumerate() {
            for y in 0..h {
                let mut row = 0.0;
                for x in 0..w {
                    row += slice[y * w + x] as f64;
                    sums[((y + 1) * stride + x + 1) * slices + s] =
                        sums[(y * stride + x + 1) * slices + s] + row;
                }
            }
            let target = sums[(h * stride + w) * slices + s] / count;
            let variance = slice
                .iter()
                .map(|&b| (b as f64 - target).powi(2))
                .sum::<f64>()
                / count;
            targets.push(target);
            inverse_variances.push(1.0 / variance.max(1e-30));
        }
        let mut by_texel = Vec::with_capacity(w * h * slices);
        for texel in 0..w * h {
            by_texel.extend(brightness.iter().map(|slice| slice[texel]));
        }
        Self {
            by_texel,
            written_sums: vec![0.0; slices],
            sums,
            slices,
            stride,
            targets,
            inverse_variances,
            written_count: 0.0,
            occurrence: super::occurrence::Occurrence::new(width, height),
        }
    }

    /// The mean a new patch should have now in every lit slice: the target, pushed against the
    /// output's running error so that the running mean returns to the target.
    pub(super) fn desired(&self) -> Vec<f64> {
        (0..self.slices)
            .map(|s| {
                let running = if self.written_count > 0.0 {
                    self.written_sums[s] / self.written_count
                } else {
                    self.targets[s]
                };
                self.targets[s] - BALANCE_GAIN * (running - self.targets[s])
            })
            .collect()
    }

    /// Slice s's mean brightness over the w x h rectangle at (x, y), for every s.
    fn rectangle_mean(&self, x: u32, y: u32, w: usize, h: usize) -> impl Iterator<Item = f64> + '_ {
        let (x0, y0) = (x as usize, y as usize);
        let (x1, y1) = (x0 + w, y0 + h);
        let n = self.slices;
        let corner = |cx: usize, cy: usize| &self.sums[(cy * self.stride + cx) * n..][..n];
        let (a, b, c, d) = (
            corner(x1, y1),
            corner(x0, y0),
            corner(x1, y0),
            corner(x0, y1),
        );
        let area = 1.0 / (w * h) as f64;
        (0..n).map(move |s| (a[s] + b[s] - c[s] - d[s]) * area)
    }

    /// Every lit slice's mean brightness over the w x h rectangle at (x, y).
    pub(super) fn rectangle_means(&self, x: u32, y: u32, w: usize, h: usize) -> Vec<f32> {
        self.rectangle_mean(x, y, w, h).map(|m| m as f32).collect()
    }

    /// How far a patch with per-slice means `means` is from `desired`, averaged over the lit
    /// slices and normalized by the exemplar's variance.
    pub(super) fn cost_of_means(&self, means: impl Iterator<Item = f64>, desired: &[f64]) -> f64 {
        let total: f64 = means
            .zip(desired)
            .zip(&self.inverse_variances)
            .map(|((mean, desired), inverse)| (mean - desired).powi(2) * inverse)
            .sum();
        total / self.slices.max(1) as f64
    }

    /// How far a patch at (x, y) of w x h is from [`desired`](Self::desired).
    /// With the cost of copying its source again ([`Self::occurrence_cost`]).
    pub(super) fn cost(&self, x: u32, y: u32, w: usize, h: usize, desired: &[f64]) -> f64 {
        self.cost_of_means(self.rectangle_mean(x, y, w, h), desired)
            + self.occurrence_cost(x, y, w, h)
    }

    /// How much more than a uniform spread the w x h rectangle at (x, y) has been copied, as
    /// a cost (see `occurrence.rs`).
    pub(super) fn occurrence_cost(&self, x: u32, y: u32, w: usize, h: usize) -> f64 {
        self.occurrence.cost(x, y, w, h)
    }

    /// Makes the copies written in this wave the next wave's (the brightness sums are seen
    /// at once: each wave's choices read [`Self::desired`] before any of them writes).
    pub(super) fn end_wave(&mut self) {
        self.occurrence.end_wave();
    }

    /// Texel `from` of the exemplar replaces `previous` (None: an empty texel) in the output.
    pub(super) fn write(&mut self, previous: Option<usize>, from: usize) {
        self.occurrence.write(previous, from);
        let n = self.slices;
        match previous {
            None => self.written_count += 1.0,
            Some(previous) => {
                let old = &self.by_texel[previous * n..][..n];
                for (sum, &value) in self.written_sums.iter_mut().zip(old) {
                    *sum -= value as f64;
                }
            }
        }
        let new = &self.by_texel[from * n..][..n];
        for (sum, &value) in self.written_sums.iter_mut().zip(new) {
            *sum += value as f64;
        }
    }
}
