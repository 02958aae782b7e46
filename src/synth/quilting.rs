//! Toroidal image quilting of whole texel vectors (Efros and Freeman 2001, made to wrap):
//! patches are placed on a grid that tiles the output exactly; each is chosen to match what is
//! already written under it (its left and top overlaps, and for the last column and row the
//! first column's and row's, across the wrap), then cut in along minimum-error boundaries.
//! The output stores, per texel, which exemplar texel it copies.

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;

use super::appearance::AppearanceImage;
use super::balance::{Balance, BALANCE_WEIGHT};
use super::graph_cut::graph_cut_mask;
use super::seam::new_texel_mask;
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

/// Runs the quilting: patch by patch along the rows, each chosen against what is written under
/// its footprint, cut in and written.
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
    let quilter = Quilter::new(exemplar, allowed_origins, options, patch, overlap)?;
    let columns = grid(options.width, patch - overlap);
    let rows = grid(options.height, patch - overlap);
    let mut balance = Balance::new(brightness, exemplar.width, exemplar.height);
    let mut source = vec![u32::MAX; options.width as usize * options.height as usize];
    let total = (columns.len() - 1) * (rows.len() - 1);
    let mut done = 0;
    for l in 0..rows.len() - 1 {
        for k in 0..columns.len() - 1 {
            if cancelled() {
                return Err(Error::Cancelled);
            }
            let footprint = Footprint {
                x: columns[k] as i64 - overlap as i64,
                y: rows[l] as i64 - overlap as i64,
                width: (columns[k + 1] - columns[k] + overlap) as usize,
                height: (rows[l + 1] - rows[l] + overlap) as usize,
                last_column: k == columns.len() - 2,
                last_row: l == rows.len() - 2,
                output_width: options.width,
                output_height: options.height,
            };
            let under = footprint.written_under(&source);
            let mut rng = ChaCha8Rng::seed_from_u64(
                options.seed ^ ((l * 65_537 + k) as u64).wrapping_mul(0x9E37_79B9_7F4A_7C15),
            );
            let chosen = quilter.choose(&footprint, &under, &balance, &mut rng);
            let take = quilter.cut(&footprint, &under, chosen);
            quilter.write(
                &footprint,
                chosen,
                &take,
                brightness,
                &mut balance,
                &mut source,
            );
            done += 1;
            progress(done, total);
        }
    }
    Ok(Quilt {
        width: options.width,
        height: options.height,
        source,
    })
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

/// What every patch's choice reads: the exemplar in appearance space and the patch origins
/// the mask allows.
struct Quilter<'a> {
    exemplar: &'a AppearanceImage,
    allowed_origins: &'a [bool],
    options: &'a SynthesisOptions,
    patch: u32,
    overlap: u32,
    /// Every allowed origin, and those on the stride-2 grid the first pass scores.
    origins: Vec<(u32, u32)>,
    coarse_origins: Vec<(u32, u32)>,
    /// The mean squared appearance vector: the overlap error's normalization.
    appearance_variance: f64,
}

impl<'a> Quilter<'a> {
    fn new(
        exemplar: &'a AppearanceImage,
        allowed_origins: &'a [bool],
        options: &'a SynthesisOptions,
        patch: u32,
        overlap: u32,
    ) -> Result<Self> {
        let (src_w, src_h) = (exemplar.width, exemplar.height);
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
        let appearance_variance = (exemplar
            .values
            .iter()
            .map(|&v| (v as f64) * (v as f64))
            .sum::<f64>()
            / (exemplar.values.len() / exemplar.dimensions.max(1)).max(1) as f64)
            .max(1e-30);
        Ok(Self {
            exemplar,
            allowed_origins,
            options,
            patch,
            overlap,
            origins,
            coarse_origins,
            appearance_variance,
        })
    }

    /// The appearance of written exemplar texel `from`.
    fn written(&self, from: usize) -> &[f32] {
        let dims = self.exemplar.dimensions;
        &self.exemplar.values[from * dims..from * dims + dims]
    }

    /// How badly a patch at `origin` matches what is written under the footprint (every
    /// `stride`-th texel counted), plus how far it pulls the brightness from its target.
    fn score(
        &self,
        origin: (u32, u32),
        footprint: &Footprint,
        under: &[WrittenTexel],
        balance: &Balance,
        stride: usize,
    ) -> f32 {
        let (sx, sy) = origin;
        let mut error = 0.0f32;
        let mut counted = 0usize;
        for &(u, v, from) in under.iter().step_by(stride) {
            let candidate = self.exemplar.texel(sx + u as u32, sy + v as u32);
            for (a, b) in candidate.iter().zip(self.written(from)) {
                error += (a - b) * (a - b);
            }
            counted += 1;
        }
        let matching = error as f64 / (counted.max(1) as f64 * self.appearance_variance);
        let balancing = balance.cost(sx, sy, footprint.width, footprint.height);
        (matching + BALANCE_WEIGHT * balancing) as f32
    }

    /// The patch's origin: random where nothing is written yet; otherwise the best of a first
    /// pass over the coarse origins (sparsely scored), refined texel by texel around the best
    /// few. Ties go to the earlier candidate, so any thread count chooses the same.
    fn choose(
        &self,
        footprint: &Footprint,
        under: &[WrittenTexel],
        balance: &Balance,
        rng: &mut ChaCha8Rng,
    ) -> (u32, u32) {
        if under.is_empty() {
            return self.origins[rng.random_range(0..self.origins.len())];
        }
        let coarse = &self.coarse_origins;
        let candidates: Vec<(u32, u32)> = if coarse.len() <= CANDIDATES {
            coarse.clone()
        } else {
            (0..CANDIDATES)
                .map(|_| coarse[rng.random_range(0..coarse.len())])
                .collect()
        };
        let mut scored: Vec<(f32, usize, (u32, u32))> = candidates
            .par_iter()
            .enumerate()
            .map(|(i, &c)| (self.score(c, footprint, under, balance, SCORE_STRIDE), i, c))
            .collect();
        scored.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
        let best: Vec<(u32, u32)> = scored.iter().take(REFINED).map(|s| s.2).collect();
        self.neighbourhood(&best)
            .par_iter()
            .map(|&c| (self.score(c, footprint, under, balance, 1), c))
            .min_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)))
            .map(|(_, c)| c)
            .unwrap_or(scored[0].2)
    }

    /// The allowed origins within [`REFINE_RADIUS`] of each of `centres`, sorted, once each.
    fn neighbourhood(&self, centres: &[(u32, u32)]) -> Vec<(u32, u32)> {
        let (src_w, src_h, patch) = (self.exemplar.width, self.exemplar.height, self.patch);
        let mut neighbourhood = Vec::new();
        for &(cx, cy) in centres {
            for dy in -REFINE_RADIUS..=REFINE_RADIUS {
                for dx in -REFINE_RADIUS..=REFINE_RADIUS {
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
        brightness: &[Vec<f32>],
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
                    balance.write(brightness, previous, from as usize);
                    source[index] = from;
                }
            }
        }
    }
}
