//! Storing parameter planes at a precision: f32 as is; f16 rounded after a power-of-two scale per
//! plane (exact, and it keeps planes beyond the half range of 65504, HDR k_s of 1e5 say,
//! finite); u8 as codes with a scale and offset per plane. Fits are measured after this step,
//! so reported errors include it.

use half::f16;
use serde::{Deserialize, Serialize};

use super::model::Precision;

/// value = offset + scale * code, for u8 planes; identity (0, 1) otherwise.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PlaneScale {
    pub offset: f32,
    pub scale: f32,
}

impl PlaneScale {
    pub const IDENTITY: PlaneScale = PlaneScale {
        offset: 0.0,
        scale: 1.0,
    };
}

/// Rounds a plane to the precision in place; returns how to decode its stored codes.
pub fn quantize_plane(values: &mut [f32], precision: Precision) -> PlaneScale {
    match precision {
        Precision::F32 => PlaneScale::IDENTITY,
        Precision::F16 => {
            let largest = values.iter().fold(0.0f32, |m, v| m.max(v.abs()));
            // At least the smallest normal float (a power of two too), which the reader takes.
            let scale = if largest > 0.0 && largest.is_finite() {
                largest.log2().ceil().exp2().max(f32::MIN_POSITIVE)
            } else {
                1.0
            };
            for value in values.iter_mut() {
                *value = f16::from_f32(*value / scale).to_f32() * scale;
            }
            PlaneScale { offset: 0.0, scale }
        }
        Precision::U8 => {
            let (low, high) = values
                .iter()
                .fold((f32::INFINITY, f32::NEG_INFINITY), |(lo, hi), &v| {
                    (lo.min(v), hi.max(v))
                });
            if !low.is_finite() || !high.is_finite() {
                return PlaneScale::IDENTITY;
            }
            // A constant plane still needs a non-zero scale to decode.
            let scale = if high > low {
                ((high - low) / 255.0).max(f32::MIN_POSITIVE)
            } else {
                1.0
            };
            for value in values.iter_mut() {
                let code = ((*value - low) / scale).round().clamp(0.0, 255.0);
                *value = low + scale * code;
            }
            PlaneScale { offset: low, scale }
        }
    }
}

/// The stored code of a quantized value (u8 planes store codes; others store the value).
pub fn stored_code(value: f32, scale: PlaneScale, precision: Precision) -> f32 {
    match precision {
        Precision::U8 => ((value - scale.offset) / scale.scale)
            .round()
            .clamp(0.0, 255.0),
        Precision::F16 => value / scale.scale,
        Precision::F32 => value,
    }
}

/// The value of a stored code.
pub fn decode_code(code: f32, scale: PlaneScale, precision: Precision) -> f32 {
    match precision {
        Precision::U8 => scale.offset + scale.scale * code,
        Precision::F16 => code * scale.scale,
        Precision::F32 => code,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn u8_planes_keep_their_range_and_round_to_256_levels() {
        let mut values: Vec<f32> = (0..1000)
            .map(|i| 0.5 + (i as f32 * 0.37).sin() * 3.0)
            .collect();
        let original = values.clone();
        let scale = quantize_plane(&mut values, Precision::U8);
        for (q, o) in values.iter().zip(&original) {
            assert!((q - o).abs() <= scale.scale * 0.5 + 1e-6);
            let code = stored_code(*q, scale, Precision::U8);
            assert_eq!(code, code.round());
            assert!((decode_code(code, scale, Precision::U8) - q).abs() < 1e-5);
        }
        let mut huge = vec![1e5f32, 3.0, 1e-3];
        let scale = quantize_plane(&mut huge, Precision::F16);
        assert!(huge.iter().all(|v| v.is_finite()) && (huge[0] - 1e5).abs() < 100.0);
        assert_eq!(
            stored_code(huge[0], scale, Precision::F16) * scale.scale,
            huge[0]
        );
        let mut constant = vec![2.5; 10];
        let scale = quantize_plane(&mut constant, Precision::U8);
        assert!(constant.iter().all(|&v| v == 2.5) && scale.scale > 0.0);
    }
}
