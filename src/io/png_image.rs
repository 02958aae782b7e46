//! 8-bit sRGB PNG output for looking at linear images.

use std::path::Path;

use super::atomic::write_atomically;
use crate::error::Result;

/// Writes an 8-bit RGB buffer (already encoded) as PNG, atomically.
pub fn write_png_rgb8(path: &Path, width: u32, height: u32, rgb: &[u8]) -> Result<()> {
    super::output_path::check_extension(path, &["png"])?;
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

/// Writes a 16-bit RGB buffer (already encoded, three codes a pixel) as PNG, atomically.
pub fn write_png_rgb16(path: &Path, width: u32, height: u32, rgb: Vec<u16>) -> Result<()> {
    super::output_path::check_extension(path, &["png"])?;
    let image = image::ImageBuffer::<image::Rgb<u16>, Vec<u16>>::from_raw(width, height, rgb)
        .ok_or_else(|| crate::error::Error::Write {
            path: path.to_path_buf(),
            message: format!("the buffer does not hold {width}x{height} RGB pixels"),
        })?;
    write_atomically(path, |temporary| {
        image
            .save_with_format(temporary, image::ImageFormat::Png)
            .map_err(|e| e.to_string())
    })
}
