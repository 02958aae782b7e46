//! Rendering with a shading map (paper section 4): the scene description shared by the
//! renderers, the CPU reference renderer, tone mapping.

pub mod camera;
pub mod cpu;
#[cfg(feature = "gpu")]
pub mod gpu;
pub mod scene;
pub mod texture_memory;
pub mod tone_map;

pub use cpu::render;
pub use scene::{Camera, Light, Projection, RenderSettings, SceneKind};
pub use tone_map::{ToneCurve, ToneMapping};
