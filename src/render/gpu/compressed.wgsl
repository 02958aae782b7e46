// Part of the preview shader (render/gpu/preview.wgsl), joined to it by render/gpu/shader.rs:
// compressed maps decoded per texel, as compress::CompressedMap decodes them; the
// parameter layers and their scales are uploaded by compressed.rs.

// Texel `index` of the decoding table (preview.wgsl's `decoding`).
fn decoding_entry(index: u32) -> vec4<f32> {
    let width = textureDimensions(decoding).x;
    return textureLoad(decoding, vec2<i32>(i32(index % width), i32(index / width)), 0);
}

// Sample `sample` of basis curve `component` of sector `sector`'s map.
fn basis_value(sector: u32, component: u32, sample: u32) -> f32 {
    let components = u32(params.compressed.y);
    let index = (sector * components + component) * u32(params.material.y) + sample;
    let layers = u32(params.compressed.x);
    return decoding_entry(2u * layers + index / 4u)[index % 4u];
}

// One parameter of a texel of sector `sector`'s map (its parameter layers follow the sectors
// before it), its stored code decoded (compress::quantize::decode_code).
fn parameter(texel: vec2<i32>, sector: u32, index: u32) -> vec3<f32> {
    let layer = sector * u32(params.compressed.y) + index;
    let stored = textureLoad(parameters, texel, i32(layer), 0).rgb;
    let layers = u32(params.compressed.x);
    return stored * decoding_entry(layer).xyz + decoding_entry(layers + layer).xyz;
}

// compress::CompressedMap::decode: one texel's value at fractional `layer`.
fn decode(texel: vec2<i32>, layer: f32, sector: u32) -> vec3<f32> {
    let top = params.material.y - 1.0;
    let r = clamp(layer / top, 0.0, 1.0);
    let kind = MATERIAL_KIND;
    var value = vec3<f32>(0.0);
    if (kind == 1u) {
        if (r > 0.0) {
            let k = parameter(texel, sector, 0u);
            let exponent = parameter(texel, sector, 1u);
            value = k * pow(vec3<f32>(r), exponent);
        }
    } else if (kind == 2u) {
        let a = parameter(texel, sector, 0u);
        let b = parameter(texel, sector, 1u);
        let c = parameter(texel, sector, 2u);
        value = a + r * (b + r * c);
    } else {
        let position = clamp(layer, 0.0, top);
        let lower = u32(min(floor(position), top));
        let upper = min(lower + 1u, u32(top));
        let weight = position - f32(lower);
        let components = u32(params.compressed.y);
        for (var p = 0u; p < components; p = p + 1u) {
            let low = basis_value(sector, p, lower);
            let curve = low + (basis_value(sector, p, upper) - low) * weight;
            value = value + parameter(texel, sector, p) * curve;
        }
    }
    // Radiance is never negative; a fit may dip below zero between samples.
    return max(value, vec3<f32>(0.0));
}

// shading_map::bilinear_wrapped over decoded texels: texel centres at (i + 0.5) / width, wrapping.
fn sample_compressed(uv: vec2<f32>, layer: f32, sector: u32) -> vec3<f32> {
    let size = vec2<i32>(i32(params.compressed.z), i32(params.compressed.w));
    let position = uv * vec2<f32>(size) - 0.5;
    let origin = floor(position);
    let fraction = position - origin;
    let c0 = ((vec2<i32>(origin) % size) + size) % size;
    let c1 = (c0 + vec2<i32>(1, 1)) % size;
    let top = mix(decode(c0, layer, sector), decode(vec2<i32>(c1.x, c0.y), layer, sector), fraction.x);
    let bottom = mix(decode(vec2<i32>(c0.x, c1.y), layer, sector), decode(c1, layer, sector), fraction.x);
    return mix(top, bottom, fraction.y);
}
