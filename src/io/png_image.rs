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

/// What a PNG's codes are, as its chunks say: sRGB-encoded colour (the `sRGB` chunk), or
/// linear codes that are not a colour (`gAMA` of 1.0, so no reader applies a display curve to
/// them).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PngCodes {
    Srgb,
    Linear,
}

/// Writes 8- or 16-bit RGB codes (three a pixel) as a PNG tagged with what they are,
/// atomically.
pub fn write_png_tagged(
    path: &Path,
    (width, height): (u32, u32),
    codes: PngSamples,
    tag: PngCodes,
) -> Result<()> {
    super::output_path::check_extension(path, &["png"])?;
    write_atomically(path, |temporary| {
        let file = std::fs::File::create(temporary).map_err(|e| e.to_string())?;
        let mut encoder = png::Encoder::new(std::io::BufWriter::new(file), width, height);
        encoder.set_color(png::ColorType::Rgb);
        match tag {
            PngCodes::Srgb => encoder.set_source_srgb(png::SrgbRenderingIntent::Perceptual),
            PngCodes::Linear => encoder.set_source_gamma(png::ScaledFloat::new(1.0)),
        }
        let bytes: Vec<u8> = match codes {
            PngSamples::Eight(codes) => {
                encoder.set_depth(png::BitDepth::Eight);
                codes.to_vec()
            }
            // PNG stores 16-bit samples big-endian.
            PngSamples::Sixteen(codes) => {
                encoder.set_depth(png::BitDepth::Sixteen);
                codes.iter().flat_map(|c| c.to_be_bytes()).collect()
            }
        };
        let mut writer = encoder.write_header().map_err(|e| e.to_string())?;
        writer.write_image_data(&bytes).map_err(|e| e.to_string())?;
        writer.finish().map_err(|e| e.to_string())
    })
}

/// The codes of [`write_png_tagged`].
#[derive(Debug, Clone, Copy)]
pub enum PngSamples<'a> {
    Eight(&'a [u8]),
    Sixteen(&'a [u16]),
}
