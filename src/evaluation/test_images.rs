//! Tiny captured images for the baselines' unit tests: one light, every texel one value.

use glam::Vec3;

use crate::capture::{CapturedImage, LightDirection};
use crate::linear_image::LinearImage;

pub fn light(elevation_deg: f32, azimuth_deg: f32) -> LightDirection {
    LightDirection {
        elevation_deg,
        azimuth_deg,
    }
}

pub fn captured(light: LightDirection, value: impl Fn(LightDirection) -> Vec3) -> CapturedImage {
    let mut image = LinearImage::new(3, 2);
    for pixel in &mut image.pixels {
        *pixel = value(light);
    }
    CapturedImage {
        path: "test".into(),
        light,
        image,
    }
}
