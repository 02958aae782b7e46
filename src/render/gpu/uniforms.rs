//! The preview's uniforms, laid out as `Params` in preview.wgsl: the camera frame shared with
//! the CPU renderer, the material's scalars, the BRDF's parameters, the lights, the sample
//! pattern, the compressed map's layer count and size (its scales and basis are a texture,
//! sized by the material: compressed.rs) and the display transform. Every mode the shader
//! reads from them is turned into its number through [`ShaderCode`], in one place.

use glam::Vec3;

use super::material::GpuMaterial;
use super::shader_codes::ShaderCode;
use super::{MAX_LIGHTS, MAX_SAMPLES};
use crate::render::camera::{sample_offsets, CameraFrame};
use crate::render::scene::{RenderSettings, MAX_AZIMUTH_GAINS};
use crate::render::tone_map::ToneMapping;

/// Uniforms, laid out as `Params` in preview.wgsl (every field a vec4 for alignment).
#[repr(C)]
#[derive(Clone, Copy, bytemuck::Pod, bytemuck::Zeroable)]
pub(super) struct Params {
    eye: [f32; 4],
    forward: [f32; 4],
    right: [f32; 4],
    up: [f32; 4],
    material: [f32; 4],
    above_max: [f32; 4],
    brdf: [f32; 4],
    background: [f32; 4],
    lights: [[f32; 12]; MAX_LIGHTS],
    offsets: [[f32; 4]; MAX_SAMPLES as usize],
    compressed: [f32; 4],
    display: [f32; 4],
    /// The capture's gains by light azimuth, four to a vec4; their count in `above_max[3]`.
    azimuth_gains: [[f32; 4]; MAX_AZIMUTH_GAINS / 4],
}

fn with_w(v: Vec3, w: f32) -> [f32; 4] {
    [v.x, v.y, v.z, w]
}

/// A mode as the float a uniform holds.
fn code(mode: impl ShaderCode) -> f32 {
    mode.shader_code() as f32
}

impl Params {
    /// The uniforms that draw `map` with `settings`; `tone` and `origin` (where the preview's
    /// pixel (0, 0) lies in the target) serve display output.
    pub(super) fn new(
        map: &GpuMaterial,
        settings: &RenderSettings,
        tone: &ToneMapping,
        origin: [u32; 2],
    ) -> Self {
        let camera = CameraFrame::new(settings);
        let mut brdf = [0.0f32; 4];
        for (slot, (_, value)) in brdf.iter_mut().zip(settings.brdf.parameters()) {
            *slot = value;
        }
        let mut lights = [[0.0f32; 12]; MAX_LIGHTS];
        for (slot, light) in lights.iter_mut().zip(&settings.lights) {
            let (vector, colour) = light.vector_and_colour();
            slot[0] = code(*light);
            slot[4..8].copy_from_slice(&with_w(vector, 0.0));
            slot[8..12].copy_from_slice(&with_w(colour, 0.0));
        }
        let mut azimuth_gains = [[0.0f32; 4]; MAX_AZIMUTH_GAINS / 4];
        for (index, gain) in settings.light_azimuth_gains.iter().enumerate() {
            azimuth_gains[index / 4][index % 4] = *gain;
        }
        let mut offsets = [[0.0f32; 4]; MAX_SAMPLES as usize];
        for (slot, offset) in offsets
            .iter_mut()
            .zip(sample_offsets(settings.samples_per_pixel))
        {
            *slot = [offset.x, offset.y, 0.0, 0.0];
        }
        Params {
            eye: with_w(camera.eye, code(camera.perspective)),
            forward: with_w(camera.forward, camera.pixel_size),
            right: with_w(camera.right, camera.centre.x),
            up: with_w(camera.up, camera.centre.y),
            material: [
                map.a_max,
                map.slice_count as f32,
                settings.rho.unwrap_or(map.rho),
                settings.uv_repeat,
            ],
            above_max: [
                code(settings.above_max),
                map.sector_count as f32,
                map.first_sector_deg,
                settings.light_azimuth_gains.len() as f32,
            ],
            brdf,
            background: with_w(settings.background, 1.0),
            lights,
            offsets,
            compressed: [
                map.parameter_layers as f32,
                map.parameters_per_channel as f32,
                map.size[0] as f32,
                map.size[1] as f32,
            ],
            display: [
                tone.exposure_stops.exp2(),
                code(tone.curve),
                origin[0] as f32,
                origin[1] as f32,
            ],
            azimuth_gains,
        }
    }
}
