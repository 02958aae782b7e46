//! Decoding one captured image to linear radiance: PNG (8/16 bit), JPEG and OpenEXR.

use std::path::Path;

use glam::Vec3;

use crate::color::{decode_srgb_u16, decode_srgb_u8};
use crate::error::{Error, Result};
use crate::linear_image::LinearImage;

/// How 8/16-bit codes map to radiance.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
#[cfg_attr(feature = "cli", derive(clap::ValueEnum))]
pub enum Encoding {
    /// sRGB-encoded (cameras, image editors): decoded with the sRGB curve.
    #[default]
    Srgb,
    /// Already linear: codes are divided by their maximum.
    Linear,
}

/// Reads an image file into linear radiance. EXR is always linear; its pixels must be finite
/// and non-negative.
pub fn read_linear_image(path: &Path, encoding: Encoding) -> Result<LinearImage> {
    let is_exr = path
        .extension()
        .and_then(|e| e.to_str())
        .is_some_and(|e| e.eq_ignore_ascii_case("exr"));
    let image = if is_exr {
        crate::io::exr_image::read_exr_rgb(path)?
    } else {
        read_integer_image(path, encoding)?
    };
    check_radiance(&image, path)?;
    Ok(image)
}

fn read_integer_image(path: &Path, encoding: Encoding) -> Result<LinearImage> {
    let decode_error = |message: String| Error::ImageDecode {
        path: path.to_path_buf(),
        message,
    };
    let bytes = std::fs::read(path).map_err(|source| Error::Read {
        path: path.to_path_buf(),
        source,
    })?;
    let decoded = image::ImageReader::new(std::io::Cursor::new(bytes))
        .with_guessed_format()
        .map_err(|e| decode_error(e.to_string()))?
        .decode()
        .map_err(|e| decode_error(format!("{e}; expected a PNG, JPEG or EXR file")))?;
    let (width, height) = (decoded.width(), decoded.height());
    let sixteen_bit = matches!(
        decoded.color(),
        image::ColorType::L16
            | image::ColorType::La16
            | image::ColorType::Rgb16
            | image::ColorType::Rgba16
    );
    let pixels: Vec<Vec3> = if sixteen_bit {
        let decode = |code: u16| match encoding {
            Encoding::Srgb => decode_srgb_u16(code),
            Encoding::Linear => code as f32 / 65535.0,
        };
        decoded
            .to_rgb16()
            .pixels()
            .map(|p| Vec3::new(decode(p[0]), decode(p[1]), decode(p[2])))
            .collect()
    } else {
        let decode = |code: u8| match encoding {
            Encoding::Srgb => decode_srgb_u8(code),
            Encoding::Linear => code as f32 / 255.0,
        };
        decoded
            .to_rgb8()
            .pixels()
            .map(|p| Vec3::new(decode(p[0]), decode(p[1]), decode(p[2])))
            .collect()
    };
    Ok(LinearImage {
        width,
        height,
        pixels,
    })
}

/// Radiance is finite and non-negative; anything else (NaN from a broken HDR merge, negative
/// values from a bad black-level subtraction) would poison every average downstream.
pub fn check_radiance(image: &LinearImage, path: &Path) -> Result<()> {
    for (index, pixel) in image.pixels.iter().enumerate() {
        for (channel, value) in ["R", "G", "B"].into_iter().zip(pixel.to_array()) {
            if !value.is_finite() || value < 0.0 {
                return Err(Error::InvalidPixel {
                    path: path.to_path_buf(),
                    x: index as u32 % image.width,
                    y: index as u32 / image.width,
                    channel,
                    value,
                });
            }
        }
    }
    Ok(())
}
