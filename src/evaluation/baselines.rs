//! What a user could pick instead of a shading map to predict a photograph under a light it
//! was not taken under, from the same training photographs:
//! - the nearest image (by light direction), scaled to the held-out image's average radiance:
//!   what the shading map's lookup would be with a single slice at the right level;
//! - per-pixel linear interpolation in light elevation between the two images around it;
//! - the RTI standards fitted over a whole dome, in [`super::light_basis`].

use crate::capture::{CapturedImage, LightDirection};
use crate::linear_image::LinearImage;

/// The angle between two light directions, in degrees.
fn angle_between_deg(a: LightDirection, b: LightDirection) -> f32 {
    a.to_vector()
        .dot(b.to_vector())
        .clamp(-1.0, 1.0)
        .acos()
        .to_degrees()
}

/// The training image whose light is nearest `light`, scaled so its average radiance is
/// `average_radiance`. A black training image is used as it is.
pub fn nearest_scaled(
    training: &[&CapturedImage],
    light: LightDirection,
    average_radiance: f64,
) -> LinearImage {
    let nearest = training
        .iter()
        .min_by(|a, b| {
            angle_between_deg(a.light, light).total_cmp(&angle_between_deg(b.light, light))
        })
        .expect("at least one training image");
    let own = nearest.image.average_radiance();
    let scale = if own > 0.0 {
        (average_radiance / own) as f32
    } else {
        1.0
    };
    let mut image = nearest.image.clone();
    for pixel in &mut image.pixels {
        *pixel *= scale;
    }
    image
}

/// Per-pixel linear interpolation in light elevation between the training images just below and
/// just above `elevation_deg` (the nearest one outside their range).
pub fn interpolated_in_elevation(training: &[&CapturedImage], elevation_deg: f32) -> LinearImage {
    let below = training
        .iter()
        .filter(|image| image.light.elevation_deg <= elevation_deg)
        .max_by(|a, b| a.light.elevation_deg.total_cmp(&b.light.elevation_deg));
    let above = training
        .iter()
        .filter(|image| image.light.elevation_deg > elevation_deg)
        .min_by(|a, b| a.light.elevation_deg.total_cmp(&b.light.elevation_deg));
    match (below, above) {
        (Some(low), Some(high)) => {
            let span = high.light.elevation_deg - low.light.elevation_deg;
            let weight = if span > 0.0 {
                (elevation_deg - low.light.elevation_deg) / span
            } else {
                0.0
            };
            let mut image = low.image.clone();
            for (pixel, &upper) in image.pixels.iter_mut().zip(&high.image.pixels) {
                *pixel += (upper - *pixel) * weight;
            }
            image
        }
        (Some(only), None) | (None, Some(only)) => only.image.clone(),
        (None, None) => unreachable!("at least one training image"),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::evaluation::test_images::{captured, light};
    use glam::Vec3;

    #[test]
    fn interpolation_and_nearest_use_the_images_around_the_light() {
        let images: Vec<CapturedImage> = [(20.0, 0.2), (40.0, 0.6)]
            .map(|(e, v)| captured(light(e, 0.0), move |_| Vec3::splat(v)))
            .into_iter()
            .collect();
        let training: Vec<&CapturedImage> = images.iter().collect();
        let middle = interpolated_in_elevation(&training, 30.0).pixels[0];
        assert!((middle.x - 0.4).abs() < 1e-6);
        let outside = interpolated_in_elevation(&training, 60.0).pixels[0];
        assert!((outside.x - 0.6).abs() < 1e-6);
        let scaled = nearest_scaled(&training, light(24.0, 0.0), 0.3).pixels[0];
        assert!(
            (scaled.x - 0.3).abs() < 1e-6,
            "the 20-degree image scaled to 0.3"
        );
    }
}
