//! Image files, the lowest layer every stage reads and writes through: decoding captures (PNG,
//! JPEG, EXR) to linear radiance, and writing EXR and PNG atomically (temporary file, then
//! rename), with every input checked to be a regular file and every output's path resolved
//! (links kept, FIFOs and devices written through) before the work.

pub mod atomic;
pub mod exr_image;
mod exr_zip;
pub mod image_file;
pub mod input_file;
pub mod json_words;
pub mod leftovers;
pub mod output_path;
pub mod png_image;
pub mod same_path;

/// Where Debian's fonts-dejavu-core puts DejaVu Sans: the editor's fallback for symbols egui's
/// fonts lack, and the bench's plots.
pub const DEJAVU_SANS_PATH: &str = "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf";
