//! The CPU reference renderer (paper section 4 and Figure 6): rays from an orthographic or
//! perspective camera hit a sphere or a plane; each hit is shaded by the lookup technique with
//! every light. Rows run in parallel with rayon; the sample pattern is fixed, so any thread
//! count gives the same image.

pub mod geometry;

use glam::{Vec2, Vec3};
use rayon::prelude::*;

use crate::error::Result;
use crate::linear_image::LinearImage;
use crate::lookup::{shade, ShadingPoint};
use crate::render::camera::{sample_offsets, CameraFrame};
use crate::render::scene::RenderSettings;
use crate::shading_map::ShadingSource;

/// What to change when a render overflows: the map's range times the light's and rho's.
pub const RENDER_OVERFLOW_ADVICE: &str =
    "the map's radiance times rho and the light's intensity overflows f32; lower rho, the light \
     intensity or the exposure of the capture";

/// Renders linear radiance; a render that overflows is refused, naming what to lower.
pub fn render(source: &dyn ShadingSource, settings: &RenderSettings) -> Result<LinearImage> {
    render_with_progress(source, settings, &|_, _| {})
}

/// [`render`], calling `progress(rows done, rows)` as rows finish (from any thread), so a
/// 16384-pixel render says how far it is.
pub fn render_with_progress(
    source: &dyn ShadingSource,
    settings: &RenderSettings,
    progress: &(dyn Fn(usize, usize) + Sync),
) -> Result<LinearImage> {
    let response = crate::lookup::Response {
        rho: settings.rho.unwrap_or_else(|| source.rho()),
        azimuth_gains: &settings.light_azimuth_gains,
    };
    render_rows(
        settings,
        |point| {
            shade(
                source,
                settings.technique,
                &settings.brdf,
                &response,
                settings.above_max,
                point,
            )
        },
        progress,
    )
}

/// Renders the scene's object with any shading of a surface point for one light: the lookup
/// techniques, or the ground truth they are measured against. Same camera, same samples.
pub fn render_with(
    settings: &RenderSettings,
    shade_point: impl Fn(&ShadingPoint) -> Vec3 + Sync,
) -> Result<LinearImage> {
    render_rows(settings, shade_point, &|_, _| {})
}

fn render_rows(
    settings: &RenderSettings,
    shade_point: impl Fn(&ShadingPoint) -> Vec3 + Sync,
    progress: &(dyn Fn(usize, usize) + Sync),
) -> Result<LinearImage> {
    settings.validate()?;
    let rows_done = std::sync::atomic::AtomicUsize::new(0);
    let rows = settings.height as usize;
    let camera = CameraFrame::new(settings);
    let offsets = sample_offsets(settings.samples_per_pixel);
    let mut image = LinearImage::new(settings.width, settings.height);
    let scale = 1.0 / offsets.len() as f32;
    image
        .pixels
        .par_chunks_mut(settings.width as usize)
        .enumerate()
        .for_each(|(row, pixels)| {
            for (column, pixel) in pixels.iter_mut().enumerate() {
                let mut sum = Vec3::ZERO;
                for offset in &offsets {
                    let film = Vec2::new(column as f32, row as f32) + *offset;
                    sum += radiance_along(settings, &camera, film, &shade_point);
                }
                *pixel = sum * scale;
            }
            let done = rows_done.fetch_add(1, std::sync::atomic::Ordering::Relaxed) + 1;
            progress(done, rows);
        });
    image.check_finite("the render", RENDER_OVERFLOW_ADVICE)?;
    Ok(image)
}

fn radiance_along(
    settings: &RenderSettings,
    camera: &CameraFrame,
    film: Vec2,
    shade_point: &impl Fn(&ShadingPoint) -> Vec3,
) -> Vec3 {
    let (origin, direction) = camera.ray(film);
    let Some(hit) = geometry::intersect(settings.scene, origin, direction, settings.uv_repeat)
    else {
        return settings.background;
    };
    let view = hit.to_local(-direction);
    let mut radiance = Vec3::ZERO;
    for light in &settings.lights {
        let (toward_light, incident) = light.arriving_at(hit.position);
        radiance += shade_point(&ShadingPoint {
            uv: hit.uv,
            view,
            light: hit.to_local(toward_light),
            incident,
        });
    }
    radiance
}
