// Part of the preview shader (render/gpu/preview.wgsl), joined to it by render/gpu/shader.rs:
// the WGSL twin of modified_phong.rs, term by term.

// brdf::ModifiedPhong::evaluate (Lafortune and Willems 1994):
// k_d / pi + k_s (n + 2) / (2 pi) cos^n(alpha), alpha from the light's mirror direction.
fn modified_phong(view: vec3<f32>, light: vec3<f32>, parameters: vec4<f32>) -> f32 {
    let exponent = parameters.x;
    let mirror = vec3<f32>(-light.x, -light.y, light.z);
    let cos_alpha = max(dot(view, mirror), 0.0);
    let lobe = (exponent + 2.0) / (2.0 * PI) * pow(cos_alpha, exponent);
    return parameters.y / PI + parameters.z * lobe;
}
