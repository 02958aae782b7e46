// Part of the preview shader (render/gpu/preview.wgsl), joined to it by render/gpu/shader.rs:
// ray hits with the sphere and the plane, as geometry.rs.

struct Hit {
    found: bool,
    position: vec3<f32>,
    tangent: vec3<f32>,
    bitangent: vec3<f32>,
    normal: vec3<f32>,
    uv: vec2<f32>,
}

// render::cpu::geometry::intersect_sphere and intersect_plane.
fn intersect(origin: vec3<f32>, direction: vec3<f32>) -> Hit {
    var hit: Hit;
    hit.found = false;
    let repeat = params.material.w;
    if (SCENE == 0u) {
        let half_b = dot(origin, direction);
        let c = dot(origin, origin) - 1.0;
        let discriminant = half_b * half_b - c;
        if (discriminant < 0.0) {
            return hit;
        }
        let root = sqrt(discriminant);
        var t = -half_b - root;
        if (t <= 0.0) {
            t = -half_b + root;
        }
        if (t <= 0.0) {
            return hit;
        }
        let normal = normalize(origin + t * direction);
        let longitude = atan2(normal.x, normal.z);
        let colatitude = acos(clamp(normal.y, -1.0, 1.0));
        hit.found = true;
        hit.position = normal;
        hit.normal = normal;
        // (cos, 0, -sin) of the longitude, from the normal without trigonometry; (1, 0, 0) at
        // the poles, where atan2(0, 0) = 0.
        let horizontal = sqrt(normal.x * normal.x + normal.z * normal.z);
        hit.tangent = select(vec3<f32>(1.0, 0.0, 0.0), vec3<f32>(normal.z, 0.0, -normal.x) / horizontal, horizontal > 0.0);
        hit.bitangent = cross(normal, hit.tangent);
        // u = 0.5 faces the camera at every repeat: the map's edges go to the back.
        hit.uv = vec2<f32>(longitude / (2.0 * PI) * repeat + 0.5, colatitude / PI * repeat * 0.5);
        return hit;
    }
    if (abs(direction.y) < 1e-8) {
        return hit;
    }
    let t = -origin.y / direction.y;
    if (t <= 0.0) {
        return hit;
    }
    let position = origin + t * direction;
    if (abs(position.x) > 1.0 || abs(position.z) > 1.0) {
        return hit;
    }
    hit.found = true;
    hit.position = position;
    hit.tangent = vec3<f32>(1.0, 0.0, 0.0);
    hit.bitangent = vec3<f32>(0.0, 0.0, -1.0);
    hit.normal = vec3<f32>(0.0, 1.0, 0.0);
    hit.uv = vec2<f32>((position.x + 1.0) * 0.5, (position.z + 1.0) * 0.5) * repeat;
    return hit;
}

fn to_local(hit: Hit, direction: vec3<f32>) -> vec3<f32> {
    return vec3<f32>(dot(direction, hit.tangent), dot(direction, hit.bitangent), dot(direction, hit.normal));
}
