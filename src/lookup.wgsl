// Part of the preview shader (render/gpu/preview.wgsl), joined to it by render/gpu/shader.rs:
// the lookup S(s, t, r) and the four techniques, as lookup.rs.

// lookup::lookup_toward: S(s, t, r), clamped or scaled above a_max, with the light at
// `azimuth` (read by maps per sector only). One sample, at the layer or the top: the CPU's two
// branches as a select, so only one layer pair is fetched.
fn lookup(uv: vec2<f32>, r: f32, azimuth: f32) -> vec3<f32> {
    let a_max = params.material.x;
    let top = params.material.y - 1.0;
    let layer = r / a_max * top;
    let value = sample_layer_toward(uv, min(layer, top), azimuth);
    let scale = select(1.0, r / a_max, layer >= top && params.above_max.x >= 0.5);
    return select(vec3<f32>(0.0), value * scale, r > 0.0);
}

// capture_fit::azimuth_gain: r's factor by the light's azimuth from gains at evenly spaced
// azimuths from 0, linear between the two around it; 1 without gains.
fn azimuth_gain(azimuth_deg: f32) -> f32 {
    let count = u32(params.above_max.w);
    if (count == 0u) {
        return 1.0;
    }
    let step = 360.0 / f32(count);
    let turned = azimuth_deg - 360.0 * floor(azimuth_deg / 360.0);
    let position = turned / step;
    let lower = min(u32(floor(position)), count - 1u);
    let upper = (lower + 1u) % count;
    let weight = position - f32(lower);
    let below = params.azimuth_gains[lower / 4u][lower % 4u];
    let above = params.azimuth_gains[upper / 4u][upper % 4u];
    return below + (above - below) * weight;
}

// lookup::shade: exit radiance from one light with one technique.
fn shade(uv: vec2<f32>, view: vec3<f32>, light: vec3<f32>, incident: vec3<f32>) -> vec3<f32> {
    let cos_light = light.z;
    if (cos_light <= 0.0 || view.z <= 0.0) {
        return vec3<f32>(0.0);
    }
    let rho = params.material.z;
    // lookup::light_azimuth_deg; only maps per sector and the capture's gains read it.
    var azimuth = 0.0;
    if (SECTORED == 1u || params.above_max.w > 0.0) {
        azimuth = degrees(atan2(light.y, light.x));
    }
    // Eq. 2: r = rho * f_r(w_o, w_i) * cos(theta_i), times the capture's gain by azimuth.
    let r = rho * azimuth_gain(azimuth) * brdf(view, light) * cos_light;
    let a_max = params.material.x;
    let top = params.material.y - 1.0;
    let technique = TECHNIQUE;
    if (technique == 3u) {
        return lookup(uv, r, azimuth) * incident;
    } else if (technique == 1u) {
        let intensity = dot(incident, LUMINANCE);
        if (intensity <= 0.0) {
            return vec3<f32>(0.0);
        }
        return lookup(uv, r * intensity, azimuth) * (incident / intensity);
    } else if (technique == 0u) {
        return sample_layer_toward(uv, top, azimuth) / a_max * r * incident;
    }
    // The angular technique: the layer of the light's elevation, at least 1 (as the CPU's
    // branch below layer 1 does), divided by it.
    let layer = max(top * min(cos_light, 1.0), 1.0);
    let texture = sample_layer_toward(uv, layer, azimuth) * (top / (a_max * layer));
    return texture * r * incident;
}
