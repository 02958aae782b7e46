//! The real-time preview on wgpu (paper section 4.1, with what old hardware could not do): the
//! shading map is a 2D texture array, one layer per slice, sampled bilinearly in (s, t) with the
//! two layers around r blended in the shader, so the r axis is never filtered across. It renders
//! headless into an offscreen texture, or into an editor's render pass.
//!
//! The files follow the frame: the device ([`context`]), the material's textures
//! ([`material`], compressed.rs, [`mipmaps`]), the uniforms, the specialized pipelines and the
//! renderer that draws; the shader is joined from WGSL files beside the Rust they mirror
//! (shader.rs).

mod compressed;
pub mod context;
mod full_screen;
pub mod material;
pub mod mipmaps;
mod pipelines;
pub mod renderer;
mod shader;
mod shader_codes;
mod uniforms;

use crate::error::Result;
use crate::linear_image::LinearImage;
use crate::material::Material;
use crate::render::scene::RenderSettings;
use crate::shading_map::ShadingMap;
pub use context::GpuContext;
pub use material::{GpuMaterial, MaterialKind};
pub use pipelines::Output;
pub use renderer::{GpuRenderer, PreparedFrame};

/// The most lights the shader takes.
pub const MAX_LIGHTS: usize = 4;
/// The most samples per pixel the shader takes.
pub const MAX_SAMPLES: u32 = 64;

/// Renders a material once on the best adapter there is, headless: the image and the
/// adapter's description ("name (backend, device type)"); `Ok(None)` where there is no adapter.
pub fn render_material_headless(
    material: &Material,
    settings: &RenderSettings,
) -> Result<Option<(LinearImage, String)>> {
    let Some(context) = GpuContext::headless()? else {
        return Ok(None);
    };
    let renderer = GpuRenderer::new(&context)?;
    let uploaded = renderer.upload(material)?;
    let image = renderer.render(&uploaded, settings)?;
    Ok(Some((image, context.describe())))
}

/// Renders once: compiles the pipeline, uploads the map, renders, reads back.
pub fn render_on_gpu(
    context: &GpuContext,
    map: &ShadingMap,
    settings: &RenderSettings,
) -> Result<LinearImage> {
    let renderer = GpuRenderer::new(context)?;
    let material = renderer.upload_full(map)?;
    renderer.render(&material, settings)
}
