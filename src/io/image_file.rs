//! Decoding one captured image to linear radiance: PNG (8/16 bit), JPEG and OpenEXR.

use std::path::Path;
use std::sync::Mutex;

use glam::{Vec3, Vec3A};
use image::ImageDecoder;

use crate::color::{linear_u16_table, linear_u8_table, srgb_u16_table, srgb_u8_table};
use crate::error::{Error, Result};
use crate::linear_image::{append_box_averages, LinearImage};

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
    /// Linear radiance of every 8-bit code.
    fn table8(self) -> &'static [f32] {
        match self {
            Encoding::Srgb => srgb_u8_table(),
            Encoding::Linear => linear_u8_table(),
        }
    }

    /// Linear radiance of every 16-bit code.
    fn table16(self) -> &'static [f32] {
        match self {
            Encoding::Srgb => srgb_u16_table(),
            Encoding::Linear => linear_u16_table(),
        }
    }
}

/// One RGB code triple as linear radiance through `table` (indexed by code).
fn code_radiance<T: Copy + Into<usize>>(pixel: &[T], table: &[f32]) -> Vec3A {
    Vec3A::new(
        table[pixel[0].into()],
        table[pixel[1].into()],
        table[pixel[2].into()],
    )
}

/// Appends the RGB code triples `codes` as linear radiance through `table` (indexed by code),
/// averaged over runs of `factor` pixels ([`append_box_averages`]), and returns how many hold a
/// channel at `top`, the format's largest code: the hot loop of a capture's crop, so the table
/// is looked up once per row, and clipping is counted while the row is in cache rather than in
/// a second pass over the image.
fn decode_codes<T: Copy + Into<usize> + Ord>(
    codes: &[T],
    table: &[f32],
    top: T,
    factor: usize,
    out: &mut Vec<Vec3A>,
) -> u32 {
    let linear = |pixel: &[T]| code_radiance(pixel, table);
    if factor <= 1 {
        out.extend(codes.chunks_exact(3).map(linear));
    } else {
        // Whole runs by exact slices, not pixel by pixel with a counter: this loop is the
        // crop's, and a run of known length unrolls.
        let runs = codes.chunks_exact(3 * factor);
        let rest = runs.remainder();
        let full = 1.0 / factor as f32;
        out.extend(runs.map(|run| run.chunks_exact(3).map(linear).sum::<Vec3A>() * full));
        if !rest.is_empty() {
            let sum: Vec3A = rest.chunks_exact(3).map(linear).sum();
            out.push(sum * (3.0 / rest.len() as f32));
        }
    }
    // A second pass while the row is in cache: counting inside the loop above slows it down
    // more than this costs, and most rows hold no clipped code, which their largest code (a
    // reduction that vectorizes, unlike `contains`) says.
    if codes.iter().copied().reduce(Ord::max) != Some(top) {
        return 0;
    }
    codes.chunks_exact(3).filter(|p| p.contains(&top)).count() as u32
}

/// Refuses a folder where an image file was named, before any decoder says something vaguer.
fn refuse_folder(path: &Path) -> Result<()> {
    crate::io::input_file::check_input_file(path, "an image file (PNG, JPEG or EXR)")
}

/// Reads an image file into linear radiance. EXR is always linear; its pixels must be finite
/// and non-negative.
pub fn read_linear_image(path: &Path, encoding: Encoding) -> Result<LinearImage> {
    let decoded = DecodedImage::read(path)?;
    let (width, height) = decoded.dimensions();
    Ok(decoded.linear_region(encoding, [0, 0, width, height]))
}

/// Code buffers handed from one decoded photograph to the next: a 24-megapixel image decoded
/// into fresh memory makes the kernel fault in and zero 72 MB of pages, and unmap them after,
/// once per image; a capture's images share one size, so each reuses a buffer of the last.
#[derive(Debug, Default)]
pub struct DecodeBuffers(Mutex<Vec<Vec<u8>>>);

impl DecodeBuffers {
    /// A buffer of `length` bytes (its contents are overwritten by the decoder).
    fn take(&self, length: usize) -> Vec<u8> {
        let mut buffer = self.lock().pop().unwrap_or_default();
        buffer.resize(length, 0);
        buffer
    }

    /// Keeps `image`'s codes for the next decode (8-bit RGB only; others are dropped).
    pub fn give_back(&self, image: DecodedImage) {
        if let DecodedImage::Codes8(image) = image {
            self.lock().push(image.into_raw());
        }
    }

    fn lock(&self) -> std::sync::MutexGuard<'_, Vec<Vec<u8>>> {
        // A panic while holding the lock leaves only buffers behind: still usable.
        self.0
            .lock()
            .unwrap_or_else(|poisoned| poisoned.into_inner())
    }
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
        Self::read_reusing(path, None)
    }

    /// [`read`](Self::read), decoding 8-bit RGB files into a buffer from `buffers` where given
    /// (hand it back with [`DecodeBuffers::give_back`]).
    pub fn read_reusing(path: &Path, buffers: Option<&DecodeBuffers>) -> Result<Self> {
        refuse_folder(path)?;
        if has_exr_extension(path) {
            let image = crate::io::exr_image::read_exr_rgb(path)?;
            check_radiance(&image, path)?;
            return Ok(Self::Linear(image));
        }
        read_integer_image(path, buffers)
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
        let mut row = Vec::with_capacity(width as usize);
        let mut pixels = Vec::with_capacity(width as usize * height as usize);
        for y in y0..y0 + height {
            row.clear();
            self.linear_row(encoding, y, x0, width, 1, &mut row);
            pixels.extend(row.iter().map(|&p| Vec3::from(p)));
        }
        LinearImage {
            width,
            height,
            pixels,
        }
    }

    /// Appends `width` pixels of row `y` from column `x0` (inside the image) to `out` as linear
    /// radiance, averaged over runs of `factor` ([`append_box_averages`]), and returns how many
    /// of them are clipped: a channel at the format's largest code, which no linearization can
    /// bring back (never, for floating-point images).
    pub fn linear_row(
        &self,
        encoding: Encoding,
        y: u32,
        x0: u32,
        width: u32,
        factor: usize,
        out: &mut Vec<Vec3A>,
    ) -> u32 {
        let (full_width, _) = self.dimensions();
        let first = (y as usize * full_width as usize + x0 as usize) * 3;
        let last = first + width as usize * 3;
        match self {
            Self::Codes8(image) => decode_codes(
                &image.as_raw()[first..last],
                encoding.table8(),
                u8::MAX,
                factor,
                out,
            ),
            Self::Codes16(image) => decode_codes(
                &image.as_raw()[first..last],
                encoding.table16(),
                u16::MAX,
                factor,
                out,
            ),
            Self::Linear(image) => {
                let row = y as usize * image.width as usize + x0 as usize;
                let pixels = image.pixels[row..row + width as usize].iter();
                append_box_averages(out, factor, pixels.map(|&p| Vec3A::from(p)));
                0
            }
        }
    }

    /// Appends every `step`-th pixel of row `y` (inside the image), from column 0, to `out` as
    /// linear radiance, averaged over runs of `factor` of them: a coarse grid of the whole
    /// image, for its preview.
    pub fn linear_row_sampled(
        &self,
        encoding: Encoding,
        y: u32,
        step: u32,
        factor: usize,
        out: &mut Vec<Vec3A>,
    ) {
        fn sample<'a, T: Copy + Into<usize>>(
            row: &'a [T],
            step: usize,
            table: &'a [f32],
        ) -> impl Iterator<Item = Vec3A> + 'a {
            row.chunks_exact(3)
                .step_by(step)
                .map(move |pixel| code_radiance(pixel, table))
        }
        let (width, _) = self.dimensions();
        let step = step.max(1) as usize;
        let width = width as usize;
        let y = y as usize;
        match self {
            Self::Codes8(image) => {
                let row = &image.as_raw()[y * width * 3..(y + 1) * width * 3];
                append_box_averages(out, factor, sample(row, step, encoding.table8()))
            }
            Self::Codes16(image) => {
                let row = &image.as_raw()[y * width * 3..(y + 1) * width * 3];
                append_box_averages(out, factor, sample(row, step, encoding.table16()))
            }
            Self::Linear(image) => {
                let row = image.pixels[y * width..(y + 1) * width]
                    .iter()
                    .step_by(step);
                append_box_averages(out, factor, row.map(|&p| Vec3A::from(p)))
            }
        }
    }

    /// One pixel as linear radiance; `x`, `y` must be inside the image.
    pub fn linear_pixel(&self, encoding: Encoding, x: u32, y: u32) -> Vec3 {
        match self {
            Self::Codes8(image) => {
                let table = encoding.table8();
                Vec3::from(image.get_pixel(x, y).0.map(|code| table[code as usize]))
            }
            Self::Codes16(image) => {
                let table = encoding.table16();
                Vec3::from(image.get_pixel(x, y).0.map(|code| table[code as usize]))
            }
            Self::Linear(image) => image.pixel(x, y),
        }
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
    let (width, height) = image::ImageReader::open(path)
        .map_err(|source| Error::Read {
            path: path.to_path_buf(),
            source,
        })?
        .with_guessed_format()
        .map_err(|e| decode_error(e.to_string()))?
        .into_dimensions()
        .map_err(|e| decode_error(format!("{e}; expected a PNG, JPEG or EXR file")))?;
    // At least a byte a pixel once decoded (grey, 8 bits).
    let file_bytes = std::fs::metadata(path).map(|m| m.len()).unwrap_or(u64::MAX);
    let claimed = crate::memory_budget::grid_bytes(width, height, 1, 1);
    refuse_bomb(path, (width, height), claimed, file_bytes)?;
    Ok((width, height))
}

/// The most decoded bytes a PNG or JPEG file can give per byte of file: deflate expands at
/// most 1032 times and a 1-bit PNG's pixel takes a byte once decoded (8 x 1032), and a JPEG
/// needs some bits per 8x8 block. A header claiming more is refused before anything is
/// allocated (a 4 KB PNG claiming 30000x30000 took 5 GB and 14 s to fail).
const MOST_DECODED_BYTES_PER_FILE_BYTE: u64 = 10_000;

/// Refuses a header that claims more decoded bytes than a file of `file_bytes` can give.
fn refuse_bomb(
    path: &Path,
    (width, height): (u32, u32),
    claimed: u64,
    file_bytes: u64,
) -> Result<()> {
    if claimed / MOST_DECODED_BYTES_PER_FILE_BYTE <= file_bytes {
        return Ok(());
    }
    Err(Error::ImageDecode {
        path: path.to_path_buf(),
        message: format!(
            "its header claims {width}x{height} pixels ({}) from a file of {file_bytes} bytes, \
             more than any PNG or JPEG can hold: it is corrupt or a decompression bomb",
            crate::memory_budget::describe_bytes(claimed)
        ),
    })
}

fn read_integer_image(path: &Path, buffers: Option<&DecodeBuffers>) -> Result<DecodedImage> {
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
    let unreadable =
        |e: image::ImageError| decode_error(format!("{e}; expected a PNG, JPEG or EXR file"));
    let decoder = reader.into_decoder().map_err(unreadable)?;
    let (width, height) = decoder.dimensions();
    let claimed = decoder.total_bytes();
    refuse_bomb(path, (width, height), claimed, bytes.len() as u64)?;
    crate::memory_budget::check_fits(format_args!("decoding {}", path.display()), claimed)?;
    if let Some(buffers) = buffers.filter(|_| decoder.color_type() == image::ColorType::Rgb8) {
        let length = usize::try_from(decoder.total_bytes())
            .map_err(|_| decode_error(format!("{width}x{height} pixels do not fit in memory")))?;
        let mut codes = buffers.take(length);
        decoder.read_image(&mut codes).map_err(unreadable)?;
        let image = image::RgbImage::from_raw(width, height, codes)
            .expect("the decoder filled width x height RGB pixels");
        return Ok(DecodedImage::Codes8(image));
    }
    let decoded = image::DynamicImage::from_decoder(decoder).map_err(unreadable)?;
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

#[cfg(test)]
mod tests {
    use super::*;

    /// A buffer handed back holds the last image's codes: the next decode must overwrite all
    /// of them, at its own size, and read exactly what a fresh decode reads.
    #[test]
    fn reused_buffers_decode_what_fresh_ones_do() {
        let folder = tempfile::tempdir().unwrap();
        let write = |name: &str, width: u32, height: u32, seed: u32| {
            let path = folder.path().join(name);
            let codes: Vec<u8> = (0..width * height * 3)
                .map(|i| ((i * 7 + seed * 13) % 251) as u8)
                .collect();
            image::save_buffer(&path, &codes, width, height, image::ExtendedColorType::Rgb8)
                .unwrap();
            path
        };
        let files = [
            write("large.png", 40, 30, 1),
            write("small.jpg", 17, 9, 2),
            write("large_again.png", 40, 30, 3),
        ];
        let buffers = DecodeBuffers::default();
        for file in &files {
            let reused = DecodedImage::read_reusing(file, Some(&buffers)).unwrap();
            let fresh = DecodedImage::read(file).unwrap();
            let (width, height) = fresh.dimensions();
            assert_eq!(reused.dimensions(), (width, height));
            let region = [0, 0, width, height];
            assert_eq!(
                reused.linear_region(Encoding::Srgb, region).pixels,
                fresh.linear_region(Encoding::Srgb, region).pixels
            );
            buffers.give_back(reused);
        }
        assert_eq!(buffers.lock().len(), 1, "one buffer went round");
    }
}
