// The full map's layers: shading_map.ktx2 as a 2D texture array (layer i = slice i), with its
// mip chain.

@group(0) @binding(0) var shading_map: texture_2d_array<f32>;
@group(0) @binding(1) var shading_map_sampler: sampler;

// The map at a fractional layer, linear between the two layers around it; its mip level from
// the uv gradients, so it may be called from non-uniform control flow.
fn shading_map_layer(uv: vec2<f32>, uv_dx: vec2<f32>, uv_dy: vec2<f32>, layer: f32) -> vec3<f32> {
    let top = SHADING_MAP_SLICES - 1.0;
    let clamped = clamp(layer, 0.0, top);
    let lower = floor(clamped);
    let upper = min(lower + 1.0, top);
    let below = textureSampleGrad(shading_map, shading_map_sampler, uv, i32(lower), uv_dx, uv_dy).rgb;
    let above = textureSampleGrad(shading_map, shading_map_sampler, uv, i32(upper), uv_dx, uv_dy).rgb;
    return mix(below, above, clamped - lower) * SHADING_MAP_RADIANCE_SCALE;
}
