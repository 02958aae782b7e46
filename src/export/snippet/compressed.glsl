// The compressed map's layers (Kautz et al. 2004, section 5, Eq. 4): the exported
// compressed.ktx2 as a texture array, a layer per parameter; four texels decoded and
// blended, wrapping.

layout(set = 0, binding = 0) uniform texture2DArray shading_map_parameters;
layout(set = 0, binding = 1) uniform sampler shading_map_parameters_sampler;

vec3 shading_map_parameter(ivec2 texel, uint index) {
    vec3 stored = texelFetch(sampler2DArray(shading_map_parameters, shading_map_parameters_sampler), ivec3(texel, int(index)), 0).rgb;
    return SHADING_MAP_PARAMETER_OFFSET[index] + SHADING_MAP_PARAMETER_SCALE[index] * stored;
}

float shading_map_basis(uint component, uint sample_index) {
    return SHADING_MAP_BASIS[component * uint(SHADING_MAP_SLICES) + sample_index];
}

// One texel at fractional `layer`, never negative.
vec3 shading_map_decode(ivec2 texel, float layer) {
    float top = SHADING_MAP_SLICES - 1.0;
    float r = clamp(layer / top, 0.0, 1.0);
    vec3 value = vec3(0.0);
    if (SHADING_MAP_MODEL == 1u) {
        vec3 k = shading_map_parameter(texel, 0u);
        vec3 exponent = shading_map_parameter(texel, 1u);
        value = r > 0.0 ? k * pow(vec3(r), exponent) : vec3(0.0);
    } else if (SHADING_MAP_MODEL == 2u) {
        vec3 a = shading_map_parameter(texel, 0u);
        vec3 b = shading_map_parameter(texel, 1u);
        vec3 c = shading_map_parameter(texel, 2u);
        value = a + r * (b + r * c);
    } else {
        float position = clamp(layer, 0.0, top);
        uint lower = uint(min(floor(position), top));
        uint upper = min(lower + 1u, uint(top));
        float weight = position - float(lower);
        for (uint p = 0u; p < SHADING_MAP_PARAMETERS; p++) {
            float low = shading_map_basis(p, lower);
            float curve = low + (shading_map_basis(p, upper) - low) * weight;
            value = value + shading_map_parameter(texel, p) * curve;
        }
    }
    return max(value, vec3(0.0));
}

// Bilinear over decoded texels, texel centres at (i + 0.5) / size, wrapping (loads need no
// gradients: `uv_dx` and `uv_dy` are taken for the full map's twin of this function).
vec3 shading_map_layer(vec2 uv, vec2 uv_dx, vec2 uv_dy, float layer) {
    ivec2 size = textureSize(sampler2DArray(shading_map_parameters, shading_map_parameters_sampler), 0).xy;
    vec2 position = uv * vec2(size) - 0.5;
    vec2 origin = floor(position);
    vec2 fraction = position - origin;
    ivec2 c0 = ((ivec2(origin) % size) + size) % size;
    ivec2 c1 = (c0 + ivec2(1, 1)) % size;
    vec3 top_row = mix(shading_map_decode(c0, layer), shading_map_decode(ivec2(c1.x, c0.y), layer), fraction.x);
    vec3 bottom_row = mix(shading_map_decode(ivec2(c0.x, c1.y), layer), shading_map_decode(c1, layer), fraction.x);
    return mix(top_row, bottom_row, fraction.y) * SHADING_MAP_RADIANCE_SCALE;
}
