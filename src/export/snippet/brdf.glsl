// The BRDFs, term by term; `parameters` packs a model's parameters in the order its name lists
// them (phong:exponent,diffuse,specular).

// brdf::Lambert::evaluate (Lambert 1760): albedo / pi.
float lambert(vec4 parameters) {
    return parameters.x / PI;
}

// brdf::ModifiedPhong::evaluate (Lafortune and Willems 1994):
// k_d / pi + k_s (n + 2) / (2 pi) cos^n(alpha), alpha from the light's mirror direction.
float modified_phong(vec3 view_direction, vec3 light_direction, vec4 parameters) {
    float exponent = parameters.x;
    vec3 mirror = vec3(-light_direction.x, -light_direction.y, light_direction.z);
    float cos_alpha = max(dot(view_direction, mirror), 0.0);
    float lobe = (exponent + 2.0) / (2.0 * PI) * pow(cos_alpha, exponent);
    return parameters.y / PI + parameters.z * lobe;
}

// brdf::BlinnPhong::evaluate: k_d / pi + k_s (n + 2) / (8 pi) (n . h)^n.
float blinn_phong(vec3 view_direction, vec3 light_direction, vec4 parameters) {
    float exponent = parameters.x;
    vec3 sum = view_direction + light_direction;
    float cos_half = dot(sum, sum) > 0.0 ? max(normalize(sum).z, 0.0) : 0.0;
    float lobe = (exponent + 2.0) / (8.0 * PI) * pow(cos_half, exponent);
    return parameters.y / PI + parameters.z * lobe;
}

// brdf::Ggx::evaluate (Walter et al. 2007; Smith G1 for GGX; Schlick's Fresnel).
float schlick(float f0, float cosine) {
    return f0 + (1.0 - f0) * pow(1.0 - clamp(cosine, 0.0, 1.0), 5.0);
}

float ggx(vec3 view_direction, vec3 light_direction, vec4 parameters) {
    float roughness = max(parameters.x, GGX_MIN_ROUGHNESS);
    float f0 = parameters.y;
    float cos_view = max(view_direction.z, 1e-6);
    float cos_light = max(light_direction.z, 1e-6);
    float alpha = roughness * roughness;
    float alpha2 = alpha * alpha;
    vec3 sum = view_direction + light_direction;
    vec3 half_vector = dot(sum, sum) > 0.0 ? normalize(sum) : vec3(0.0);
    float cos_half = max(half_vector.z, 0.0);
    float denominator = cos_half * cos_half * (alpha2 - 1.0) + 1.0;
    float distribution = alpha2 / (PI * denominator * denominator);
    float g1_light = 2.0 * cos_light / (cos_light + sqrt(alpha2 + (1.0 - alpha2) * cos_light * cos_light));
    float g1_view = 2.0 * cos_view / (cos_view + sqrt(alpha2 + (1.0 - alpha2) * cos_view * cos_view));
    float fresnel = schlick(f0, dot(view_direction, half_vector));
    float specular = distribution * g1_light * g1_view * fresnel / (4.0 * cos_light * cos_view);
    float diffuse = parameters.z / PI * (1.0 - schlick(f0, cos_light)) * (1.0 - schlick(f0, cos_view));
    return diffuse + specular;
}
