// The shading-map preview (paper section 4.1): per pixel, a ray from the same camera as the CPU
// reference renderer hits the sphere or the plane; r = rho * f_r * cos(theta_i) picks the layer
// of the shading map, a 2D texture array sampled bilinearly in (s, t) and blended between two
// layers in the shader, so the r axis is never filtered across. Every function mirrors the Rust
// one named in its comment, term by term.

struct Light {
    // x: 0 directional (vector = direction toward the light), 1 point (vector = position).
    kind: vec4<f32>,
    vector: vec4<f32>,
    colour: vec4<f32>,
}

struct Params {
    eye: vec4<f32>,        // xyz; w: 1 perspective, 0 orthographic
    forward: vec4<f32>,    // xyz; w: pixel size
    right: vec4<f32>,      // xyz; w: film centre x
    up: vec4<f32>,         // xyz; w: film centre y
    material: vec4<f32>,   // a_max, slice count, rho, uv repeat
    // x: above a_max, 0 clamp, 1 scale. (The technique, BRDF model, scene, samples and light
    // count are override constants: pipelines.rs.)
    above_max: vec4<f32>,
    brdf: vec4<f32>,       // the model's parameters, in BrdfModel::parameters() order
    background: vec4<f32>,
    lights: array<Light, 4>,
    offsets: array<vec4<f32>, 64>, // xy: sample positions inside the pixel
    // x: the material kind (as MATERIAL_KIND); y: parameters per channel; z, w: width and
    // height in texels.
    compressed: vec4<f32>,
    // PCA basis curves, component-major, N samples each, packed four to a vec4.
    basis: array<vec4<f32>, 64>,
    // For display output: x: the exposure's factor 2^stops, y: the tone curve (0 filmic,
    // 1 clamp); zw: where the preview's pixel (0, 0) lies in the target (a viewport's origin).
    display: vec4<f32>,
    // Per parameter layer of a compressed map, per channel: value = stored * scale + offset
    // (f16 layers: the plane's power-of-two scale; u8 layers, read as code / 255: 255 times
    // the plane's scale, and its offset; f32: 1 and 0).
    parameter_scale: array<vec4<f32>, 16>,
    parameter_offset: array<vec4<f32>, 16>,
}

// The mip level of the current pixel's footprint (0 without mipmaps).
var<private> lod: f32 = 0.0;

@group(0) @binding(0) var<uniform> params: Params;
@group(0) @binding(1) var slices: texture_2d_array<f32>;
@group(0) @binding(2) var slice_sampler: sampler;
@group(0) @binding(3) var parameters: texture_2d_array<f32>;

// The material's kind, fixed per pipeline so each pipeline holds only its own decoder:
// 0 a full map in `slices`, 1 k r^K, 2 a + b r + c r^2, 3 PCA weights, in `parameters`.
override MATERIAL_KIND: u32 = 0u;
// 1: read each pixel's footprint from the mip chains; 0: level 0, as the CPU reference does.
// Fixed per pipeline too, so a frame without mipmaps carries no footprint code.
override MIPMAPS: u32 = 0u;
// The BRDF model (0 Lambert, 1 modified Phong, 2 Blinn-Phong, 3 GGX), the technique (0 lit
// texture, 1 lookup with L_i, 2 angular, 3 lookup with r) and the scene (0 sphere, 1 plane),
// fixed per pipeline as well (pipelines.rs): a software rasterizer runs both sides of a branch,
// so a frame pays only for the model, technique and scene it shows.
override BRDF_MODEL: u32 = 1u;
override TECHNIQUE: u32 = 3u;
override SCENE: u32 = 0u;
// Samples per pixel and lights, fixed per pipeline too so both loops have constant trip counts
// and unroll: lavapipe runs a loop of uniform but unknown length with per-lane masks, and
// samples textures inside it on a slow path (measured: a third of the frame at 1024x1024).
override SAMPLES: u32 = 1u;
override LIGHTS: u32 = 1u;
// What a pixel holds: 0 linear radiance (an Rgba32Float target, read back and tone-mapped on the
// CPU); 1 the tone-mapped display value, for an sRGB target whose hardware encodes it; 2 the
// display value sRGB-encoded here, for a plain Unorm target such as egui's.
override OUTPUT: u32 = 0u;

const PI: f32 = 3.14159265358979;
const LUMINANCE: vec3<f32> = vec3<f32>(0.2126, 0.7152, 0.0722);

@vertex
fn vertex_main(@builtin(vertex_index) index: u32) -> @builtin(position) vec4<f32> {
    // One triangle covering the screen.
    let x = f32((index << 1u) & 2u);
    let y = f32(index & 2u);
    return vec4<f32>(x * 2.0 - 1.0, 1.0 - y * 2.0, 0.0, 1.0);
}

// brdf::ModifiedPhong::evaluate (Lafortune and Willems 1994):
// k_d / pi + k_s (n + 2) / (2 pi) cos^n(alpha), alpha from the light's mirror direction.
fn modified_phong(view: vec3<f32>, light: vec3<f32>) -> f32 {
    let exponent = params.brdf.x;
    let mirror = vec3<f32>(-light.x, -light.y, light.z);
    let cos_alpha = max(dot(view, mirror), 0.0);
    let lobe = (exponent + 2.0) / (2.0 * PI) * pow(cos_alpha, exponent);
    return params.brdf.y / PI + params.brdf.z * lobe;
}

// brdf::BlinnPhong::evaluate: k_d / pi + k_s (n + 2) / (8 pi) (n . h)^n (Blinn distribution
// with the implicit geometry term; Real-Time Rendering 3rd ed., 7.6).
fn blinn_phong(view: vec3<f32>, light: vec3<f32>) -> f32 {
    let exponent = params.brdf.x;
    let sum = view + light;
    var cos_half = 0.0;
    if (dot(sum, sum) > 0.0) {
        cos_half = max(normalize(sum).z, 0.0);
    }
    let lobe = (exponent + 2.0) / (8.0 * PI) * pow(cos_half, exponent);
    return params.brdf.y / PI + params.brdf.z * lobe;
}

// brdf::Ggx::evaluate (Walter et al. 2007; Smith G1 for GGX; Schlick's Fresnel).
fn schlick(f0: f32, cosine: f32) -> f32 {
    return f0 + (1.0 - f0) * pow(1.0 - clamp(cosine, 0.0, 1.0), 5.0);
}

fn ggx(view: vec3<f32>, light: vec3<f32>) -> f32 {
    let roughness = max(params.brdf.x, 0.02);
    let f0 = params.brdf.y;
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
    let diffuse = params.brdf.z / PI * (1.0 - schlick(f0, cos_light)) * (1.0 - schlick(f0, cos_view));
    return diffuse + specular;
}

// brdf::BrdfModel::evaluate: zero below the surface.
fn brdf(view: vec3<f32>, light: vec3<f32>) -> f32 {
    if (view.z <= 0.0 || light.z <= 0.0) {
        return 0.0;
    }
    if (BRDF_MODEL == 0u) {
        return params.brdf.x / PI;
    } else if (BRDF_MODEL == 1u) {
        return modified_phong(view, light);
    } else if (BRDF_MODEL == 2u) {
        return blinn_phong(view, light);
    }
    return ggx(view, light);
}

fn basis_value(component: u32, sample: u32) -> f32 {
    let index = component * u32(params.material.y) + sample;
    return params.basis[index / 4u][index % 4u];
}

// One parameter of a texel, its stored code decoded (compress::quantize::decode_code).
fn parameter(texel: vec2<i32>, index: u32) -> vec3<f32> {
    let stored = textureLoad(parameters, texel, i32(index), 0).rgb;
    return stored * params.parameter_scale[index].xyz + params.parameter_offset[index].xyz;
}

// compress::CompressedMap::decode: one texel's value at fractional `layer`.
fn decode(texel: vec2<i32>, layer: f32) -> vec3<f32> {
    let top = params.material.y - 1.0;
    let r = clamp(layer / top, 0.0, 1.0);
    let kind = MATERIAL_KIND;
    var value = vec3<f32>(0.0);
    if (kind == 1u) {
        if (r > 0.0) {
            let k = parameter(texel, 0u);
            let exponent = parameter(texel, 1u);
            value = k * pow(vec3<f32>(r), exponent);
        }
    } else if (kind == 2u) {
        let a = parameter(texel, 0u);
        let b = parameter(texel, 1u);
        let c = parameter(texel, 2u);
        value = a + r * (b + r * c);
    } else {
        let position = clamp(layer, 0.0, top);
        let lower = u32(min(floor(position), top));
        let upper = min(lower + 1u, u32(top));
        let weight = position - f32(lower);
        let components = u32(params.compressed.y);
        for (var p = 0u; p < components; p = p + 1u) {
            let low = basis_value(p, lower);
            let curve = low + (basis_value(p, upper) - low) * weight;
            value = value + parameter(texel, p) * curve;
        }
    }
    // Radiance is never negative; a fit may dip below zero between samples.
    return max(value, vec3<f32>(0.0));
}

// shading_map::bilinear_wrapped over decoded texels: texel centres at (i + 0.5) / width, wrapping.
fn sample_compressed(uv: vec2<f32>, layer: f32) -> vec3<f32> {
    let size = vec2<i32>(i32(params.compressed.z), i32(params.compressed.w));
    let position = uv * vec2<f32>(size) - 0.5;
    let origin = floor(position);
    let fraction = position - origin;
    let c0 = ((vec2<i32>(origin) % size) + size) % size;
    let c1 = (c0 + vec2<i32>(1, 1)) % size;
    let top = mix(decode(c0, layer), decode(vec2<i32>(c1.x, c0.y), layer), fraction.x);
    let bottom = mix(decode(vec2<i32>(c0.x, c1.y), layer), decode(c1, layer), fraction.x);
    return mix(top, bottom, fraction.y);
}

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
    if (MATERIAL_KIND != 0u) {
        return sample_compressed(uv, layer);
    }
    let top = params.material.y - 1.0;
    let l = clamp(layer, 0.0, top);
    let lower = min(floor(l), top);
    let weight = l - lower;
    let below = sample_slice(uv, i32(lower));
    let above = sample_slice(uv, i32(min(lower + 1.0, top)));
    return below + (above - below) * weight;
}

// lookup::lookup: S(s, t, r), clamped or scaled above a_max. One sample_layer, at the layer or
// the top: the CPU's two branches as a select, so only one layer pair is fetched.
fn lookup(uv: vec2<f32>, r: f32) -> vec3<f32> {
    let a_max = params.material.x;
    let top = params.material.y - 1.0;
    let layer = r / a_max * top;
    let value = sample_layer(uv, min(layer, top));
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
    let technique = TECHNIQUE;
    if (technique == 3u) {
        return lookup(uv, r) * incident;
    } else if (technique == 1u) {
        let intensity = dot(incident, LUMINANCE);
        if (intensity <= 0.0) {
            return vec3<f32>(0.0);
        }
        return lookup(uv, r * intensity) * (incident / intensity);
    } else if (technique == 0u) {
        return sample_layer(uv, top) / a_max * r * incident;
    }
    // The angular technique: the layer of the light's elevation, at least 1 (as the CPU's
    // branch below layer 1 does), divided by it.
    let layer = max(top * min(cos_light, 1.0), 1.0);
    let texture = sample_layer(uv, layer) * (top / (a_max * layer));
    return texture * r * incident;
}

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
        hit.uv = vec2<f32>((longitude / (2.0 * PI) + 0.5) * repeat, colatitude / PI * repeat * 0.5);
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

// render::cpu::radiance_along.
fn radiance_along(film: vec2<f32>) -> vec3<f32> {
    let offset = (film - vec2<f32>(params.right.w, params.up.w)) * params.forward.w;
    let across = params.right.xyz * offset.x - params.up.xyz * offset.y;
    var origin = params.eye.xyz;
    var direction = params.forward.xyz;
    if (params.eye.w > 0.5) {
        direction = normalize(params.forward.xyz + across);
    } else {
        origin = params.eye.xyz + across;
    }
    let hit = intersect(origin, direction);
    if (!hit.found) {
        return params.background.rgb;
    }
    let view = to_local(hit, -direction);
    var radiance = vec3<f32>(0.0);
    for (var i = 0u; i < LIGHTS; i = i + 1u) {
        let light = params.lights[i];
        var toward = vec3<f32>(0.0);
        var incident = light.colour.rgb;
        if (light.kind.x < 0.5) {
            if (dot(light.vector.xyz, light.vector.xyz) > 0.0) {
                toward = normalize(light.vector.xyz);
            }
        } else {
            let to_light = light.vector.xyz - hit.position;
            let distance_squared = max(dot(to_light, to_light), 1e-8);
            toward = to_light / sqrt(distance_squared);
            incident = light.colour.rgb / distance_squared;
        }
        radiance = radiance + shade(hit.uv, view, to_local(hit, toward), incident);
    }
    return radiance;
}

// render::tone_map::ToneMapping::apply: exposure, then the filmic curve (Narkowicz 2015) or a
// clip at 1. NaN reads 0 and infinity 1, as on the CPU.
fn tone_map(linear: f32) -> f32 {
    let exposed = linear * params.display.x;
    let x = select(0.0, exposed, exposed > 0.0);
    if (params.display.y > 0.5) {
        return min(x, 1.0);
    }
    let filmic = clamp((x * (2.51 * x + 0.03)) / (x * (2.43 * x + 0.59) + 0.14), 0.0, 1.0);
    return select(filmic, 1.0, x > 3.4e38);
}

// capture::srgb::linear_to_srgb.
fn encode_srgb(value: f32) -> f32 {
    let linear = clamp(value, 0.0, 1.0);
    return select(1.055 * pow(linear, 1.0 / 2.4) - 0.055, linear * 12.92, linear <= 0.0031308);
}

fn output(radiance: vec3<f32>) -> vec4<f32> {
    if (OUTPUT == 0u) {
        return vec4<f32>(radiance, 1.0);
    }
    let display = vec3<f32>(tone_map(radiance.r), tone_map(radiance.g), tone_map(radiance.b));
    if (OUTPUT == 1u) {
        return vec4<f32>(display, 1.0);
    }
    return vec4<f32>(encode_srgb(display.r), encode_srgb(display.g), encode_srgb(display.b), 1.0);
}

@fragment
fn fragment_main(@builtin(position) position: vec4<f32>) -> @location(0) vec4<f32> {
    let pixel = floor(position.xy - params.display.zw);
    if (MIPMAPS == 1u) {
        lod = footprint_lod(pixel + vec2<f32>(0.5));
    }
    var sum = vec3<f32>(0.0);
    for (var i = 0u; i < SAMPLES; i = i + 1u) {
        sum = sum + radiance_along(pixel + params.offsets[i].xy);
    }
    return output(sum / f32(SAMPLES));
}
