// Part of the preview shader (render/gpu/preview.wgsl), joined to it by render/gpu/shader.rs:
// camera rays from the frame camera.rs uploads, and the mip level of a pixel's footprint.

fn camera_ray_origin(film: vec2<f32>) -> vec3<f32> {
    let offset = (film - vec2<f32>(params.right.w, params.up.w)) * params.forward.w;
    let across = params.right.xyz * offset.x - params.up.xyz * offset.y;
    if (params.eye.w > 0.5) {
        return params.eye.xyz;
    }
    return params.eye.xyz + across;
}

fn camera_ray_direction(film: vec2<f32>) -> vec3<f32> {
    let offset = (film - vec2<f32>(params.right.w, params.up.w)) * params.forward.w;
    let across = params.right.xyz * offset.x - params.up.xyz * offset.y;
    if (params.eye.w > 0.5) {
        return normalize(params.forward.xyz + across);
    }
    return params.forward.xyz;
}

// The mip level whose texels match the pixel's footprint, from the texture coordinates where
// the rays through the neighbouring pixels land (ray differentials; integer jumps of u at the
// sphere's seam removed). Level 0 where a neighbour misses the object.
fn footprint_lod(film: vec2<f32>) -> f32 {
    let centre = intersect(camera_ray_origin(film), camera_ray_direction(film));
    let right = intersect(camera_ray_origin(film + vec2<f32>(1.0, 0.0)), camera_ray_direction(film + vec2<f32>(1.0, 0.0)));
    let below = intersect(camera_ray_origin(film + vec2<f32>(0.0, 1.0)), camera_ray_direction(film + vec2<f32>(0.0, 1.0)));
    if (!centre.found || !right.found || !below.found) {
        return 0.0;
    }
    let size = vec2<f32>(textureDimensions(slices));
    var dx = right.uv - centre.uv;
    var dy = below.uv - centre.uv;
    dx = dx - round(dx);
    dy = dy - round(dy);
    let footprint = max(length(dx * size), length(dy * size));
    return max(log2(max(footprint, 1e-8)), 0.0);
}
