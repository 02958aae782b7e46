// Part of the preview shader (render/gpu/preview.wgsl), joined to it by render/gpu/shader.rs:
// ShadingSource::sample_layer (source.rs) for a map in the `slices` texture array.

// One slice, bilinear (the sampler wraps): at the footprint's mip level, or at level 0 as a
// constant, which keeps software rasterizers on their fast path.
fn sample_slice(uv: vec2<f32>, slice: i32) -> vec3<f32> {
    if (MIPMAPS == 1u) {
        return textureSampleLevel(slices, slice_sampler, uv, slice, lod).rgb;
    }
    return textureSampleLevel(slices, slice_sampler, uv, slice, 0.0).rgb;
}

// ShadingSource::sample_layer for ShadingMap: bilinear (the sampler wraps), linear between the
// two layers around `layer`; for a compressed map, CompressedMap::sample_layer. Both layers are
// always fetched (the upper one clamped to the top): where the weight is 0 or the lower layer is
// the top, the blend gives the lower one exactly, as the CPU's early return does, and there is
// no branch for a software rasterizer to run both sides of.
fn sample_layer(uv: vec2<f32>, layer: f32) -> vec3<f32> {
    return sample_sector_layer(uv, layer, 0u);
}

// One sector's map (sector 0 of a map of one sector): its slices, or its parameter layers.
fn sample_sector_layer(uv: vec2<f32>, layer: f32, sector: u32) -> vec3<f32> {
    if (MATERIAL_KIND != 0u) {
        return sample_compressed(uv, layer, sector);
    }
    return sample_map_layer(uv, layer, f32(sector) * params.material.y);
}

// One full map's layer, the map's slices starting at array layer `first`.
fn sample_map_layer(uv: vec2<f32>, layer: f32, first: f32) -> vec3<f32> {
    let top = params.material.y - 1.0;
    let l = clamp(layer, 0.0, top);
    let lower = min(floor(l), top);
    let weight = l - lower;
    let below = sample_slice(uv, i32(first + lower));
    let above = sample_slice(uv, i32(first + min(lower + 1.0, top)));
    return below + (above - below) * weight;
}

// ShadingSource::sample_layer_toward: the paper's map ignores the light's azimuth; maps per
// sector (AzimuthSectors, sectors.rs) blend the two sectors whose centres bracket it, as
// AzimuthSectors::bracket finds them.
fn sample_layer_toward(uv: vec2<f32>, layer: f32, azimuth_deg: f32) -> vec3<f32> {
    if (SECTORED == 0u) {
        return sample_layer(uv, layer);
    }
    let count = params.above_max.y;
    let turned = azimuth_deg - params.above_max.z;
    let position = (turned - 360.0 * floor(turned / 360.0)) / (360.0 / count);
    let lower = min(floor(position), count - 1.0);
    let weight = clamp(position - lower, 0.0, 1.0);
    let upper = select(lower + 1.0, 0.0, lower + 1.0 >= count);
    let below = sample_sector_layer(uv, layer, u32(lower));
    let above = sample_sector_layer(uv, layer, u32(upper));
    return below + (above - below) * weight;
}
