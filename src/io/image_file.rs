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

impl Encoding {
    /// An 8-bit RGB code triple as linear radiance.
    fn rgb8(self, codes: [u8; 3]) -> Vec3 {
        Vec3::from(codes.map(|code| match self {
            Encoding::Srgb => decode_srgb_u8(code),
            Encoding::Linear => code as f32 / 255.0,
        }))
    }

    /// A 16-bit RGB code triple as linear radiance.
    fn rgb16(self, codes: [u16; 3]) -> Vec3 {
        Vec3::from(codes.map(|code| match self {
            Encoding::Srgb => decode_srgb_u16(code),
            Encoding::Linear => code as f32 / 65535.0,
        }))
    }
}

/// Refuses a folder where an image file was named, before any decoder says something vaguer.
fn refuse_folder(path: &Path) -> Result<()> {
    if path.is_dir() {
        return Err(Error::ImageDecode {
            path: path.to_path_buf(),
            message: "this is a folder: expected an image file".into(),
        });
    }
    Ok(())
}

/// Reads an image file into linear radiance. EXR is always linear; its pixels must be finite
/// and non-negative.
pub fn read_linear_image(path: &Path, encoding: Encoding) -> Result<LinearImage> {
    let decoded = DecodedImage::read(path)?;
    let (width, height) = decoded.dimensions();
    Ok(decoded.linear_region(encoding, [0, 0, width, height]))
}

/// An image as its file holds it: 8 or 16-bit codes, or linear floats (checked finite and
/// non-negative). Captures are cropped in this form, so a 24-megapixel photograph never exists
/// as 32-bit floats at full size.
pub enum DecodedImage {
    Codes8(image::RgbImage),
    Codes16(image::ImageBuffer<image::Rgb<u16>, Vec<u16>>),
    Linear(LinearImage),
}

impl DecodedImage {
    /// Decodes a PNG, JPEG or EXR file (by its extension for EXR, by its content otherwise).
    /// A truncated file is an error: decoders that would fill the missing rows with grey are
    /// checked against the format's end marker.
    pub fn read(path: &Path) -> Result<Self> {
        refuse_folder(path)?;
        if has_exr_extension(path) {
            let image = crate::io::exr_image::read_exr_rgb(path)?;
            check_radiance(&image, path)?;
            return Ok(Self::Linear(image));
        }
        read_integer_image(path)
    }

    /// Width and height in pixels.
    pub fn dimensions(&self) -> (u32, u32) {
        match self {
            Self::Codes8(image) => image.dimensions(),
            Self::Codes16(image) => image.dimensions(),
            Self::Linear(image) => (image.width, image.height),
        }
    }

    /// The rectangle `[x, y, width, height]` (inside the image) as linear radiance.
    pub fn linear_region(
        &self,
        encoding: Encoding,
        [x0, y0, width, height]: [u32; 4],
    ) -> LinearImage {
        let mut pixels = Vec::with_capacity(width as usize * height as usize);
        for y in y0..y0 + height {
            self.linear_row(encoding, y, x0, width, &mut pixels);
        }
        LinearImage {
            width,
            height,
            pixels,
        }
    }

    /// Appends `width` pixels of row `y` from column `x0` (inside the image) to `out`, as
    /// linear radiance: the hot loop of a capture's crop, one table lookup per code.
    pub fn linear_row(&self, encoding: Encoding, y: u32, x0: u32, width: u32, out: &mut Vec<Vec3>) {
        let (full_width, _) = self.dimensions();
        let first = (y as usize * full_width as usize + x0 as usize) * 3;
        let last = first + width as usize * 3;
        match self {
            Self::Codes8(image) => out.extend(
                image.as_raw()[first..last]
                    .chunks_exact(3)
                    .map(|p| encoding.rgb8([p[0], p[1], p[2]])),
            ),
            Self::Codes16(image) => out.extend(
                image.as_raw()[first..last]
                    .chunks_exact(3)
                    .map(|p| encoding.rgb16([p[0], p[1], p[2]])),
            ),
            Self::Linear(image) => {
                let row = y as usize * image.width as usize + x0 as usize;
                out.extend_from_slice(&image.pixels[row..row + width as usize]);
            }
        }
    }

    /// One pixel as linear radiance; `x`, `y` must be inside the image.
    pub fn linear_pixel(&self, encoding: Encoding, x: u32, y: u32) -> Vec3 {
        match self {
            Self::Codes8(image) => encoding.rgb8(image.get_pixel(x, y).0),
            Self::Codes16(image) => encoding.rgb16(image.get_pixel(x, y).0),
            Self::Linear(image) => image.pixel(x, y),
        }
    }

    /// The fraction of pixels in `[x, y, width, height]` with a channel at the format's
    /// largest code: clipped highlights, which no linearization can bring back. Zero for
    /// floating-point images, which do not clip.
    pub fn saturated_fraction(&self, [x0, y0, width, height]: [u32; 4]) -> f64 {
        fn count<T: Copy + PartialEq + Sync>(
            codes: &[T],
            full_width: u32,
            [x0, y0, width, height]: [u32; 4],
            top: T,
        ) -> u64 {
            use rayon::prelude::*;
            (y0..y0 + height)
                .into_par_iter()
                .map(|y| {
                    let first = (y as usize * full_width as usize + x0 as usize) * 3;
                    codes[first..first + width as usize * 3]
                        .chunks_exact(3)
                        .filter(|p| p.contains(&top))
                        .count() as u64
                })
                .sum()
        }
        let region = [x0, y0, width, height];
        let clipped = match self {
            Self::Codes8(image) => count(image.as_raw(), image.width(), region, u8::MAX),
            Self::Codes16(image) => count(image.as_raw(), image.width(), region, u16::MAX),
            Self::Linear(_) => 0,
        };
        clipped as f64 / (width as f64 * height as f64).max(1.0)
    }
}

fn has_exr_extension(path: &Path) -> bool {
    path.extension()
        .and_then(|e| e.to_str())
        .is_some_and(|e| e.eq_ignore_ascii_case("exr"))
}

/// Width and height from the file's header alone, without decoding its pixels.
pub fn image_dimensions(path: &Path) -> Result<(u32, u32)> {
    let decode_error = |message: String| Error::ImageDecode {
        path: path.to_path_buf(),
        message,
    };
    refuse_folder(path)?;
    if has_exr_extension(path) {
        return crate::io::exr_image::exr_dimensions(path);
    }
    image::ImageReader::open(path)
        .map_err(|source| Error::Read {
            path: path.to_path_buf(),
            source,
        })?
        .with_guessed_format()
        .map_err(|e| decode_error(e.to_string()))?
        .into_dimensions()
        .map_err(|e| decode_error(format!("{e}; expected a PNG, JPEG or EXR file")))
}

fn read_integer_image(path: &Path) -> Result<DecodedImage> {
    let decode_error = |message: String| Error::ImageDecode {
        path: path.to_path_buf(),
        message,
    };
    let bytes = std::fs::read(path).map_err(|source| Error::Read {
        path: path.to_path_buf(),
        source,
    })?;
    let reader = image::ImageReader::new(std::io::Cursor::new(&bytes))
        .with_guessed_format()
        .map_err(|e| decode_error(e.to_string()))?;
    if reader.format() == Some(image::ImageFormat::Jpeg) && !jpeg_is_complete(&bytes) {
        return Err(decode_error(
            "the JPEG file ends before its end-of-image marker: it is truncated (copy it again)"
                .into(),
        ));
    }
    if reader.format() == Some(image::ImageFormat::Png) && !png_is_complete(&bytes) {
        return Err(decode_error(
            "the PNG file ends before its IEND chunk: it is truncated (copy it again)".into(),
        ));
    }
    let decoded = reader
        .decode()
        .map_err(|e| decode_error(format!("{e}; expected a PNG, JPEG or EXR file")))?;
    let sixteen_bit = matches!(
        decoded.color(),
        image::ColorType::L16
            | image::ColorType::La16
            | image::ColorType::Rgb16
            | image::ColorType::Rgba16
    );
    Ok(if sixteen_bit {
        DecodedImage::Codes16(decoded.into_rgb16())
    } else {
        DecodedImage::Codes8(decoded.into_rgb8())
    })
}

/// JPEG decoders fill a truncated scan with grey and report success, so the file must end in
/// the end-of-image marker (FF D9), allowing for padding some cameras append after it.
fn jpeg_is_complete(bytes: &[u8]) -> bool {
    let tail = &bytes[bytes.len().saturating_sub(4096)..];
    tail.windows(2).any(|pair| pair == [0xFF, 0xD9])
}

/// A PNG decoder stops reading once the image data is in, so a file cut inside its final
/// IEND chunk still decodes: the chunk (its length, type and CRC) must be whole.
fn png_is_complete(bytes: &[u8]) -> bool {
    const IEND: [u8; 12] = [0, 0, 0, 0, b'I', b'E', b'N', b'D', 0xAE, 0x42, 0x60, 0x82];
    let tail = &bytes[bytes.len().saturating_sub(4096)..];
    tail.windows(IEND.len()).any(|window| window == IEND)
}

/// The brightest radiance a capture may hold: far above any exposure (HDR merges in absolute
/// units stay below 1e6), and far enough below f32's range that sums, fits and renders of it
/// cannot overflow.
pub const MAX_RADIANCE: f32 = 1e9;

/// Radiance is finite, non-negative and at most [`MAX_RADIANCE`]; anything else (NaN from a
/// broken HDR merge, negative values from a bad black-level subtraction) would poison every
/// average downstream.
pub fn check_radiance(image: &LinearImage, path: &Path) -> Result<()> {
    for (index, pixel) in image.pixels.iter().enumerate() {
        for (channel, value) in ["R", "G", "B"].into_iter().zip(pixel.to_array()) {
            if !value.is_finite() || !(0.0..=MAX_RADIANCE).contains(&value) {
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
