//! RMS and PSNR of a prediction against a reference, accumulated in a fixed order so that any
//! thread count gives the same figures.

use rayon::prelude::*;
use serde::Serialize;

use crate::linear_image::LinearImage;

/// Squared error summed over samples (texels times channels), and how many: what RMS and PSNR
/// come from, and what adds across cases.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct SquaredError {
    pub sum: f64,
    pub samples: u64,
}

impl SquaredError {
    /// Squared differences of two images of one size, over every texel and channel; rows in
    /// parallel, summed in row order.
    pub fn between(prediction: &LinearImage, reference: &LinearImage) -> Self {
        Self::of_rows(reference.width, reference.height, |x, y| {
            let index = (y * reference.width + x) as usize;
            (prediction.pixels[index], reference.pixels[index])
        })
    }

    /// Squared differences of `pair(x, y) = (prediction, reference)` over a grid.
    pub fn of_rows(
        width: u32,
        height: u32,
        pair: impl Fn(u32, u32) -> (glam::Vec3, glam::Vec3) + Sync,
    ) -> Self {
        let rows: Vec<f64> = (0..height)
            .into_par_iter()
            .map(|y| {
                (0..width)
                    .map(|x| {
                        let (prediction, reference) = pair(x, y);
                        let difference = (prediction - reference).as_dvec3();
                        difference.length_squared()
                    })
                    .sum()
            })
            .collect();
        Self {
            sum: rows.iter().sum(),
            samples: width as u64 * height as u64 * 3,
        }
    }

    /// RMS and PSNR against the peak value `peak`.
    pub fn measure(self, peak: f64) -> ErrorMeasure {
        let mean = if self.samples == 0 {
            0.0
        } else {
            self.sum / self.samples as f64
        };
        ErrorMeasure::from_mean_square(mean, peak)
    }
}

impl std::ops::Add for SquaredError {
    type Output = Self;
    fn add(self, other: Self) -> Self {
        Self {
            sum: self.sum + other.sum,
            samples: self.samples + other.samples,
        }
    }
}

/// One error figure: RMS and PSNR (dB; capped at [`MAX_PSNR_DB`] where the error is zero).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ErrorMeasure {
    pub rms: f64,
    pub psnr_db: f64,
}

/// The PSNR reported for an exact match, so the figure stays finite (and JSON can hold it).
pub const MAX_PSNR_DB: f64 = 200.0;

impl ErrorMeasure {
    pub fn from_mean_square(mean_square: f64, peak: f64) -> Self {
        let psnr_db = if mean_square > 0.0 {
            (10.0 * (peak * peak / mean_square).log10()).min(MAX_PSNR_DB)
        } else {
            MAX_PSNR_DB
        };
        Self {
            rms: mean_square.sqrt(),
            psnr_db,
        }
    }
}

pub use crate::statistics::median;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn psnr_of_a_known_error() {
        // A uniform error of 0.1 against a peak of 1: RMS 0.1, PSNR 20 dB.
        let measure = ErrorMeasure::from_mean_square(0.01, 1.0);
        assert!((measure.rms - 0.1).abs() < 1e-12);
        assert!((measure.psnr_db - 20.0).abs() < 1e-9);
        assert_eq!(
            ErrorMeasure::from_mean_square(0.0, 1.0).psnr_db,
            MAX_PSNR_DB
        );
        assert_eq!(median(&[3.0, 1.0, 2.0]), Some(2.0));
        assert_eq!(median(&[4.0, 1.0, 2.0, 3.0]), Some(2.5));
        assert_eq!(median(&[]), None);
    }
}
