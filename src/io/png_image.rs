//! 8-bit sRGB PNG output for looking at linear images.

use std::path::Path;

use super::atomic::write_atomically;
use crate::error::Result;

/// Writes an 8-bit RGB buffer (already encoded) as PNG, atomically.
pub fn write_png_rgb8(path: &Path, width: u32, height: u32, rgb: &[u8]) -> Result<()> {
    write_atomically(path, |temporary| {
        image::save_buffer_with_format(
            temporary,
            rgb,
            width,
            height,
            image::ExtendedColorType::Rgb8,
            image::ImageFormat::Png,
        )
        .map_err(|e| e.to_string())
    })
}
