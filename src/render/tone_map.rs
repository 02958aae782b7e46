//! From linear radiance to a picture: exposure, a tone curve, sRGB encoding. The GPU preview
//! uses the same curve, so the two renderers' PNGs compare directly.

use serde::{Deserialize, Serialize};

use crate::color::encode_srgb_u8;
use crate::linear_image::LinearImage;

/// The tone curve applied after exposure.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
#[cfg_attr(feature = "cli", derive(clap::ValueEnum))]
pub enum ToneCurve {
    /// Narkowicz's fit of the ACES filmic curve (2015): a soft shoulder for highlights.
    #[default]
    Filmic,
    /// Radiance clipped at 1: the capture's own values, as shot.
    Clamp,
}

/// Exposure in stops and the curve.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ToneMapping {
    pub exposure_stops: f32,
    pub curve: ToneCurve,
}

impl Default for ToneMapping {
    fn default() -> Self {
        Self {
            exposure_stops: 0.0,
            curve: ToneCurve::Filmic,
        }
    }
}

/// The exposures a preview takes, in stops: far beyond what any capture needs, and within
/// f32's range after `exp2`.
pub const MAX_EXPOSURE_STOPS: f32 = 40.0;

impl ToneMapping {
    /// Checks the exposure once, where the settings are built or read.
    pub fn validate(&self) -> crate::error::Result<()> {
        if !(self.exposure_stops.is_finite() && self.exposure_stops.abs() <= MAX_EXPOSURE_STOPS) {
            return Err(crate::error::Error::parameter(
                "exposure",
                self.exposure_stops,
                format!("a number of stops from -{MAX_EXPOSURE_STOPS} to {MAX_EXPOSURE_STOPS}"),
            ));
        }
        Ok(())
    }

    /// One linear value to a display value in [0, 1] (before sRGB encoding).
    pub fn apply(&self, linear: f32) -> f32 {
        let x = (linear * self.exposure_stops.exp2()).max(0.0);
        match self.curve {
            ToneCurve::Clamp => x.min(1.0),
            ToneCurve::Filmic => {
                if !x.is_finite() {
                    return 1.0;
                }
                ((x * (2.51 * x + 0.03)) / (x * (2.43 * x + 0.59) + 0.14)).clamp(0.0, 1.0)
            }
        }
    }

    /// The image as 8-bit sRGB RGB bytes.
    pub fn to_srgb8(&self, image: &LinearImage) -> Vec<u8> {
        image
            .pixels
            .iter()
            .flat_map(|p| p.to_array().map(|c| encode_srgb_u8(self.apply(c))))
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_filmic_curve_is_monotone_and_bounded() {
        let tone = ToneMapping::default();
        let mut previous = 0.0;
        for i in 0..2000 {
            let value = tone.apply(i as f32 * 0.01);
            assert!(value >= previous && value <= 1.0);
            previous = value;
        }
        assert_eq!(tone.apply(0.0), 0.0);
        assert_eq!(tone.apply(f32::INFINITY), 1.0);
        assert_eq!(tone.apply(f32::NAN), 0.0);
    }
}
