//! The preview shader, joined from WGSL files that each sit beside the Rust they mirror (the
//! BRDF terms beside brdf/, the lookup beside lookup.rs, ...), so a change to one model is made
//! in one folder, in both languages. The files are joined at build time; the constants the
//! shader shares with the Rust code (the GGX roughness floor) are written in from the Rust
//! constants, so the two cannot drift apart.

use crate::brdf::ggx::MIN_ROUGHNESS;

/// The WGSL files, in the data flow's order (WGSL declarations may come in any order).
const PARTS: &str = concat!(
    include_str!("preview.wgsl"),
    include_str!("../../brdf/lambert.wgsl"),
    include_str!("../../brdf/modified_phong.wgsl"),
    include_str!("../../brdf/blinn_phong.wgsl"),
    include_str!("../../brdf/ggx.wgsl"),
    include_str!("../../brdf/model.wgsl"),
    include_str!("../../shading_map/source.wgsl"),
    include_str!("compressed.wgsl"),
    include_str!("../../lookup.wgsl"),
    include_str!("../cpu/geometry.wgsl"),
    include_str!("../camera.wgsl"),
    include_str!("../tone_map.wgsl"),
    include_str!("../../color.wgsl"),
);

/// The whole preview shader: the constants shared with the Rust code, then the parts.
pub(super) fn preview_source() -> String {
    // `{:?}` writes an f32 with its decimal point (0.02, 1.0), as WGSL wants a float literal.
    format!("const GGX_MIN_ROUGHNESS: f32 = {MIN_ROUGHNESS:?};\n\n{PARTS}")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_joined_shader_parses_and_validates() {
        let module = naga::front::wgsl::parse_str(&preview_source())
            .unwrap_or_else(|e| panic!("{}", e.emit_to_string(&preview_source())));
        naga::valid::Validator::new(
            naga::valid::ValidationFlags::all(),
            naga::valid::Capabilities::all(),
        )
        .validate(&module)
        .unwrap();
        assert!(preview_source().starts_with("const GGX_MIN_ROUGHNESS: f32 = 0.02;"));
    }
}
