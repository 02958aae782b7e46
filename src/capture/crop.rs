//! One crop rectangle for every image, then a resample to the working size (paper section 6:
//! "cropped to 1024x1024 and then downscaled to 512x512").

use glam::{Vec3, Vec3A};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use crate::error::{Error, Result};
use crate::linear_image::{append_box_averages, LinearImage};

/// A rectangle in pixels of the source images.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CropRect {
    pub x: u32,
    pub y: u32,
    pub width: u32,
    pub height: u32,
}

/// Parses an image or map size, `W` (square) or `WxH`, in pixels; each side must be above 0.
pub fn parse_size(text: &str) -> Result<(u32, u32)> {
    let invalid = || Error::parameter("size", text, "W or WxH in pixels, each above 0");
    let side = |part: &str| {
        part.trim()
            .parse::<u32>()
            .ok()
            .filter(|&v| v > 0)
            .ok_or_else(invalid)
    };
    match text.split_once(['x', 'X']) {
        Some((width, height)) => Ok((side(width)?, side(height)?)),
        None => side(text).map(|s| (s, s)),
    }
}

impl CropRect {
    /// The largest centred square that fits an image.
    pub fn centered_square(image_width: u32, image_height: u32) -> Self {
        let side = image_width.min(image_height);
        Self {
            x: (image_width - side) / 2,
            y: (image_height - side) / 2,
            width: side,
            height: side,
        }
    }

    /// Parses `X,Y,W,H`.
    pub fn parse(text: &str) -> Result<Self> {
        let numbers: Vec<u32> = text
            .split(',')
            .map(|part| part.trim().parse::<u32>())
            .collect::<std::result::Result<_, _>>()
            .map_err(|_| Error::parameter("crop", text, "four non-negative integers X,Y,W,H"))?;
        match numbers[..] {
            [x, y, width, height] => Ok(Self {
                x,
                y,
                width,
                height,
            }),
            _ => Err(Error::parameter(
                "crop",
                text,
                "four non-negative integers X,Y,W,H",
            )),
        }
    }

    /// Checks that the rectangle is non-empty and inside an image of the given size.
    pub fn check_inside(&self, image_width: u32, image_height: u32) -> Result<()> {
        let fits = self.width > 0
            && self.height > 0
            && self
                .x
                .checked_add(self.width)
                .is_some_and(|r| r <= image_width)
            && self
                .y
                .checked_add(self.height)
                .is_some_and(|b| b <= image_height);
        if fits {
            Ok(())
        } else {
            Err(Error::CropOutside {
                x: self.x,
                y: self.y,
                width: self.width,
                height: self.height,
                image_width,
                image_height,
            })
        }
    }
}

/// Cuts `rect` out of `image`; the rectangle must have been checked.
pub fn crop(image: &LinearImage, rect: CropRect) -> LinearImage {
    let mut pixels = Vec::with_capacity(rect.width as usize * rect.height as usize);
    for y in rect.y..rect.y + rect.height {
        let start = y as usize * image.width as usize + rect.x as usize;
        pixels.extend_from_slice(&image.pixels[start..start + rect.width as usize]);
    }
    LinearImage {
        width: rect.width,
        height: rect.height,
        pixels,
    }
}

/// Resamples to `width` x `height` with a separable tent filter whose support widens with the
/// scale factor (a triangle filter, area-correct when shrinking).
///
/// Written here rather than taken from `image::imageops::resize`, which clamps float pixels to
/// [0, 1] and would clip HDR radiance. The kernel is non-negative on purpose: Lanczos lobes ring
/// around bright HDR texels and can produce negative radiance.
pub fn resample(image: &LinearImage, width: u32, height: u32) -> LinearImage {
    if image.width == width && image.height == height {
        return image.clone();
    }
    let source_width = image.width as usize;
    resample_rows(
        (image.width, image.height),
        &|y, factor, row| {
            append_box_averages(
                row,
                factor,
                image.pixels[y * source_width..(y + 1) * source_width]
                    .iter()
                    .map(|&p| Vec3A::from(p)),
            )
        },
        width,
        height,
    )
}

/// The image shrunk (never enlarged) so its longer side is at most `longest`.
pub fn shrunk(image: LinearImage, longest: u32) -> LinearImage {
    let (width, height) = shrunk_size((image.width, image.height), longest);
    if (width, height) == (image.width, image.height) {
        return image;
    }
    resample(&image, width, height)
}

/// The size [`shrunk`] gives an image of `width` x `height`.
pub fn shrunk_size((width, height): (u32, u32), longest: u32) -> (u32, u32) {
    let side = width.max(height);
    if side <= longest {
        return (width, height);
    }
    let scale = longest as f64 / side as f64;
    (
        ((width as f64 * scale).round() as u32).max(1),
        ((height as f64 * scale).round() as u32).max(1),
    )
}

/// [`resample`] of an image given row by row: `row(y, factor, out)` appends source row `y` to
/// `out`, each run of `factor` pixels averaged into one (see [`append_box_averages`]; the last
/// run may be shorter). A capture's photographs are fed so straight from their decoded codes,
/// without a float copy of the whole crop. Rows are `Vec3A`, so each tap is one four-lane
/// multiply and add.
///
/// Where the image shrinks 5 times or more along an axis, its samples are first averaged over
/// runs of up to 2/5 of the scale (`BOX_RUN_PER_SCALE`): across, the row source averages
/// them as it decodes; down, runs of rows are summed before their one horizontal pass. The
/// tent then weighs a half to a third as many samples on each axis, so filtering costs less
/// than reading the codes, and the kernel (that box, then the tent) widens by under 4% in
/// standard deviation.
///
/// The target rows are made in bands of `BAND_ROWS`, in parallel: each band filters the
/// source rows (or runs of rows) its vertical taps reach, one at a time, and adds each into
/// the target rows that weigh it. No image of source height is held, and each target texel
/// sums its taps in source order, so the result does not depend on the banding or the thread
/// count.
pub fn resample_rows(
    (source_width, source_height): (u32, u32),
    row: &(dyn Fn(usize, usize, &mut Vec<Vec3A>) + Sync),
    width: u32,
    height: u32,
) -> LinearImage {
    let box_run = |source: u32, target: u32| {
        ((source as f64 / target as f64 * BOX_RUN_PER_SCALE).floor() as usize).max(1)
    };
    let (across, down) = (box_run(source_width, width), box_run(source_height, height));
    let horizontal = AxisTaps::tent(source_width, width, across);
    let vertical = AxisTaps::tent(source_height, height, down);
    let source_height = source_height as usize;
    let width = width as usize;
    let mut pixels = vec![Vec3A::ZERO; width * height as usize];
    pixels
        .par_chunks_mut(width * BAND_ROWS)
        .enumerate()
        .for_each_init(
            || {
                let line = Vec::with_capacity(source_width as usize);
                (line.clone(), line, vec![Vec3A::ZERO; width])
            },
            |(line, averaged, filtered), (band, targets)| {
                let band_rows = band * BAND_ROWS..band * BAND_ROWS + targets.len() / width;
                for sample in vertical.reach(band_rows.clone()) {
                    // The sample's run of rows, averaged before the one horizontal pass.
                    let rows = sample * down..((sample + 1) * down).min(source_height);
                    let count = rows.len();
                    for (index, y) in rows.enumerate() {
                        let into = if index == 0 {
                            &mut *averaged
                        } else {
                            &mut *line
                        };
                        into.clear();
                        row(y, across, into);
                        if index > 0 {
                            averaged
                                .iter_mut()
                                .zip(&*line)
                                .for_each(|(sum, &value)| *sum += value);
                        }
                    }
                    if count > 1 {
                        let reciprocal = 1.0 / count as f32;
                        averaged.iter_mut().for_each(|sum| *sum *= reciprocal);
                    }
                    horizontal.filter(averaged, filtered);
                    for target_row in band_rows.clone() {
                        let Some(weight) = vertical.weight(target_row, sample) else {
                            continue;
                        };
                        let start = (target_row - band_rows.start) * width;
                        for (target, &value) in
                            targets[start..start + width].iter_mut().zip(&*filtered)
                        {
                            *target += value * weight;
                        }
                    }
                }
            },
        );
    LinearImage {
        width: width as u32,
        height,
        pixels: pixels.into_iter().map(Vec3::from).collect(),
    }
}

/// The integral of the unit-height tent of half width `support` from its left end to `offset`
/// from its centre.
fn tent_integral(offset: f64, support: f64) -> f64 {
    let offset = offset.clamp(-support, support);
    if offset <= 0.0 {
        (offset + support).powi(2) / (2.0 * support)
    } else {
        support - (support - offset).powi(2) / (2.0 * support)
    }
}

/// The longest box run, as a share of the scale, that rows are averaged over before the tent
/// (see [`resample_rows`]): a box of 2/5 of the tent's half width adds 8% to its variance.
const BOX_RUN_PER_SCALE: f64 = 0.4;

/// Target rows resampled together: enough that a band's overlap with the next (the tent's
/// half width in source rows, filtered twice) costs a few per cent, few enough that even a
/// small map splits into bands for every thread.
const BAND_ROWS: usize = 32;

/// A tent filter along one axis: for each target sample, a run of consecutive source samples
/// and their normalized weights.
struct AxisTaps {
    /// The first source sample of each target's run.
    first: Vec<usize>,
    /// Target `t`'s weights are `weights[offsets[t]..offsets[t + 1]]`.
    offsets: Vec<usize>,
    weights: Vec<f32>,
}

impl AxisTaps {
    /// The taps of a tent whose support widens with the scale factor (area-correct when
    /// shrinking, linear interpolation when enlarging), over `source_size` pixels averaged in
    /// runs of `factor`.
    fn tent(source_size: u32, target_size: u32, factor: usize) -> Self {
        let scale = source_size as f64 / target_size as f64;
        let support = scale.max(1.0);
        let source_size = source_size as usize;
        let samples = source_size.div_ceil(factor);
        let mut taps = Self {
            first: Vec::with_capacity(target_size as usize),
            offsets: vec![0],
            weights: Vec::new(),
        };
        for target in 0..target_size {
            let centre = (target as f64 + 0.5) * scale;
            let lowest = ((centre - support) / factor as f64).floor().max(0.0) as usize;
            let highest = (((centre + support) / factor as f64).ceil() as usize + 1).min(samples);
            // The samples closer than the support form one run. A single pixel weighs the
            // tent at its centre; a box run the tent's integral over the run, since it stands
            // for all its pixels (point weights would pull a ramp off centre by up to half a
            // percent of a texel).
            let run: Vec<(usize, f32)> = (lowest..highest)
                .filter_map(|sample| {
                    let weight = if factor == 1 {
                        1.0 - ((sample as f64 + 0.5 - centre) / support).abs()
                    } else {
                        let start = (sample * factor) as f64 - centre;
                        let end = (((sample + 1) * factor).min(source_size)) as f64 - centre;
                        (tent_integral(end, support) - tent_integral(start, support)) / support
                    };
                    (weight > 0.0).then_some((sample, weight as f32))
                })
                .collect();
            let start = taps.weights.len();
            match run.first() {
                Some(&(first, _)) => {
                    taps.first.push(first);
                    taps.weights.extend(run.iter().map(|&(_, weight)| weight));
                }
                None => {
                    taps.first
                        .push(((centre as usize) / factor).min(samples - 1));
                    taps.weights.push(1.0);
                }
            }
            let total: f32 = taps.weights[start..].iter().sum();
            taps.weights[start..].iter_mut().for_each(|w| *w /= total);
            taps.offsets.push(taps.weights.len());
        }
        taps
    }

    /// The first source sample and the weights of target `target`.
    fn run(&self, target: usize) -> (usize, &[f32]) {
        (
            self.first[target],
            &self.weights[self.offsets[target]..self.offsets[target + 1]],
        )
    }

    /// The source samples that the targets `targets` weigh.
    fn reach(&self, targets: std::ops::Range<usize>) -> std::ops::Range<usize> {
        let start = targets.clone().map(|t| self.first[t]).min().unwrap_or(0);
        let end = targets
            .map(|t| self.first[t] + self.offsets[t + 1] - self.offsets[t])
            .max()
            .unwrap_or(0);
        start..end
    }

    /// The weight target `target` gives source sample `source`, if any.
    fn weight(&self, target: usize, source: usize) -> Option<f32> {
        let (first, weights) = self.run(target);
        source
            .checked_sub(first)
            .and_then(|index| weights.get(index).copied())
    }

    /// Filters one line of source samples into `out`, one value per target.
    fn filter(&self, source: &[Vec3A], out: &mut [Vec3A]) {
        let tap =
            |first: usize, weights: &[f32], index: usize| source[first + index] * weights[index];
        // Four targets at a time: one target's sum is a chain of dependent additions, four
        // are independent chains the processor overlaps. Each still adds its taps in order.
        let mut targets = out.chunks_exact_mut(4);
        let mut target = 0;
        for group in &mut targets {
            let runs = [0, 1, 2, 3].map(|k| self.run(target + k));
            let common = runs
                .iter()
                .map(|(_, weights)| weights.len())
                .min()
                .unwrap_or(0);
            let mut sums = [Vec3A::ZERO; 4];
            for index in 0..common {
                for (sum, &(first, weights)) in sums.iter_mut().zip(&runs) {
                    *sum += tap(first, weights, index);
                }
            }
            for ((sum, &(first, weights)), value) in sums.iter_mut().zip(&runs).zip(group) {
                for index in common..weights.len() {
                    *sum += tap(first, weights, index);
                }
                *value = *sum;
            }
            target += 4;
        }
        for value in targets.into_remainder() {
            let (first, weights) = self.run(target);
            *value = (0..weights.len())
                .map(|index| tap(first, weights, index))
                .sum();
            target += 1;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn downscaling_keeps_the_average_and_stays_non_negative() {
        let mut image = LinearImage::new(97, 61);
        for (i, p) in image.pixels.iter_mut().enumerate() {
            // A checkerboard with one huge HDR texel: ringing filters go negative here.
            *p = Vec3::splat(if i % 2 == 0 { 0.0 } else { 1.0 });
        }
        let small = resample(&image, 13, 8);
        let ratio = small.average_radiance() / image.average_radiance();
        assert!((ratio - 1.0).abs() < 0.02, "ratio {ratio}");
        image.pixels[500] = Vec3::splat(1e5);
        let spiky = resample(&image, 13, 8);
        assert!(spiky.pixels.iter().all(|p| p.min_element() >= 0.0));
        let uniform = LinearImage {
            pixels: vec![Vec3::splat(0.25); 97 * 61],
            ..image.clone()
        };
        let resized = resample(&uniform, 40, 33);
        assert!(resized.pixels.iter().all(|p| (p.x - 0.25).abs() < 1e-6));
    }

    /// A ramp is reproduced at every target centre away from the border by any symmetric
    /// kernel: a box run weighed off its centre, or a band that misses a row, would shift it.
    /// Box runs then a tent are symmetric only to within a fifth of a source pixel (2e-4 of
    /// the ramp here; weighing each run at its centre instead would miss by 2.8e-4).
    #[test]
    fn shrinking_far_keeps_every_texel_centred() {
        let (width, height) = (1001, 757);
        let ramp = |x: f32, y: f32| Vec3::new(x / width as f32, y / height as f32, 0.5);
        let image = LinearImage {
            width,
            height,
            pixels: (0..height)
                .flat_map(|y| (0..width).map(move |x| ramp(x as f32 + 0.5, y as f32 + 0.5)))
                .collect(),
        };
        // 1001 -> 13 shrinks 77 times (box runs of 30, the last one short), 757 -> 29 and
        // 757 -> 90 shrink 26 and 8.4 times (runs of 10 and 3 rows).
        for (target_width, target_height) in [(13, 29), (121, 90)] {
            let small = resample(&image, target_width, target_height);
            let (scale_x, scale_y) = (
                width as f32 / target_width as f32,
                height as f32 / target_height as f32,
            );
            for y in 2..target_height - 2 {
                for x in 2..target_width - 2 {
                    let expected = ramp((x as f32 + 0.5) * scale_x, (y as f32 + 0.5) * scale_y);
                    let found = small.pixel(x, y);
                    assert!(
                        (found - expected).abs().max_element() < 2e-4,
                        "{target_width}x{target_height} texel ({x}, {y}): {found} against \
                         {expected}"
                    );
                }
            }
        }
    }

    #[test]
    fn the_resample_does_not_depend_on_the_thread_count() {
        let mut image = LinearImage::new(803, 611);
        for (i, p) in image.pixels.iter_mut().enumerate() {
            *p = Vec3::new(
                (i % 7) as f32,
                (i % 13) as f32 * 0.1,
                ((i * 31) % 101) as f32,
            );
        }
        let on = |threads: usize| {
            rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .expect("a thread pool")
                .install(|| [resample(&image, 97, 61), resample(&image, 400, 300)])
        };
        assert_eq!(on(1), on(3));
    }

    #[test]
    fn crop_rectangles_are_checked() {
        assert!(CropRect::parse("0,0,10,10")
            .unwrap()
            .check_inside(10, 10)
            .is_ok());
        assert!(CropRect::parse("1,0,10,10")
            .unwrap()
            .check_inside(10, 10)
            .is_err());
        assert!(CropRect::parse("0,0,0,10")
            .unwrap()
            .check_inside(10, 10)
            .is_err());
        assert!(CropRect::parse("4294967295,0,2,2")
            .unwrap()
            .check_inside(10, 10)
            .is_err());
        assert!(CropRect::parse("1,2,3").is_err());
        assert_eq!(CropRect::centered_square(487, 439).x, 24);
    }
}
