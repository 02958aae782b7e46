//! Shader snippets a developer pastes into an engine: the lookup with r (Eq. 2 and 3) with the
//! two-layer blend, for the chosen BRDF, with the material's constants filled in, in WGSL and
//! GLSL. The WGSL takes the BRDF terms from the very files the preview renders with
//! (`brdf/*.wgsl`); the GLSL's are their twins (`snippet/brdf.glsl`). Both read the exported
//! `shading_map.ktx2` as a texture array and a sampler at bindings 0 and 1 of group (set) 0;
//! the compressed snippets read `compressed.ktx2` at binding 0 (and, in GLSL, a sampler at 1)
//! and decode its parameters as the renderers do.

use super::snippet_names::{for_engines, Prefix};
use crate::brdf::{ggx::MIN_ROUGHNESS, BrdfKind, BrdfModel};
use crate::compress::{CompressedMap, CompressionModel, Precision};
use crate::shading_map::ShadingMap;

/// The shading language of a snippet.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ShaderLanguage {
    Wgsl,
    Glsl,
}

/// The WGSL file of each model, as the preview shader joins it.
fn wgsl_brdf(kind: BrdfKind) -> (&'static str, &'static str) {
    match kind {
        BrdfKind::Lambert => (
            include_str!("../brdf/lambert.wgsl"),
            "lambert(SHADING_MAP_BRDF)",
        ),
        BrdfKind::ModifiedPhong => (
            include_str!("../brdf/modified_phong.wgsl"),
            "modified_phong(view, light, SHADING_MAP_BRDF)",
        ),
        BrdfKind::BlinnPhong => (
            include_str!("../brdf/blinn_phong.wgsl"),
            "blinn_phong(view, light, SHADING_MAP_BRDF)",
        ),
        BrdfKind::Ggx => (
            include_str!("../brdf/ggx.wgsl"),
            "ggx(view, light, SHADING_MAP_BRDF)",
        ),
    }
}

fn glsl_brdf_call(kind: BrdfKind) -> &'static str {
    match kind {
        BrdfKind::Lambert => "lambert(SHADING_MAP_BRDF)",
        BrdfKind::ModifiedPhong => {
            "modified_phong(view_direction, light_direction, SHADING_MAP_BRDF)"
        }
        BrdfKind::BlinnPhong => "blinn_phong(view_direction, light_direction, SHADING_MAP_BRDF)",
        BrdfKind::Ggx => "ggx(view_direction, light_direction, SHADING_MAP_BRDF)",
    }
}

/// The BRDF's parameters packed as the shaders take them.
fn packed_parameters(brdf: &BrdfModel) -> [f32; 4] {
    let mut packed = [0.0; 4];
    for (slot, (_, value)) in packed.iter_mut().zip(brdf.parameters()) {
        *slot = value;
    }
    packed
}

/// A float literal both languages take (`{:?}` always writes a decimal point or an exponent).
fn literal(value: f32) -> String {
    format!("{value:?}")
}

/// What a snippet reads: the full map's texture array, or the compressed map's parameters.
#[derive(Debug, Clone, Copy)]
pub enum SnippetSource<'a> {
    Full(&'a ShadingMap),
    Compressed(&'a CompressedMap),
}

impl SnippetSource<'_> {
    fn a_max(&self) -> f32 {
        match self {
            SnippetSource::Full(map) => map.metadata.a_max as f32,
            SnippetSource::Compressed(map) => map.metadata.a_max as f32,
        }
    }

    fn slices(&self) -> usize {
        match self {
            SnippetSource::Full(map) => map.slice_count(),
            SnippetSource::Compressed(map) => map.metadata.slice_count,
        }
    }

    fn rho(&self) -> f32 {
        match self {
            SnippetSource::Full(map) => map.metadata.rho,
            SnippetSource::Compressed(map) => map.metadata.rho,
        }
    }

    fn describe(&self) -> String {
        match self {
            SnippetSource::Full(map) => format!(
                "a map of {} slices ({}x{} texels) in shading_map.ktx2",
                map.slice_count(),
                map.width(),
                map.height()
            ),
            SnippetSource::Compressed(map) => format!(
                "{} at {} of a map of {} slices ({}x{} texels) in compressed.ktx2",
                map.metadata.model,
                map.metadata.precision,
                map.metadata.slice_count,
                map.metadata.width,
                map.metadata.height
            ),
        }
    }
}

/// The compressed map's constants: the model's code, its parameter count, each parameter's
/// scale and offset per channel (folding in UNORM's code / 255), and PCA's basis.
fn compressed_constants(map: &CompressedMap, language: ShaderLanguage) -> String {
    let metadata = &map.metadata;
    let parameters = metadata.model.parameters_per_channel();
    let code = match metadata.model {
        CompressionModel::Paper | CompressionModel::Power | CompressionModel::PowerFree => 1,
        CompressionModel::Quadratic => 2,
        CompressionModel::Pca { .. } => 3,
    };
    // A shader reading an 8-bit UNORM texel gets code / 255.
    let unorm = if metadata.precision == Precision::U8 {
        255.0
    } else {
        1.0
    };
    let triple = |parameter: usize, field: &dyn Fn(usize) -> f32| {
        let [r, g, b] = [0, 1, 2].map(|channel| literal(field(parameter * 3 + channel)));
        match language {
            ShaderLanguage::Wgsl => format!("vec3<f32>({r}, {g}, {b})"),
            ShaderLanguage::Glsl => format!("vec3({r}, {g}, {b})"),
        }
    };
    let scales: Vec<String> = (0..parameters)
        .map(|p| triple(p, &|plane| metadata.plane_scales[plane].scale * unorm))
        .collect();
    let offsets: Vec<String> = (0..parameters)
        .map(|p| triple(p, &|plane| metadata.plane_scales[plane].offset))
        .collect();
    let mut basis: Vec<String> = metadata
        .basis
        .iter()
        .flatten()
        .map(|&v| literal(v))
        .collect();
    if basis.is_empty() {
        // Only PCA reads it; the others still need an array, and arrays are not empty.
        basis.push(literal(0.0));
    }
    let (scales, offsets, basis_list) = (scales.join(", "), offsets.join(", "), basis.join(", "));
    match language {
        ShaderLanguage::Wgsl => format!(
            "const SHADING_MAP_MODEL: u32 = {code}u;\nconst SHADING_MAP_PARAMETERS: u32 = \
             {parameters}u;\nconst SHADING_MAP_PARAMETER_SCALE = array<vec3<f32>, {parameters}>({scales});\n\
             const SHADING_MAP_PARAMETER_OFFSET = array<vec3<f32>, {parameters}>({offsets});\n\
             const SHADING_MAP_BASIS = array<f32, {count}>({basis_list});\n",
            count = basis.len()
        ),
        ShaderLanguage::Glsl => format!(
            "const uint SHADING_MAP_MODEL = {code}u;\nconst uint SHADING_MAP_PARAMETERS = \
             {parameters}u;\nconst vec3 SHADING_MAP_PARAMETER_SCALE[{parameters}] = \
             vec3[{parameters}]({scales});\nconst vec3 SHADING_MAP_PARAMETER_OFFSET[{parameters}] = \
             vec3[{parameters}]({offsets});\nconst float SHADING_MAP_BASIS[{count}] = \
             float[{count}]({basis_list});\n",
            count = basis.len()
        ),
    }
}

/// The snippet for `source` (its a_max, slice count and rho, or `rho` where given) with
/// `brdf`; `radiance_scale` is the exported map texture's (1 for RGBA16F and for parameters).
pub fn shader_snippet(
    source: SnippetSource<'_>,
    brdf: &BrdfModel,
    rho: Option<f32>,
    radiance_scale: f32,
    language: ShaderLanguage,
) -> String {
    let rho = rho.unwrap_or(source.rho());
    let [p0, p1, p2, p3] = packed_parameters(brdf).map(literal);
    let header = format!(
        "shadingmap {}: the lookup with r for {brdf} on {}",
        env!("CARGO_PKG_VERSION"),
        source.describe()
    );
    let (a_max, slices, rho, scale) = (
        literal(source.a_max()),
        literal(source.slices() as f32),
        literal(rho),
        literal(radiance_scale),
    );
    let min = literal(MIN_ROUGHNESS);
    let setup = engine_setup(source, language);
    let snippet = match language {
        ShaderLanguage::Wgsl => {
            let (terms, call) = wgsl_brdf(brdf.kind());
            let (extra, layers) = match source {
                SnippetSource::Full(_) => (String::new(), include_str!("snippet/full.wgsl")),
                SnippetSource::Compressed(map) => (
                    compressed_constants(map, language),
                    include_str!("snippet/compressed.wgsl"),
                ),
            };
            format!(
                "// {header}.\n{setup}\nconst PI: f32 = 3.14159265358979;\nconst GGX_MIN_ROUGHNESS: f32 \
                 = {min};\nconst SHADING_MAP_A_MAX: f32 = {a_max};\nconst SHADING_MAP_SLICES: f32 \
                 = {slices};\nconst SHADING_MAP_RHO: f32 = {rho};\nconst SHADING_MAP_RADIANCE_SCALE: \
                 f32 = {scale};\nconst SHADING_MAP_BRDF: vec4<f32> = vec4<f32>({p0}, {p1}, {p2}, \
                 {p3});\n{extra}\n{terms}\nfn shading_map_brdf(view: vec3<f32>, light: vec3<f32>) -> f32 \
                 {{\n    return {call};\n}}\n\n{layers}\n{radiance}",
                radiance = include_str!("snippet/radiance.wgsl"),
            )
        }
        ShaderLanguage::Glsl => {
            let (extra, layers) = match source {
                SnippetSource::Full(_) => (String::new(), include_str!("snippet/full.glsl")),
                SnippetSource::Compressed(map) => (
                    compressed_constants(map, language),
                    include_str!("snippet/compressed.glsl"),
                ),
            };
            format!(
                "// {header}.\n// GLSL 4.50 (Vulkan): separate texture and sampler objects.\n{setup}\nconst float \
                 PI = 3.14159265358979;\nconst float GGX_MIN_ROUGHNESS = {min};\nconst float \
                 SHADING_MAP_A_MAX = {a_max};\nconst float SHADING_MAP_SLICES = {slices};\nconst float \
                 SHADING_MAP_RHO = {rho};\nconst float SHADING_MAP_RADIANCE_SCALE = {scale};\nconst vec4 \
                 SHADING_MAP_BRDF = vec4({p0}, {p1}, {p2}, {p3});\n{extra}\n{terms}\nfloat \
                 shading_map_brdf(vec3 view_direction, vec3 light_direction) {{\n    return {call};\n}}\n\n{layers}\n{radiance}",
                terms = include_str!("snippet/brdf.glsl"),
                call = glsl_brdf_call(brdf.kind()),
                radiance = include_str!("snippet/radiance.glsl"),
            )
        }
    };
    let prefix = match source {
        SnippetSource::Full(_) => Prefix::ShadingMap,
        SnippetSource::Compressed(_) => Prefix::CompressedMap,
    };
    for_engines(&snippet, prefix)
}

/// How an engine binds what the snippet reads, and its uv convention.
fn engine_setup(source: SnippetSource<'_>, language: ShaderLanguage) -> String {
    let (group, texture) = match language {
        ShaderLanguage::Wgsl => ("group 0", "texture_2d_array<f32>"),
        ShaderLanguage::Glsl => ("set 0", "texture2DArray"),
    };
    let what = match source {
        SnippetSource::Full(_) => format!(
            "// Bind shading_map.ktx2 ({group}, binding 0) as a {texture}, layer i = slice i,\n\
             // with its mip chain, and a sampler at binding 1: repeat in u and v, linear\n\
             // filtering within and between mip levels. Call shading_map_radiance from uniform\n\
             // control flow of a fragment shader, or shading_map_radiance_grad (uv gradients\n\
             // passed in) from anywhere."
        ),
        SnippetSource::Compressed(_) => format!(
            "// Bind compressed.ktx2 ({group}, binding 0{}) as a {texture}, layer p = parameter p;\n\
             // the snippet decodes four texels and blends them, so no filtering is asked of the\n\
             // sampler. Call compressed_map_radiance from uniform control flow of a fragment\n\
             // shader, or compressed_map_radiance_grad from anywhere (the loads ignore its\n\
             // gradients).",
            match language {
                ShaderLanguage::Wgsl => "",
                ShaderLanguage::Glsl => ", a sampler at binding 1",
            }
        ),
    };
    format!(
        "{what}\n// uv (0, 0) is the texture's first texel row, its top as the KTX2 orientation\n\
         // says (rd): u to the right, v down, one tile per unit. Every global is prefixed\n\
         // ({prefix}), so the full map's snippet (shading_map_), the compressed map's\n\
         // (compressed_map_) and an engine's own shaders can share one module.\n",
        prefix = match source {
            SnippetSource::Full(_) => "shading_map_, SHADING_MAP_",
            SnippetSource::Compressed(_) => "compressed_map_, COMPRESSED_MAP_",
        }
    )
}
