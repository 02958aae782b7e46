// The lookup with r (Kautz et al. 2004, section 4, Eq. 2 and 3): r = rho * f_r * cos picks the
// layer r / a_max * (N - 1); the two layers around it are blended; above a_max the top layer is
// scaled by r / a_max.

// Exit radiance toward `view_direction` from a distant light toward `light_direction` arriving
// with `incident`; both unit vectors in the surface's tangent frame (z along the normal).
// `uv_dx` and `uv_dy` are dFdx(uv) and dFdy(uv), taken where control flow is uniform: this one
// may be called from anywhere (inside a branch on the light, a loop over lights).
vec3 shading_map_radiance_grad(vec2 uv, vec2 uv_dx, vec2 uv_dy, vec3 view_direction, vec3 light_direction, vec3 incident) {
    bool facing = view_direction.z > 0.0 && light_direction.z > 0.0;
    // Eq. 2: r = rho * f_r(w_o, w_i) * cos(theta_i).
    float r = facing
        ? SHADING_MAP_RHO * shading_map_brdf(view_direction, light_direction) * light_direction.z
        : 0.0;
    float top = SHADING_MAP_SLICES - 1.0;
    float layer = r / SHADING_MAP_A_MAX * top;
    vec3 value = shading_map_layer(uv, uv_dx, uv_dy, min(layer, top));
    float scale = layer >= top ? r / SHADING_MAP_A_MAX : 1.0;
    return r > 0.0 ? value * scale * incident : vec3(0.0);
}

// The same, its gradients taken here: call it from uniform control flow of a fragment shader
// only (derivatives need it); elsewhere call shading_map_radiance_grad.
vec3 shading_map_radiance(vec2 uv, vec3 view_direction, vec3 light_direction, vec3 incident) {
    return shading_map_radiance_grad(uv, dFdx(uv), dFdy(uv), view_direction, light_direction, incident);
}
