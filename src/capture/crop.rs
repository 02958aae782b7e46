//! One crop rectangle for every image, then a resample to the working size (paper section 6:
//! "cropped to 1024x1024 and then downscaled to 512x512").

use glam::Vec3;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use crate::error::{Error, Result};
use crate::linear_image::LinearImage;

/// A rectangle in pixels of the source images.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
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
        &|y, row| row.extend_from_slice(&image.pixels[y * source_width..(y + 1) * source_width]),
        width,
        height,
    )
}

/// The image shrunk (never enlarged) so its longer side is at most `longest`.
pub fn shrunk(image: LinearImage, longest: u32) -> LinearImage {
    let side = image.width.max(image.height);
    if side <= longest {
        return image;
    }
    let scale = longest as f64 / side as f64;
    let width = ((image.width as f64 * scale).round() as u32).max(1);
    let height = ((image.height as f64 * scale).round() as u32).max(1);
    resample(&image, width, height)
}

/// [`resample`] of an image given row by row: `row(y, out)` appends source row `y` to `out`.
/// A capture's photographs are fed so straight from their decoded codes, without a float copy
/// of the whole crop.
pub fn resample_rows(
    (source_width, source_height): (u32, u32),
    row: &(dyn Fn(usize, &mut Vec<Vec3>) + Sync),
    width: u32,
    height: u32,
) -> LinearImage {
    let horizontal = filter_weights(source_width, width);
    let vertical = filter_weights(source_height, height);

    // Horizontal pass: source rows, target columns.
    let mut wide = vec![Vec3::ZERO; width as usize * source_height as usize];
    wide.par_chunks_mut(width as usize)
        .enumerate()
        .for_each_init(
            || Vec::with_capacity(source_width as usize),
            |source, (y, targets)| {
                source.clear();
                row(y, source);
                for (target, taps) in targets.iter_mut().zip(&horizontal) {
                    *target = taps
                        .iter()
                        .map(|&(index, weight)| source[index] * weight)
                        .sum();
                }
            },
        );

    // Vertical pass.
    let mut pixels = vec![Vec3::ZERO; width as usize * height as usize];
    pixels
        .par_chunks_mut(width as usize)
        .zip(vertical.par_iter())
        .for_each(|(row, taps)| {
            for (x, target) in row.iter_mut().enumerate() {
                *target = taps
                    .iter()
                    .map(|&(index, weight)| wide[index * width as usize + x] * weight)
                    .sum();
            }
        });
    LinearImage {
        width,
        height,
        pixels,
    }
}

/// For each target sample, the source indices and normalized weights of a tent filter.
fn filter_weights(source_size: u32, target_size: u32) -> Vec<Vec<(usize, f32)>> {
    let scale = source_size as f64 / target_size as f64;
    let support = scale.max(1.0);
    (0..target_size)
        .map(|target| {
            let centre = (target as f64 + 0.5) * scale;
            let first = (centre - support).floor().max(0.0) as usize;
            let last = ((centre + support).ceil() as usize).min(source_size as usize);
            let mut taps: Vec<(usize, f32)> = (first..last)
                .filter_map(|source| {
                    let distance = ((source as f64 + 0.5 - centre) / support).abs();
                    (distance < 1.0).then_some((source, (1.0 - distance) as f32))
                })
                .collect();
            if taps.is_empty() {
                let nearest = (centre as usize).min(source_size as usize - 1);
                taps.push((nearest, 1.0));
            }
            let total: f32 = taps.iter().map(|&(_, w)| w).sum();
            taps.iter_mut().for_each(|(_, w)| *w /= total);
            taps
        })
        .collect()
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
