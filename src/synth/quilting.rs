//! Toroidal image quilting of whole texel vectors (Efros and Freeman 2001, made to wrap):
//! patches are placed on a grid that tiles the output exactly; each is chosen to match what is
//! already written under it (its left and top overlaps, and for the last column and row the
//! first column's and row's, across the wrap), then cut in along minimum-error boundaries.
//! Patches go in waves along anti-diagonals, each wave's chosen in parallel (see [`quilt`]);
//! the search for each patch's origin is in `search.rs`. The output stores, per texel, which
//! exemplar texel it copies.

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;

use super::appearance::AppearanceImage;
use super::balance::{Balance, BALANCE_WEIGHT};
use super::candidate_scores::ScoredQuery;
use super::graph_cut::graph_cut_mask;
use super::near_best::draw_near_best;
use super::seam::new_texel_mask;
use super::search::{
    block_mean_image, block_side, mean_square, OverlapQuery, PatchSearch, PlanarImage,
    SearchBreadth, COARSE_CANDIDATES,
};
use super::search_audit::SearchAudit;
use super::{SeamCut, SynthesisOptions};
use crate::error::{Error, Result};

/// The indices of the `count` lowest scores, ties to the lower index, best first.
fn best_few(mut scored: Vec<(f32, usize)>, count: usize) -> Vec<usize> {
    let order = |a: &(f32, usize), b: &(f32, usize)| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1));
    if scored.len() > count {
        scored.select_nth_unstable_by(count - 1, order);
        scored.truncate(count);
    }
    scored.sort_by(order);
    scored.into_iter().map(|(_, i)| i).collect()
}

/// Output texel -> exemplar texel index, row-major.
pub struct Quilt {
    pub width: u32,
    pub height: u32,
    pub source: Vec<u32>,
}

/// Patch boundaries along one axis: `count + 1` cumulative positions from 0 to `size`, at
/// least two cells so the last can be cut against the first across the wrap. Cells differ by
/// at most one texel, so sizes that are not multiples of the step tile exactly.
fn grid(size: u32, step: u32) -> Vec<u32> {
    let count = size.div_ceil(step).max(2);
    (0..=count)
        .map(|k| ((k as u64 * size as u64) / count as u64) as u32)
        .collect()
}

/// Runs the quilting: each patch chosen against what is written under its footprint, cut in
/// and written. Patches go in waves: a wave holds the patches whose footprints overlap no
/// earlier patch that is still unwritten, so they are chosen in parallel against the same
/// output (and the same brightness balance) and then written in raster order. The waves depend
/// only on the grid, so any thread count gives the same map.
#[allow(clippy::too_many_arguments)]
pub fn quilt(
    exemplar: &AppearanceImage,
    brightness: &[Vec<f32>],
    allowed_origins: &[bool],
    options: &SynthesisOptions,
    patch: u32,
    overlap: u32,
    progress: &dyn Fn(usize, usize),
    cancelled: &dyn Fn() -> bool,
    breadth: SearchBreadth,
    audit: Option<&SearchAudit>,
) -> Result<Quilt> {
    let mut balance = Balance::new(brightness, exemplar.width, exemplar.height);
    let quilter = Quilter::new(
        exemplar,
        allowed_origins,
        options,
        (patch, overlap),
        breadth,
        &balance,
    )?;
    let columns = grid(options.width, patch - overlap);
    let rows = grid(options.height, patch - overlap);
    let (cells_across, cells_down) = (columns.len() - 1, rows.len() - 1);
    let footprints: Vec<Footprint> = (0..cells_down)
        .flat_map(|l| (0..cells_across).map(move |k| (l, k)))
        .map(|(l, k)| Footprint {
            x: columns[k] as i64 - overlap as i64,
            y: rows[l] as i64 - overlap as i64,
            width: (columns[k + 1] - columns[k] + overlap) as usize,
            height: (rows[l + 1] - rows[l] + overlap) as usize,
            last_column: k == cells_across - 1,
            last_row: l == cells_down - 1,
            output_width: options.width,
            output_height: options.height,
        })
        .collect();
    let mut source = vec![u32::MAX; options.width as usize * options.height as usize];
    let total = footprints.len();
    let mut done = 0;
    for wave in waves(&footprints, cells_across) {
        if cancelled() {
            return Err(Error::Cancelled);
        }
        let placed: Vec<((u32, u32), Vec<bool>)> = wave
            .par_iter()
            .map(|&index| {
                let footprint = &footprints[index];
                let under = footprint.written_under(&source);
                let (l, k) = (index / cells_across, index % cells_across);
                let mut rng = ChaCha8Rng::seed_from_u64(
                    options.seed ^ ((l * 65_537 + k) as u64).wrapping_mul(0x9E37_79B9_7F4A_7C15),
                );
                let chosen = quilter.choose(footprint, &under, &balance, &mut rng, audit, index);
                (chosen, quilter.cut(footprint, &under, chosen))
            })
            .collect();
        for (&index, (chosen, take)) in wave.iter().zip(placed) {
            quilter.write(&footprints[index], chosen, &take, &mut balance, &mut source);
            done += 1;
            progress(done, total);
        }
        balance.end_wave();
    }
    Ok(Quilt {
        width: options.width,
        height: options.height,
        source,
    })
}

/// The patches (indices in raster order) grouped in waves. Patches are taken along
/// anti-diagonals (column + 2 row, then raster order), which for the inner patches is the
/// raster order's dependencies exactly (left, above, above right); a patch goes one wave after
/// the last patch before it whose footprint overlaps its own, across the wrap too. Raster
/// order would chain every row's first patch to the row above's last one across the wrap, and
/// leave nothing to run in parallel; on the diagonals the last column instead comes after the
/// next row's first patch, and cuts against it like any other written neighbour. A cell is
/// wider than the overlap, so only the rows next to a patch's can overlap it.
fn waves(footprints: &[Footprint], cells_across: usize) -> Vec<Vec<usize>> {
    let cells_down = footprints.len() / cells_across;
    let mut order: Vec<usize> = (0..footprints.len()).collect();
    order.sort_by_key(|&i| (i % cells_across + 2 * (i / cells_across), i));
    let mut rank = vec![0usize; footprints.len()];
    for (position, &index) in order.iter().enumerate() {
        rank[index] = position;
    }
    let mut wave_of = vec![0usize; footprints.len()];
    for &index in &order {
        let row = index / cells_across;
        let mut near_rows = vec![
            (row + cells_down - 1) % cells_down,
            row,
            (row + 1) % cells_down,
        ];
        near_rows.sort_unstable();
        near_rows.dedup();
        let mut wave = 0;
        for r in near_rows {
            for other in r * cells_across..(r + 1) * cells_across {
                if rank[other] < rank[index] && footprints[other].overlaps(&footprints[index]) {
                    wave = wave.max(wave_of[other] + 1);
                }
            }
        }
        wave_of[index] = wave;
    }
    let count = wave_of.iter().max().map_or(0, |w| w + 1);
    let mut waves = vec![Vec::new(); count];
    for &index in &order {
        waves[wave_of[index]].push(index);
    }
    waves
}

/// Where one patch goes: its own grid cell plus an overlap margin to its left and top, in
/// output texels (wrapping), and whether it closes a row or column across the wrap.
struct Footprint {
    x: i64,
    y: i64,
    width: usize,
    height: usize,
    last_column: bool,
    last_row: bool,
    output_width: u32,
    output_height: u32,
}

/// A texel already written under a footprint: (u, v) in the footprint, and the exemplar texel
/// it copies.
type WrittenTexel = (usize, usize, usize);

impl Footprint {
    /// Whether two footprints share a texel, across the wrap too.
    fn overlaps(&self, other: &Footprint) -> bool {
        let cyclic = |a: i64, a_len: usize, b: i64, b_len: usize, size: u32| {
            let size = size as i64;
            (b - a).rem_euclid(size) < a_len as i64 || (a - b).rem_euclid(size) < b_len as i64
        };
        cyclic(self.x, self.width, other.x, other.width, self.output_width)
            && cyclic(
                self.y,
                self.height,
                other.y,
                other.height,
                self.output_height,
            )
    }

    /// The output texel at (u, v) of the footprint, row-major.
    fn output_index(&self, u: usize, v: usize) -> usize {
        let x = (self.x + u as i64).rem_euclid(self.output_width as i64) as usize;
        let y = (self.y + v as i64).rem_euclid(self.output_height as i64) as usize;
        y * self.output_width as usize + x
    }

    /// The texels already written under the footprint.
    fn written_under(&self, source: &[u32]) -> Vec<WrittenTexel> {
        let mut under = Vec::new();
        for v in 0..self.height {
            for u in 0..self.width {
                let index = self.output_index(u, v);
                if source[index] != u32::MAX {
                    under.push((u, v, source[index] as usize));
                }
            }
        }
        under
    }
}

/// What every patch's choice reads: the exemplar in appearance space, the patch origins the
/// mask allows, and for the coarse-to-fine search the exemplar's block means.
struct Quilter<'a> {
    exemplar: &'a AppearanceImage,
    allowed_origins: &'a [bool],
    options: &'a SynthesisOptions,
    patch: u32,
    overlap: u32,
    /// Every allowed origin.
    origins: Vec<(u32, u32)>,
    /// The mean squared appearance vector: the overlap error's normalization.
    appearance_variance: f64,
    pyramid: Option<Pyramid>,
    breadth: SearchBreadth,
}

/// The block levels of the coarse-to-fine search, coarsest first: the first is scored on all
/// the allowed origins of its grid (their patches' mean brightness per lit slice kept for the
/// balance), each next one around the previous one's best.
struct Pyramid {
    levels: Vec<BlockLevel>,
    /// The coarsest level a plane per dimension, and its grid of placements.
    top: PlanarImage,
    across: usize,
    down: usize,
    origins: Vec<(u32, u32)>,
    brightness: Vec<f32>,
    lit_slices: usize,
}

/// The exemplar's block means at one side, and their mean square.
struct BlockLevel {
    side: u32,
    image: AppearanceImage,
    variance: f64,
}

impl BlockLevel {
    fn new(exemplar: &AppearanceImage, side: u32) -> Self {
        let image = block_mean_image(exemplar, side);
        Self {
            side,
            variance: mean_square(&image),
            image,
        }
    }
}

impl Pyramid {
    /// Blocks of [`block_side`] for the overlap, doubled while the coarsest grid holds more
    /// than [`COARSE_CANDIDATES`] origins and the overlap keeps two blocks across; down to
    /// blocks of 2.
    fn new(
        exemplar: &AppearanceImage,
        origins: &[(u32, u32)],
        overlap: u32,
        patch: u32,
        balance: &Balance,
    ) -> Self {
        let on_grid = |side: u32| -> Vec<(u32, u32)> {
            origins
                .iter()
                .copied()
                .filter(|&(x, y)| x % side == 0 && y % side == 0)
                .collect()
        };
        let mut side = block_side(overlap);
        let mut grid = on_grid(side);
        while grid.len() > COARSE_CANDIDATES && side * 4 <= overlap {
            side *= 2;
            grid = on_grid(side);
        }
        if grid.is_empty() {
            grid = origins.to_vec();
        }
        let brightness: Vec<f32> = grid
            .par_iter()
            .flat_map_iter(|&(x, y)| balance.rectangle_means(x, y, patch as usize, patch as usize))
            .collect();
        let levels: Vec<BlockLevel> = std::iter::successors(Some(side), |s| Some(s / 2))
            .take_while(|&s| s > 1)
            .map(|s| BlockLevel::new(exemplar, s))
            .collect();
        Self {
            top: PlanarImage::new(&levels[0].image),
            across: ((exemplar.width - patch) / side + 1) as usize,
            down: ((exemplar.height - patch) / side + 1) as usize,
            levels,
            lit_slices: brightness.len() / grid.len(),
            origins: grid,
            brightness,
        }
    }
}

impl<'a> Quilter<'a> {
    fn new(
        exemplar: &'a AppearanceImage,
        allowed_origins: &'a [bool],
        options: &'a SynthesisOptions,
        (patch, overlap): (u32, u32),
        breadth: SearchBreadth,
        balance: &Balance,
    ) -> Result<Self> {
        let (src_w, src_h) = (exemplar.width, exemplar.height);
        let origins: Vec<(u32, u32)> = (0..=src_h - patch)
            .flat_map(|y| (0..=src_w - patch).map(move |x| (x, y)))
            .filter(|&(x, y)| allowed_origins[(y * (src_w - patch + 1) + x) as usize])
            .collect();
        if origins.is_empty() {
            return Err(Error::parameter(
                "source mask",
                "(it leaves no room for a patch)",
                format!("a usable region holding at least one {patch}x{patch} patch"),
            ));
        }
        let pyramid = (options.search == PatchSearch::CoarseToFine && block_side(overlap) > 1)
            .then(|| Pyramid::new(exemplar, &origins, overlap, patch, balance));
        Ok(Self {
            exemplar,
            allowed_origins,
            options,
            patch,
            overlap,
            origins,
            appearance_variance: mean_square(exemplar),
            pyramid,
            breadth,
        })
    }

    /// The appearance of written exemplar texel `from`.
    fn written(&self, from: usize) -> &[f32] {
        let dims = self.exemplar.dimensions;
        &self.exemplar.values[from * dims..from * dims + dims]
    }

    /// The patch's origin: random where nothing is written yet; otherwise the best match of
    /// what is written under the footprint, found as `options.search` says (ties to the
    /// earlier candidate), or with a choice tolerance drawn among the near-best
    /// (`near_best.rs`) by the placement's seeded generator over candidates in a fixed order:
    /// any thread count chooses the same. With an `audit`, the
    /// exhaustive search's best on the same query is scored too, for placement `index`.
    fn choose(
        &self,
        footprint: &Footprint,
        under: &[WrittenTexel],
        balance: &Balance,
        rng: &mut ChaCha8Rng,
        audit: Option<&SearchAudit>,
        index: usize,
    ) -> (u32, u32) {
        if under.is_empty() {
            return self.origins[rng.random_range(0..self.origins.len())];
        }
        let mut query = OverlapQuery::new(self.exemplar.dimensions);
        for &(u, v, from) in under {
            query.push(u as u32, v as u32, self.written(from));
        }
        let desired = balance.desired();
        let around;
        let candidates = match &self.pyramid {
            Some(pyramid) => {
                around = self.coarse_candidates(pyramid, &query, footprint, balance, &desired);
                &around
            }
            None => &self.origins,
        };
        let scored = ScoredQuery {
            exemplar: self.exemplar,
            appearance_variance: self.appearance_variance,
            query: &query,
            footprint: (footprint.width, footprint.height),
            balance,
            desired: &desired,
        };
        let tolerance = self.options.choice_tolerance;
        let scores = scored.scores(candidates, tolerance, f64::INFINITY);
        let Some((score, chosen)) = draw_near_best(&scores, tolerance, Some(rng)) else {
            return self.origins[0];
        };
        if let Some(audit) = audit {
            // The search is audited on its best, which the draw only departs from by the
            // tolerance it is allowed; the best candidate is one of the origins, so the
            // optimum is no higher than its score.
            let optimum = draw_near_best(&scored.scores(&self.origins, 0.0, score), 0.0, None)
                .map_or(f64::INFINITY, |(optimum, _)| optimum);
            audit.record(index, score, optimum);
        }
        candidates[chosen]
    }

    /// The origins the coarse-to-fine search scores texel by texel: the coarsest block level
    /// on every allowed origin of its grid, each finer one around the best of the coarser.
    fn coarse_candidates(
        &self,
        pyramid: &Pyramid,
        query: &OverlapQuery,
        footprint: &Footprint,
        balance: &Balance,
        desired: &[f64],
    ) -> Vec<(u32, u32)> {
        let (fw, fh) = (footprint.width, footprint.height);
        // The coarsest level: every allowed origin of its grid.
        let top = &pyramid.levels[0];
        let blocks = query.block_means(top.side, fw, fh);
        let errors = blocks.error_image(&pyramid.top, pyramid.across, pyramid.down);
        let normalization = blocks.texels().max(1) as f64 * top.variance;
        let slices = pyramid.lit_slices;
        let scored: Vec<(f32, usize)> = pyramid
            .origins
            .iter()
            .enumerate()
            .map(|(i, &(x, y))| {
                let placement = (y / top.side) as usize * pyramid.across + (x / top.side) as usize;
                let matching = errors[placement] as f64 / normalization;
                let means = &pyramid.brightness[i * slices..(i + 1) * slices];
                let balancing = balance.cost_of_means(means.iter().map(|&m| m as f64), desired)
                    + balance.occurrence_cost(x, y, fw, fh);
                ((matching + BALANCE_WEIGHT * balancing) as f32, i)
            })
            .collect();
        let kept = if pyramid.levels.len() > 1 {
            self.breadth.kept_per_level
        } else {
            self.breadth.refined
        };
        let mut centres: Vec<(u32, u32)> = best_few(scored, kept)
            .into_iter()
            .map(|i| pyramid.origins[i])
            .collect();
        // Each finer level scores the origins on its own grid around the coarser one's best:
        // within half a coarse block, so together they reach every origin between.
        let mut side = top.side;
        for (index, level) in pyramid.levels.iter().enumerate().skip(1) {
            let around = self.neighbourhood(&centres, (side / 2) as i64, level.side as i64);
            side = level.side;
            let blocks = query.block_means(side, fw, fh);
            let normalization = blocks.texels().max(1) as f64 * level.variance;
            let scored: Vec<(f32, usize)> = around
                .par_iter()
                .with_min_len(64)
                .enumerate()
                .map(|(i, &(x, y))| {
                    let matching = blocks.squared_error(&level.image, x / side, y / side) as f64
                        / normalization;
                    let balancing = balance.cost(x, y, fw, fh, desired);
                    ((matching + BALANCE_WEIGHT * balancing) as f32, i)
                })
                .collect();
            let last = index + 1 == pyramid.levels.len();
            let kept = if last {
                self.breadth.refined
            } else {
                self.breadth.kept_per_level
            };
            centres = best_few(scored, kept)
                .into_iter()
                .map(|i| around[i])
                .collect();
        }
        self.neighbourhood(&centres, (side / 2) as i64, 1)
    }

    /// The allowed origins within `radius` of each of `centres` in steps of `step`, sorted,
    /// once each.
    fn neighbourhood(&self, centres: &[(u32, u32)], radius: i64, step: i64) -> Vec<(u32, u32)> {
        let (src_w, src_h, patch) = (self.exemplar.width, self.exemplar.height, self.patch);
        let mut neighbourhood = Vec::new();
        for &(cx, cy) in centres {
            for dy in (-radius..=radius).step_by(step as usize) {
                for dx in (-radius..=radius).step_by(step as usize) {
                    let (x, y) = (cx as i64 + dx, cy as i64 + dy);
                    let inside = (0..=(src_w - patch) as i64).contains(&x)
                        && (0..=(src_h - patch) as i64).contains(&y);
                    if inside
                        && self.allowed_origins
                            [(y as u32 * (src_w - patch + 1) + x as u32) as usize]
                    {
                        neighbourhood.push((x as u32, y as u32));
                    }
                }
            }
        }
        neighbourhood.sort_unstable();
        neighbourhood.dedup();
        neighbourhood
    }

    /// Which texels of the footprint the chosen patch writes: the cut through its per-texel
    /// error where something is written (0 elsewhere).
    fn cut(&self, footprint: &Footprint, under: &[WrittenTexel], chosen: (u32, u32)) -> Vec<bool> {
        let (fw, fh) = (footprint.width, footprint.height);
        let mut errors = vec![0.0f32; fw * fh];
        let mut written = vec![false; fw * fh];
        for &(u, v, from) in under {
            let candidate = self
                .exemplar
                .texel(chosen.0 + u as u32, chosen.1 + v as u32);
            errors[v * fw + u] = candidate
                .iter()
                .zip(self.written(from))
                .map(|(a, b)| (a - b) * (a - b))
                .sum();
            written[v * fw + u] = true;
        }
        match self.options.seams {
            SeamCut::DynamicProgramming => new_texel_mask(
                &errors,
                &written,
                fw,
                fh,
                self.overlap as usize,
                self.overlap as usize,
                footprint.last_column,
                footprint.last_row,
                self.overlap as usize,
            ),
            SeamCut::GraphCut => graph_cut_mask(&errors, &written, fw, fh),
        }
    }

    /// Writes the patch's texels where `take` says, keeping the balance's running sums.
    fn write(
        &self,
        footprint: &Footprint,
        chosen: (u32, u32),
        take: &[bool],
        balance: &mut Balance,
        source: &mut [u32],
    ) {
        let fw = footprint.width;
        for v in 0..footprint.height {
            for u in 0..fw {
                if take[v * fw + u] {
                    let from = (chosen.1 + v as u32) * self.exemplar.width + chosen.0 + u as u32;
                    let index = footprint.output_index(u, v);
                    let previous = (source[index] != u32::MAX).then_some(source[index] as usize);
                    balance.write(previous, from as usize);
                    source[index] = from;
                }
            }
        }
    }
}
