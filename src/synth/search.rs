//! How each patch's origin is found (the matching step of image quilting, DESIGN section 2):
//! the error of a candidate is the squared appearance distance over what is already written
//! under the patch's footprint. Scoring every exemplar position on every overlap texel is the
//! reference; it costs output patches times input positions times overlap texels, which at
//! 4096x4096 from a 512x512 exemplar is hours. The default searches coarse to fine instead:
//! block means of the overlap against block means of the exemplar on the block grid of
//! origins, then the best few searched again with blocks half the side around them, down to
//! every origin around the best `REFINED`, scored texel by texel. Blocks grow with the input
//! (up to `COARSE_CANDIDATES` origins on their grid), so the cost per patch grows far slower
//! than the input.

use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use super::appearance::AppearanceImage;

/// Most origins on the grid of the coarsest blocks before the blocks grow (while the overlap
/// keeps two across): a 256x256 exemplar has 2,401 origins on its 4x4 grid, a 512x512 one
/// 3,249 on its 8x8 grid. Past that the coarsest level grows with the input, at a few
/// operations per origin and block.
pub(super) const COARSE_CANDIDATES: usize = 4_096;
/// Best candidates of a block level searched again at the next, with blocks half the side.
/// With 64 the search audit (`bench synth-search`) found the leather's picks 2.3% above the
/// exhaustive optima from 512x512 to 320x320 (the rule allows 2%): the optimum had dropped
/// out at a block level; 128 finds it there, for about a quarter more time at 4096x4096.
pub(super) const KEPT_PER_LEVEL: usize = 128;
/// Best candidates of the last block level searched again texel by texel.
pub(super) const REFINED: usize = 16;

/// How widely the coarse-to-fine search looks: the candidates each block level keeps for the
/// next, and those of the last level searched texel by texel around them. The defaults are
/// `KEPT_PER_LEVEL` and `REFINED`; the bench sweeps others (speed against the
/// [`SearchAudit`](super::SearchAudit)'s objective ratio).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub struct SearchBreadth {
    pub kept_per_level: usize,
    pub refined: usize,
}

impl Default for SearchBreadth {
    fn default() -> Self {
        Self {
            kept_per_level: KEPT_PER_LEVEL,
            refined: REFINED,
        }
    }
}

/// How a patch's origin is searched.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
#[cfg_attr(feature = "cli", derive(clap::ValueEnum))]
pub enum PatchSearch {
    /// Every allowed origin, scored on every overlap texel: the reference, slow on big jobs.
    Exhaustive,
    /// Block means of the overlap matched on the block grid of origins, the best searched
    /// again with blocks half the side, the last level's best `REFINED` texel by texel
    /// around them. Overlaps under 8 texels, whose blocks would be single texels, are
    /// searched exhaustively.
    #[default]
    CoarseToFine,
}

impl PatchSearch {
    pub fn describe(self) -> &'static str {
        match self {
            PatchSearch::Exhaustive => "exhaustive",
            PatchSearch::CoarseToFine => "coarse to fine",
        }
    }
}

/// The side of the blocks of the coarse search for an overlap: about a quarter of the overlap
/// (a power of two, at most 4), so the overlap strips keep a few blocks across.
pub(super) fn block_side(overlap: u32) -> u32 {
    match overlap {
        0..=7 => 1,
        8..=15 => 2,
        _ => 4,
    }
}

/// One row run of written texels: `len` texels from (u, v) of the footprint, whose values
/// start at `start` in the query.
#[derive(Debug, Clone, Copy)]
struct Run {
    u: u32,
    v: u32,
    len: u32,
    start: usize,
}

/// What a candidate is scored against: texels of the footprint (or blocks, at the coarse
/// level) with their appearance, kept as row runs so that a candidate's texels are read as
/// contiguous slices of the exemplar.
#[derive(Debug, Clone)]
pub(super) struct OverlapQuery {
    runs: Vec<Run>,
    values: Vec<f32>,
    dimensions: usize,
    texels: usize,
}

impl OverlapQuery {
    pub(super) fn new(dimensions: usize) -> Self {
        Self {
            runs: Vec::new(),
            values: Vec::new(),
            dimensions,
            texels: 0,
        }
    }

    /// Adds texel (u, v) with its appearance; texels must come row by row, left to right.
    pub(super) fn push(&mut self, u: u32, v: u32, value: &[f32]) {
        match self.runs.last_mut() {
            Some(run) if run.v == v && run.u + run.len == u => run.len += 1,
            _ => self.runs.push(Run {
                u,
                v,
                len: 1,
                start: self.values.len(),
            }),
        }
        self.values.extend_from_slice(&value[..self.dimensions]);
        self.texels += 1;
    }

    pub(super) fn texels(&self) -> usize {
        self.texels
    }

    /// The sum of squared appearance differences between the query and `image` placed with
    /// the footprint's (0, 0) at (x, y).
    pub(super) fn squared_error(&self, image: &AppearanceImage, x: u32, y: u32) -> f32 {
        self.squared_error_unless(image, x, y, |_| false)
            .expect("a sum never stopped")
    }

    /// [`Self::squared_error`], or None as soon as the sum so far makes `over` true (checked
    /// after each run of texels). The sum only grows, so a stopped one would have ended over
    /// too (for any `over` that holds for every value above one that makes it hold); one that
    /// is not stopped is exactly the full sum.
    pub(super) fn squared_error_unless(
        &self,
        image: &AppearanceImage,
        x: u32,
        y: u32,
        over: impl Fn(f32) -> bool,
    ) -> Option<f32> {
        let width = image.width as usize;
        let dims = self.dimensions;
        let mut total = 0.0f32;
        for run in &self.runs {
            let start = ((y + run.v) as usize * width + (x + run.u) as usize) * dims;
            let count = run.len as usize * dims;
            total += squared_distance(
                &image.values[start..start + count],
                &self.values[run.start..run.start + count],
            );
            if over(total) {
                return None;
            }
        }
        Some(total)
    }

    /// The squared error at every placement of a grid, `across` x `down` from (0, 0),
    /// row-major: each query texel adds its differences to whole rows of placements at once,
    /// so the work runs along contiguous memory whatever the query's shape.
    pub(super) fn error_image(&self, planes: &PlanarImage, across: usize, down: usize) -> Vec<f32> {
        let dims = self.dimensions;
        let width = planes.width;
        let mut errors = vec![0.0f32; across * down];
        errors
            .par_chunks_mut(across)
            .with_min_len(8)
            .enumerate()
            .for_each(|(y, out)| {
                for run in &self.runs {
                    for k in 0..run.len as usize {
                        let (u, v) = (run.u as usize + k, run.v as usize);
                        let query = &self.values[run.start + k * dims..][..dims];
                        for (plane, &q) in planes.planes.iter().zip(query) {
                            let row = &plane[(y + v) * width + u..][..across];
                            for (e, &t) in out.iter_mut().zip(row) {
                                *e += (t - q) * (t - q);
                            }
                        }
                    }
                }
            });
        errors
    }

    /// The query at blocks of `side` x `side` texels: the mean of every block of the
    /// `width` x `height` footprint whose texels are all in the query.
    pub(super) fn block_means(&self, side: u32, width: usize, height: usize) -> OverlapQuery {
        let dims = self.dimensions;
        let side_usize = side as usize;
        let (blocks_across, blocks_down) = (width / side_usize, height / side_usize);
        let mut sums = vec![0.0f32; blocks_across * blocks_down * dims];
        let mut counts = vec![0usize; blocks_across * blocks_down];
        for run in &self.runs {
            let bv = run.v as usize / side_usize;
            if bv >= blocks_down {
                continue;
            }
            for k in 0..run.len as usize {
                let bu = (run.u as usize + k) / side_usize;
                if bu >= blocks_across {
                    continue;
                }
                let block = bv * blocks_across + bu;
                counts[block] += 1;
                let value = &self.values[run.start + k * dims..run.start + (k + 1) * dims];
                for (sum, v) in sums[block * dims..(block + 1) * dims].iter_mut().zip(value) {
                    *sum += v;
                }
            }
        }
        let full = side_usize * side_usize;
        let mut query = OverlapQuery::new(dims);
        let mut mean = vec![0.0f32; dims];
        for bv in 0..blocks_down {
            for bu in 0..blocks_across {
                let block = bv * blocks_across + bu;
                if counts[block] == full {
                    for (m, s) in mean.iter_mut().zip(&sums[block * dims..(block + 1) * dims]) {
                        *m = s / full as f32;
                    }
                    query.push(bu as u32, bv as u32, &mean);
                }
            }
        }
        query
    }
}

/// The exemplar's appearance at blocks of `side` x `side` texels (their means), the blocks
/// starting at multiples of `side`.
pub(super) fn block_mean_image(exemplar: &AppearanceImage, side: u32) -> AppearanceImage {
    let dims = exemplar.dimensions;
    let (width, height) = (exemplar.width / side, exemplar.height / side);
    let mut values = vec![0.0f32; width as usize * height as usize * dims];
    let scale = 1.0 / (side * side) as f32;
    for by in 0..height {
        for bx in 0..width {
            let out = (by as usize * width as usize + bx as usize) * dims;
            for y in by * side..(by + 1) * side {
                for x in bx * side..(bx + 1) * side {
                    for (o, v) in values[out..out + dims].iter_mut().zip(exemplar.texel(x, y)) {
                        *o += v * scale;
                    }
                }
            }
        }
    }
    AppearanceImage {
        width,
        height,
        dimensions: dims,
        values,
    }
}

/// An appearance image stored a plane per dimension, for [`OverlapQuery::error_image`].
pub(super) struct PlanarImage {
    pub width: usize,
    pub planes: Vec<Vec<f32>>,
}

impl PlanarImage {
    pub(super) fn new(image: &AppearanceImage) -> Self {
        let dims = image.dimensions;
        Self {
            width: image.width as usize,
            planes: (0..dims)
                .map(|d| image.values.iter().skip(d).step_by(dims).copied().collect())
                .collect(),
        }
    }
}

/// The mean squared appearance vector of an image: what normalizes its overlap errors.
pub(super) fn mean_square(image: &AppearanceImage) -> f64 {
    let texels = (image.values.len() / image.dimensions.max(1)).max(1);
    (image
        .values
        .iter()
        .map(|&v| (v as f64) * (v as f64))
        .sum::<f64>()
        / texels as f64)
        .max(1e-30)
}

/// Sum of squared differences, accumulated in eight lanes so the compiler vectorizes it (the
/// order is fixed, so the result is the same on every run and thread count).
fn squared_distance(a: &[f32], b: &[f32]) -> f32 {
    let mut lanes = [0.0f32; 8];
    let mut chunks_a = a.chunks_exact(8);
    let mut chunks_b = b.chunks_exact(8);
    for (x, y) in (&mut chunks_a).zip(&mut chunks_b) {
        for i in 0..8 {
            let d = x[i] - y[i];
            lanes[i] += d * d;
        }
    }
    let mut total = lanes.iter().sum::<f32>();
    for (x, y) in chunks_a.remainder().iter().zip(chunks_b.remainder()) {
        total += (x - y) * (x - y);
    }
    total
}

#[cfg(test)]
mod tests {
    use super::*;

    use crate::synth::appearance::test_image as image;

    #[test]
    fn runs_give_the_texel_by_texel_error() {
        let exemplar = image(20, 16, 3);
        let written = [(0u32, 0u32), (1, 0), (2, 0), (5, 0), (0, 1), (1, 1), (4, 3)];
        let mut query = OverlapQuery::new(3);
        for &(u, v) in &written {
            query.push(u, v, exemplar.texel(u + 3, v + 2));
        }
        assert_eq!(query.texels(), written.len());
        assert_eq!(query.runs.len(), 4);
        // Placed where it was taken from, the error is zero; elsewhere it is the plain sum.
        assert_eq!(query.squared_error(&exemplar, 3, 2), 0.0);
        let expected: f32 = written
            .iter()
            .map(|&(u, v)| {
                exemplar
                    .texel(u + 7, v + 5)
                    .iter()
                    .zip(exemplar.texel(u + 3, v + 2))
                    .map(|(a, b)| (a - b) * (a - b))
                    .sum::<f32>()
            })
            .sum();
        assert!((query.squared_error(&exemplar, 7, 5) - expected).abs() < 1e-4);
    }

    #[test]
    fn block_means_keep_only_whole_blocks() {
        let exemplar = image(16, 16, 2);
        let mut query = OverlapQuery::new(2);
        // A left strip 4 wide and 9 tall of a 12 x 9 footprint: blocks of 4 give two whole
        // ones (rows 0-3 and 4-7); row 8 is a partial block.
        for v in 0..9 {
            for u in 0..4 {
                query.push(u, v, exemplar.texel(u + 4, v + 4));
            }
        }
        let blocks = query.block_means(4, 12, 9);
        assert_eq!(blocks.texels(), 2);
        let coarse = block_mean_image(&exemplar, 4);
        assert_eq!((coarse.width, coarse.height), (4, 4));
        // Taken from (4, 4), the blocks match the coarse image at (1, 1).
        assert!(blocks.squared_error(&coarse, 1, 1) < 1e-10);
        assert!(blocks.squared_error(&coarse, 0, 0) > 1e-3);
    }

    #[test]
    fn the_error_image_is_every_placement_scored() {
        let exemplar = image(24, 20, 4);
        let mut query = OverlapQuery::new(4);
        for v in 0..6 {
            for u in 0..6 {
                if u < 2 || v < 2 {
                    query.push(u, v, exemplar.texel(u + 9, v + 5));
                }
            }
        }
        let (across, down) = (24 - 6 + 1, 20 - 6 + 1);
        let errors = query.error_image(&PlanarImage::new(&exemplar), across, down);
        for y in 0..down {
            for x in 0..across {
                let direct = query.squared_error(&exemplar, x as u32, y as u32);
                assert!((errors[y * across + x] - direct).abs() <= 1e-4 * direct.max(1.0));
            }
        }
        assert_eq!(errors[5 * across + 9], 0.0);
    }

    #[test]
    fn block_side_fits_the_overlap() {
        assert_eq!(block_side(2), 1);
        assert_eq!(block_side(8), 2);
        assert_eq!(block_side(16), 4);
        assert_eq!(block_side(40), 4);
    }
}
