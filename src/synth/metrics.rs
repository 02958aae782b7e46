//! How good a synthesized map is, for tests and the bench: seams across the wrap, cuts inside
//! the tile, exactness of copied texels, slice radiances, and coherence with the exemplar.

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;
use serde::Serialize;

use super::appearance::{appearance_space, AppearanceImage};
use super::APPEARANCE_DIMENSIONS;
use crate::linear_image::LUMINANCE_WEIGHTS;
use crate::shading_map::ShadingMap;

/// The quality figures of one synthesized map.
#[derive(Debug, Clone, Serialize)]
pub struct SynthesisMetrics {
    /// Per slice (slice 0 is black and left out): mean absolute luminance difference across the
    /// wrap edges over the mean between interior neighbours. 1.0: the seam looks like any other
    /// pair of neighbouring texels.
    pub seam_scores: Vec<f64>,
    /// Per lit slice: how much the cuts between patches inside the tile break the material
    /// (`cut_seams.rs`; 0 where every cut continues it).
    pub cut_scores: Vec<f64>,
    /// Share of output texels whose whole N-slice vector equals some input texel's.
    pub exact_texels: f64,
    /// Per slice: |output average - input average| / input average.
    pub radiance_errors: Vec<f64>,
    /// Mean distance of output 5x5 neighbourhoods to their nearest exemplar neighbourhood,
    /// over the exemplar's own (to its nearest neighbourhood at least 5 texels away).
    pub coherence: f64,
}

impl SynthesisMetrics {
    pub fn worst_seam(&self) -> f64 {
        self.seam_scores.iter().cloned().fold(0.0, f64::max)
    }
    pub fn worst_cut(&self) -> f64 {
        self.cut_scores.iter().cloned().fold(0.0, f64::max)
    }
    pub fn worst_radiance_error(&self) -> f64 {
        self.radiance_errors.iter().cloned().fold(0.0, f64::max)
    }
}

fn luminance(map: &ShadingMap, slice: usize, x: u32, y: u32) -> f64 {
    map.slices[slice].pixel(x, y).dot(LUMINANCE_WEIGHTS) as f64
}

/// The wrap seam score of every lit slice (1 to N - 1; slice 0 is black).
pub fn seam_scores(map: &ShadingMap) -> Vec<f64> {
    (1..map.slice_count()).map(|s| seam_score(map, s)).collect()
}

/// The wrap seam scores of the map `source` gathers from `exemplar` (see
/// `SynthesisPlan`), without gathering it.
pub fn gathered_seam_scores(
    exemplar: &ShadingMap,
    source: &[u32],
    (width, height): (u32, u32),
) -> Vec<f64> {
    (1..exemplar.slice_count())
        .into_par_iter()
        .map(|slice| {
            let pixels = &exemplar.slices[slice].pixels;
            seam_score_of((width, height), |x, y| {
                let texel = source[(y * width + x) as usize] as usize;
                pixels[texel].dot(LUMINANCE_WEIGHTS) as f64
            })
        })
        .collect()
}

/// The wrap seam score of one slice (see [`SynthesisMetrics::seam_scores`]).
pub fn seam_score(map: &ShadingMap, slice: usize) -> f64 {
    seam_score_of((map.width(), map.height()), |x, y| {
        luminance(map, slice, x, y)
    })
}

/// The wrap seam score of a slice whose luminance at (x, y) is `luminance(x, y)`.
fn seam_score_of((w, h): (u32, u32), luminance: impl Fn(u32, u32) -> f64) -> f64 {
    let (mut interior, mut interior_count) = (0.0f64, 0usize);
    let (mut seam, mut seam_count) = (0.0f64, 0usize);
    for y in 0..h {
        for x in 0..w {
            let here = luminance(x, y);
            for (neighbour, on_seam) in [
                (luminance((x + 1) % w, y), x + 1 == w),
                (luminance(x, (y + 1) % h), y + 1 == h),
            ] {
                let difference = (here - neighbour).abs();
                if on_seam {
                    seam += difference;
                    seam_count += 1;
                } else {
                    interior += difference;
                    interior_count += 1;
                }
            }
        }
    }
    let interior_mean = interior / interior_count.max(1) as f64;
    let seam_mean = seam / seam_count.max(1) as f64;
    if interior_mean <= 0.0 {
        return if seam_mean <= 0.0 { 1.0 } else { f64::INFINITY };
    }
    seam_mean / interior_mean
}

/// All metrics of a synthesis from `input`; `seed` picks the sampled neighbourhoods. Coherence
/// is measured in the input's appearance space, the output's texels mapped into it through
/// `source` (output texel -> input texel).
pub fn measure(
    input: &ShadingMap,
    output: &ShadingMap,
    source: &[u32],
    seed: u64,
) -> SynthesisMetrics {
    let appearance = appearance_space(input, APPEARANCE_DIMENSIONS);
    let dims = appearance.dimensions;
    let output_appearance = AppearanceImage {
        width: output.width(),
        height: output.height(),
        dimensions: dims,
        values: source
            .iter()
            .flat_map(|&s| {
                appearance.values[s as usize * dims..(s as usize + 1) * dims]
                    .iter()
                    .copied()
            })
            .collect(),
    };
    let seam_scores = (1..output.slice_count())
        .map(|s| seam_score(output, s))
        .collect();
    let radiance_errors = input
        .measured_slice_radiances()
        .iter()
        .zip(output.measured_slice_radiances())
        .skip(1)
        .map(|(a, b)| if *a > 0.0 { (a - b).abs() / a } else { b.abs() })
        .collect();
    SynthesisMetrics {
        seam_scores,
        cut_scores: super::cut_seams::cut_scores(input, source, (output.width(), output.height())),
        exact_texels: exact_share(input, output),
        radiance_errors,
        coherence: coherence(&appearance, &output_appearance, seed),
    }
}

fn texel_key(map: &ShadingMap, index: usize) -> Vec<u32> {
    map.slices
        .iter()
        .flat_map(|s| s.pixels[index].to_array().map(f32::to_bits))
        .collect()
}

fn exact_share(input: &ShadingMap, output: &ShadingMap) -> f64 {
    let known: std::collections::HashSet<Vec<u32>> = (0..input.slices[0].pixels.len())
        .map(|i| texel_key(input, i))
        .collect();
    let count = output.slices[0].pixels.len();
    let exact = (0..count)
        .filter(|&i| known.contains(&texel_key(output, i)))
        .count();
    exact as f64 / count as f64
}

const RADIUS: i64 = 2;
const SAMPLES: usize = 400;

/// The (2 RADIUS + 1)^2 texels around (x, y) of `image`, row by row, wrapping or not.
fn neighbourhood(image: &AppearanceImage, x: i64, y: i64, wrap: bool) -> Vec<f32> {
    let mut values = Vec::with_capacity(((2 * RADIUS + 1).pow(2)) as usize * image.dimensions);
    for dy in -RADIUS..=RADIUS {
        for dx in -RADIUS..=RADIUS {
            let (u, v) = if wrap {
                (
                    (x + dx).rem_euclid(image.width as i64),
                    (y + dy).rem_euclid(image.height as i64),
                )
            } else {
                (x + dx, y + dy)
            };
            values.extend_from_slice(image.texel(u as u32, v as u32));
        }
    }
    values
}

/// The smallest distance from `query` (a [`neighbourhood`]) to the exemplar's neighbourhoods
/// around `centres`. A sum passing the best so far is stopped after its row (it only grows),
/// so the result is exactly the least of all the full sums.
fn nearest_distance(
    query: &[f32],
    exemplar: &AppearanceImage,
    centres: impl Iterator<Item = (i64, i64)>,
) -> f64 {
    let dims = exemplar.dimensions;
    let (side, width) = ((2 * RADIUS + 1) as usize, exemplar.width as usize);
    let mut best = f32::INFINITY;
    'centres: for (cx, cy) in centres {
        let mut total = 0.0f32;
        for (row, dy) in (-RADIUS..=RADIUS).enumerate() {
            // A row of the neighbourhood is contiguous in the exemplar.
            let start = ((cy + dy) as usize * width + (cx - RADIUS) as usize) * dims;
            let exemplar_row = &exemplar.values[start..][..side * dims];
            let query_row = &query[row * side * dims..][..side * dims];
            for (p, q) in query_row
                .chunks_exact(dims)
                .zip(exemplar_row.chunks_exact(dims))
            {
                total += p.iter().zip(q).map(|(u, v)| (u - v) * (u - v)).sum::<f32>();
            }
            if total > best {
                continue 'centres;
            }
        }
        best = best.min(total);
    }
    best.sqrt() as f64
}

/// Mean nearest-neighbourhood distance of sampled output texels (wrapping) over that of sampled
/// exemplar texels to exemplar neighbourhoods at least 5 texels away; exemplar neighbourhoods
/// on a grid of stride 2.
fn coherence(exemplar: &AppearanceImage, output: &AppearanceImage, seed: u64) -> f64 {
    let (w, h) = (exemplar.width as i64, exemplar.height as i64);
    if w <= 2 * RADIUS + 1 || h <= 2 * RADIUS + 1 {
        return 1.0;
    }
    let candidates: Vec<(i64, i64)> = (RADIUS..h - RADIUS)
        .step_by(2)
        .flat_map(|y| (RADIUS..w - RADIUS).step_by(2).map(move |x| (x, y)))
        .collect();
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let output_samples: Vec<(i64, i64)> = (0..SAMPLES)
        .map(|_| {
            (
                rng.random_range(0..output.width as i64),
                rng.random_range(0..output.height as i64),
            )
        })
        .collect();
    let exemplar_samples: Vec<(i64, i64)> = (0..SAMPLES)
        .map(|_| {
            (
                rng.random_range(RADIUS..w - RADIUS),
                rng.random_range(RADIUS..h - RADIUS),
            )
        })
        .collect();
    let nearest =
        |image: &AppearanceImage, (x, y): (i64, i64), wrap: bool, exclude_self: bool| -> f64 {
            let centres = candidates
                .iter()
                .copied()
                .filter(|&(cx, cy)| !exclude_self || (cx - x).abs().max((cy - y).abs()) >= 5);
            nearest_distance(&neighbourhood(image, x, y, wrap), exemplar, centres)
        };
    let output_mean: f64 = output_samples
        .par_iter()
        .map(|&s| nearest(output, s, true, false))
        .sum::<f64>()
        / SAMPLES as f64;
    let exemplar_mean: f64 = exemplar_samples
        .par_iter()
        .map(|&s| nearest(exemplar, s, false, true))
        .sum::<f64>()
        / SAMPLES as f64;
    if exemplar_mean <= 0.0 {
        return if output_mean <= 0.0 {
            1.0
        } else {
            f64::INFINITY
        };
    }
    output_mean / exemplar_mean
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_stopped_search_finds_exactly_the_least_full_distance() {
        let (width, height, dimensions) = (20u32, 18u32, 3usize);
        let exemplar = crate::synth::appearance::test_image(width, height, dimensions);
        let output = AppearanceImage {
            values: exemplar.values.iter().map(|v| v * 0.8 + 0.1).collect(),
            ..exemplar.clone()
        };
        let centres: Vec<(i64, i64)> = (RADIUS..height as i64 - RADIUS)
            .flat_map(|y| (RADIUS..width as i64 - RADIUS).map(move |x| (x, y)))
            .collect();
        let side = (2 * RADIUS + 1) as usize;
        for (x, y, wrap) in [(0, 0, true), (7, 9, true), (19, 17, true), (5, 5, false)] {
            let query = neighbourhood(&output, x, y, wrap);
            // Every full sum, in the same order, then the least.
            let full = centres
                .iter()
                .map(|&(cx, cy)| {
                    let mut total = 0.0f32;
                    for (row, dy) in (-RADIUS..=RADIUS).enumerate() {
                        for (column, dx) in (-RADIUS..=RADIUS).enumerate() {
                            let p = &query[(row * side + column) * dimensions..][..dimensions];
                            let q = exemplar.texel((cx + dx) as u32, (cy + dy) as u32);
                            total += p.iter().zip(q).map(|(u, v)| (u - v) * (u - v)).sum::<f32>();
                        }
                    }
                    total.sqrt()
                })
                .fold(f32::INFINITY, f32::min) as f64;
            let stopped = nearest_distance(&query, &exemplar, centres.iter().copied());
            assert_eq!(stopped.to_bits(), full.to_bits(), "at ({x}, {y})");
        }
    }
}
