// Part of the preview shader (render/gpu/preview.wgsl), joined to it by render/gpu/shader.rs:
// the WGSL twin of ggx.rs, term by term.

// brdf::Ggx::evaluate (Walter et al. 2007; Smith G1 for GGX; Schlick's Fresnel).
fn schlick(f0: f32, cosine: f32) -> f32 {
    return f0 + (1.0 - f0) * pow(1.0 - clamp(cosine, 0.0, 1.0), 5.0);
}

fn ggx(view: vec3<f32>, light: vec3<f32>, parameters: vec4<f32>) -> f32 {
    // GGX_MIN_ROUGHNESS is brdf::ggx::MIN_ROUGHNESS, written in by shader.rs.
    let roughness = max(parameters.x, GGX_MIN_ROUGHNESS);
    let f0 = parameters.y;
    let cos_view = max(view.z, 1e-6);
    let cos_light = max(light.z, 1e-6);
    let alpha = roughness * roughness;
    let alpha2 = alpha * alpha;
    let sum = view + light;
    var half_vector = vec3<f32>(0.0);
    if (dot(sum, sum) > 0.0) {
        half_vector = normalize(sum);
    }
    let cos_half = max(half_vector.z, 0.0);
    // Trowbridge-Reitz / GGX normal distribution (Walter et al., Eq. 33).
    let denominator = cos_half * cos_half * (alpha2 - 1.0) + 1.0;
    let distribution = alpha2 / (PI * denominator * denominator);
    // Smith G1 for GGX (Walter et al., Eq. 34), separable: G = G1(l) G1(v).
    let g1_light = 2.0 * cos_light / (cos_light + sqrt(alpha2 + (1.0 - alpha2) * cos_light * cos_light));
    let g1_view = 2.0 * cos_view / (cos_view + sqrt(alpha2 + (1.0 - alpha2) * cos_view * cos_view));
    let fresnel = schlick(f0, dot(view, half_vector));
    let specular = distribution * g1_light * g1_view * fresnel / (4.0 * cos_light * cos_view);
    let diffuse = parameters.z / PI * (1.0 - schlick(f0, cos_light)) * (1.0 - schlick(f0, cos_view));
    return diffuse + specular;
}
