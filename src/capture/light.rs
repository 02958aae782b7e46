//! Light directions of a capture (paper section 3.1: a distant light moved along an arc).

use glam::Vec3;
use serde::{Deserialize, Serialize};

/// The direction toward a distant light, in the camera frame (z toward the camera, which looks
/// straight down at the material).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct LightDirection {
    /// Angle above the material's plane: 90 is straight above.
    pub elevation_deg: f32,
    /// Angle around the normal, counter-clockwise from +x.
    pub azimuth_deg: f32,
}

impl LightDirection {
    /// From a direction vector (need not be unit length): elevation = asin(z), azimuth =
    /// atan2(y, x), as the RTI light-file convention defines them.
    /// Any finite non-zero vector works: it is first divided by its largest component, so a
    /// length that overflows f32 (components near 1e38) or underflows it cannot reach the
    /// normalization.
    pub fn from_vector(direction: Vec3) -> Option<Self> {
        let largest = direction.abs().max_element();
        if !largest.is_finite() || largest <= 0.0 {
            return None;
        }
        let unit = (direction / largest).normalize();
        Some(Self {
            elevation_deg: unit.z.clamp(-1.0, 1.0).asin().to_degrees(),
            azimuth_deg: unit.y.atan2(unit.x).to_degrees(),
        })
    }

    /// The unit vector toward the light.
    pub fn to_vector(self) -> Vec3 {
        let elevation = self.elevation_deg.to_radians();
        let azimuth = self.azimuth_deg.to_radians();
        Vec3::new(
            elevation.cos() * azimuth.cos(),
            elevation.cos() * azimuth.sin(),
            elevation.sin(),
        )
    }
}

/// The smallest angle between two azimuths, in degrees, in [0, 180].
pub fn azimuth_difference_deg(a: f32, b: f32) -> f32 {
    let difference = (a - b).rem_euclid(360.0);
    difference.min(360.0 - difference)
}
