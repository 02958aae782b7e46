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
    /// Light azimuths of the source images, in the same order (absent in maps written before
    /// they were kept: the capture's BRDF of such a map has no azimuth gains).
    #[serde(default)]
    pub source_azimuths_deg: Vec<f32>,
    /// Average radiances of the source images, in the same order.
    pub source_radiances: Vec<f64>,
    /// The shade factor of Eq. 2, r = rho * f_r * cos(theta_i).
    pub rho: f32,
}

/// The dimmest a_max a map may have: below it a capture is black (see `linearize`), and
/// dividing by it (the lookup's r / a_max) would overflow.
pub const MIN_A_MAX: f64 = 1e-12;

/// A map's a_max (in [MIN_A_MAX, f32's range]) and rho (positive, finite), as a full or a
/// compressed map's metadata must hold them.
pub fn check_a_max_and_rho(a_max: f64, rho: f32) -> Result<(), String> {
    if !(a_max.is_finite() && a_max >= MIN_A_MAX && a_max <= f32::MAX as f64) {
        return Err(format!(
            "a_max {a_max:e}: expected a finite average radiance from {MIN_A_MAX:e}"
        ));
    }
    if crate::values::check_rho(rho).is_err() {
        return Err(format!(
            "rho {rho}: expected a number from {:e} to {:e}",
            crate::values::MIN_RHO,
            crate::values::MAX_RHO
        ));
    }
    Ok(())
}

impl ShadingMapMetadata {
    /// Checks metadata read from a file before anything indexes with it: at least 2 slices
    /// (at most `MAX_SLICES`), a_max in [MIN_A_MAX, f32's range], a positive finite rho, slice
    /// radiances rising from 0 to a_max as Eq. 1 places them, and one source radiance per
    /// source elevation. The message says what disagrees.
    pub fn check(&self) -> Result<(), String> {
        let count = self.slice_radiances.len();
        let max_slices = crate::shading_map::linearize::MAX_SLICES;
        if !(2..=max_slices).contains(&count) {
            return Err(format!(
                "{count} slice radiances: expected 2 to {max_slices} slices"
            ));
        }
        check_a_max_and_rho(self.a_max, self.rho)?;
        for (index, &radiance) in self.slice_radiances.iter().enumerate() {
            let target = index as f64 * self.a_max / (count - 1) as f64;
            if !radiance.is_finite() || (radiance - target).abs() > 1e-3 * self.a_max {
                return Err(format!(
                    "slice {index} radiance {radiance}: expected {target} (slice radiances rise \
                     linearly from 0 to a_max {})",
                    self.a_max
                ));
            }
        }
        if self.source_elevations_deg.len() != self.source_radiances.len() {
            return Err(format!(
                "{} source elevations but {} source radiances: expected one of each per image",
                self.source_elevations_deg.len(),
                self.source_radiances.len()
            ));
        }
        let azimuths = self.source_azimuths_deg.len();
        if azimuths != 0 && azimuths != self.source_radiances.len() {
            return Err(format!(
                "{azimuths} source azimuths but {} source radiances: expected one of each per \
                 image, or none",
                self.source_radiances.len()
            ));
        }
        let finite_sources = self.source_elevations_deg.iter().all(|e| e.is_finite())
            && self.source_azimuths_deg.iter().all(|a| a.is_finite())
            && self.source_radiances.iter().all(|r| r.is_finite());
        if !finite_sources {
            return Err("a source elevation or radiance is not finite".into());
        }
        // As a capture's photographs can hold them (the capture's BRDF is fitted to these).
        let max_radiance = crate::io::image_file::MAX_RADIANCE as f64;
        if let Some(radiance) = self
            .source_radiances
            .iter()
            .find(|r| !(0.0..=max_radiance).contains(*r))
        {
            return Err(format!(
                "a source radiance is {radiance:e}: expected 0 to {max_radiance:e}, as a \
                 photograph's average"
            ));
        }
        if let Some(elevation) = self
            .source_elevations_deg
            .iter()
            .find(|e| !(-90.0..=90.0).contains(*e))
        {
            return Err(format!(
                "a source elevation is {elevation} degrees: expected -90 to 90"
            ));
        }
        Ok(())
    }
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
