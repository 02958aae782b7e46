//! Beyond the paper: how K sectors of light azimuth are made from a dome. Eq. 1 within each
//! sector sorts the sector's lights by radiance and interpolates the two around each target,
//! which mixes lights of different azimuths in a sector and leaves a sparsely lit sector to
//! its few images. The least-squares fit instead asks for the K x N slices that, read the way
//! the renderers read them (linear between the two sectors around the light's azimuth and the
//! two slices around its radiance), best reproduce every captured image, with a small penalty
//! on the second differences along radiance and around the circle of azimuth: a gap between
//! lit sectors is bridged by its neighbours, and each image weighs in on the four slices its
//! light falls between. Slice 0 stays black, and since radiance r itself (every texel's average
//! rising linearly with r, in every sector) is both reproduced exactly and unpenalized, every
//! slice keeps its target average: the fitted sectors blend as Eq. 1's do. (Where the fit
//! undershoots below black, the slice is clamped and scaled back to its target.)
//!
//! The normal equations depend only on the lights, so they are solved once (banded, by
//! [`crate::banded_solve`]) for a weight per slice and image, and each slice is that weighted
//! sum of the images: Eq. 1 with more than two images per slice.

use glam::Vec3;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use super::linearize::checked_radiances;
use super::map::ShadingMap;
use super::sectors::{
    azimuth_difference, bracket_azimuth, dome_metadata, evenly_spaced_centres, AzimuthSectors,
};
use crate::banded_solve::BandedMatrix;
use crate::capture::CapturedImage;
use crate::error::Result;
use crate::linear_image::LinearImage;

/// How the maps of K > 1 sectors are made (one sector is always the paper's Eq. 1 map).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
#[cfg_attr(feature = "cli", derive(clap::ValueEnum))]
pub enum SectorFit {
    /// Every slice of every sector fitted at once to every image, as the lookup reads them.
    #[default]
    LeastSquares,
    /// Eq. 1 within each sector, from the images in it (at least the 3 nearest by azimuth).
    PerSector,
}

impl SectorFit {
    pub const ALL: [SectorFit; 2] = [SectorFit::LeastSquares, SectorFit::PerSector];

    /// The name on the command line and in files.
    pub fn name(self) -> &'static str {
        match self {
            SectorFit::LeastSquares => "least-squares",
            SectorFit::PerSector => "per-sector",
        }
    }
}

/// How evaluation tables name a map of `count` sectors made by `fit`: "1 sector" (the paper's
/// map, whatever the fit), "K sectors" (least squares), "K sectors, Eq. 1 each".
pub fn sector_map_label(count: usize, fit: SectorFit) -> String {
    match (count, fit) {
        (1, _) => "1 sector".into(),
        (_, SectorFit::LeastSquares) => format!("{count} sectors"),
        (_, SectorFit::PerSector) => format!("{count} sectors, Eq. 1 each"),
    }
}

/// The (count, fit) pairs an evaluation of `counts` and `fits` makes: one sector once.
pub fn sector_maps_to_evaluate(counts: &[usize], fits: &[SectorFit]) -> Vec<(usize, SectorFit)> {
    let mut pairs = Vec::new();
    for &fit in fits {
        for &count in counts {
            let pair = (
                count,
                if count == 1 {
                    SectorFit::PerSector
                } else {
                    fit
                },
            );
            if !pairs.contains(&pair) {
                pairs.push(pair);
            }
        }
    }
    pairs
}

impl std::fmt::Display for SectorFit {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// The weights of the smoothness penalties against the images, at K sectors: along radiance
/// `RADIANCE_SMOOTHNESS / K` in each sector, so that the sectors together weigh as one map's
/// penalty (and sectors that all agree, as around a single arc, are the same fit for any K);
/// around the circle `AZIMUTH_SMOOTHNESS * K`, as second differences shrink with the spacing.
/// Measured with `eval --holdout` on the shared domes (median RMS of every light off the arc,
/// left out in turn), these equal 0.01 each at 8 sectors: 0.001 to 0.03 there differ by under
/// 10%, 0.1 and up blur the gold leaf of realrti-item4 (0.0055 against 0.0047); a constant
/// azimuth weight loses on item4 from 16 sectors (0.0059 against 0.0054 at 24), its K^3 (the
/// curvature's own scaling) on realrti-item1 (0.0032 against 0.0027 at 16).
pub const RADIANCE_SMOOTHNESS: f64 = 0.08;
pub const AZIMUTH_SMOOTHNESS: f64 = 0.00125;

/// Weights below this (relative to the image's share of the slice) are skipped when slices are
/// summed: they move no texel by a representable amount.
const NEGLIGIBLE_WEIGHT: f64 = 1e-7;

/// Unknown (slice, sector) for slice 1..N (slice 0 is black), slice-major so that the normal
/// matrix is banded: neighbours in azimuth lie within K of each other, in radiance 2K.
fn unknown(slice: usize, sector: usize, sectors: usize) -> usize {
    (slice - 1) * sectors + sector
}

/// The lookup's weights on the unknowns for a light at `azimuth_deg` of average radiance
/// `radiance`: the two sectors around it times the two slices around r (at most 4 entries).
pub(super) fn lookup_weights(
    centres_deg: &[f32],
    slice_count: usize,
    a_max: f64,
    azimuth_deg: f32,
    radiance: f64,
) -> Vec<(usize, f64)> {
    let (lower, upper, azimuth_weight) = bracket_azimuth(centres_deg, azimuth_deg);
    let top = (slice_count - 1) as f64;
    let layer = (radiance / a_max * top).clamp(0.0, top);
    let below = (layer.floor() as usize).min(slice_count - 2);
    let slice_weight = layer - below as f64;
    let azimuth_weight = azimuth_weight as f64;
    let mut weights: Vec<(usize, f64)> = Vec::with_capacity(4);
    for (sector, a) in [(lower, 1.0 - azimuth_weight), (upper, azimuth_weight)] {
        for (slice, s) in [(below, 1.0 - slice_weight), (below + 1, slice_weight)] {
            if slice == 0 || a * s == 0.0 {
                continue;
            }
            let index = unknown(slice, sector, centres_deg.len());
            match weights.iter_mut().find(|(u, _)| *u == index) {
                Some(entry) => entry.1 += a * s,
                None => weights.push((index, a * s)),
            }
        }
    }
    weights
}

/// Adds `smoothness` times the square of the linear form `row` (unknown, coefficient) to the
/// normal matrix.
fn add_penalty(matrix: &mut BandedMatrix, row: &[(usize, f64)], smoothness: f64) {
    for &(p, a) in row {
        for &(q, b) in row {
            if p >= q {
                matrix.add(p, q, smoothness * a * b);
            }
        }
    }
}

/// The weight of every image in every slice of every sector: `weights[unknown][image]`.
pub(super) fn slice_weights(
    centres_deg: &[f32],
    slice_count: usize,
    a_max: f64,
    lights: &[(f32, f64)],
) -> Result<Vec<Vec<f64>>> {
    let sectors = centres_deg.len();
    let radiance_smoothness = RADIANCE_SMOOTHNESS / sectors as f64;
    let azimuth_smoothness = AZIMUTH_SMOOTHNESS * sectors as f64;
    let size = (slice_count - 1) * sectors;
    let mut matrix = BandedMatrix::zeros(size, 2 * sectors);
    let rows: Vec<Vec<(usize, f64)>> = lights
        .iter()
        .map(|&(azimuth, radiance)| {
            lookup_weights(centres_deg, slice_count, a_max, azimuth, radiance)
        })
        .collect();
    for row in &rows {
        add_penalty(&mut matrix, row, 1.0);
    }
    for slice in 1..slice_count {
        for sector in 0..sectors {
            // Along radiance: S(j-1) - 2 S(j) + S(j+1), with S(0) black.
            if slice + 1 < slice_count {
                let mut row = vec![
                    (unknown(slice, sector, sectors), -2.0),
                    (unknown(slice + 1, sector, sectors), 1.0),
                ];
                if slice > 1 {
                    row.push((unknown(slice - 1, sector, sectors), 1.0));
                }
                add_penalty(&mut matrix, &row, radiance_smoothness);
            }
            // Around the circle: the sectors before and after (one and the same of two).
            if sectors > 1 {
                let mut row = vec![(unknown(slice, sector, sectors), -2.0)];
                for neighbour in [(sector + sectors - 1) % sectors, (sector + 1) % sectors] {
                    let index = unknown(slice, neighbour, sectors);
                    match row.iter_mut().find(|(u, _)| *u == index) {
                        Some(entry) => entry.1 += 1.0,
                        None => row.push((index, 1.0)),
                    }
                }
                add_penalty(&mut matrix, &row, azimuth_smoothness);
            }
        }
    }
    let factor = matrix.factor()?;
    let mut weights = vec![vec![0.0; lights.len()]; size];
    for (image, row) in rows.iter().enumerate() {
        let mut column = vec![0.0; size];
        for &(index, value) in row {
            column[index] = value;
        }
        factor.solve(&mut column);
        for (slice_weights, value) in weights.iter_mut().zip(column) {
            slice_weights[image] = value;
        }
    }
    Ok(weights)
}

/// Each image's light azimuth and average radiance (`radiances`): all the fit needs of it.
pub(super) fn sector_lights(images: &[&CapturedImage], radiances: &[f64]) -> Vec<(f32, f64)> {
    images
        .iter()
        .zip(radiances)
        .map(|(image, &radiance)| (image.light.azimuth_deg, radiance))
        .collect()
}

/// The images whose lights the fit weighs directly on the sector at `centre_deg`: those less
/// than one sector spacing away in azimuth (the others reach it through its neighbours).
pub fn fitted_members(images: &[&CapturedImage], centre_deg: f32, spacing_deg: f32) -> Vec<usize> {
    (0..images.len())
        .filter(|&index| {
            azimuth_difference(centre_deg, images[index].light.azimuth_deg).abs() < spacing_deg
        })
        .collect()
}

/// `count` sectors of light azimuth (the first centred on `first_deg`) of `slice_count`
/// slices fitted by least squares to `images` (lit from above the horizon, of one size).
pub fn fit_sectors(
    images: &[&CapturedImage],
    slice_count: usize,
    count: usize,
    first_deg: f32,
) -> Result<AzimuthSectors> {
    let (radiances, a_max) = checked_radiances(images, slice_count)?;
    let centres_deg = evenly_spaced_centres(first_deg, count);
    let weights = slice_weights(
        &centres_deg,
        slice_count,
        a_max,
        &sector_lights(images, &radiances),
    )?;
    let metadata = dome_metadata(images, radiances, a_max, slice_count);
    let (width, height) = (images[0].image.width, images[0].image.height);
    let mut fitted = weighted_sums(images, &weights, width, height);
    fitted
        .par_iter_mut()
        .enumerate()
        .for_each(|(index, slice)| {
            let target = metadata.slice_radiances[index / count + 1];
            // Clamping raised the average where the fit undershot; scaled back to the target,
            // the slice blends with the others as Eq. 1's slices do.
            let measured = slice.average_radiance();
            if measured > target {
                let scale = (target / measured) as f32;
                slice.pixels.iter_mut().for_each(|pixel| *pixel *= scale);
            }
        });
    // Unknowns are slice-major (slice 1 of every sector, then slice 2, ...): the i-th
    // fitted image is sector i mod K's next slice.
    let mut maps: Vec<ShadingMap> = (0..count)
        .map(|_| ShadingMap {
            slices: vec![LinearImage::new(width, height)],
            metadata: metadata.clone(),
        })
        .collect();
    for (index, slice) in fitted.into_iter().enumerate() {
        maps[index % count].slices.push(slice);
    }
    AzimuthSectors::new(centres_deg, maps)
}

/// Texels of one block of the weighted sums: every image's block (47 images of 2048 texels
/// take 1.1 MB) stays in the cache while every slice's sum of them is made.
const SUM_BLOCK: usize = 2048;

/// Every slice's weighted sum of the images (`weights[slice][image]`), clamped at black: where
/// the fit undershoots between a bright and a dark image (its weights are not all positive),
/// negative radiance would only be clipped later, by every renderer, and would break the
/// compressed models' fits. Summed in f32 block by block of texels, in parallel over blocks:
/// each image is read from memory once for all the slices, not once per slice, and each texel's
/// sum runs over the images in their order, whatever the thread count.
fn weighted_sums(
    images: &[&CapturedImage],
    weights: &[Vec<f64>],
    width: u32,
    height: u32,
) -> Vec<LinearImage> {
    let texels = width as usize * height as usize;
    // Per slice, the images that count and their weights.
    let terms: Vec<Vec<(usize, f32)>> = weights
        .iter()
        .map(|slice_weights| {
            let largest = slice_weights.iter().fold(0.0f64, |m, w| m.max(w.abs()));
            slice_weights
                .iter()
                .enumerate()
                .filter(|(_, weight)| weight.abs() > NEGLIGIBLE_WEIGHT * largest)
                .map(|(image, &weight)| (image, weight as f32))
                .collect()
        })
        .collect();
    let mut sums: Vec<Vec<Vec3>> = vec![vec![Vec3::ZERO; texels]; weights.len()];
    // Block b of every slice's sum, for the block's worker alone.
    let mut blocks: Vec<Vec<&mut [Vec3]>> = (0..texels.div_ceil(SUM_BLOCK))
        .map(|_| Vec::with_capacity(weights.len()))
        .collect();
    for sum in &mut sums {
        for (block, chunk) in blocks.iter_mut().zip(sum.chunks_mut(SUM_BLOCK)) {
            block.push(chunk);
        }
    }
    blocks
        .into_par_iter()
        .enumerate()
        .for_each(|(block, mut outputs)| {
            let start = block * SUM_BLOCK;
            for (output, slice_terms) in outputs.iter_mut().zip(&terms) {
                let end = start + output.len();
                for &(image, weight) in slice_terms {
                    let pixels = &images[image].image.pixels[start..end];
                    for (out, &pixel) in output.iter_mut().zip(pixels) {
                        *out += pixel * weight;
                    }
                }
                output.iter_mut().for_each(|out| *out = out.max(Vec3::ZERO));
            }
        });
    sums.into_iter()
        .map(|pixels| LinearImage {
            width,
            height,
            pixels,
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The fit reproduces r itself exactly: each slice's weights on the images' radiances sum
    /// to its target, in every sector, whatever the lights.
    #[test]
    fn every_slice_keeps_its_target_radiance() {
        let lights = [
            (0.0, 0.2),
            (20.0, 0.5),
            (95.0, 0.3),
            (100.0, 0.9),
            (250.0, 0.6),
            (300.0, 0.1),
        ];
        for sectors in [2, 3, 8] {
            let centres = evenly_spaced_centres(10.0, sectors);
            let weights = slice_weights(&centres, 6, 0.9, &lights).unwrap();
            for slice in 1..6 {
                for sector in 0..sectors {
                    let reproduced: f64 = weights[unknown(slice, sector, sectors)]
                        .iter()
                        .zip(&lights)
                        .map(|(w, &(_, radiance))| w * radiance)
                        .sum();
                    let target = slice as f64 * 0.9 / 5.0;
                    assert!(
                        (reproduced - target).abs() < 1e-9,
                        "{sectors} sectors, slice {slice}, sector {sector}: {reproduced}"
                    );
                }
            }
        }
    }
}
