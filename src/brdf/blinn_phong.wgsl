// Part of the preview shader (render/gpu/preview.wgsl), joined to it by render/gpu/shader.rs:
// the WGSL twin of blinn_phong.rs, term by term.

// brdf::BlinnPhong::evaluate: k_d / pi + k_s (n + 2) / (8 pi) (n . h)^n (Blinn distribution
// with the implicit geometry term; Real-Time Rendering 3rd ed., 7.6).
fn blinn_phong(view: vec3<f32>, light: vec3<f32>, parameters: vec4<f32>) -> f32 {
    let exponent = parameters.x;
    let sum = view + light;
    var cos_half = 0.0;
    if (dot(sum, sum) > 0.0) {
        cos_half = max(normalize(sum).z, 0.0);
    }
    let lobe = (exponent + 2.0) / (8.0 * PI) * pow(cos_half, exponent);
    return parameters.y / PI + parameters.z * lobe;
}
