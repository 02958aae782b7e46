// Part of the preview shader (render/gpu/preview.wgsl), joined to it by render/gpu/shader.rs:
// the WGSL twin of lambert.rs.

// brdf::Lambert::evaluate (Lambert 1760): albedo / pi.
fn lambert(parameters: vec4<f32>) -> f32 {
    return parameters.x / PI;
}
