// The lookup with r (Kautz et al. 2004, section 4, Eq. 2 and 3): r = rho * f_r * cos picks the
// layer r / a_max * (N - 1); the two layers around it are blended; above a_max the top layer is
// scaled by r / a_max.

// Exit radiance toward `view` from a distant light toward `light` arriving with `incident`;
// `view` and `light` are unit vectors in the surface's tangent frame (z along the normal).
// `uv_dx` and `uv_dy` are dpdx(uv) and dpdy(uv), taken where control flow is uniform: this one
// may be called from anywhere (inside a branch on the light, a loop over lights).
fn shading_map_radiance_grad(uv: vec2<f32>, uv_dx: vec2<f32>, uv_dy: vec2<f32>, view: vec3<f32>, light: vec3<f32>, incident: vec3<f32>) -> vec3<f32> {
    let facing = view.z > 0.0 && light.z > 0.0;
    // Eq. 2: r = rho * f_r(w_o, w_i) * cos(theta_i).
    let r = select(0.0, SHADING_MAP_RHO * shading_map_brdf(view, light) * light.z, facing);
    let top = SHADING_MAP_SLICES - 1.0;
    let layer = r / SHADING_MAP_A_MAX * top;
    let value = shading_map_layer(uv, uv_dx, uv_dy, min(layer, top));
    let scale = select(1.0, r / SHADING_MAP_A_MAX, layer >= top);
    return select(vec3<f32>(0.0), value * scale * incident, r > 0.0);
}

// The same, its gradients taken here: call it from uniform control flow of a fragment shader
// only (derivatives need it); elsewhere call shading_map_radiance_grad.
fn shading_map_radiance(uv: vec2<f32>, view: vec3<f32>, light: vec3<f32>, incident: vec3<f32>) -> vec3<f32> {
    return shading_map_radiance_grad(uv, dpdx(uv), dpdy(uv), view, light, incident);
}
