//! "Photographs" a mesostructure as the paper's capture does (section 3.1): camera straight
//! down, a distant light at one azimuth and several elevations, with self-shadowing.

use std::f32::consts::PI;

use glam::Vec3;
use rayon::prelude::*;

use super::height_field::Mesostructure;
use crate::capture::LightDirection;
use crate::linear_image::LinearImage;

/// Exponent of the glossy lobe (modified Phong) on top of the albedo.
const GLOSS_EXPONENT: f32 = 24.0;

/// Linear radiance seen from straight above with a distant light of `intensity` from `light`.
/// A texel is in shadow when the height field rises above the ray toward the light.
pub fn photograph(surface: &Mesostructure, light: LightDirection, intensity: f32) -> LinearImage {
    let toward_light = light.to_vector();
    let max_height = surface.max_height();
    let horizontal = glam::Vec2::new(toward_light.x, -toward_light.y);
    let horizontal_length = horizontal.length();
    // Height gained per texel travelled toward the light.
    let rise = toward_light.z / horizontal_length.max(1e-6);
    let step = if horizontal_length > 1e-6 {
        horizontal / horizontal_length * 0.5
    } else {
        glam::Vec2::ZERO
    };
    let width = surface.width as usize;
    let mut image = LinearImage::new(surface.width, surface.height);
    image
        .pixels
        .par_chunks_mut(width)
        .enumerate()
        .for_each(|(y, row)| {
            for (x, pixel) in row.iter_mut().enumerate() {
                let index = y * width + x;
                let normal = surface.normal_at(x as i64, y as i64);
                let cos_light = normal.dot(toward_light);
                if cos_light <= 0.0 {
                    continue;
                }
                if step != glam::Vec2::ZERO
                    && in_shadow(surface, x, y, step, rise * 0.5, max_height)
                {
                    continue;
                }
                let mirror = 2.0 * cos_light * normal - toward_light;
                let gloss = surface.gloss[index];
                let lobe =
                    (GLOSS_EXPONENT + 2.0) / (2.0 * PI) * mirror.z.max(0.0).powf(GLOSS_EXPONENT);
                let reflectance =
                    surface.albedo[index] * (1.0 - gloss) / PI + Vec3::splat(gloss * lobe);
                *pixel = reflectance * cos_light * intensity;
            }
        });
    image
}

fn in_shadow(
    surface: &Mesostructure,
    x: usize,
    y: usize,
    step: glam::Vec2,
    rise_per_step: f32,
    max_height: f32,
) -> bool {
    let start = surface.height_at(x as i64, y as i64);
    let mut position = glam::Vec2::new(x as f32, y as f32);
    let mut ray_height = start + 0.25;
    while ray_height < max_height {
        position += step;
        ray_height += rise_per_step;
        if surface.height_bilinear(position.x, position.y) > ray_height {
            return true;
        }
    }
    false
}
