//! The numbers the shader reads for the library's modes, in one place: preview.wgsl's override
//! constants (pipelines.rs) and the modes and flags in its uniforms (uniforms.rs) both come from
//! here, and the WGSL comments beside each constant list the same numbers.

use super::material::MaterialKind;
use super::pipelines::Output;
use crate::brdf::BrdfKind;
use crate::lookup::{AboveMax, Technique};
use crate::render::scene::{Light, SceneKind};
use crate::render::tone_map::ToneCurve;

/// A mode as the shader numbers it.
pub(super) trait ShaderCode {
    fn shader_code(self) -> u32;
}

impl ShaderCode for MaterialKind {
    /// MATERIAL_KIND.
    fn shader_code(self) -> u32 {
        match self {
            MaterialKind::FullMap => 0,
            MaterialKind::Power => 1,
            MaterialKind::Quadratic => 2,
            MaterialKind::Pca => 3,
        }
    }
}

impl ShaderCode for BrdfKind {
    /// BRDF_MODEL.
    fn shader_code(self) -> u32 {
        match self {
            BrdfKind::Lambert => 0,
            BrdfKind::ModifiedPhong => 1,
            BrdfKind::BlinnPhong => 2,
            BrdfKind::Ggx => 3,
        }
    }
}

impl ShaderCode for Technique {
    /// TECHNIQUE.
    fn shader_code(self) -> u32 {
        match self {
            Technique::LitTexture => 0,
            Technique::LookupWithLi => 1,
            Technique::Angular => 2,
            Technique::LookupWithR => 3,
        }
    }
}

impl ShaderCode for SceneKind {
    /// SCENE.
    fn shader_code(self) -> u32 {
        match self {
            SceneKind::Sphere => 0,
            SceneKind::Plane => 1,
        }
    }
}

impl ShaderCode for Output {
    /// OUTPUT: linear radiance, display values for an sRGB target (the hardware encodes), or
    /// sRGB-encoded display values for a plain Unorm target.
    fn shader_code(self) -> u32 {
        match self {
            Output::Linear => 0,
            Output::Display(format) if format.is_srgb() => 1,
            Output::Display(_) => 2,
        }
    }
}

impl ShaderCode for AboveMax {
    /// `params.above_max.x`.
    fn shader_code(self) -> u32 {
        match self {
            AboveMax::Clamp => 0,
            AboveMax::Scale => 1,
        }
    }
}

impl ShaderCode for ToneCurve {
    /// `params.display.y`.
    fn shader_code(self) -> u32 {
        match self {
            ToneCurve::Filmic => 0,
            ToneCurve::Clamp => 1,
        }
    }
}

impl ShaderCode for Light {
    /// `Light.kind.x`.
    fn shader_code(self) -> u32 {
        match self {
            Light::Directional { .. } => 0,
            Light::Point { .. } => 1,
        }
    }
}

impl ShaderCode for bool {
    /// A flag (`MIPMAPS`; `params.eye.w`, perspective).
    fn shader_code(self) -> u32 {
        self as u32
    }
}
