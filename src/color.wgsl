// Part of the preview shader (render/gpu/preview.wgsl), joined to it by render/gpu/shader.rs:
// the sRGB encoding of color.rs.

// color::linear_to_srgb.
fn encode_srgb(value: f32) -> f32 {
    let linear = clamp(value, 0.0, 1.0);
    return select(1.055 * pow(linear, 1.0 / 2.4) - 0.055, linear * 12.92, linear <= 0.0031308);
}
