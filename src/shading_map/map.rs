//! The shading map (paper section 3.2, Figure 3): N slices whose average radiance rises
//! linearly from black (slice 0) to a_max (slice N-1), read as "BRDF times cosine" for a light
//! of unit intensity.

use glam::Vec3;
use serde::{Deserialize, Serialize};

use crate::linear_image::LinearImage;

/// What a shading map knows about itself; stored in its EXR file beside the slices.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ShadingMapMetadata {
    /// The largest average radiance of the source images: the top slice's.
    pub a_max: f64,
    /// r_i = i * a_max / (N - 1): the average radiance each slice was resampled to (Eq. 1).
    pub slice_radiances: Vec<f64>,
    /// Light elevations of the source images, in the order they were captured.
    pub source_elevations_deg: Vec<f32>,
    /// Average radiances of the source images, in the same order.
    pub source_radiances: Vec<f64>,
    /// The shade factor of Eq. 2, r = rho * f_r * cos(theta_i).
    pub rho: f32,
}

/// A shading map: slices of one size, with their metadata.
#[derive(Debug, Clone, PartialEq)]
pub struct ShadingMap {
    pub slices: Vec<LinearImage>,
    pub metadata: ShadingMapMetadata,
}

impl ShadingMap {
    pub fn width(&self) -> u32 {
        self.slices[0].width
    }

    pub fn height(&self) -> u32 {
        self.slices[0].height
    }

    pub fn slice_count(&self) -> usize {
        self.slices.len()
    }

    /// The texel of one slice.
    pub fn texel(&self, slice: usize, x: u32, y: u32) -> Vec3 {
        self.slices[slice].pixel(x, y)
    }

    /// The measured average radiance of each slice (equal to the metadata's targets up to
    /// float rounding after linearization).
    pub fn measured_slice_radiances(&self) -> Vec<f64> {
        self.slices
            .iter()
            .map(LinearImage::average_radiance)
            .collect()
    }
}
