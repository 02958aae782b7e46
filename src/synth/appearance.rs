//! Appearance space (Lefebvre and Hoppe, "Appearance-space texture synthesis", 2006): each
//! texel's 3N values (every slice, every channel) projected on their leading principal
//! components, so patch matching sees all slices at once in a few numbers per texel.

use rayon::prelude::*;

use crate::principal_components::{leading_eigenvectors, second_moment};
use crate::shading_map::ShadingMap;

/// A few principal-component coordinates per texel, texel-major.
#[derive(Debug, Clone)]
pub struct AppearanceImage {
    pub width: u32,
    pub height: u32,
    pub dimensions: usize,
    pub values: Vec<f32>,
}

/// A `width` x `height` appearance image of `dims` values a texel, in -1..1 and varied with
/// no pattern a search could exploit: the search and metric tests' exemplar.
#[cfg(test)]
pub(crate) fn test_image(width: u32, height: u32, dims: usize) -> AppearanceImage {
    let values = (0..width as usize * height as usize * dims)
        .map(|i| ((i * 7919) % 101) as f32 / 50.0 - 1.0)
        .collect();
    AppearanceImage {
        width,
        height,
        dimensions: dims,
        values,
    }
}

impl AppearanceImage {
    /// The coordinates of texel (x, y).
    pub fn texel(&self, x: u32, y: u32) -> &[f32] {
        let start = (y as usize * self.width as usize + x as usize) * self.dimensions;
        &self.values[start..start + self.dimensions]
    }
}

/// Values a texel holds up to which the covariance is estimated from every texel: a map of 8
/// slices. Longer vectors (several sectors' slices, or many slices) take every `s`-th texel
/// in each direction, `s` the ceiling of the square root of their length over this, so a
/// 4-sector map of 8 slices (96 values) reads a quarter of its texels: its covariance costs 4
/// times a lone map's instead of 16 (it was the largest part of a 4-sector tile's extra time).
/// The stride never leaves fewer than [`MIN_COVARIANCE_TEXELS`] texels; the mean is still
/// every texel's.
const FULL_COVARIANCE_VALUES: usize = 24;
/// The fewest texels a subsampled covariance is estimated from (all of a smaller map): the 16,384
/// a 256x256 map of 4 sectors gives.
const MIN_COVARIANCE_TEXELS: usize = 16_384;

/// Projects every texel of `map` on the `dimensions` leading principal components of its 3N
/// values (centred; the covariance estimated from every texel, or from a regular subsample
/// of them for vectors longer than 24 values: a map of 8 slices).
pub fn appearance_space(map: &ShadingMap, dimensions: usize) -> AppearanceImage {
    let n = map.slice_count() * 3;
    let dimensions = dimensions.min(n).max(1);
    let texels = map.width() as usize * map.height() as usize;
    let vector = |texel: usize, out: &mut [f64]| {
        for (slice_index, slice) in map.slices.iter().enumerate() {
            let p = slice.pixels[texel];
            out[slice_index * 3] = p.x as f64;
            out[slice_index * 3 + 1] = p.y as f64;
            out[slice_index * 3 + 2] = p.z as f64;
        }
    };
    let mut mean = vec![0.0f64; n];
    let mut buffer = vec![0.0f64; n];
    for texel in 0..texels {
        vector(texel, &mut buffer);
        for (m, v) in mean.iter_mut().zip(&buffer) {
            *m += v;
        }
    }
    mean.iter_mut().for_each(|m| *m /= texels as f64);
    // Covariance: the second moment of the centred vectors (its scale does not move the axes).
    let width = map.width() as usize;
    let mut stride = (n.div_ceil(FULL_COVARIANCE_VALUES) as f64).sqrt().ceil() as usize;
    while stride > 1 && texels / (stride * stride) < MIN_COVARIANCE_TEXELS {
        stride -= 1;
    }
    let (rows, per_row) = (
        (map.height() as usize).div_ceil(stride),
        width.div_ceil(stride),
    );
    let covariance = second_moment(n, rows, per_row, |y, x, centred| {
        vector(y * stride * width + x * stride, centred);
        for (c, m) in centred.iter_mut().zip(&mean) {
            *c -= m;
        }
    });
    let axes = leading_eigenvectors(&covariance, n, dimensions);
    let mut values = vec![0.0f32; texels * dimensions];
    values.par_chunks_mut(dimensions).enumerate().for_each_init(
        || vec![0.0f64; n],
        |centred, (texel, out)| {
            vector(texel, centred);
            for (c, m) in centred.iter_mut().zip(&mean) {
                *c -= m;
            }
            for (value, axis) in out.iter_mut().zip(&axes) {
                *value = axis
                    .iter()
                    .zip(centred.iter())
                    .map(|(a, c)| a * c)
                    .sum::<f64>() as f32;
            }
        },
    );
    AppearanceImage {
        width: map.width(),
        height: map.height(),
        dimensions,
        values,
    }
}
