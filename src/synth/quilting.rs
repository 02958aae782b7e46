//! Toroidal image quilting of whole texel vectors (Efros and Freeman 2001, made to wrap):
//! patches are placed on a grid that tiles the output exactly; each is chosen to match what is
//! already written under it (its left and top overlaps, and for the last column and row the
//! first column's and row's, across the wrap), then cut in along minimum-error boundaries.
//! The output stores, per texel, which exemplar texel it copies.

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;

use super::appearance::AppearanceImage;
use super::graph_cut::graph_cut_mask;
use super::seam::{horizontal_cut, vertical_cut};
use super::{SeamCut, SynthesisOptions};
use crate::error::{Error, Result};

/// Most candidate positions scored per patch, taken from the origins on a grid of stride 2
/// (the local search below fills in between); beyond, a seeded random subset of them.
const CANDIDATES: usize = 3000;
/// Every this many overlap texels are scored in the first pass.
const SCORE_STRIDE: usize = 3;
/// Best candidates whose neighbourhoods are searched again, with every overlap texel.
const REFINED: usize = 6;
/// Radius of that local search.
const REFINE_RADIUS: i64 = 2;
/// Weight of the brightness balance against the overlap match (both normalized by their
/// variances): without it, a non-stationary exemplar's brighter or darker parts can win most
/// patches and move the slices' average radiance by 15% or more.
const BALANCE_WEIGHT: f64 = 1.0;
/// How strongly a new patch is asked to make up for the output's running brightness error.
const BALANCE_GAIN: f64 = 8.0;

/// Keeps the output's mean brightness in every lit slice near the exemplar's while patches are
/// chosen.
struct Balance {
    /// Per lit slice, a summed-area table of luminance, (width + 1) x (height + 1).
    sums: Vec<Vec<f64>>,
    stride: usize,
    targets: Vec<f64>,
    variances: Vec<f64>,
    written_sums: Vec<f64>,
    written_count: f64,
}

impl Balance {
    /// `brightness[s][texel]`: the luminance of lit slice s.
    fn new(brightness: &[Vec<f32>], width: u32, height: u32) -> Self {
        let (w, h) = (width as usize, height as usize);
        let stride = w + 1;
        let count = (w * h) as f64;
        let mut sums = Vec::new();
        let mut targets = Vec::new();
        let mut variances = Vec::new();
        for slice in brightness {
            let mut table = vec![0.0f64; stride * (h + 1)];
            for y in 0..h {
                let mut row = 0.0;
                for x in 0..w {
                    row += slice[y * w + x] as f64;
                    table[(y + 1) * stride + x + 1] = table[y * stride + x + 1] + row;
                }
            }
            let target = table[h * stride + w] / count;
            let variance = slice
                .iter()
                .map(|&b| (b as f64 - target).powi(2))
                .sum::<f64>()
                / count;
            sums.push(table);
            targets.push(target);
            variances.push(variance.max(1e-30));
        }
        Self {
            written_sums: vec![0.0; sums.len()],
            sums,
            stride,
            targets,
            variances,
            written_count: 0.0,
        }
    }

    fn rectangle_mean(table: &[f64], stride: usize, x: u32, y: u32, w: usize, h: usize) -> f64 {
        let (x0, y0) = (x as usize, y as usize);
        let (x1, y1) = (x0 + w, y0 + h);
        (table[y1 * stride + x1] + table[y0 * stride + x0]
            - table[y0 * stride + x1]
            - table[y1 * stride + x0])
            / (w * h) as f64
    }

    /// How far a patch at (x, y) of w x h is, averaged over the lit slices, from the mean a new
    /// patch should have now: the target, pushed against the output's running error so that
    /// the running mean returns to the target (normalized by the exemplar's variance).
    fn cost(&self, x: u32, y: u32, w: usize, h: usize) -> f64 {
        let mut total = 0.0;
        for (s, table) in self.sums.iter().enumerate() {
            let running = if self.written_count > 0.0 {
                self.written_sums[s] / self.written_count
            } else {
                self.targets[s]
            };
            let desired = self.targets[s] - BALANCE_GAIN * (running - self.targets[s]);
            let mean = Self::rectangle_mean(table, self.stride, x, y, w, h);
            total += (mean - desired).powi(2) / self.variances[s];
        }
        total / self.sums.len().max(1) as f64
    }

    /// Texel `from` of the exemplar replaces `previous` (None: an empty texel) in the output.
    fn write(&mut self, brightness: &[Vec<f32>], previous: Option<usize>, from: usize) {
        match previous {
            None => self.written_count += 1.0,
            Some(previous) => {
                for (sum, slice) in self.written_sums.iter_mut().zip(brightness) {
                    *sum -= slice[previous] as f64;
                }
            }
        }
        for (sum, slice) in self.written_sums.iter_mut().zip(brightness) {
            *sum += slice[from] as f64;
        }
    }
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

/// Runs the quilting.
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
) -> Result<Quilt> {
    let (out_w, out_h) = (options.width, options.height);
    let (src_w, src_h) = (exemplar.width, exemplar.height);
    let columns = grid(out_w, patch - overlap);
    let rows = grid(out_h, patch - overlap);
    let origins: Vec<(u32, u32)> = (0..=src_h - patch)
        .flat_map(|y| (0..=src_w - patch).map(move |x| (x, y)))
        .filter(|&(x, y)| allowed_origins[(y * (src_w - patch + 1) + x) as usize])
        .collect();
    if origins.is_empty() {
        return Err(Error::parameter(
            "source mask",
            "no room for a patch",
            format!("a usable region holding at least one {patch}x{patch} patch"),
        ));
    }
    let mut coarse_origins: Vec<(u32, u32)> = origins
        .iter()
        .copied()
        .filter(|&(x, y)| x % 2 == 0 && y % 2 == 0)
        .collect();
    if coarse_origins.is_empty() {
        coarse_origins = origins.clone();
    }
    let mut balance = Balance::new(brightness, src_w, src_h);
    let appearance_variance = (exemplar
        .values
        .iter()
        .map(|&v| (v as f64) * (v as f64))
        .sum::<f64>()
        / (exemplar.values.len() / exemplar.dimensions.max(1)).max(1) as f64)
        .max(1e-30);
    let mut source = vec![u32::MAX; out_w as usize * out_h as usize];
    let total = (columns.len() - 1) * (rows.len() - 1);
    let dims = exemplar.dimensions;
    let mut done = 0;
    for l in 0..rows.len() - 1 {
        for k in 0..columns.len() - 1 {
            if cancelled() {
                return Err(Error::Cancelled);
            }
            let last_column = k == columns.len() - 2;
            let last_row = l == rows.len() - 2;
            // Footprint: the patch's own cell plus an overlap margin to its left and top.
            let (margin_x, margin_y) = (overlap, overlap);
            let fx = columns[k] as i64 - margin_x as i64;
            let fy = rows[l] as i64 - margin_y as i64;
            let fw = (columns[k + 1] - columns[k] + margin_x) as usize;
            let fh = (rows[l + 1] - rows[l] + margin_y) as usize;
            let output_index = |u: usize, v: usize| {
                let x = (fx + u as i64).rem_euclid(out_w as i64) as usize;
                let y = (fy + v as i64).rem_euclid(out_h as i64) as usize;
                y * out_w as usize + x
            };
            // Texels already written under the footprint, with their appearance.
            let mut overlap_texels: Vec<(usize, usize, usize)> = Vec::new();
            for v in 0..fh {
                for u in 0..fw {
                    let index = output_index(u, v);
                    if source[index] != u32::MAX {
                        overlap_texels.push((u, v, source[index] as usize));
                    }
                }
            }
            let score = |(sx, sy): (u32, u32), stride: usize| -> f32 {
                let mut error = 0.0f32;
                let mut counted = 0usize;
                for &(u, v, from) in overlap_texels.iter().step_by(stride) {
                    let candidate = exemplar.texel(sx + u as u32, sy + v as u32);
                    let written = &exemplar.values[from * dims..from * dims + dims];
                    for (a, b) in candidate.iter().zip(written) {
                        error += (a - b) * (a - b);
                    }
                    counted += 1;
                }
                let matching = error as f64 / (counted.max(1) as f64 * appearance_variance);
                (matching + BALANCE_WEIGHT * balance.cost(sx, sy, fw, fh)) as f32
            };
            let mut rng = ChaCha8Rng::seed_from_u64(
                options.seed ^ ((l * 65_537 + k) as u64).wrapping_mul(0x9E37_79B9_7F4A_7C15),
            );
            let chosen = if overlap_texels.is_empty() {
                origins[rng.random_range(0..origins.len())]
            } else {
                let candidates: Vec<(u32, u32)> = if coarse_origins.len() <= CANDIDATES {
                    coarse_origins.clone()
                } else {
                    (0..CANDIDATES)
                        .map(|_| coarse_origins[rng.random_range(0..coarse_origins.len())])
                        .collect()
                };
                let mut scored: Vec<(f32, usize, (u32, u32))> = candidates
                    .par_iter()
                    .enumerate()
                    .map(|(i, &c)| (score(c, SCORE_STRIDE), i, c))
                    .collect();
                scored.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
                // Search around the best few texel by texel, all overlap texels counted.
                let mut neighbourhood: Vec<(u32, u32)> = Vec::new();
                for &(_, _, (cx, cy)) in scored.iter().take(REFINED) {
                    for dy in -REFINE_RADIUS..=REFINE_RADIUS {
                        for dx in -REFINE_RADIUS..=REFINE_RADIUS {
                            let (x, y) = (cx as i64 + dx, cy as i64 + dy);
                            if (0..=(src_w - patch) as i64).contains(&x)
                                && (0..=(src_h - patch) as i64).contains(&y)
                                && allowed_origins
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
                    .par_iter()
                    .map(|&c| (score(c, 1), c))
                    .min_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)))
                    .map(|(_, c)| c)
                    .unwrap_or(scored[0].2)
            };

            // Per-texel error of the chosen patch where something is written (0 elsewhere).
            let mut errors = vec![0.0f32; fw * fh];
            let mut written = vec![false; fw * fh];
            for &(u, v, from) in &overlap_texels {
                let candidate = exemplar.texel(chosen.0 + u as u32, chosen.1 + v as u32);
                let old = &exemplar.values[from * dims..from * dims + dims];
                errors[v * fw + u] = candidate
                    .iter()
                    .zip(old)
                    .map(|(a, b)| (a - b) * (a - b))
                    .sum();
                written[v * fw + u] = true;
            }
            let take = match options.seams {
                SeamCut::DynamicProgramming => new_texel_mask(
                    &errors,
                    &written,
                    fw,
                    fh,
                    margin_x as usize,
                    margin_y as usize,
                    last_column,
                    last_row,
                    overlap as usize,
                ),
                SeamCut::GraphCut => graph_cut_mask(&errors, &written, fw, fh),
            };
            for v in 0..fh {
                for u in 0..fw {
                    if take[v * fw + u] {
                        let from = (chosen.1 + v as u32) * src_w + chosen.0 + u as u32;
                        let index = output_index(u, v);
                        let previous =
                            (source[index] != u32::MAX).then_some(source[index] as usize);
                        balance.write(brightness, previous, from as usize);
                        source[index] = from;
                    }
                }
            }
            done += 1;
            progress(done, total);
        }
    }
    Ok(Quilt {
        width: out_w,
        height: out_h,
        source,
    })
}

/// Which texels of the footprint the new patch writes: every unwritten one, and written ones
/// on the new patch's side of each boundary cut (left and top strips; right and bottom strips
/// for the last column and row, where the first ones wrap around).
#[allow(clippy::too_many_arguments)]
fn new_texel_mask(
    errors: &[f32],
    written: &[bool],
    width: usize,
    height: usize,
    margin_x: usize,
    margin_y: usize,
    last_column: bool,
    last_row: bool,
    overlap: usize,
) -> Vec<bool> {
    let mut take: Vec<bool> = written.iter().map(|&w| !w).collect();
    let mut new_side = vec![true; width * height];
    let strip = |x0: usize, w: usize, y0: usize, h: usize| -> Vec<f32> {
        let mut values = Vec::with_capacity(w * h);
        for y in y0..y0 + h {
            values.extend_from_slice(&errors[y * width + x0..y * width + x0 + w]);
        }
        values
    };
    let strip_width = |margin: usize, size: usize| margin.min(size);
    if margin_x > 0 {
        let w = strip_width(margin_x, width);
        let cut = vertical_cut(&strip(0, w, 0, height), w, height);
        for (y, &c) in cut.iter().enumerate() {
            for x in 0..c {
                new_side[y * width + x] = false;
            }
        }
    }
    if margin_y > 0 {
        let h = strip_width(margin_y, height);
        let cut = horizontal_cut(&strip(0, width, 0, h), width, h);
        for (x, &c) in cut.iter().enumerate() {
            for y in 0..c {
                new_side[y * width + x] = false;
            }
        }
    }
    if last_column && width > overlap {
        let x0 = width - overlap;
        let cut = vertical_cut(&strip(x0, overlap, 0, height), overlap, height);
        for (y, &c) in cut.iter().enumerate() {
            for x in x0 + c + 1..width {
                new_side[y * width + x] = false;
            }
        }
    }
    if last_row && height > overlap {
        let y0 = height - overlap;
        let cut = horizontal_cut(&strip(0, width, y0, overlap), width, overlap);
        for (x, &c) in cut.iter().enumerate() {
            for y in y0 + c + 1..height {
                new_side[y * width + x] = false;
            }
        }
    }
    for (t, (&w, &n)) in take.iter_mut().zip(written.iter().zip(&new_side)) {
        if w && n {
            *t = true;
        }
    }
    take
}
