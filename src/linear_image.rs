//! A linear-radiance RGB image: the unit every stage passes along (captures, slices, renders).

use glam::{Vec3, Vec3A};

/// Row-major RGB pixels in linear radiance (top row first).
#[derive(Debug, Clone, PartialEq)]
pub struct LinearImage {
    pub width: u32,
    pub height: u32,
    pub pixels: Vec<Vec3>,
}

/// Rec. 709 / sRGB luminance weights: the paper's "average radiance" of a colour image.
pub const LUMINANCE_WEIGHTS: Vec3 = Vec3::new(0.2126, 0.7152, 0.0722);

impl LinearImage {
    /// A black image.
    pub fn new(width: u32, height: u32) -> Self {
        Self {
            width,
            height,
            pixels: vec![Vec3::ZERO; width as usize * height as usize],
        }
    }

    /// The pixel at column `x`, row `y`.
    pub fn pixel(&self, x: u32, y: u32) -> Vec3 {
        self.pixels[y as usize * self.width as usize + x as usize]
    }

    /// The image repeated `across` x `down` times: to look at a tileable image's seams.
    pub fn repeated(&self, across: u32, down: u32) -> LinearImage {
        let (w, h) = (self.width, self.height);
        LinearImage {
            width: w * across,
            height: h * down,
            pixels: (0..h * down)
                .flat_map(|y| (0..w * across).map(move |x| (x % w, y % h)))
                .map(|(x, y)| self.pixel(x, y))
                .collect(),
        }
    }

    /// Refuses an image with a NaN or infinite value: `what` names it and `advice` says what
    /// to change, for the message. Every render is checked so before it is returned.
    pub fn check_finite(&self, what: &str, advice: &str) -> crate::error::Result<()> {
        let Some(index) = self.pixels.iter().position(|p| !p.is_finite()) else {
            return Ok(());
        };
        let pixel = self.pixels[index];
        Err(crate::error::Error::NonFinite {
            what: what.to_string(),
            x: index as u32 % self.width.max(1),
            y: index as u32 / self.width.max(1),
            value: pixel
                .to_array()
                .into_iter()
                .find(|v| !v.is_finite())
                .unwrap_or(f32::NAN),
            advice: advice.to_string(),
        })
    }

    /// Mean luminance over all pixels, accumulated in f64 so a 4k image of small values loses
    /// no precision.
    pub fn average_radiance(&self) -> f64 {
        if self.pixels.is_empty() {
            return 0.0;
        }
        let sum: f64 = self
            .pixels
            .iter()
            .map(|p| p.dot(LUMINANCE_WEIGHTS) as f64)
            .sum();
        sum / self.pixels.len() as f64
    }
}

/// Appends the averages of consecutive runs of `factor` pixels to `out` (the last run may be
/// shorter): how a row source (an image decoder) hands the resampler
/// (`capture::crop`) a row it asks for pre-averaged.
pub fn append_box_averages(
    out: &mut Vec<Vec3A>,
    factor: usize,
    pixels: impl Iterator<Item = Vec3A>,
) {
    if factor <= 1 {
        out.extend(pixels);
        return;
    }
    let reciprocal = 1.0 / factor as f32;
    let (mut sum, mut count) = (Vec3A::ZERO, 0);
    for pixel in pixels {
        sum += pixel;
        count += 1;
        if count == factor {
            out.push(sum * reciprocal);
            (sum, count) = (Vec3A::ZERO, 0);
        }
    }
    if count > 0 {
        out.push(sum / count as f32);
    }
}
