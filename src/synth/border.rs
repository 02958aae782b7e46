//! Where the tile's border runs. A toroidal synthesis has no special column or row: every
//! cyclic shift of it tiles exactly as well and holds the same texels. The border is where the
//! repetition shows when the tile is laid out, so it is placed, as artists place a tile's edge
//! in a grout line, on the column and the row across which the material varies least (each
//! lit slice's difference relative to its own mean neighbour difference, the worst slice of
//! any sector counted).

use rayon::prelude::*;

/// The cyclic shift (dx, dy) that puts the border of the `width` x `height` output whose texel
/// i is exemplar texel `source[i]` on the quietest column and row: output column dx becomes
/// column 0, row dy row 0. `brightness` is each lit slice's luminance per exemplar texel
/// (`super::lit_brightness`). Ties go to the smallest shift, so the choice is deterministic.
pub fn quietest_border(
    brightness: &[Vec<f32>],
    source: &[u32],
    width: u32,
    height: u32,
) -> (u32, u32) {
    let (w, h) = (width as usize, height as usize);
    // Luminance per lit slice, output texel order.
    let luminance: Vec<Vec<f32>> = brightness
        .par_iter()
        .map(|slice| source.iter().map(|&s| slice[s as usize]).collect())
        .collect();
    let per_slice: Vec<LineDifferences> = luminance
        .par_iter()
        .map(|values| LineDifferences::new(values, w, h))
        .collect();
    // The line whose worst slice differs least across it, relative to that slice's mean.
    let quietest = |count: usize, length: usize, pick: fn(&LineDifferences) -> &[f64]| {
        let worst_slice = |line: usize| {
            per_slice
                .iter()
                .filter(|slice| slice.mean > 0.0)
                .map(|slice| pick(slice)[line] / (length as f64 * slice.mean))
                .fold(0.0, f64::max)
        };
        (0..count)
            .map(|line| (worst_slice(line), line))
            .fold((f64::INFINITY, 0), |best, candidate| {
                if candidate.0 < best.0 {
                    candidate
                } else {
                    best
                }
            })
            .1 as u32
    };
    (
        quietest(w, h, |slice| &slice.columns),
        quietest(h, w, |slice| &slice.rows),
    )
}

/// One slice's summed differences across each column boundary (between column x - 1 and x,
/// cyclically) and each row boundary, and the mean over all neighbour pairs.
struct LineDifferences {
    columns: Vec<f64>,
    rows: Vec<f64>,
    mean: f64,
}

impl LineDifferences {
    fn new(values: &[f32], w: usize, h: usize) -> Self {
        let mut columns = vec![0.0; w];
        let mut rows = vec![0.0; h];
        for (y, (row, previous)) in values
            .chunks_exact(w)
            .zip(values.chunks_exact(w).cycle().skip(h - 1))
            .enumerate()
        {
            for (x, (column, &here)) in columns.iter_mut().zip(row).enumerate() {
                let left = row[(x + w - 1) % w];
                *column += (here as f64 - left as f64).abs();
                rows[y] += (here as f64 - previous[x] as f64).abs();
            }
        }
        let mean = (columns.iter().sum::<f64>() + rows.iter().sum::<f64>()) / (2 * w * h) as f64;
        Self {
            columns,
            rows,
            mean,
        }
    }
}

/// `source` shifted cyclically so output (dx, dy) lands at (0, 0).
pub fn shift_source(source: &[u32], width: u32, height: u32, (dx, dy): (u32, u32)) -> Vec<u32> {
    let (w, h) = (width as usize, height as usize);
    (0..h)
        .flat_map(|y| (0..w).map(move |x| (x, y)))
        .map(|(x, y)| source[((y + dy as usize) % h) * w + (x + dx as usize) % w])
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::linear_image::LinearImage;
    use crate::shading_map::{ShadingMap, ShadingMapMetadata};
    use glam::Vec3;

    /// A map whose lit slices vary as `value(x, y)` times the slice index.
    fn map(width: u32, height: u32, value: &dyn Fn(u32, u32) -> f32) -> ShadingMap {
        let slices = (0..3)
            .map(|slice| LinearImage {
                width,
                height,
                pixels: (0..height)
                    .flat_map(|y| (0..width).map(move |x| (x, y)))
                    .map(|(x, y)| Vec3::splat(value(x, y) * slice as f32))
                    .collect(),
            })
            .collect();
        ShadingMap {
            slices,
            metadata: ShadingMapMetadata {
                a_max: 2.0,
                slice_radiances: vec![0.0, 1.0, 2.0],
                source_elevations_deg: vec![],

                source_azimuths_deg: vec![],
                source_radiances: vec![],
                rho: 1.0,
            },
        }
    }

    #[test]
    fn the_border_goes_where_the_material_is_quietest() {
        // Rough everywhere (a hash), but columns 10..13 and rows 4..7 are flat.
        let rough = |x: u32, y: u32| ((x * 7919 + y * 104729) % 97) as f32 / 97.0;
        let exemplar = map(24, 16, &|x, y| {
            if (10..13).contains(&x) || (4..7).contains(&y) {
                0.5
            } else {
                rough(x, y)
            }
        });
        let source: Vec<u32> = (0..24 * 16).collect();
        let brightness = super::super::lit_brightness(std::slice::from_ref(&exemplar));
        let (dx, dy) = quietest_border(&brightness, &source, 24, 16);
        assert!((11..13).contains(&dx), "column {dx}");
        assert!((5..7).contains(&dy), "row {dy}");
    }

    #[test]
    fn a_shift_is_a_cyclic_permutation() {
        let source: Vec<u32> = (0..5 * 3).collect();
        let shifted = shift_source(&source, 5, 3, (2, 1));
        assert_eq!(shifted[0], 5 + 2);
        assert_eq!(shifted[4], 5 + 1); // (4, 0) <- (6 % 5, 1)
        assert_eq!(shifted[2 * 5 + 3], 0); // (3, 2) <- (0, 0)
        let mut sorted = shifted.clone();
        sorted.sort_unstable();
        assert_eq!(sorted, source);
        assert_eq!(shift_source(&source, 5, 3, (0, 0)), source);
    }
}
