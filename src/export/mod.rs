//! Writing results: EXR and PNG images, each written atomically (temporary file, then rename).

pub mod atomic;
pub mod exr_image;
pub mod png_image;
