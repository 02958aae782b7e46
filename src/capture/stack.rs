//! The capture stack cropped and downscaled (paper section 6: "cropped to 1024x1024 and then
//! downscaled to 512x512"), one image at a time: each photograph is decoded, cropped in its
//! file's own 8/16-bit codes, turned to linear radiance and resampled before the next is
//! decoded, so peak memory follows the output stack and not the camera's resolution.

use std::sync::atomic::{AtomicU32, Ordering};

use rayon::prelude::*;

use super::crop::{resample_rows, shrunk_size, CropRect};
use super::{Capture, CapturedImage};
use crate::error::{Error, Result};
use crate::io::image_file::{DecodeBuffers, DecodedImage};
use crate::linear_image::LinearImage;
use crate::memory_budget::{check_fits, grid_bytes};

/// The default working size, as the paper downscales to 512x512.
pub const DEFAULT_SIZE: u32 = 512;
/// The widest or tallest map a build makes.
pub const MAX_SIZE: u32 = 8192;
/// Longest side of the whole-image previews kept for the editor's crop view.
pub const PREVIEW_SIDE: u32 = 768;
/// Above this share of clipped texels an image earns a warning.
const SATURATION_WARNING: f64 = 0.05;
/// A crop this many times smaller than the map is upscaled so far it will look blurred.
const UPSCALE_WARNING: f64 = 2.0;

/// A capture's images cropped and resampled to the working size.
#[derive(Debug, Clone)]
pub struct Resampled {
    pub images: Vec<CapturedImage>,
    pub crop: CropRect,
    pub size: [u32; 2],
    /// Each whole source image shrunk to at most [`PREVIEW_SIDE`]: what the crop is drawn on
    /// (empty unless asked for: see [`resample_capture_with_previews`]).
    pub previews: Vec<LinearImage>,
    /// What will build badly: clipped highlights, identical images, a crop upscaled far.
    pub warnings: Vec<String>,
}

/// The map's width where none is asked for: [`DEFAULT_SIZE`], or the crop's width where that is
/// smaller, so a build left to its defaults never upscales the photographs (an upscaled map
/// holds no more detail, only blur, in more bytes).
pub fn default_width(crop_rect: CropRect) -> u32 {
    DEFAULT_SIZE.min(crop_rect.width).max(2)
}

/// The map's size for a crop and a requested width (default [`default_width`]): the height
/// follows the crop's aspect, and both sides must lie in 2..=[`MAX_SIZE`] (a thin crop must not
/// make the height explode).
pub fn map_size(crop_rect: CropRect, size: Option<u32>) -> Result<[u32; 2]> {
    let width = size.unwrap_or_else(|| default_width(crop_rect));
    if !(2..=MAX_SIZE).contains(&width) {
        return Err(Error::parameter(
            "size",
            width,
            format!("2 to {MAX_SIZE} texels"),
        ));
    }
    let height = (width as f64 * crop_rect.height as f64 / crop_rect.width.max(1) as f64)
        .round()
        .max(1.0);
    if !(2.0..=MAX_SIZE as f64).contains(&height) {
        return Err(Error::parameter(
            "size",
            width,
            format!(
                "a width that keeps the height within 2 to {MAX_SIZE} texels: the crop is \
                 {}x{}, so the height would be {height}",
                crop_rect.width, crop_rect.height
            ),
        ));
    }
    Ok([width, height as u32])
}

/// Crops every image of a capture to `crop_rect` (default: the largest centred square) and
/// resamples it to `size` texels wide (see [`map_size`]). Images are decoded in parallel, but
/// only as many at once as the memory budget allows for a full-size decode each.
pub fn resample_capture(
    capture: &Capture,
    crop_rect: Option<CropRect>,
    size: Option<u32>,
) -> Result<Resampled> {
    resample(capture, crop_rect, size, false)
}

/// [`resample_capture`], and a preview of each whole image for the editor's crop view (about a
/// tenth more work from a 24-megapixel photograph).
pub fn resample_capture_with_previews(
    capture: &Capture,
    crop_rect: Option<CropRect>,
    size: Option<u32>,
) -> Result<Resampled> {
    resample(capture, crop_rect, size, true)
}

fn resample(
    capture: &Capture,
    crop_rect: Option<CropRect>,
    size: Option<u32>,
    with_previews: bool,
) -> Result<Resampled> {
    let (source_width, source_height) = capture.size();
    let crop_rect =
        crop_rect.unwrap_or_else(|| CropRect::centered_square(source_width, source_height));
    crop_rect.check_inside(source_width, source_height)?;
    let [width, height] = map_size(crop_rect, size)?;
    let count = capture.images.len();
    check_fits(
        format_args!("a stack of {count} images of {width}x{height} texels"),
        grid_bytes(width, height, count, 12),
    )?;
    // One decode holds the file's codes (6 bytes a pixel for 16-bit ones; an EXR's floats take
    // 12, which this undercounts) and the map being resampled, in four-lane sums and then as
    // the image (the row-by-row resampling holds no more of the crop than a row per thread).
    let per_decode = grid_bytes(source_width, source_height, 1, 6).saturating_add(grid_bytes(
        width,
        height,
        1,
        16 + 12,
    ));
    check_fits(
        format_args!("decoding one {source_width}x{source_height} image"),
        per_decode,
    )?;
    let at_once = (crate::memory_budget::available_bytes()? / 2 / per_decode.max(1))
        .clamp(1, rayon::current_num_threads().max(1) as u64) as usize;

    let mut decoded = Vec::with_capacity(count);
    // At most `at_once` buffers, freed when the stack is made.
    let buffers = DecodeBuffers::default();
    for batch in capture.images.chunks(at_once) {
        let results: Vec<Result<(CapturedImage, Option<LinearImage>, f64)>> = batch
            .par_iter()
            .map(|source| {
                let file = DecodedImage::read_reusing(&source.path, Some(&buffers))?;
                if file.dimensions() != capture.size() {
                    let (found_width, found_height) = file.dimensions();
                    return Err(Error::SizeMismatch {
                        path: source.path.clone(),
                        found_width,
                        found_height,
                        first_path: capture.images[0].path.clone(),
                        expected_width: source_width,
                        expected_height: source_height,
                    });
                }
                let preview = with_previews.then(|| preview_of(&file, capture));
                let (x0, y0) = (crop_rect.x, crop_rect.y);
                // The resampler may read a row twice (bands overlap), so each row's count is
                // stored, not added.
                let clipped_per_row: Vec<AtomicU32> =
                    (0..crop_rect.height).map(|_| AtomicU32::new(0)).collect();
                let image = resample_rows(
                    (crop_rect.width, crop_rect.height),
                    &|y, factor, row| {
                        let clipped = file.linear_row(
                            capture.encoding,
                            y0 + y as u32,
                            x0,
                            crop_rect.width,
                            factor,
                            row,
                        );
                        clipped_per_row[y].store(clipped, Ordering::Relaxed);
                    },
                    width,
                    height,
                );
                let clipped: u64 = clipped_per_row
                    .iter()
                    .map(|count| count.load(Ordering::Relaxed) as u64)
                    .sum();
                let saturated = clipped as f64 / (crop_rect.width as f64 * crop_rect.height as f64);
                buffers.give_back(file);
                let captured = CapturedImage {
                    path: source.path.clone(),
                    light: source.light,
                    image,
                };
                Ok((captured, preview, saturated))
            })
            .collect();
        decoded.extend(results);
    }
    let decoded: Vec<_> = decoded.into_iter().collect::<Result<_>>()?;

    let mut warnings = Vec::new();
    let mut images = Vec::with_capacity(count);
    let mut previews = Vec::with_capacity(count);
    for (captured, preview, saturated) in decoded {
        if saturated > SATURATION_WARNING {
            warnings.push(format!(
                "{}: {:.0}% of the crop's texels are clipped at the brightest code; its \
                 highlights are lost (shoot it darker)",
                captured.path.display(),
                saturated * 100.0
            ));
        }
        images.push(captured);
        previews.extend(preview);
    }
    let upscale = width as f64 / crop_rect.width as f64;
    if upscale > UPSCALE_WARNING {
        warnings.push(format!(
            "the crop is {}x{} pixels but the map {width}x{height} texels: upscaled {upscale:.1}x, \
             it will look blurred (choose a smaller size or a larger crop)",
            crop_rect.width, crop_rect.height
        ));
    }
    if images.len() > 1
        && images[1..]
            .iter()
            .all(|other| other.image == images[0].image)
    {
        warnings.push(format!(
            "all {} images are identical: the light's moves changed nothing, so every slice \
             will look the same",
            images.len()
        ));
    }
    Ok(Resampled {
        images,
        crop: crop_rect,
        size: [width, height],
        previews,
        warnings,
    })
}

/// The whole image, shrunk to at most [`PREVIEW_SIDE`] on its longer side, from the file's
/// codes sampled on a grid at least twice as fine as the preview, so no full-size float copy
/// is made and most pixels are not even read.
fn preview_of(file: &DecodedImage, capture: &Capture) -> LinearImage {
    let (width, height) = file.dimensions();
    let step = (width.max(height) / (2 * PREVIEW_SIDE)).max(1);
    let sampled = (width.div_ceil(step), height.div_ceil(step));
    let (preview_width, preview_height) = shrunk_size(sampled, PREVIEW_SIDE);
    resample_rows(
        sampled,
        &|y, factor, row| {
            file.linear_row_sampled(capture.encoding, y as u32 * step, step, factor, row)
        },
        preview_width,
        preview_height,
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_default_width_never_upscales_the_crop_but_an_asked_one_may() {
        let small = CropRect {
            x: 10,
            y: 0,
            width: 300,
            height: 150,
        };
        assert_eq!(map_size(small, None).unwrap(), [300, 150]);
        assert_eq!(map_size(small, Some(512)).unwrap(), [512, 256]);
        let large = CropRect::centered_square(2000, 1500);
        assert_eq!(map_size(large, None).unwrap(), [DEFAULT_SIZE, DEFAULT_SIZE]);
        // A crop a pixel wide still makes a map the build can take (2 texels at least).
        let thin = CropRect {
            x: 0,
            y: 0,
            width: 1,
            height: 1,
        };
        assert_eq!(default_width(thin), 2);
    }
}
