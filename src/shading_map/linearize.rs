//! Linearization (paper Eq. 1): resample the captured stack into N slices whose average
//! radiance rises linearly, r_i = i * a_max / (N - 1), each slice the linear interpolation of
//! the two images whose average radiances bracket r_i.

use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use super::map::{ShadingMap, ShadingMapMetadata};
use crate::capture::CapturedImage;
use crate::error::{Error, Result};
use crate::linear_image::LinearImage;

/// Where one slice came from: `weight` of `upper` and `1 - weight` of `lower` (None = black).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SliceSource {
    pub target_radiance: f64,
    pub lower: Option<usize>,
    pub upper: Option<usize>,
    pub weight: f32,
}

/// A shading map and how it was made.
#[derive(Debug, Clone)]
pub struct Linearization {
    pub map: ShadingMap,
    pub slice_sources: Vec<SliceSource>,
    pub warnings: Vec<String>,
    /// How the slice count was picked, where an error budget picked it
    /// ([`super::slice_budget::fewest_slices`]).
    pub slice_choice: Option<super::slice_budget::SliceChoice>,
}

/// The fewest slices: black and the brightest image.
pub const MIN_SLICES: usize = 2;
/// More slices than this add storage, not information, for ~10 captured images.
pub const MAX_SLICES: usize = 256;

/// Linearizes images that share one size (as `load_capture` returns them, sorted by elevation).
pub fn linearize(images: &[CapturedImage], slice_count: usize) -> Result<Linearization> {
    let images: Vec<&CapturedImage> = images.iter().collect();
    linearize_to(&images, slice_count, None)
}

/// [`linearize`] to the targets of `a_max` where given (never below the brightest image's
/// average radiance, the default). Targets above the brightest image are that image scaled to them: what
/// one sector of light azimuth ([`super::sectors`]) needs to share the whole capture's slices.
pub fn linearize_to(
    images: &[&CapturedImage],
    slice_count: usize,
    a_max: Option<f64>,
) -> Result<Linearization> {
    let (radiances, brightest_radiance) = checked_radiances(images, slice_count)?;
    let a_max = a_max.map_or(brightest_radiance, |a_max| a_max.max(brightest_radiance));

    let mut warnings = Vec::new();
    let mut order: Vec<usize> = (0..images.len()).collect();
    order.sort_by(|&a, &b| radiances[a].total_cmp(&radiances[b]).then(a.cmp(&b)));
    let out_of_order: Vec<usize> = (1..images.len())
        .filter(|&i| radiances[i] < radiances[i - 1])
        .collect();
    if let Some(&first) = out_of_order.first() {
        warnings.push(format!(
            "average radiance does not rise with light elevation at {} of {} images (first: \
             {:.4} at {:.1} deg after {:.4} at {:.1} deg); images are sorted by radiance instead",
            out_of_order.len(),
            images.len(),
            radiances[first],
            images[first].light.elevation_deg,
            radiances[first - 1],
            images[first - 1].light.elevation_deg,
        ));
    }
    // Knots of the piecewise-linear stack: black at radiance 0, then the images by radiance.
    let knots: Vec<(f64, Option<usize>)> = std::iter::once((0.0, None))
        .chain(order.iter().map(|&index| (radiances[index], Some(index))))
        .collect();
    let slice_sources: Vec<SliceSource> = (0..slice_count)
        .map(|slice| {
            let target = slice as f64 * a_max / (slice_count - 1) as f64;
            slice_source(&knots, target)
        })
        .collect();

    warnings.extend(rescaled_photograph_warning(images, &slice_sources));
    warnings.extend(grazing_light_warning(images));

    let (width, height) = (images[0].image.width, images[0].image.height);
    let slices: Vec<LinearImage> = slice_sources
        .par_iter()
        .map(|source| blend(images, source, width, height))
        .collect();
    let slice_radiances = slice_sources.iter().map(|s| s.target_radiance).collect();
    let brightest = images[order[order.len() - 1]];
    let metadata = ShadingMapMetadata {
        a_max,
        slice_radiances,
        source_elevations_deg: images.iter().map(|i| i.light.elevation_deg).collect(),

        source_azimuths_deg: images.iter().map(|i| i.light.azimuth_deg).collect(),
        source_radiances: radiances,
        rho: default_rho(a_max, brightest.light.elevation_deg),
    };
    Ok(Linearization {
        map: ShadingMap { slices, metadata },
        slice_sources,
        warnings,
        slice_choice: None,
    })
}

/// Checks that `slice_count` slices can be made of `images` (at least one, not all black)
/// and returns each image's average radiance and the brightest of them: what every way of
/// linearizing starts from.
pub(super) fn checked_radiances(
    images: &[&CapturedImage],
    slice_count: usize,
) -> Result<(Vec<f64>, f64)> {
    if !(MIN_SLICES..=MAX_SLICES).contains(&slice_count) {
        return Err(Error::parameter(
            "slice count",
            slice_count,
            format!("{MIN_SLICES} to {MAX_SLICES} (slice 0 is black, so 1 slice holds nothing)"),
        ));
    }
    if images.is_empty() {
        return Err(Error::parameter("image count", 0, "at least 1 image"));
    }
    let radiances: Vec<f64> = images
        .par_iter()
        .map(|image| image.image.average_radiance())
        .collect();
    let brightest = radiances.iter().cloned().fold(0.0, f64::max);
    // Below this a capture is black up to 8-bit rounding noise; dividing by it would blow up.
    if brightest < crate::shading_map::map::MIN_A_MAX {
        return Err(Error::BlackCapture { a_max: brightest });
    }
    Ok((radiances, brightest))
}

/// Below this elevation a light rakes the surface: its photograph holds the long shadows the
/// lowest slices are made of.
pub const GRAZING_ELEVATION_DEG: f32 = 25.0;

/// Says where two or more slices (other than black) are one photograph times a factor (below
/// the dimmest photograph or above the brightest): those slices add storage, not shadows.
fn rescaled_photograph_warning(
    images: &[&CapturedImage],
    slice_sources: &[SliceSource],
) -> Option<String> {
    let rescaled: Vec<(usize, usize)> = slice_sources
        .iter()
        .enumerate()
        .filter_map(|(slice, source)| match (source.lower, source.upper) {
            (None, Some(image)) => Some((slice, image)),
            _ => None,
        })
        .collect();
    let name = |image: usize| {
        let path = &images[image].path;
        path.file_name().map_or_else(
            || path.display().to_string(),
            |n| n.to_string_lossy().into_owned(),
        )
    };
    let mut described = Vec::new();
    for image in rescaled
        .iter()
        .map(|&(_, image)| image)
        .collect::<std::collections::BTreeSet<_>>()
    {
        let slices: Vec<String> = rescaled
            .iter()
            .filter(|&&(_, of)| of == image)
            .map(|(slice, _)| slice.to_string())
            .collect();
        if slices.len() >= 2 {
            described.push(format!(
                "slices {} are {} rescaled",
                slices.join(", "),
                name(image)
            ));
        }
    }
    (!described.is_empty()).then(|| {
        format!(
            "{}: no photograph lies between their radiances, so they hold one photograph's \
             shadows; photographs under a lower light (or fewer slices) fill them",
            described.join("; ")
        )
    })
}

/// Says when no photograph was lit from below [`GRAZING_ELEVATION_DEG`]: the dark slices then
/// lack the long shadows of a raking light.
fn grazing_light_warning(images: &[&CapturedImage]) -> Option<String> {
    let lowest = images
        .iter()
        .map(|image| image.light.elevation_deg)
        .fold(f32::INFINITY, f32::min);
    (lowest.is_finite() && lowest >= GRAZING_ELEVATION_DEG).then(|| {
        format!(
            "no grazing light: the lowest light is at {lowest:.1} deg (none below \
             {GRAZING_ELEVATION_DEG:.0} deg), so the darkest slices lack the long shadows of a \
             raking light"
        )
    })
}

/// The knots bracketing `target`: the first knot at or above it and the one before. Since the
/// lower knot lies strictly below the target, their radiances differ and the weight is finite
/// even where images share one radiance. Above the brightest knot, that image is scaled: a
/// weight above 1 of it over black.
fn slice_source(knots: &[(f64, Option<usize>)], target: f64) -> SliceSource {
    if target <= 0.0 {
        return SliceSource {
            target_radiance: 0.0,
            lower: None,
            upper: None,
            weight: 0.0,
        };
    }
    let (top_radiance, top_image) = knots[knots.len() - 1];
    if target > top_radiance {
        return SliceSource {
            target_radiance: target,
            lower: None,
            upper: top_image,
            weight: (target / top_radiance) as f32,
        };
    }
    let upper = knots
        .iter()
        .position(|&(radiance, _)| radiance >= target)
        .unwrap_or(knots.len() - 1);
    let (upper_radiance, upper_image) = knots[upper];
    let (lower_radiance, lower_image) = knots[upper - 1];
    let weight = ((target - lower_radiance) / (upper_radiance - lower_radiance)).clamp(0.0, 1.0);
    SliceSource {
        target_radiance: target,
        lower: lower_image,
        upper: upper_image,
        weight: weight as f32,
    }
}

fn blend(images: &[&CapturedImage], source: &SliceSource, width: u32, height: u32) -> LinearImage {
    let mut slice = LinearImage::new(width, height);
    let weight = source.weight;
    match (source.lower, source.upper) {
        (_, None) => {}
        (None, Some(upper)) => {
            for (out, &u) in slice.pixels.iter_mut().zip(&images[upper].image.pixels) {
                *out = u * weight;
            }
        }
        (Some(lower), Some(upper)) => {
            let pairs = images[lower]
                .image
                .pixels
                .iter()
                .zip(&images[upper].image.pixels);
            for (out, (&l, &u)) in slice.pixels.iter_mut().zip(pairs) {
                *out = l + (u - l) * weight;
            }
        }
    }
    slice
}

/// rho such that a white Lambertian surface (f_r = 1/pi), lit from the brightest image's
/// elevation, reads exactly the top slice: r = rho * cos(theta_i) / pi = a_max.
pub fn default_rho(a_max: f64, brightest_elevation_deg: f32) -> f32 {
    // Below ~6 degrees the cosine is tiny and noisy; such a capture's brightest image is not a
    // grazing one, so this guard only keeps rho finite.
    let cos_theta = brightest_elevation_deg.to_radians().sin().max(0.1) as f64;
    (a_max * std::f64::consts::PI / cos_theta) as f32
}
