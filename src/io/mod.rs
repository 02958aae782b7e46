//! Image files, the lowest layer every stage reads and writes through: decoding captures (PNG,
//! JPEG, EXR) to linear radiance, and writing EXR and PNG atomically (temporary file, then
//! rename).

pub mod atomic;
pub mod exr_image;
pub mod image_file;
pub mod png_image;

/// Where Debian's fonts-dejavu-core puts DejaVu Sans: the editor's fallback for symbols egui's
/// fonts lack, and the bench's plots.
pub const DEJAVU_SANS_PATH: &str = "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf";
