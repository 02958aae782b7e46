// Part of the preview shader (render/gpu/preview.wgsl), joined to it by render/gpu/shader.rs:
// the model chosen per pipeline (BRDF_MODEL), as BrdfModel::evaluate chooses it in mod.rs.

// brdf::BrdfModel::evaluate: zero below the surface.
fn brdf(view: vec3<f32>, light: vec3<f32>) -> f32 {
    if (view.z <= 0.0 || light.z <= 0.0) {
        return 0.0;
    }
    if (BRDF_MODEL == 0u) {
        return lambert(params.brdf);
    } else if (BRDF_MODEL == 1u) {
        return modified_phong(view, light, params.brdf);
    } else if (BRDF_MODEL == 2u) {
        return blinn_phong(view, light, params.brdf);
    }
    return ggx(view, light, params.brdf);
}
