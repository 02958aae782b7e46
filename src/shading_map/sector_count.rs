//! Beyond the paper: how many sectors of light azimuth a dome supports. More sectors follow
//! the shadows around the circle more closely, but each holds fewer lights, and where a
//! hand-held capture leaves azimuths sparse, a sector is left to one or two images. The
//! least-squares sectors ([`super::sector_fit`]) are a linear smoother of the images, so every
//! image's leave-one-out error is exact and cheap: its residual divided by one minus its own
//! weight in its prediction (the hat matrix's diagonal), with the squared norms of residuals
//! taken from the images' Gram matrix. `--azimuth-sectors auto` picks the count of the least
//! median leave-one-out error (the held-out evaluation's own measure) on the capture itself.

use rayon::prelude::*;
use serde::Serialize;

use super::linearize::checked_radiances;
use super::sector_fit::{lookup_weights, sector_lights, slice_weights, SectorFit};
use super::sectors::{
    check_sector_counts, evenly_spaced_centres, linearize_sectors, AzimuthSectors,
};
use crate::capture::CapturedImage;
use crate::error::{Error, Result};
use crate::statistics::median;

/// The counts `auto` chooses among.
pub const CANDIDATE_SECTOR_COUNTS: [usize; 5] = [2, 4, 8, 16, 24];

/// The leave-one-out error sums over at most about this many texels, a regular grid of them:
/// it picks one number among a few, and the Gram matrix costs images^2 x texels.
const SCORED_TEXELS: usize = 4096;

/// One candidate count and its median leave-one-out RMS (the capture's radiance), with how
/// far it lies above the least one, image by image, against the noise of that measurement.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SectorCountScore {
    pub count: usize,
    pub leave_one_out_rms: f64,
    /// The median over the images of this count's error less the least median's count's (0
    /// for that count itself).
    pub excess_over_least: f64,
    /// The standard error of that median (1.2533 sd / sqrt(images)): what the images' spread
    /// leaves uncertain.
    pub noise: f64,
}

/// The count picked and every candidate's score, in the order given.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SectorCountChoice {
    pub count: usize,
    /// The count of the least median leave-one-out RMS; `count` is smaller where the gain of
    /// this one over it is within the measurement's noise.
    pub least_error_count: usize,
    pub scores: Vec<SectorCountScore>,
}

impl SectorCountChoice {
    /// One line for a person: the pick and what the others scored.
    pub fn describe(&self) -> String {
        let scores: Vec<String> = self
            .scores
            .iter()
            .map(|score| format!("{}: {:.4}", score.count, score.leave_one_out_rms))
            .collect();
        if self.count != self.least_error_count {
            let least = self
                .scores
                .iter()
                .find(|s| s.count == self.count)
                .map_or((0.0, 0.0), |s| (s.excess_over_least, s.noise));
            return format!(
                "{} azimuth sectors: {} scored least, but {} is only {:.5} worse image by \
                 image, within the noise ({:.5}); the median leave-one-out RMS of {}",
                self.count,
                self.least_error_count,
                self.count,
                least.0,
                least.1,
                scores.join(", ")
            );
        }
        let gain = match self.gain_over_smaller() {
            Some((smaller, gain)) => format!(" ({:.1}% below {smaller} sectors)", gain * 100.0),
            None => String::new(),
        };
        format!(
            "{} azimuth sectors{gain}, the least median leave-one-out RMS of {}",
            self.count,
            scores.join(", ")
        )
    }

    /// The next smaller candidate count and how much lower the pick's error is than its, as a
    /// fraction of its error (None where the pick is the smallest candidate).
    pub fn gain_over_smaller(&self) -> Option<(usize, f64)> {
        let picked = self.scores.iter().find(|s| s.count == self.count)?;
        let smaller = self
            .scores
            .iter()
            .filter(|s| s.count < self.count)
            .max_by_key(|s| s.count)?;
        let gain = 1.0 - picked.leave_one_out_rms / smaller.leave_one_out_rms;
        Some((smaller.count, gain))
    }
}

/// Sums of the products of every two images over a regular grid of texels (all channels).
fn gram_matrix(images: &[&CapturedImage]) -> Vec<f64> {
    let (width, height) = (images[0].image.width, images[0].image.height);
    let texels = (width * height) as usize;
    let stride = ((texels as f64 / SCORED_TEXELS as f64).sqrt().ceil() as u32).max(1);
    let scored: Vec<usize> = (0..height)
        .step_by(stride as usize)
        .flat_map(|y| {
            (0..width)
                .step_by(stride as usize)
                .map(move |x| (y * width + x) as usize)
        })
        .collect();
    let count = images.len();
    let rows: Vec<Vec<f64>> = (0..count)
        .into_par_iter()
        .map(|row| {
            (0..count)
                .map(|column| {
                    scored
                        .iter()
                        .map(|&texel| {
                            let (a, b) = (
                                images[row].image.pixels[texel],
                                images[column].image.pixels[texel],
                            );
                            a.as_dvec3().dot(b.as_dvec3())
                        })
                        .sum()
                })
                .collect()
        })
        .collect();
    let per_value = (scored.len() * 3) as f64;
    rows.into_iter()
        .flatten()
        .map(|sum: f64| sum / per_value)
        .collect()
}

/// Each image's leave-one-out RMS, for least-squares sectors of `count`; `gram` is
/// [`gram_matrix`] (mean products per value).
fn leave_one_out_errors(
    lights: &[(f32, f64)],
    gram: &[f64],
    slice_count: usize,
    count: usize,
    first_deg: f32,
    a_max: f64,
) -> Result<Vec<f64>> {
    let centres_deg = evenly_spaced_centres(first_deg, count);
    let weights = slice_weights(&centres_deg, slice_count, a_max, lights)?;
    let images = lights.len();
    let errors: Vec<f64> = (0..images)
        .into_par_iter()
        .map(|image| {
            let (azimuth, radiance) = lights[image];
            // The residual's weights on the images: this image less its prediction.
            let mut residual = vec![0.0; images];
            for (unknown, value) in
                lookup_weights(&centres_deg, slice_count, a_max, azimuth, radiance)
            {
                for (r, w) in residual.iter_mut().zip(&weights[unknown]) {
                    *r -= value * w;
                }
            }
            let own = -residual[image];
            residual[image] += 1.0;
            let squared: f64 = (0..images)
                .map(|row| {
                    let gram_row = &gram[row * images..(row + 1) * images];
                    residual[row]
                        * residual
                            .iter()
                            .zip(gram_row)
                            .map(|(r, g)| r * g)
                            .sum::<f64>()
                })
                .sum();
            squared.max(0.0).sqrt() / (1.0 - own).abs().max(1e-6)
        })
        .collect();
    Ok(errors)
}

/// The smallest count no larger than `least` whose excess over it is within its noise
/// (`least` itself has none).
fn smallest_within_noise(scores: &[SectorCountScore], least: usize) -> usize {
    scores
        .iter()
        .filter(|score| score.count <= least)
        .filter(|score| score.excess_over_least <= score.noise)
        .map(|score| score.count)
        .min()
        .unwrap_or(least)
}

/// The median of `values` and its standard error: 1.2533 sigma / sqrt(count), the median's
/// of a normal sample, with sigma estimated robustly (1.4826 times the median absolute
/// deviation), since a few images with large errors would otherwise make every gain look like
/// noise.
fn median_and_noise(values: &[f64]) -> (f64, f64) {
    let finite: Vec<f64> = values.iter().copied().filter(|v| v.is_finite()).collect();
    let Some(middle) = median(&finite) else {
        return (f64::INFINITY, 0.0);
    };
    let deviations: Vec<f64> = finite.iter().map(|v| (v - middle).abs()).collect();
    let sigma = 1.4826 * median(&deviations).unwrap_or(0.0);
    (middle, 1.2533 * sigma / (finite.len() as f64).sqrt())
}

/// Of `candidates` (each 1 to 64), the sector count whose least-squares sectors of
/// `slice_count` slices (the first centred on `first_deg`) predict each image of `images`
/// best from the others, by the median RMS; but the smallest count whose errors, image by
/// image, lie above that count's by no more than the noise of their median difference: a
/// gain the measurement cannot tell from chance buys no sectors.
pub fn choose_sector_count(
    images: &[&CapturedImage],
    slice_count: usize,
    first_deg: f32,
    candidates: &[usize],
) -> Result<SectorCountChoice> {
    check_sector_counts(candidates)?;
    if candidates.is_empty() || images.len() < 2 {
        return Err(Error::parameter(
            "sector count choice",
            format!("{} candidates, {} images", candidates.len(), images.len()),
            "at least one candidate count and two images (one left out of the others)",
        ));
    }
    let (radiances, a_max) = checked_radiances(images, slice_count)?;
    let lights = sector_lights(images, &radiances);
    let gram = gram_matrix(images);
    let errors = candidates
        .iter()
        .map(|&count| leave_one_out_errors(&lights, &gram, slice_count, count, first_deg, a_max))
        .collect::<Result<Vec<_>>>()?;
    let medians: Vec<f64> = errors.iter().map(|e| median_and_noise(e).0).collect();
    let least = (0..candidates.len())
        .min_by(|&a, &b| {
            medians[a]
                .total_cmp(&medians[b])
                .then(candidates[a].cmp(&candidates[b]))
        })
        .expect("at least one candidate");
    let scores: Vec<SectorCountScore> = candidates
        .iter()
        .zip(&errors)
        .zip(&medians)
        .map(|((&count, own), &leave_one_out_rms)| {
            // Paired, image by image: the images' own spread (bright and dark, dense and
            // sparse azimuths) cancels, and what is left is the counts' difference.
            let differences: Vec<f64> =
                own.iter().zip(&errors[least]).map(|(a, b)| a - b).collect();
            let (excess_over_least, noise) = median_and_noise(&differences);
            SectorCountScore {
                count,
                leave_one_out_rms,
                excess_over_least,
                noise,
            }
        })
        .collect();
    let count = smallest_within_noise(&scores, candidates[least]);
    Ok(SectorCountChoice {
        count,
        least_error_count: candidates[least],
        scores,
    })
}

/// Least-squares sectors of the count [`choose_sector_count`] picks among
/// [`CANDIDATE_SECTOR_COUNTS`] (`--azimuth-sectors auto`), and how it picked it.
pub fn fit_picked_sectors(
    images: &[&CapturedImage],
    slice_count: usize,
    first_deg: f32,
) -> Result<(AzimuthSectors, SectorCountChoice)> {
    let choice = choose_sector_count(images, slice_count, first_deg, &CANDIDATE_SECTOR_COUNTS)?;
    let sectors = linearize_sectors(
        images,
        slice_count,
        choice.count,
        first_deg,
        SectorFit::LeastSquares,
    )?;
    Ok((sectors, choice))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn score(count: usize, excess_over_least: f64, noise: f64) -> SectorCountScore {
        SectorCountScore {
            count,
            leave_one_out_rms: 0.01 + excess_over_least,
            excess_over_least,
            noise,
        }
    }

    /// A gain within the noise buys no sectors; one beyond it does; a larger count than the
    /// least one's is never taken, however noisy.
    #[test]
    fn a_gain_within_the_noise_picks_the_smaller_count() {
        let scores = [
            score(2, 0.004, 0.001),
            score(4, 0.0008, 0.001),
            score(8, 0.0, 0.0),
            score(16, 0.0001, 0.01),
        ];
        assert_eq!(smallest_within_noise(&scores, 8), 4);
        let clear = [
            score(2, 0.004, 0.001),
            score(4, 0.002, 0.001),
            score(8, 0.0, 0.0),
        ];
        assert_eq!(smallest_within_noise(&clear, 8), 8);
        let (middle, noise) = median_and_noise(&[1.0, 2.0, 3.0, f64::NAN]);
        assert_eq!(middle, 2.0);
        // Deviations 1, 0, 1: their median 1, so sigma 1.4826.
        assert!(
            (noise - 1.2533 * 1.4826 / 3f64.sqrt()).abs() < 1e-12,
            "{noise}"
        );
        assert_eq!(median_and_noise(&[]), (f64::INFINITY, 0.0));
    }

    /// The hat matrix's leave-one-out residual is the residual of the fit made without the
    /// image (at the same slice targets), for every image.
    #[test]
    fn the_shortcut_is_the_fit_without_the_image() {
        let lights: Vec<(f32, f64)> = (0..14)
            .map(|index| {
                let azimuth = (index as f32 * 47.0).rem_euclid(360.0);
                (azimuth, 0.05 + 0.06 * ((index * 5) % 9) as f64)
            })
            .collect();
        let a_max = lights.iter().map(|l| l.1).fold(0.0, f64::max);
        let images = lights.len();
        // A Gram matrix of images that are unit vectors: squared norms are plain sums.
        let gram: Vec<f64> = (0..images * images)
            .map(|i| if i / images == i % images { 1.0 } else { 0.0 })
            .collect();
        for count in [2, 5, 8] {
            let centres = evenly_spaced_centres(12.0, count);
            let mut refitted = Vec::new();
            for held in 0..images {
                let others: Vec<(f32, f64)> = (0..images)
                    .filter(|&i| i != held)
                    .map(|i| lights[i])
                    .collect();
                let weights = slice_weights(&centres, 6, a_max, &others).unwrap();
                let (azimuth, radiance) = lights[held];
                let mut prediction = vec![0.0; images];
                for (unknown, value) in lookup_weights(&centres, 6, a_max, azimuth, radiance) {
                    for (slot, other) in (0..images).filter(|&i| i != held).enumerate() {
                        prediction[other] += value * weights[unknown][slot];
                    }
                }
                prediction[held] -= 1.0;
                refitted.push(prediction.iter().map(|p| p * p).sum::<f64>().sqrt());
            }
            let all = median(&leave_one_out_errors(&lights, &gram, 6, count, 12.0, a_max).unwrap())
                .unwrap();
            let median_refitted = median(&refitted).unwrap();
            assert!(
                (all - median_refitted).abs() < 1e-9 * median_refitted.max(1.0),
                "{count} sectors: {all} against {median_refitted}"
            );
        }
    }
}
