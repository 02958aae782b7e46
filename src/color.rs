//! The sRGB transfer function (IEC 61966-2-1): 8/16-bit captures are sRGB-encoded and must be
//! decoded to linear radiance before any averaging (DESIGN section 1, capture).

use std::sync::OnceLock;

/// sRGB-encoded value in [0, 1] to linear.
pub fn srgb_to_linear(encoded: f32) -> f32 {
    if encoded <= 0.04045 {
        encoded / 12.92
    } else {
        ((encoded + 0.055) / 1.055).powf(2.4)
    }
}

/// Linear value to sRGB-encoded, clamped to [0, 1].
pub fn linear_to_srgb(linear: f32) -> f32 {
    let linear = if linear.is_nan() {
        0.0
    } else {
        linear.clamp(0.0, 1.0)
    };
    if linear <= 0.003_130_8 {
        linear * 12.92
    } else {
        1.055 * linear.powf(1.0 / 2.4) - 0.055
    }
}

/// Decodes an 8-bit sRGB code through a table built once.
pub fn decode_srgb_u8(code: u8) -> f32 {
    srgb_u8_table()[code as usize]
}

/// Decodes a 16-bit sRGB code through a table built once.
pub fn decode_srgb_u16(code: u16) -> f32 {
    srgb_u16_table()[code as usize]
}

/// Linear radiance of every 8-bit sRGB code.
pub fn srgb_u8_table() -> &'static [f32] {
    static TABLE: OnceLock<Vec<f32>> = OnceLock::new();
    TABLE.get_or_init(|| build_table(255, srgb_to_linear))
}

/// Linear radiance of every 16-bit sRGB code (64k entries: 256 KiB).
pub fn srgb_u16_table() -> &'static [f32] {
    static TABLE: OnceLock<Vec<f32>> = OnceLock::new();
    TABLE.get_or_init(|| build_table(65535, srgb_to_linear))
}

/// Every 8-bit code of an already linear image, divided by its maximum.
pub fn linear_u8_table() -> &'static [f32] {
    static TABLE: OnceLock<Vec<f32>> = OnceLock::new();
    TABLE.get_or_init(|| build_table(255, |value| value))
}

/// Every 16-bit code of an already linear image, divided by its maximum.
pub fn linear_u16_table() -> &'static [f32] {
    static TABLE: OnceLock<Vec<f32>> = OnceLock::new();
    TABLE.get_or_init(|| build_table(65535, |value| value))
}

fn build_table(max_code: u32, decode: fn(f32) -> f32) -> Vec<f32> {
    (0..=max_code)
        .map(|code| decode(code as f32 / max_code as f32))
        .collect()
}

/// Linear value to an 8-bit sRGB code, rounded.
pub fn encode_srgb_u8(linear: f32) -> u8 {
    (linear_to_srgb(linear) * 255.0 + 0.5) as u8
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_8_bit_code_round_trips() {
        for code in 0..=255u8 {
            assert_eq!(encode_srgb_u8(decode_srgb_u8(code)), code);
        }
    }

    #[test]
    fn the_curve_meets_its_fixed_points() {
        assert_eq!(decode_srgb_u8(0), 0.0);
        assert!((decode_srgb_u8(255) - 1.0).abs() < 1e-6);
        assert!((decode_srgb_u16(65535) - 1.0).abs() < 1e-6);
        // Mid grey 0.5 encoded is about 0.214 linear.
        assert!((srgb_to_linear(0.5) - 0.214_041).abs() < 1e-5);
        assert_eq!(linear_to_srgb(f32::NAN), 0.0);
    }
}
