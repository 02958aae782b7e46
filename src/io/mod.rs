//! Image files, the lowest layer every stage reads and writes through: decoding captures (PNG,
//! JPEG, EXR) to linear radiance, and writing EXR and PNG atomically (temporary file, then
//! rename).

pub mod atomic;
pub mod exr_image;
pub mod image_file;
pub mod png_image;
