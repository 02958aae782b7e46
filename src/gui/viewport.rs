//! The editor's 3D view (paper section 4.1, in the window): an egui paint callback whose
//! `prepare` and `paint` run the wgpu preview renderer on eframe's own device, into egui's render
//! pass at the view's rectangle. Uploads happen only when the material changes; every other edit
//! (BRDF, lights, camera, tone) is new uniforms in the next frame.

use std::collections::HashMap;
use std::sync::Arc;

use egui_wgpu::{CallbackResources, CallbackTrait, ScreenDescriptor};

use crate::material::Material;
use crate::render::gpu::{GpuContext, GpuMaterial, GpuRenderer, Output, PreparedFrame};
use crate::render::{RenderSettings, ToneMapping};

/// What the renderer keeps between frames, in egui's callback resources.
struct PreviewResources {
    renderer: GpuRenderer,
    /// The uploaded material and the key it was uploaded for.
    uploaded: Option<(u64, GpuMaterial)>,
    /// This frame's draws, one per view (a split view has two).
    frames: HashMap<usize, PreparedFrame>,
    /// The last error, shown in the status line.
    error: Option<String>,
}

/// Sets up the renderer on eframe's device; false where eframe runs without wgpu.
pub fn install(render_state: Option<&egui_wgpu::RenderState>) -> Result<(), String> {
    let Some(state) = render_state else {
        return Err("no wgpu device: the preview needs eframe's wgpu renderer".into());
    };
    let context = GpuContext::new(state.device.clone(), state.queue.clone(), &state.adapter);
    let renderer = GpuRenderer::new(&context).map_err(|e| e.to_string())?;
    state
        .renderer
        .write()
        .callback_resources
        .insert(PreviewResources {
            renderer,
            uploaded: None,
            frames: HashMap::new(),
            error: None,
        });
    Ok(())
}

/// One view's draw: the material (and the key that says when it changed), the settings, where
/// it lands.
pub struct PreviewCallback {
    pub view: usize,
    pub material: Arc<Material>,
    pub material_key: u64,
    pub settings: RenderSettings,
    pub tone: ToneMapping,
    /// The view's top-left corner in the target's pixels.
    pub origin: [u32; 2],
    pub target_format: wgpu::TextureFormat,
}

impl CallbackTrait for PreviewCallback {
    fn prepare(
        &self,
        _device: &wgpu::Device,
        _queue: &wgpu::Queue,
        _screen: &ScreenDescriptor,
        _encoder: &mut wgpu::CommandEncoder,
        resources: &mut CallbackResources,
    ) -> Vec<wgpu::CommandBuffer> {
        let Some(preview) = resources.get_mut::<PreviewResources>() else {
            return Vec::new();
        };
        if preview.uploaded.as_ref().map(|(key, _)| *key) != Some(self.material_key) {
            match preview.renderer.upload(&self.material) {
                Ok(uploaded) => preview.uploaded = Some((self.material_key, uploaded)),
                Err(error) => {
                    preview.error = Some(error.to_string());
                    preview.uploaded = None;
                }
            }
        }
        let Some((_, material)) = &preview.uploaded else {
            preview.frames.remove(&self.view);
            return Vec::new();
        };
        let output = Output::Display(self.target_format);
        match preview
            .renderer
            .prepare(material, &self.settings, output, &self.tone, self.origin)
        {
            Ok(frame) => {
                preview.frames.insert(self.view, frame);
                preview.error = None;
            }
            Err(error) => {
                preview.frames.remove(&self.view);
                preview.error = Some(error.to_string());
            }
        }
        Vec::new()
    }

    fn paint(
        &self,
        _info: egui::PaintCallbackInfo,
        render_pass: &mut wgpu::RenderPass<'static>,
        resources: &CallbackResources,
    ) {
        if let Some(preview) = resources.get::<PreviewResources>() {
            if let Some(frame) = preview.frames.get(&self.view) {
                preview.renderer.paint(frame, render_pass);
            }
        }
    }
}

/// The renderer's last error, if any.
pub fn last_error(render_state: Option<&egui_wgpu::RenderState>) -> Option<String> {
    let state = render_state?;
    let renderer = state.renderer.read();
    renderer
        .callback_resources
        .get::<PreviewResources>()
        .and_then(|p| p.error.clone())
}

/// The adapter the preview draws with, as the status line names it.
pub fn adapter(render_state: Option<&egui_wgpu::RenderState>) -> Option<String> {
    let state = render_state?;
    let info = state.adapter.get_info();
    Some(format!(
        "{} ({:?}, {:?})",
        info.name, info.backend, info.device_type
    ))
}
