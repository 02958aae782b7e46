//! Pictures for the editor's views: linear images through the display transform into egui
//! textures, and a texture cache keyed by what they show, so a frame uploads nothing unchanged.

use std::collections::HashMap;

use crate::capture::crop::resample;
use crate::linear_image::LinearImage;
use crate::render::ToneMapping;

/// A linear image as an sRGB egui picture, through `tone`.
pub fn color_image(image: &LinearImage, tone: &ToneMapping) -> egui::ColorImage {
    egui::ColorImage::from_rgb(
        [image.width as usize, image.height as usize],
        &tone.to_srgb8(image),
    )
}

/// The image shrunk (never enlarged) so its longer side is at most `longest`.
pub fn shrunk(image: &LinearImage, longest: u32) -> LinearImage {
    let side = image.width.max(image.height);
    if side <= longest {
        return image.clone();
    }
    let scale = longest as f64 / side as f64;
    let width = ((image.width as f64 * scale).round() as u32).max(1);
    let height = ((image.height as f64 * scale).round() as u32).max(1);
    resample(image, width, height)
}

/// Textures by name; each remembers the key (a run's generation, a slice index...) it was made
/// for and is remade only when the key changes.
#[derive(Default)]
pub struct Textures {
    made: HashMap<String, (u64, egui::TextureHandle)>,
}

impl Textures {
    /// The texture `name` for `key`, made by `make` where it is missing or stale.
    pub fn get(
        &mut self,
        ctx: &egui::Context,
        name: &str,
        key: u64,
        make: impl FnOnce() -> egui::ColorImage,
    ) -> egui::TextureHandle {
        if let Some((made_for, texture)) = self.made.get(name) {
            if *made_for == key {
                return texture.clone();
            }
        }
        let texture = ctx.load_texture(name, make(), egui::TextureOptions::LINEAR);
        self.made.insert(name.to_string(), (key, texture.clone()));
        texture
    }
}
