//! How visible the cuts between patches are inside the tile (issue 28). The wrap seam score
//! (`metrics::seam_scores`) sees only the tile's edges and coherence samples neighbourhoods, so
//! a tile whose patches break a regular weave's threads along their cuts scored as well as one
//! that keeps them. Where each output texel came from says where the cuts are: two neighbouring
//! output texels whose exemplar texels are not neighbours the same way. Across such a cut, the
//! texel that is there is compared with the one the exemplar has there (the continuation of its
//! neighbour's source), both ways; a cut that lands on the material's period continues it
//! exactly and scores 0.

use rayon::prelude::*;

use crate::shading_map::ShadingMap;

/// Per lit slice (1 to N - 1): the mean absolute luminance difference between each texel across
/// a cut and the exemplar's continuation there, over the exemplar's mean difference between
/// neighbours. 0: every cut continues the material; 1: a cut is as visible as a step to a
/// neighbour; a broken thread scores 2 or more. `source` maps the `width` x `height` output
/// (row-major, wrapping) to exemplar texels; a cut whose continuation falls outside the
/// exemplar on both sides is left out, and a tile without cuts scores 0.
pub fn cut_scores(exemplar: &ShadingMap, source: &[u32], (width, height): (u32, u32)) -> Vec<f64> {
    let (ew, eh) = (exemplar.width() as i64, exemplar.height() as i64);
    let (w, h) = (width as usize, height as usize);
    super::lit_brightness(std::slice::from_ref(exemplar))
        .into_par_iter()
        .map(|brightness| {
            let luminance: Vec<f64> = brightness.into_iter().map(f64::from).collect();
            let at = |x: i64, y: i64| {
                ((0..ew).contains(&x) && (0..eh).contains(&y))
                    .then(|| luminance[(y * ew + x) as usize])
            };
            let position = |texel: u32| (texel as i64 % ew, texel as i64 / ew);
            let (mut total, mut cuts) = (0.0f64, 0usize);
            for y in 0..h {
                for x in 0..w {
                    let here = source[y * w + x];
                    for (dx, dy) in [(1i64, 0i64), (0, 1)] {
                        let next = source[((y + dy as usize) % h) * w + (x + dx as usize) % w];
                        let ((sx, sy), (nx, ny)) = (position(here), position(next));
                        if (nx, ny) == (sx + dx, sy + dy) {
                            continue;
                        }
                        // What the exemplar continues each side with, against what is there.
                        let (sum, sides) = [
                            at(sx + dx, sy + dy).map(|c| (c - luminance[next as usize]).abs()),
                            at(nx - dx, ny - dy).map(|c| (c - luminance[here as usize]).abs()),
                        ]
                        .into_iter()
                        .flatten()
                        .fold((0.0, 0usize), |(sum, sides), error| {
                            (sum + error, sides + 1)
                        });
                        if sides > 0 {
                            total += sum / sides as f64;
                            cuts += 1;
                        }
                    }
                }
            }
            let neighbours = mean_neighbour_difference(&luminance, ew as usize, eh as usize);
            if cuts == 0 || neighbours <= 0.0 {
                0.0
            } else {
                total / cuts as f64 / neighbours
            }
        })
        .collect()
}

/// The mean absolute difference between horizontally and vertically neighbouring texels of a
/// `w` x `h` image (not across its edges).
fn mean_neighbour_difference(values: &[f64], w: usize, h: usize) -> f64 {
    let (mut total, mut count) = (0.0f64, 0usize);
    for y in 0..h {
        for x in 0..w {
            let here = values[y * w + x];
            if x + 1 < w {
                total += (values[y * w + x + 1] - here).abs();
                count += 1;
            }
            if y + 1 < h {
                total += (values[(y + 1) * w + x] - here).abs();
                count += 1;
            }
        }
    }
    if count == 0 {
        0.0
    } else {
        total / count as f64
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::linear_image::LinearImage;
    use crate::shading_map::ShadingMapMetadata;
    use glam::Vec3;

    /// A 32x32 exemplar of vertical threads, one bright column in four, in its lit slice.
    fn threads() -> ShadingMap {
        let thread = |x: usize| if x.is_multiple_of(4) { 1.0 } else { 0.2 };
        let slice = |scale: f32| LinearImage {
            width: 32,
            height: 32,
            pixels: (0..32 * 32)
                .map(|i| Vec3::splat(scale * thread(i % 32)))
                .collect(),
        };
        ShadingMap {
            slices: vec![slice(0.0), slice(1.0)],
            metadata: ShadingMapMetadata {
                a_max: 1.0,
                slice_radiances: vec![0.0, 1.0],
                source_elevations_deg: vec![],
                source_azimuths_deg: vec![],
                source_radiances: vec![],
                rho: 1.0,
            },
        }
    }

    /// A 32x16 tile: the exemplar's top rows, the bottom half shifted `shift` texels along.
    fn shifted(shift: u32) -> Vec<u32> {
        (0..16u32)
            .flat_map(|y| {
                (0..32u32).map(move |x| {
                    let sx = if y < 8 { x } else { (x + shift) % 32 };
                    y * 32 + sx
                })
            })
            .collect()
    }

    #[test]
    fn a_cut_on_the_period_is_invisible_and_one_off_it_breaks_the_threads() {
        let exemplar = threads();
        // Shifted by the period: every cut continues the threads.
        assert_eq!(cut_scores(&exemplar, &shifted(4), (32, 16)), vec![0.0]);
        // Shifted by half of it: across the cut rows, half the columns put a gap where the
        // exemplar has a thread or the reverse (0.8 apart), so the cuts' mean error is 0.4;
        // the exemplar's neighbours differ by 0.8 in 15 of each row's 31 pairs across and never
        // down (992 pairs each way): about 2.07.
        let neighbours = 15.0 * 0.8 * 32.0 / 1984.0;
        let broken = cut_scores(&exemplar, &shifted(2), (32, 16));
        assert!((broken[0] - 0.4 / neighbours).abs() < 1e-6, "{broken:?}");
        assert!(broken[0] > 2.0);
        // Without cuts (the exemplar itself, which wraps onto itself): 0.
        let whole: Vec<u32> = (0..32 * 32).collect();
        assert_eq!(cut_scores(&exemplar, &whole, (32, 32)), vec![0.0]);
    }
}
