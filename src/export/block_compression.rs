//! GPU block compression of the map's slices, the formats engines ship: BC6H (unsigned half
//! floats, HDR radiance as it is) and BC7 (8-bit, sRGB-encoded radiance / radiance_scale), a
//! 16-byte block per 4x4 texels (1 byte a texel, against RGBA16F's 8).
//!
//! Encoding is Intel's ISPC texture compressor through `intel_tex_2` (the encoder engines' own
//! pipelines use; its kernels are compiled ahead, so no compiler is needed here); decoding, to
//! measure what the format costs, is `bcdec_rs`, a port of the reference-checked bcdec.

use glam::Vec3;
use half::f16;
use rayon::prelude::*;

use crate::color::{decode_srgb_u8, encode_srgb_u8};
use crate::linear_image::LinearImage;

/// The block-compressed formats the export writes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum BlockFormat {
    /// BC6H unsigned float: linear radiance up to 65504.
    Bc6h,
    /// BC7 sRGB: radiance divided by a scale, sRGB-encoded.
    Bc7Srgb,
}

/// Bytes of one 4x4 block.
pub const BLOCK_BYTES: usize = 16;

/// The image's side rounded up to whole blocks.
fn blocks_across(side: u32) -> u32 {
    side.div_ceil(4)
}

/// The texels of `image` padded to whole blocks by repeating the last row and column (so a 2x2
/// or 1x1 mip level encodes as one block whose extra texels do not pull its colours).
fn padded_texel(image: &LinearImage, x: u32, y: u32) -> Vec3 {
    let x = x.min(image.width - 1);
    let y = y.min(image.height - 1);
    image.pixels[(y * image.width + x) as usize]
}

/// Encodes one level: `scale` divides the radiance first (BC7; 1 for BC6H).
pub fn encode_level(image: &LinearImage, format: BlockFormat, scale: f32) -> Vec<u8> {
    let width = blocks_across(image.width) * 4;
    // Rows of whole blocks, four texel rows at a time, encoded in parallel.
    let band_bytes = blocks_across(image.width) as usize * BLOCK_BYTES;
    let mut blocks = vec![0u8; band_bytes * blocks_across(image.height) as usize];
    blocks
        .par_chunks_mut(band_bytes)
        .enumerate()
        .for_each(|(band, out)| {
            let y0 = band as u32 * 4;
            match format {
                BlockFormat::Bc6h => {
                    let mut texels = Vec::with_capacity(width as usize * 4 * 8);
                    for y in y0..y0 + 4 {
                        for x in 0..width {
                            // The kernel reads half bit patterns as unsigned integers: a
                            // negative zero (0x8000) would encode as the brightest value.
                            let p = padded_texel(image, x, y).max(Vec3::ZERO);
                            for value in [p.x, p.y, p.z, 1.0] {
                                texels.extend_from_slice(&f16::from_f32(value).to_le_bytes());
                            }
                        }
                    }
                    let surface = intel_tex_2::RgbaSurface {
                        data: &texels,
                        width,
                        height: 4,
                        stride: width * 8,
                    };
                    intel_tex_2::bc6h::compress_blocks_into(
                        &intel_tex_2::bc6h::basic_settings(),
                        &surface,
                        out,
                    );
                }
                BlockFormat::Bc7Srgb => {
                    let mut texels = Vec::with_capacity(width as usize * 4 * 4);
                    for y in y0..y0 + 4 {
                        for x in 0..width {
                            let p = padded_texel(image, x, y) / scale;
                            texels.extend([p.x, p.y, p.z].map(encode_srgb_u8));
                            texels.push(255);
                        }
                    }
                    let surface = intel_tex_2::RgbaSurface {
                        data: &texels,
                        width,
                        height: 4,
                        stride: width * 4,
                    };
                    intel_tex_2::bc7::compress_blocks_into(
                        &intel_tex_2::bc7::opaque_basic_settings(),
                        &surface,
                        out,
                    );
                }
            }
        });
    blocks
}

/// Decodes one level of `width` x `height` texels back to linear radiance (times `scale` for
/// BC7), as a GPU sampling it would see it.
pub fn decode_level(
    blocks: &[u8],
    (width, height): (u32, u32),
    format: BlockFormat,
    scale: f32,
) -> LinearImage {
    let across = blocks_across(width) as usize;
    let mut image = LinearImage::new(width, height);
    for (index, block) in blocks.chunks_exact(BLOCK_BYTES).enumerate() {
        let (bx, by) = ((index % across) as u32 * 4, (index / across) as u32 * 4);
        let mut texels = [Vec3::ZERO; 16];
        match format {
            BlockFormat::Bc6h => {
                let mut decoded = [0f32; 16 * 3];
                bcdec_rs::bc6h_float(block, &mut decoded, 4 * 3, false);
                for (texel, rgb) in texels.iter_mut().zip(decoded.chunks_exact(3)) {
                    *texel = Vec3::new(rgb[0], rgb[1], rgb[2]);
                }
            }
            BlockFormat::Bc7Srgb => {
                let mut decoded = [0u8; 16 * 4];
                bcdec_rs::bc7(block, &mut decoded, 4 * 4);
                for (texel, rgba) in texels.iter_mut().zip(decoded.chunks_exact(4)) {
                    *texel = Vec3::new(
                        decode_srgb_u8(rgba[0]),
                        decode_srgb_u8(rgba[1]),
                        decode_srgb_u8(rgba[2]),
                    ) * scale;
                }
            }
        }
        for (offset, texel) in texels.iter().enumerate() {
            let (x, y) = (bx + offset as u32 % 4, by + offset as u32 / 4);
            if x < width && y < height {
                image.pixels[(y * width + x) as usize] = *texel;
            }
        }
    }
    image
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A gradient from `darkest` to `brightest` times a colour, over the image.
    fn gradient(width: u32, height: u32, darkest: f32, brightest: f32) -> LinearImage {
        let mut image = LinearImage::new(width, height);
        for y in 0..height {
            for x in 0..width {
                let t = (x + y * width) as f32 / (width * height) as f32;
                let level = darkest + (brightest - darkest) * t;
                image.pixels[(y * width + x) as usize] = Vec3::new(1.0, 0.7, 0.4) * level;
            }
        }
        image
    }

    #[test]
    fn both_formats_decode_close_to_what_was_encoded_at_odd_sizes_and_hdr() {
        // BC6H interpolates in the half floats' bit patterns, roughly log space: within a
        // block that spans one or two octaves its steps are a few percent of the value (a
        // block from black to white is its worst case, far coarser). BC7 steps are linear in
        // sRGB codes.
        for (width, height) in [(1, 1), (2, 3), (5, 7), (16, 16)] {
            for (format, darkest, brightest, scale, relative, absolute) in [
                (BlockFormat::Bc6h, 0.3, 1.0, 1.0, 0.06, 0.0),
                (BlockFormat::Bc6h, 1500.0, 5000.0, 1.0, 0.06, 0.0),
                (BlockFormat::Bc7Srgb, 0.0, 3.0, 3.0, 0.0, 0.03 * 3.0),
            ] {
                let image = gradient(width, height, darkest, brightest);
                let blocks = encode_level(&image, format, scale);
                let expected_blocks = (width.div_ceil(4) * height.div_ceil(4)) as usize;
                assert_eq!(blocks.len(), expected_blocks * BLOCK_BYTES);
                let decoded = decode_level(&blocks, (width, height), format, scale);
                for (a, b) in image.pixels.iter().zip(&decoded.pixels) {
                    let error = (*a - *b).abs().max_element();
                    assert!(
                        error <= relative * a.max_element() + absolute,
                        "{format:?} {width}x{height}: {a} came back {b}"
                    );
                }
            }
        }
    }

    #[test]
    fn black_stays_black() {
        let image = LinearImage::new(8, 8);
        for format in [BlockFormat::Bc6h, BlockFormat::Bc7Srgb] {
            let decoded = decode_level(&encode_level(&image, format, 1.0), (8, 8), format, 1.0);
            assert!(
                decoded.pixels.iter().all(|p| *p == Vec3::ZERO),
                "{format:?}"
            );
        }
    }
}
