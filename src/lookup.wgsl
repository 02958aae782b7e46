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

// lookup::shade: exit radiance from one light with one technique.
fn shade(uv: vec2<f32>, view: vec3<f32>, light: vec3<f32>, incident: vec3<f32>) -> vec3<f32> {
    let cos_light = light.z;
    if (cos_light <= 0.0 || view.z <= 0.0) {
        return vec3<f32>(0.0);
    }
    let rho = params.material.z;
    // Eq. 2: r = rho * f_r(w_o, w_i) * cos(theta_i).
    let r = rho * brdf(view, light) * cos_light;
    let a_max = params.material.x;
    let top = params.material.y - 1.0;
    // lookup::light_azimuth_deg; only maps per sector read it, and the compiler drops it for
    // the rest (SECTORED is a constant).
    var azimuth = 0.0;
    if (SECTORED == 1u) {
        azimuth = degrees(atan2(light.y, light.x));
    }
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
