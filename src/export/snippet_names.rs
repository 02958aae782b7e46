//! The shader snippets' names as an engine needs them: every global of the snippet prefixed,
//! the full map's `shading_map_` and `SHADING_MAP_`, the compressed map's `compressed_map_` and
//! `COMPRESSED_MAP_`, so both snippets and an engine's own shaders can live in one module, and
//! no comment naming a file of this repository. The BRDF
//! terms come from the very WGSL the preview renders with, whose names are short; they are
//! renamed here, identifier by identifier, in the comments as well (a small scanner, not a WGSL
//! parser: the files are ours and hold no strings, and naga's writer would drop the comments).

/// The BRDF files' globals and what the snippets call them.
const RENAMED: [(&str, &str); 7] = [
    ("PI", "SHADING_MAP_PI"),
    ("GGX_MIN_ROUGHNESS", "SHADING_MAP_GGX_MIN_ROUGHNESS"),
    ("lambert", "shading_map_lambert"),
    ("modified_phong", "shading_map_modified_phong"),
    ("blinn_phong", "shading_map_blinn_phong"),
    ("ggx", "shading_map_ggx"),
    ("schlick", "shading_map_schlick"),
];

/// The prefix of a snippet's globals.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Prefix {
    /// `shading_map_`, `SHADING_MAP_`: the full map's snippet.
    ShadingMap,
    /// `compressed_map_`, `COMPRESSED_MAP_`: the compressed map's.
    CompressedMap,
}

/// `source` (WGSL or GLSL, written with the `shading_map_` prefix) with its globals prefixed
/// as `prefix` says and the comments that name this repository's files or types dropped
/// (`brdf::Ggx::evaluate (Walter et al. 2007)` keeps its reference: `GGX (Walter et al. 2007)`).
pub fn for_engines(source: &str, prefix: Prefix) -> String {
    let mut lines = Vec::new();
    for line in source.lines() {
        let (code, comment) = match line.find("//") {
            Some(at) => (&line[..at], Some(&line[at + 2..])),
            None => (line, None),
        };
        // Comments name the functions too ("call shading_map_radiance_grad"): renamed alike.
        let comment = comment.map(|text| engine_comment(text).map(|text| renamed(&text, prefix)));
        match comment {
            // A comment line about this repository alone goes.
            Some(None) if code.trim().is_empty() => continue,
            Some(Some(text)) => lines.push(format!("{}//{text}", renamed(code, prefix))),
            _ => lines.push(renamed(code, prefix)),
        }
    }
    let mut text = lines.join("\n");
    text.push('\n');
    text
}

/// A comment as an engine reads it: `None` where it only says where the code lives here.
fn engine_comment(comment: &str) -> Option<String> {
    if [".rs", ".wgsl", "shader.rs", "mod.rs"]
        .iter()
        .any(|file| comment.contains(file))
    {
        return None;
    }
    // "brdf::ModifiedPhong::evaluate (Lafortune and Willems 1994):" keeps the reference.
    let text = match comment.trim_start().strip_prefix("brdf::") {
        Some(rest) => match rest.find("::evaluate") {
            Some(at) => {
                let model = match &rest[..at] {
                    "Ggx" => "GGX",
                    "ModifiedPhong" => "Modified Phong",
                    "BlinnPhong" => "Blinn-Phong",
                    other => other,
                };
                format!(" {model}{}", &rest[at + "::evaluate".len()..])
            }
            None => comment.to_string(),
        },
        None => comment.to_string(),
    };
    Some(text)
}

/// `code` with every identifier of [`RENAMED`] replaced, and every prefixed one given
/// `prefix`.
fn renamed(code: &str, prefix: Prefix) -> String {
    let mut out = String::with_capacity(code.len() + 16);
    let mut word = String::new();
    let flush = |word: &mut String, out: &mut String| {
        let name = RENAMED
            .iter()
            .find(|(short, _)| short == word)
            .map_or(word.as_str(), |(_, long)| long);
        match (
            prefix,
            name.strip_prefix("shading_map_"),
            name.strip_prefix("SHADING_MAP_"),
        ) {
            (Prefix::CompressedMap, Some(rest), _) => {
                out.push_str("compressed_map_");
                out.push_str(rest);
            }
            (Prefix::CompressedMap, _, Some(rest)) => {
                out.push_str("COMPRESSED_MAP_");
                out.push_str(rest);
            }
            _ => out.push_str(name),
        }
        word.clear();
    };
    for c in code.chars() {
        if c.is_ascii_alphanumeric() || c == '_' {
            word.push(c);
        } else {
            flush(&mut word, &mut out);
            out.push(c);
        }
    }
    flush(&mut word, &mut out);
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn globals_are_prefixed_and_comments_name_no_file_of_ours() {
        let source = "// Part of the preview shader (render/gpu/preview.wgsl):\n\
                      // brdf::Ggx::evaluate (Walter et al. 2007).\n\
                      fn ggx(v: f32) -> f32 {\n    // why: the lobe.\n    \
                      return max(v, GGX_MIN_ROUGHNESS) / PI + schlick(v, v) + ggx_like;\n}";
        let engine = for_engines(source, Prefix::ShadingMap);
        assert_eq!(
            engine,
            "// GGX (Walter et al. 2007).\nfn shading_map_ggx(v: f32) -> f32 {\n    // why: the \
             lobe.\n    return max(v, SHADING_MAP_GGX_MIN_ROUGHNESS) / SHADING_MAP_PI + \
             shading_map_schlick(v, v) + ggx_like;\n}\n"
        );
        let compressed = for_engines(
            "let k = shading_map_parameter(PI, SHADING_MAP_A_MAX);",
            Prefix::CompressedMap,
        );
        assert_eq!(
            compressed,
            "let k = compressed_map_parameter(COMPRESSED_MAP_PI, COMPRESSED_MAP_A_MAX);\n"
        );
    }
}
