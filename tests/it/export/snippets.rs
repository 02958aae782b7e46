//! The shader snippets through Dawn's Tint, which enforces WGSL's uniformity analysis (naga,
//! which the other snippet tests use, does not): each snippet is called as an engine would,
//! from uniform control flow and from inside a branch on a fragment input, and a call that
//! breaks uniformity must be refused, so the check is known to bite. Tint runs in Node through
//! the npm package `webgpu` (`npm ci --prefix tests/tint`, which `.ci/run` does).

use std::path::{Path, PathBuf};
use std::process::Command;

use shadingmap::export::snippet::{shader_snippet, ShaderLanguage, SnippetSource};
use shadingmap::{CompressionModel, Precision};

/// The Tint checker, or why it cannot run (a skip here, a failure in CI).
fn tint() -> Result<PathBuf, String> {
    let folder = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/tint");
    if !folder.join("node_modules/webgpu").is_dir() {
        return Err(format!(
            "Dawn's Tint is not installed: npm ci --prefix {}",
            folder.display()
        ));
    }
    match Command::new("node").arg("--version").output() {
        Ok(output) if output.status.success() => Ok(folder.join("check.mjs")),
        _ => Err("node is not installed".into()),
    }
}

/// Tint's verdict on each source: `Ok` where it takes it, else its messages.
fn tint_verdicts(checker: &Path, sources: &[(String, String)]) -> Vec<Result<(), String>> {
    let folder = tempfile::tempdir().unwrap();
    sources
        .iter()
        .enumerate()
        .map(|(index, (what, source))| {
            let file = folder.path().join(format!("snippet-{index}.wgsl"));
            std::fs::write(&file, source).unwrap();
            let output = Command::new("node")
                .arg(checker)
                .arg(&file)
                .output()
                .unwrap();
            let said = String::from_utf8_lossy(&output.stdout).into_owned();
            match output.status.code() {
                Some(0) => Ok(()),
                Some(1) => Err(format!("{what}: {said}")),
                code => panic!("the Tint checker failed to run ({code:?}): {said}"),
            }
        })
        .collect()
}

/// A fragment shader around `snippet`: the plain call in uniform control flow, the `_grad` one
/// inside a branch on the light (a fragment input, so non-uniform); `misuse` calls the plain
/// one inside the branch as well, which needs uniform control flow for its derivatives.
fn in_a_fragment_shader(snippet: &str, misuse: bool) -> String {
    let prefix = super::snippet_prefix(snippet);
    let inside = if misuse {
        format!("{prefix}_radiance(uv, view, light, vec3<f32>(1.0))")
    } else {
        format!("{prefix}_radiance_grad(uv, uv_dx, uv_dy, view, light, vec3<f32>(1.0))")
    };
    format!(
        "{snippet}\n@fragment\nfn main(@location(0) uv: vec2<f32>, @location(1) toward: \
         vec3<f32>) -> @location(0) vec4<f32> {{\n    let view = vec3<f32>(0.0, 0.0, 1.0);\n    \
         let light = normalize(toward);\n    let uv_dx = dpdx(uv);\n    let uv_dy = dpdy(uv);\n    \
         var color = {prefix}_radiance(uv, view, light, vec3<f32>(1.0));\n    if (light.z > \
         0.5) {{\n        color = color + {inside};\n    }}\n    return vec4<f32>(color, 1.0);\n}}\n"
    )
}

#[test]
fn the_wgsl_snippets_pass_tint_with_uniformity_enforced() {
    let checker = match tint() {
        Ok(checker) => checker,
        Err(why) if std::env::var_os("SHADINGMAP_CI").is_some() => panic!("{why}"),
        Err(why) => {
            eprintln!("skipped: {why}");
            return;
        }
    };
    let map = super::small_map(4, 4);
    let mut snippets = Vec::new();
    for brdf in [
        "lambert",
        "phong:exponent=60",
        "blinn:exponent=12",
        "ggx:roughness=0.3",
    ] {
        let brdf: shadingmap::BrdfModel = brdf.parse().unwrap();
        let wgsl = shader_snippet(
            SnippetSource::Full(&map),
            &brdf,
            None,
            1.0,
            ShaderLanguage::Wgsl,
        );
        snippets.push((format!("the full map with {brdf}"), wgsl));
    }
    let brdf: shadingmap::BrdfModel = "phong:exponent=20".parse().unwrap();
    for (model, precision) in [
        (CompressionModel::Power, Precision::U8),
        (CompressionModel::Quadratic, Precision::F16),
        (CompressionModel::Pca { components: 3 }, Precision::F32),
    ] {
        let compressed = crate::common::compress_one(&map, model, precision).unwrap();
        let source = SnippetSource::Compressed(&compressed);
        let wgsl = shader_snippet(source, &brdf, None, 1.0, ShaderLanguage::Wgsl);
        snippets.push((format!("{model} at {precision}"), wgsl));
    }
    // Every global prefixed, no file of this repository named.
    for (what, wgsl) in &snippets {
        for word in [
            "const PI",
            "fn ggx",
            "fn lambert",
            ".rs",
            "preview.wgsl",
            "var compressed:",
        ] {
            assert!(!wgsl.contains(word), "{what} holds {word:?}:\n{wgsl}");
        }
    }
    // The full map's snippet and a compressed one in one module, as an engine that ships both
    // would have them (their bindings renumbered): no name meets another.
    let compressed = snippets[4].1.replace(
        "@binding(0) var compressed_map_parameters",
        "@binding(2) var compressed_map_parameters",
    );
    let together = format!(
        "{}\n{compressed}\n@fragment\nfn main(@location(0) uv: vec2<f32>) -> @location(0) \
         vec4<f32> {{\n    let light = vec3<f32>(0.0, 0.6, 0.8);\n    let view = vec3<f32>(0.0, \
         0.0, 1.0);\n    return vec4<f32>(shading_map_radiance(uv, view, light, vec3<f32>(1.0)) \
         + compressed_map_radiance(uv, view, light, vec3<f32>(1.0)), 1.0);\n}}\n",
        snippets[0].1
    );
    tint_verdicts(
        &checker,
        &[("both snippets in one module".into(), together)],
    )
    .remove(0)
    .unwrap();
    let sources: Vec<(String, String)> = snippets
        .iter()
        .map(|(what, wgsl)| (what.clone(), in_a_fragment_shader(wgsl, false)))
        .collect();
    for verdict in tint_verdicts(&checker, &sources) {
        verdict.unwrap();
    }
    // The check bites: derivatives in a branch on a fragment input are refused.
    let (what, wgsl) = &snippets[0];
    let misused = tint_verdicts(
        &checker,
        &[(what.clone(), in_a_fragment_shader(wgsl, true))],
    );
    let refusal = misused[0].as_ref().unwrap_err();
    assert!(refusal.contains("uniform control flow"), "{refusal}");
}
