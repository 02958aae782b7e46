// The compressed map's layers (Kautz et al. 2004, section 5, Eq. 4): the exported
// compressed.ktx2 as a texture array, a layer per parameter, each stored
// value turned back by its plane's scale and offset; four texels decoded and blended, wrapping,
// since a model's parameters cannot be filtered before decoding.

@group(0) @binding(0) var shading_map_parameters: texture_2d_array<f32>;

fn shading_map_parameter(texel: vec2<i32>, index: u32) -> vec3<f32> {
    var scales = SHADING_MAP_PARAMETER_SCALE;
    var offsets = SHADING_MAP_PARAMETER_OFFSET;
    let stored = textureLoad(shading_map_parameters, texel, i32(index), 0).rgb;
    return offsets[index] + scales[index] * stored;
}

fn shading_map_basis(component: u32, sample: u32) -> f32 {
    var basis = SHADING_MAP_BASIS;
    return basis[component * u32(SHADING_MAP_SLICES) + sample];
}

// One texel at fractional `layer`, never negative.
fn shading_map_decode(texel: vec2<i32>, layer: f32) -> vec3<f32> {
    let top = SHADING_MAP_SLICES - 1.0;
    let r = clamp(layer / top, 0.0, 1.0);
    var value = vec3<f32>(0.0);
    if (SHADING_MAP_MODEL == 1u) {
        // k r^K (the paper's model and its free variant).
        let k = shading_map_parameter(texel, 0u);
        let exponent = shading_map_parameter(texel, 1u);
        value = select(vec3<f32>(0.0), k * pow(vec3<f32>(r), exponent), r > 0.0);
    } else if (SHADING_MAP_MODEL == 2u) {
        // a + b r + c r^2.
        let a = shading_map_parameter(texel, 0u);
        let b = shading_map_parameter(texel, 1u);
        let c = shading_map_parameter(texel, 2u);
        value = a + r * (b + r * c);
    } else {
        // PCA: the weights times the basis curves, linear between their samples.
        let position = clamp(layer, 0.0, top);
        let lower = u32(min(floor(position), top));
        let upper = min(lower + 1u, u32(top));
        let weight = position - f32(lower);
        for (var p = 0u; p < SHADING_MAP_PARAMETERS; p = p + 1u) {
            let low = shading_map_basis(p, lower);
            let curve = low + (shading_map_basis(p, upper) - low) * weight;
            value = value + shading_map_parameter(texel, p) * curve;
        }
    }
    return max(value, vec3<f32>(0.0));
}

// Bilinear over decoded texels, texel centres at (i + 0.5) / size, wrapping (loads need no
// gradients: `uv_dx` and `uv_dy` are taken for the full map's twin of this function).
fn shading_map_layer(uv: vec2<f32>, uv_dx: vec2<f32>, uv_dy: vec2<f32>, layer: f32) -> vec3<f32> {
    let size = vec2<i32>(textureDimensions(shading_map_parameters));
    let position = uv * vec2<f32>(size) - 0.5;
    let origin = floor(position);
    let fraction = position - origin;
    let c0 = ((vec2<i32>(origin) % size) + size) % size;
    let c1 = (c0 + vec2<i32>(1, 1)) % size;
    let top = mix(shading_map_decode(c0, layer), shading_map_decode(vec2<i32>(c1.x, c0.y), layer), fraction.x);
    let bottom = mix(shading_map_decode(vec2<i32>(c0.x, c1.y), layer), shading_map_decode(c1, layer), fraction.x);
    return mix(top, bottom, fraction.y) * SHADING_MAP_RADIANCE_SCALE;
}
