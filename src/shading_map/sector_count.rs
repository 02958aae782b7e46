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

/// One candidate count and its median leave-one-out RMS (the capture's radiance).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SectorCountScore {
    pub count: usize,
    pub leave_one_out_rms: f64,
}

/// The count picked and every candidate's score, in the order given.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SectorCountChoice {
    pub count: usize,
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

/// The median over the images of each one's leave-one-out RMS, for least-squares sectors of
/// `count`; `gram` is [`gram_matrix`] (mean products per value).
fn leave_one_out_rms(
    lights: &[(f32, f64)],
    gram: &[f64],
    slice_count: usize,
    count: usize,
    first_deg: f32,
    a_max: f64,
) -> Result<f64> {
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
    Ok(median(&errors).unwrap_or(f64::INFINITY))
}

/// Of `candidates` (each 1 to 64), the sector count whose least-squares sectors of
/// `slice_count` slices (the first centred on `first_deg`) predict each image of `images`
/// best from the others, by the median RMS; the smaller count where two tie.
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
    let scores = candidates
        .iter()
        .map(|&count| {
            leave_one_out_rms(&lights, &gram, slice_count, count, first_deg, a_max).map(
                |leave_one_out_rms| SectorCountScore {
                    count,
                    leave_one_out_rms,
                },
            )
        })
        .collect::<Result<Vec<_>>>()?;
    let count = scores
        .iter()
        .min_by(|a, b| {
            a.leave_one_out_rms
                .total_cmp(&b.leave_one_out_rms)
                .then(a.count.cmp(&b.count))
        })
        .expect("at least one candidate")
        .count;
    Ok(SectorCountChoice { count, scores })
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
            let all = leave_one_out_rms(&lights, &gram, 6, count, 12.0, a_max).unwrap();
            let median_refitted = median(&refitted).unwrap();
            assert!(
                (all - median_refitted).abs() < 1e-9 * median_refitted.max(1.0),
                "{count} sectors: {all} against {median_refitted}"
            );
        }
    }
}
