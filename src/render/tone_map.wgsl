// Part of the preview shader (render/gpu/preview.wgsl), joined to it by render/gpu/shader.rs:
// exposure and the tone curve, as tone_map.rs.

// render::tone_map::ToneMapping::apply: exposure, then the filmic curve (Narkowicz 2015) or a
// clip at 1. NaN reads 0 and infinity 1, as on the CPU.
fn tone_map(linear: f32) -> f32 {
    let exposed = linear * params.display.x;
    let x = select(0.0, exposed, exposed > 0.0);
    if (params.display.y > 0.5) {
        return min(x, 1.0);
    }
    let filmic = clamp((x * (2.51 * x + 0.03)) / (x * (2.43 * x + 0.59) + 0.14), 0.0, 1.0);
    return select(filmic, 1.0, x > 3.4e38);
}
