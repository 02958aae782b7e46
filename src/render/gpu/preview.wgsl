// The shading-map preview (paper section 4.1): per pixel, a ray from the same camera as the CPU
// reference renderer hits the sphere or the plane; r = rho * f_r * cos(theta_i) picks the layer
// of the shading map, a 2D texture array sampled bilinearly in (s, t) and blended between two
// layers in the shader, so the r axis is never filtered across. Every function mirrors the Rust
// one named in its comment, term by term. This file holds the uniforms, the bindings, the
// override constants and the entry points; the other stages' WGSL sits beside their Rust twins
// and is joined to this file by shader.rs (the list is there).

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
    // x: above a_max, 0 clamp, 1 scale; y: sectors of light azimuth K (1 but for maps per
    // sector); z: the first sector's centre, degrees; w: the capture's gains by light azimuth
    // (0: none). (The technique, BRDF model, scene, samples and light count are override
    // constants: pipelines.rs.)
    above_max: vec4<f32>,
    brdf: vec4<f32>,       // the model's parameters, in BrdfModel::parameters() order
    background: vec4<f32>,
    lights: array<Light, 4>,
    offsets: array<vec4<f32>, 64>, // xy: sample positions inside the pixel
    // x: parameter layers L of a compressed map (sectors x parameters per channel; the
    // material kind is MATERIAL_KIND); y: parameters per channel; z, w: width and height in
    // texels.
    compressed: vec4<f32>,
    // For display output: x: the exposure's factor 2^stops, y: the tone curve (0 filmic,
    // 1 clamp); zw: where the preview's pixel (0, 0) lies in the target (a viewport's origin).
    display: vec4<f32>,
    // The gains by light azimuth (above_max.w of them), four to a vec4: see lookup.wgsl.
    azimuth_gains: array<vec4<f32>, 6>,
}

// The mip level of the current pixel's footprint (0 without mipmaps).
var<private> lod: f32 = 0.0;

@group(0) @binding(0) var<uniform> params: Params;
@group(0) @binding(1) var slices: texture_2d_array<f32>;
@group(0) @binding(2) var slice_sampler: sampler;
@group(0) @binding(3) var parameters: texture_2d_array<f32>;
// A compressed map's decoding table, sized by its material (not by the uniforms), texel i at
// (i % width, i / width): L per-layer scales (value = stored * scale + offset; f16 layers:
// the plane's power-of-two scale; u8 layers, read as code / 255: 255 times the plane's scale;
// f32: 1), then L offsets, then the PCA basis curves, sector-major then component-major, N
// samples each, packed four to a texel.
@group(0) @binding(4) var decoding: texture_2d<f32>;

// The material's kind, fixed per pipeline so each pipeline holds only its own decoder:
// 0 a full map in `slices`, 1 k r^K, 2 a + b r + c r^2, 3 PCA weights, in `parameters`.
override MATERIAL_KIND: u32 = 0u;
// 1: maps per sector of light azimuth (above_max.y of them), sector after sector in `slices` or
// `parameters`; 0: the paper's one map, which reads no azimuth.
override SECTORED: u32 = 0u;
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
