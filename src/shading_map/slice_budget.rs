//! Only the slices a scene needs (DESIGN.md section 2): the fewest slices N whose map still
//! reproduces the photographs it was made of. A map read at an image's own average radiance
//! (the paper's lookup, r = a_i) should give back that image; with few slices it gives a blend
//! of the two slices around a_i instead. The error is that difference's RMS over every image,
//! texel and channel, in the capture's radiance (0..1 for LDR photographs).

use rayon::prelude::*;
use serde::Serialize;

use super::linearize::{linearize, Linearization, MIN_SLICES};
use super::map::ShadingMap;
use super::sectors::{bracket_azimuth, AsSectors};
use crate::capture::CapturedImage;
use crate::error::{Error, Result};

/// The most slices the search tries: past it, more slices add storage and no accuracy a
/// capture of ~10 images can show.
pub const MAX_AUTO_SLICES: usize = 64;

/// The slice count a budget picked, and the error of every count tried.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SliceChoice {
    pub slices: usize,
    pub rms: f64,
    pub max_rms: f64,
    /// (slices, RMS) of every count tried, fewest first.
    pub tried: Vec<(usize, f64)>,
}

/// RMS of the material (a lone map is one sector) read at each image's average radiance, and
/// of several sectors at its light's azimuth, against the image itself.
pub fn reproduction_error(
    images: &[CapturedImage],
    material: &(impl AsSectors<ShadingMap> + Sync),
) -> f64 {
    let maps = material.sector_maps();
    let map = &maps[0];
    let a_max = map.metadata.a_max;
    let top = (map.slice_count() - 1) as f64;
    // Per image, in order; texels summed in row order: the same sum at any thread count.
    let sums: Vec<f64> = images
        .par_iter()
        .map(|image| {
            let layer = if a_max > 0.0 {
                (image.image.average_radiance() / a_max * top) as f32
            } else {
                0.0
            };
            let (lower, weight) = (layer.floor() as usize, layer.fract());
            let lower = lower.min(map.slice_count() - 1);
            let upper = (lower + 1).min(map.slice_count() - 1);
            // The two sectors around the light (one map: itself), blended as two slices are.
            let (first, second, between) =
                bracket_azimuth(material.sector_centres_deg(), image.light.azimuth_deg);
            let read = |sector: &ShadingMap, texel: usize| {
                let (b, a) = (
                    sector.slices[lower].pixels[texel],
                    sector.slices[upper].pixels[texel],
                );
                b + (a - b) * weight
            };
            image
                .image
                .pixels
                .iter()
                .enumerate()
                .map(|(texel, &photo)| {
                    let mut predicted = read(&maps[first], texel);
                    if first != second && between > 0.0 {
                        predicted = predicted.lerp(read(&maps[second], texel), between);
                    }
                    (predicted - photo).as_dvec3().length_squared()
                })
                .sum::<f64>()
        })
        .collect();
    let samples = images
        .iter()
        .map(|image| image.image.pixels.len() * 3)
        .sum::<usize>()
        .max(1);
    (sums.iter().sum::<f64>() / samples as f64).sqrt()
}

/// Checks an error budget (`name` as the user set it): a positive, finite RMS in `units`.
/// The slice budget, the model budget and the build's option share it.
pub fn check_error_budget(name: &'static str, max_rms: f64, units: &str) -> Result<()> {
    if max_rms.is_finite() && max_rms > 0.0 {
        return Ok(());
    }
    Err(Error::parameter(
        name,
        max_rms,
        format!("a positive RMS in {units} (0..1 for 8-bit photographs), e.g. 0.01"),
    ))
}

/// Linearizes with the fewest slices (from [`MIN_SLICES`] up to [`MAX_AUTO_SLICES`]) whose map
/// reproduces the images within an RMS of `max_rms`.
pub fn fewest_slices(
    images: &[CapturedImage],
    max_rms: f64,
) -> Result<(Linearization, SliceChoice)> {
    check_error_budget("max error", max_rms, "the capture's radiance")?;
    let (mut linearization, choice) = fewest_within(max_rms, |slices| {
        let linearization = linearize(images, slices)?;
        let rms = reproduction_error(images, &linearization.map);
        Ok((linearization, rms))
    })?;
    linearization.slice_choice = Some(choice.clone());
    Ok((linearization, choice))
}

/// The search of every slice budget: `make(slices)` (a material and its reproduction RMS) for
/// [`MIN_SLICES`] slices up to [`MAX_AUTO_SLICES`], the first within `max_rms` kept with the
/// record of every count tried. The one map's search and the sectors' share it.
pub fn fewest_within<T>(
    max_rms: f64,
    mut make: impl FnMut(usize) -> Result<(T, f64)>,
) -> Result<(T, SliceChoice)> {
    let mut tried = Vec::new();
    for slices in MIN_SLICES..=MAX_AUTO_SLICES {
        let (made, rms) = make(slices)?;
        tried.push((slices, rms));
        if rms <= max_rms {
            let choice = SliceChoice {
                slices,
                rms,
                max_rms,
                tried,
            };
            return Ok((made, choice));
        }
    }
    Err(budget_unreached(max_rms, &tried))
}

/// The error where no slice count tried, (slices, RMS) each, reaches `max_rms`: it names the
/// best of them.
fn budget_unreached(max_rms: f64, tried: &[(usize, f64)]) -> Error {
    let (best, best_rms) = tried
        .iter()
        .copied()
        .min_by(|a, b| a.1.total_cmp(&b.1))
        .unwrap_or((MIN_SLICES, f64::INFINITY));
    Error::parameter(
        "max error",
        max_rms,
        format!(
            "an RMS some slice count up to {MAX_AUTO_SLICES} reaches: the best is {best_rms:.6} \
             with {best} slices"
        ),
    )
}
