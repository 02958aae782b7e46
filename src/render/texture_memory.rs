//! What a material takes in GPU texture memory, as the wgpu preview uploads it (section 4.1):
//! one source for the renderer's own count and for `bench render`, which reports it without a
//! GPU.

use crate::compress::Precision;

/// Mip levels of a full chain down to 1x1.
pub fn mip_level_count(width: u32, height: u32) -> u32 {
    32 - width.max(height).max(1).leading_zeros()
}

/// A full map: `slices` RGBA16F layers (8 bytes a texel) with their mip chains.
pub fn full_map_bytes(width: u32, height: u32, slices: usize) -> u64 {
    (0..mip_level_count(width, height))
        .map(|level| {
            let (w, h) = ((width >> level).max(1), (height >> level).max(1));
            w as u64 * h as u64 * slices as u64 * 8
        })
        .sum()
}

/// Bytes of one texel of a compressed map's parameter layer: RGB in a four-channel texel of
/// the precision's format (RGBA32F, RGBA16F, RGBA8).
pub fn parameter_texel_bytes(precision: Precision) -> u64 {
    match precision {
        Precision::F32 => 16,
        Precision::F16 => 8,
        Precision::U8 => 4,
    }
}

/// A compressed map: one parameter layer per parameter per channel's model.
pub fn compressed_map_bytes(
    width: u32,
    height: u32,
    parameters: usize,
    precision: Precision,
) -> u64 {
    width as u64 * height as u64 * parameters as u64 * parameter_texel_bytes(precision)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn chains_count_every_level() {
        assert_eq!(mip_level_count(512, 512), 10);
        assert_eq!(mip_level_count(1, 1), 1);
        assert_eq!(mip_level_count(300, 7), 9);
        // 4x2, 2x1, 1x1.
        assert_eq!(full_map_bytes(4, 2, 1), (8 + 2 + 1) * 8);
    }
}
