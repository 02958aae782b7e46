//! The preview's render pipelines, one per combination of what a frame's shader must do: the
//! material's kind, mipmaps or not, the BRDF model, the technique, the scene, the samples per
//! pixel, the light count and the output (linear radiance, or display values in a target
//! format). Each is fixed
//! by WGSL override constants, so the driver compiles only that combination's code. On a GPU
//! this saves registers; on a software rasterizer such as lavapipe, which runs both sides of
//! every branch under a lane mask, it is what makes the frame fast. Pipelines are compiled on
//! first use and kept.

use std::collections::HashMap;
use std::sync::Mutex;

use super::context::GpuContext;
use super::full_screen::full_screen_pipeline;
use super::material::MaterialKind;
use super::shader_codes::ShaderCode;
use crate::brdf::BrdfKind;
use crate::error::Result;
use crate::lookup::Technique;
use crate::render::scene::{RenderSettings, SceneKind};

/// What a frame's pixels hold.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Output {
    /// Linear radiance in a float target (the context's `linear_format`), for reading back
    /// (the CLI, the tests).
    Linear,
    /// Exposed, tone-mapped and sRGB-encoded display values in a target of this format: an
    /// sRGB format (the hardware encodes) or a plain 8-bit Unorm one (the shader encodes), such
    /// as an editor's viewport.
    Display(wgpu::TextureFormat),
}

impl Output {
    /// The target's format on `context`'s adapter.
    pub fn format(self, context: &GpuContext) -> wgpu::TextureFormat {
        match self {
            Self::Linear => context.linear_format,
            Self::Display(format) => format,
        }
    }
}

/// What one pipeline is specialized for: the values of preview.wgsl's overrides, as the
/// library's own types (their numbers come from shader_codes.rs).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub(super) struct PipelineKey {
    /// MATERIAL_KIND.
    pub material_kind: MaterialKind,
    /// SECTORED: maps per sector of light azimuth.
    pub sectored: bool,
    /// MIPMAPS.
    pub mipmaps: bool,
    /// BRDF_MODEL: the model, whatever its parameters (those are uniforms).
    pub brdf: BrdfKind,
    /// TECHNIQUE.
    pub technique: Technique,
    /// SCENE.
    pub scene: SceneKind,
    /// SAMPLES: per pixel.
    pub samples: u32,
    /// LIGHTS: how many.
    pub lights: u32,
    /// OUTPUT, and the target's format.
    pub output: Output,
}

impl PipelineKey {
    pub fn new(
        (material_kind, sectored): (MaterialKind, bool),
        settings: &RenderSettings,
        output: Output,
    ) -> Self {
        Self {
            material_kind,
            sectored,
            mipmaps: settings.mipmaps,
            brdf: settings.brdf.kind(),
            technique: settings.technique,
            scene: settings.scene,
            samples: settings.samples_per_pixel,
            lights: settings.lights.len() as u32,
            output,
        }
    }

    fn constants(&self) -> [(&'static str, f64); 9] {
        [
            ("MATERIAL_KIND", self.material_kind.shader_code() as f64),
            ("SECTORED", self.sectored.shader_code() as f64),
            ("MIPMAPS", self.mipmaps.shader_code() as f64),
            ("BRDF_MODEL", self.brdf.shader_code() as f64),
            ("TECHNIQUE", self.technique.shader_code() as f64),
            ("SCENE", self.scene.shader_code() as f64),
            ("SAMPLES", self.samples as f64),
            ("LIGHTS", self.lights as f64),
            ("OUTPUT", self.output.shader_code() as f64),
        ]
    }
}

/// The shader, its layout, and the pipelines compiled so far.
pub(super) struct PipelineCache {
    shader: wgpu::ShaderModule,
    layout: wgpu::PipelineLayout,
    compiled: Mutex<HashMap<PipelineKey, wgpu::RenderPipeline>>,
}

impl PipelineCache {
    pub fn new(shader: wgpu::ShaderModule, layout: wgpu::PipelineLayout) -> Self {
        Self {
            shader,
            layout,
            compiled: Mutex::new(HashMap::new()),
        }
    }

    /// The pipeline for `key`, compiled now if it is the first time; a validation error (a
    /// driver that rejects the shader, say) is returned, not raised as a panic.
    pub fn get(&self, context: &GpuContext, key: PipelineKey) -> Result<wgpu::RenderPipeline> {
        let device = &context.device;
        let mut compiled = self
            .compiled
            .lock()
            .unwrap_or_else(|poisoned| poisoned.into_inner());
        if let Some(pipeline) = compiled.get(&key) {
            return Ok(pipeline.clone());
        }
        let scope = device.push_error_scope(wgpu::ErrorFilter::Validation);
        let constants = key.constants();
        let pipeline = full_screen_pipeline(
            device,
            "preview",
            &self.shader,
            Some(&self.layout),
            &constants,
            key.output.format(context),
        );
        if let Some(error) = pollster::block_on(scope.pop()) {
            return Err(context.error("pipeline", error));
        }
        compiled.insert(key, pipeline.clone());
        Ok(pipeline)
    }
}
