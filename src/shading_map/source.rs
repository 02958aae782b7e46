//! What any renderer reads (paper section 4, the lookup's S): a map it can sample at (s, t) and a
//! fractional layer. A full shading map is one; a compressed map, decoded per texel, is another.
//! It lives with the shading map so that compression, which implements it, needs nothing from
//! the lookup or the renderers.

use glam::{Vec2, Vec3};

use super::ShadingMap;
use crate::linear_image::LinearImage;

/// Anything a renderer can look shading up in: a full shading map or a compressed one.
pub trait ShadingSource: Sync {
    fn slice_count(&self) -> usize;
    /// The top slice's average radiance.
    fn a_max(&self) -> f32;
    /// The default shade factor rho of Eq. 2.
    fn rho(&self) -> f32;
    /// The BRDF and rho fitted to the photographs the map was made from (see
    /// [`fit_capture_brdf`](crate::brdf::fit_capture_brdf)); `None` where they are not known.
    fn capture_brdf(&self) -> Option<crate::brdf::CaptureBrdf> {
        None
    }
    /// The map at (u, v) (wrapping, bilinear) and fractional `layer` in [0, N - 1].
    fn sample_layer(&self, uv: Vec2, layer: f32) -> Vec3;
    /// The same with the light at `azimuth_deg` in the surface's tangent frame (counter-clockwise
    /// from the tangent, +u, toward the bitangent, -v). The paper's map depends on the light
    /// only through r and ignores it; maps per sector of azimuth ([`super::AzimuthSectors`])
    /// blend the two sectors around it.
    fn sample_layer_toward(&self, uv: Vec2, layer: f32, azimuth_deg: f32) -> Vec3 {
        let _ = azimuth_deg;
        self.sample_layer(uv, layer)
    }
    /// Whether [`Self::sample_layer_toward`] reads the azimuth at all: a renderer skips
    /// computing it (an atan2 per sample and light) for the paper's map.
    fn reads_azimuth(&self) -> bool {
        false
    }
}

impl ShadingSource for ShadingMap {
    fn slice_count(&self) -> usize {
        self.slices.len()
    }

    fn a_max(&self) -> f32 {
        self.metadata.a_max as f32
    }

    fn rho(&self) -> f32 {
        self.metadata.rho
    }

    /// Fitted from the source elevations and radiances the map's metadata keeps.
    fn capture_brdf(&self) -> Option<crate::brdf::CaptureBrdf> {
        crate::brdf::fit_capture_brdf(
            &self.metadata.source_elevations_deg,
            &self.metadata.source_azimuths_deg,
            &self.metadata.source_radiances,
        )
    }

    fn sample_layer(&self, uv: Vec2, layer: f32) -> Vec3 {
        let top = self.slices.len() - 1;
        let layer = layer.clamp(0.0, top as f32);
        let lower = (layer.floor() as usize).min(top);
        let weight = layer - lower as f32;
        let below = sample_bilinear_wrapped(&self.slices[lower], uv);
        if weight <= 0.0 || lower == top {
            return below;
        }
        let above = sample_bilinear_wrapped(&self.slices[lower + 1], uv);
        below + (above - below) * weight
    }
}

/// Bilinear sample with texel centres at (i + 0.5) / width and wrap-around at every edge.
pub fn sample_bilinear_wrapped(image: &LinearImage, uv: Vec2) -> Vec3 {
    bilinear_wrapped(image.width, image.height, uv, |texel| image.pixels[texel])
}

/// Bilinear filtering of any texel source: `fetch` returns the value of a row-major texel index.
pub fn bilinear_wrapped(width: u32, height: u32, uv: Vec2, fetch: impl Fn(usize) -> Vec3) -> Vec3 {
    let x = uv.x * width as f32 - 0.5;
    let y = uv.y * height as f32 - 0.5;
    let (x0, y0) = (x.floor(), y.floor());
    let (fx, fy) = (x - x0, y - y0);
    // NaN coordinates cast to 0: a defined texel rather than a panic.
    let wrap = |value: f32, size: u32| (value as i64).rem_euclid(size as i64) as usize;
    let (column0, row0) = (wrap(x0, width), wrap(y0, height));
    let column1 = (column0 + 1) % width as usize;
    let row1 = (row0 + 1) % height as usize;
    let stride = width as usize;
    let top = fetch(row0 * stride + column0).lerp(fetch(row0 * stride + column1), fx);
    let bottom = fetch(row1 * stride + column0).lerp(fetch(row1 * stride + column1), fx);
    top.lerp(bottom, fy)
}
