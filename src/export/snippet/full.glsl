// The full map's layers: shading_map.ktx2 as a 2D texture array (layer i = slice i), with its
// mip chain.

layout(set = 0, binding = 0) uniform texture2DArray shading_map;
layout(set = 0, binding = 1) uniform sampler shading_map_sampler;

// The map at a fractional layer, linear between the two layers around it; its mip level from
// the uv gradients, so it may be called from non-uniform control flow.
vec3 shading_map_layer(vec2 uv, vec2 uv_dx, vec2 uv_dy, float layer) {
    float top = SHADING_MAP_SLICES - 1.0;
    float clamped = clamp(layer, 0.0, top);
    float lower = floor(clamped);
    float upper = min(lower + 1.0, top);
    vec3 below = textureGrad(sampler2DArray(shading_map, shading_map_sampler), vec3(uv, lower), uv_dx, uv_dy).rgb;
    vec3 above = textureGrad(sampler2DArray(shading_map, shading_map_sampler), vec3(uv, upper), uv_dx, uv_dy).rgb;
    return mix(below, above, clamped - lower) * SHADING_MAP_RADIANCE_SCALE;
}
