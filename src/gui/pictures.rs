//! Pictures for the editor's views: linear images through the display transform into egui
//! textures, and a texture cache keyed by what they show, so a frame uploads nothing unchanged.

use std::collections::HashMap;

use crate::linear_image::LinearImage;
use crate::render::ToneMapping;

/// A linear image as an sRGB egui picture, through `tone`.
pub fn color_image(image: &LinearImage, tone: &ToneMapping) -> egui::ColorImage {
    egui::ColorImage::from_rgb(
        [image.width as usize, image.height as usize],
        &tone.to_srgb8(image),
    )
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
