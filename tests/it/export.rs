//! Export, read back by readers we did not write: KTX2 files through the `ktx2` crate's
//! `Reader` (header, level sizes, data format descriptor, key/value data and texel values).

use crate::common;

mod snippets;

use glam::Vec3;
use half::f16;
use ktx2::{ColorModel, Format, Reader, TransferFunction};
use shadingmap::capture::{CapturedImage, LightDirection};
use shadingmap::color::srgb_to_linear;
use shadingmap::export::mip_chain::level_count;
use shadingmap::export::{map_texture, parameter_texture, MapEncoding, Supercompression};
use shadingmap::{linearize, CompressionModel, Precision, ShadingMap};

pub(super) fn small_map(width: u32, height: u32) -> ShadingMap {
    let images: Vec<CapturedImage> = [(0.1, 15.0), (0.4, 40.0), (0.7, 65.0), (0.9, 88.0)]
        .iter()
        .enumerate()
        .map(|(shift, &(level, elevation_deg))| {
            let mut image = common::patterned_image(width, height, level);
            let texels = image.pixels.len();
            image.pixels.rotate_left(shift * 3 % texels);
            CapturedImage {
                path: "x.png".into(),
                light: LightDirection {
                    elevation_deg,
                    azimuth_deg: 0.0,
                },
                image,
            }
        })
        .collect();
    linearize(&images, 6).unwrap().map
}

fn half_at(bytes: &[u8], index: usize) -> f32 {
    f16::from_le_bytes([bytes[index * 2], bytes[index * 2 + 1]]).to_f32()
}

fn record(reader: &Reader<&[u8]>) -> serde_json::Value {
    let (_, value) = reader
        .key_value_data()
        .find(|(key, _)| *key == "shadingmap")
        .expect("the shadingmap entry");
    serde_json::from_slice(&value[..value.len() - 1]).unwrap()
}

#[test]
fn the_map_is_a_texture_array_with_a_mip_chain_per_slice() {
    for (width, height) in [(8, 4), (5, 3), (1, 1)] {
        let map = small_map(width, height);
        let bytes = map_texture(&map, MapEncoding::HalfFloat)
            .unwrap()
            .encode(Supercompression::None)
            .unwrap();
        let reader = Reader::new(bytes.as_slice()).unwrap();
        let header = reader.header();
        assert_eq!(header.format, Some(Format::R16G16B16A16_SFLOAT));
        assert_eq!((header.pixel_width, header.pixel_height), (width, height));
        assert_eq!(header.layer_count, 6);
        assert_eq!(header.face_count, 1);
        assert_eq!(header.level_count, level_count(width, height));
        assert_eq!(reader.color_model(), Some(ColorModel::RGBSDA));
        assert_eq!(reader.transfer_function(), Some(TransferFunction::Linear));
        let keys: Vec<(&str, Vec<u8>)> = reader
            .key_value_data()
            .map(|(k, v)| (k, v.to_vec()))
            .collect();
        assert!(
            keys.contains(&("KTXorientation", b"rd\0".to_vec())),
            "{keys:?}"
        );
        assert!(reader.writer().unwrap().starts_with("shadingmap"));
        let record = record(&reader);
        assert_eq!(record["slice_count"], 6);
        assert_eq!(record["a_max"].as_f64().unwrap(), map.metadata.a_max);

        let levels: Vec<_> = reader.levels().collect();
        for (level, data) in levels.iter().enumerate() {
            let (w, h) = ((width >> level).max(1), (height >> level).max(1));
            assert_eq!(data.data.len(), (w * h * 6 * 8) as usize, "level {level}");
            assert_eq!(data.uncompressed_byte_length, data.data.len() as u64);
        }
        // Level 0, layer k, is slice k; alpha is 1.
        let texels = (width * height) as usize;
        for (slice, image) in map.slices.iter().enumerate() {
            for (texel, pixel) in image.pixels.iter().enumerate() {
                let base = (slice * texels + texel) * 4;
                for channel in 0..3 {
                    let stored = half_at(levels[0].data, base + channel);
                    assert_eq!(stored, f16::from_f32(pixel[channel]).to_f32());
                }
                assert_eq!(half_at(levels[0].data, base + 3), 1.0);
            }
        }
        // Level 1 of an even map is the 2x2 average of level 0, slice by slice.
        if (width, height) == (8, 4) {
            let slice = 5;
            let level1 = (slice * 4 * 2) * 4;
            let expected = (map.slices[slice].pixels[0]
                + map.slices[slice].pixels[1]
                + map.slices[slice].pixels[8]
                + map.slices[slice].pixels[9])
                / 4.0;
            assert!((half_at(levels[1].data, level1) - expected.x).abs() < 2e-3);
        }
    }
}

#[test]
fn an_srgb_map_decodes_to_the_radiance_it_was_made_of() {
    let mut map = small_map(4, 4);
    // An HDR texel: RGBA8 divides by the largest value instead of clipping it.
    map.slices[5].pixels[2] = Vec3::new(3.0, 0.5, 0.1);
    let bytes = map_texture(&map, MapEncoding::Srgb8)
        .unwrap()
        .encode(Supercompression::None)
        .unwrap();
    let reader = Reader::new(bytes.as_slice()).unwrap();
    assert_eq!(reader.header().format, Some(Format::R8G8B8A8_SRGB));
    assert_eq!(reader.transfer_function(), Some(TransferFunction::SRGB));
    let scale = record(&reader)["radiance_scale"].as_f64().unwrap() as f32;
    assert_eq!(scale, 3.0);
    let level0 = reader.levels().next().unwrap().data;
    let texel = (5 * 16 + 2) * 4;
    let decoded = srgb_to_linear(level0[texel] as f32 / 255.0) * scale;
    assert!((decoded - 3.0).abs() < 1e-3, "{decoded}");
    let decoded = srgb_to_linear(level0[texel + 1] as f32 / 255.0) * scale;
    assert!((decoded - 0.5).abs() < 0.02, "{decoded}");
}

#[test]
fn parameters_are_stored_in_their_precision_with_their_scales() {
    let map = small_map(6, 5);
    for (model, precision, format) in [
        (
            CompressionModel::Power,
            Precision::U8,
            Format::R8G8B8A8_UNORM,
        ),
        (
            CompressionModel::Pca { components: 2 },
            Precision::F16,
            Format::R16G16B16A16_SFLOAT,
        ),
        (
            CompressionModel::Quadratic,
            Precision::F32,
            Format::R32G32B32A32_SFLOAT,
        ),
    ] {
        let compressed = common::compress_one(&map, model, precision).unwrap();
        let bytes = parameter_texture(&compressed)
            .encode(Supercompression::None)
            .unwrap();
        let reader = Reader::new(bytes.as_slice()).unwrap();
        let header = reader.header();
        assert_eq!(header.format, Some(format));
        assert_eq!(header.layer_count as usize, model.parameters_per_channel());
        assert_eq!(header.level_count, 1);
        let record = record(&reader);
        let scales = record["plane_scales"].as_array().unwrap();
        let data = reader.levels().next().unwrap().data;
        let texels = 30;
        for parameter in 0..model.parameters_per_channel() {
            for channel in 0..3 {
                let plane = parameter * 3 + channel;
                let (offset, scale) = (
                    scales[plane]["offset"].as_f64().unwrap() as f32,
                    scales[plane]["scale"].as_f64().unwrap() as f32,
                );
                for texel in [0, 7, 29] {
                    let index = (parameter * texels + texel) * 4 + channel;
                    let stored = match precision {
                        Precision::U8 => data[index] as f32,
                        Precision::F16 => half_at(data, index),
                        Precision::F32 => {
                            f32::from_le_bytes(data[index * 4..index * 4 + 4].try_into().unwrap())
                        }
                    };
                    let expected = compressed.planes[plane][texel];
                    let decoded = offset + scale * stored;
                    assert!(
                        (decoded - expected).abs() <= 1e-4 * expected.abs().max(1.0),
                        "{model} {precision} plane {plane}: {decoded} vs {expected}"
                    );
                }
            }
        }
        if let CompressionModel::Pca { components } = model {
            assert_eq!(record["basis"].as_array().unwrap().len(), components);
        }
    }
}

#[test]
fn the_export_folder_holds_every_format_each_read_by_its_own_reader() {
    let folder = tempfile::tempdir().unwrap();
    let material = folder.path().join("material");
    let export = folder.path().join("export");
    let text = |p: &std::path::Path| p.to_str().unwrap().to_owned();
    let (success, _, stderr) = common::shadingmap(&[
        "build",
        &text(&common::bundled_sample()),
        "-o",
        &text(&material),
        "--size",
        "40",
        "--slices",
        "5",
    ]);
    assert!(success, "{stderr}");
    let map_path = material.join("shading_map.exr");
    let (success, stdout, stderr) = common::shadingmap(&[
        "export",
        &text(&map_path),
        "-o",
        &text(&export),
        "--model",
        "pca:2",
        "--precision",
        "u8",
    ]);
    assert!(success, "{stderr}");
    assert!(stdout.contains("shading_map.ktx2"), "{stdout}");
    let manifest: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(export.join("material.json")).unwrap())
            .unwrap();
    let files = manifest["files"].as_array().unwrap();
    // Two KTX2, one EXR, five slice PNGs, two parameter PNGs and four shader snippets (WGSL and
    // GLSL, for the full map and for the compressed one).
    assert_eq!(files.len(), 2 + 1 + 5 + 2 + 4, "{files:?}");
    let wgsl = std::fs::read_to_string(export.join("shading_map.wgsl")).unwrap();
    assert!(wgsl.contains("fn shading_map_radiance"));
    for file in files {
        let path = export.join(file["file"].as_str().unwrap());
        assert_eq!(
            std::fs::metadata(&path).unwrap().len(),
            file["bytes"].as_u64().unwrap()
        );
    }
    let map = shadingmap::read_shading_map(&map_path)
        .unwrap()
        .into_one("one map")
        .unwrap();

    let bytes = std::fs::read(export.join("shading_map.ktx2")).unwrap();
    let reader = Reader::new(bytes.as_slice()).unwrap();
    assert_eq!(reader.header().layer_count, 5);
    assert_eq!(reader.header().level_count, level_count(40, 40));
    let bytes = std::fs::read(export.join("compressed.ktx2")).unwrap();
    let reader = Reader::new(bytes.as_slice()).unwrap();
    assert_eq!(reader.header().format, Some(Format::R8G8B8A8_UNORM));
    assert_eq!(reader.header().layer_count, 2);

    // The EXR: one part, channels LAYER.R/G/B, values as the map holds them.
    let exr_path = export.join("shading_map.exr");
    let meta = exr::meta::MetaData::read_from_file(&exr_path, false).unwrap();
    assert_eq!(meta.headers.len(), 1, "a single-part file");
    let names: Vec<String> = meta.headers[0]
        .channels
        .list
        .iter()
        .map(|c| c.name.to_string())
        .collect();
    for name in ["slice_00.R", "slice_04.B", "param_0.G", "param_1.B"] {
        assert!(names.contains(&name.to_string()), "{name} in {names:?}");
    }
    let image = exr::prelude::read_all_flat_layers_from_file(&exr_path).unwrap();
    let channel = image.layer_data[0]
        .channel_data
        .list
        .iter()
        .find(|c| c.name.to_string() == "slice_03.G")
        .unwrap();
    let samples: Vec<f32> = channel.sample_data.values_as_f32().collect();
    for texel in [0, 17, 1599] {
        assert_eq!(samples[texel], map.slices[3].pixels[texel].y);
    }
    // The map came from a half-float file: its slices are stored as halves, losing nothing.
    assert!(matches!(
        channel.sample_data,
        exr::prelude::FlatSamples::F16(_)
    ));

    // PNGs: 16 bits, the map's size, decoded by the image crate.
    let slice = image::open(export.join("slices/slice_04.png")).unwrap();
    assert_eq!((slice.width(), slice.height()), (40, 40));
    assert!(matches!(slice, image::DynamicImage::ImageRgb16(_)));
    let scale = manifest["png_slice_scale"].as_f64().unwrap() as f32;
    let code = slice.to_rgb16().get_pixel(5, 7)[1];
    let decoded = srgb_to_linear(code as f32 / 65535.0) * scale;
    assert!((decoded - map.slices[4].pixels[7 * 40 + 5].y).abs() < 1e-3);
    assert!(image::open(export.join("parameters/param_1.png")).is_ok());
    // The chunks say what the codes are: sRGB colour for slices, linear codes for parameters.
    let info_of = |file: &str| {
        let decoder = png::Decoder::new(std::io::BufReader::new(
            std::fs::File::open(export.join(file)).unwrap(),
        ));
        decoder.read_info().unwrap().info().clone()
    };
    let slice_info = info_of("slices/slice_04.png");
    assert!(slice_info.srgb.is_some(), "no sRGB chunk");
    let parameter_info = info_of("parameters/param_1.png");
    assert!(parameter_info.srgb.is_none());
    assert_eq!(
        parameter_info.gamma(),
        Some(png::ScaledFloat::new(1.0)),
        "no gAMA of 1.0"
    );
}

#[test]
fn an_export_replaces_only_its_own_folders_and_leaves_nothing_half_written() {
    let folder = tempfile::tempdir().unwrap();
    let foreign = folder.path().join("foreign");
    std::fs::create_dir(&foreign).unwrap();
    std::fs::write(foreign.join("notes.txt"), "mine").unwrap();
    let map_file = folder.path().join("map.exr");
    shadingmap::write_shading_map(
        &map_file,
        &small_map(6, 6),
        shadingmap::SamplePrecision::Half,
    )
    .unwrap();
    let text = |p: &std::path::Path| p.to_str().unwrap().to_owned();
    let (success, _, stderr) =
        common::shadingmap(&["export", &text(&map_file), "-o", &text(&foreign)]);
    assert!(!success);
    assert!(stderr.contains("material.json"), "{stderr}");
    assert_eq!(
        std::fs::read_to_string(foreign.join("notes.txt")).unwrap(),
        "mine"
    );
    // A bad format or depth changes nothing either.
    let target = folder.path().join("target");
    for arguments in [vec!["--format", "gltf"], vec!["--png-bits", "12"]] {
        let mut all = vec![
            "export".to_string(),
            text(&map_file),
            "-o".into(),
            text(&target),
        ];
        all.extend(arguments.iter().map(|a| a.to_string()));
        let all: Vec<&str> = all.iter().map(String::as_str).collect();
        let (success, _, stderr) = common::shadingmap(&all);
        assert!(!success, "{arguments:?}");
        assert!(
            stderr.contains("expected") || stderr.contains("invalid"),
            "{stderr}"
        );
        assert!(!target.exists());
    }
    // Exporting twice replaces the first export whole.
    for _ in 0..2 {
        let (success, _, stderr) = common::shadingmap(&[
            "export",
            &text(&map_file),
            "-o",
            &text(&target),
            "--format",
            "ktx2",
        ]);
        assert!(success, "{stderr}");
    }
    let entries = std::fs::read_dir(&target).unwrap().count();
    assert_eq!(entries, 2, "shading_map.ktx2 and material.json");
}

fn validate(module: &naga::Module) {
    naga::valid::Validator::new(
        naga::valid::ValidationFlags::all(),
        naga::valid::Capabilities::all(),
    )
    .validate(module)
    .unwrap();
}

/// The prefix of a snippet's globals: the full map's or the compressed map's.
pub(super) fn snippet_prefix(snippet: &str) -> &'static str {
    match snippet.contains("compressed_map_radiance(") {
        true => "compressed_map",
        false => "shading_map",
    }
}

/// Parses and validates a WGSL snippet inside a fragment entry point that calls it, as an
/// engine's shader would; `what` names it in a failure.
fn validate_wgsl_snippet(wgsl: &str, what: &str) {
    let prefix = snippet_prefix(wgsl);
    let source = format!(
        "{wgsl}\n@fragment\nfn main(@location(0) uv: vec2<f32>) -> @location(0) vec4<f32> {{\n    \
         return vec4<f32>({prefix}_radiance(uv, vec3<f32>(0.0, 0.0, 1.0), \
         normalize(vec3<f32>(0.3, 0.2, 0.9)), vec3<f32>(1.0)), 1.0);\n}}\n"
    );
    let module = naga::front::wgsl::parse_str(&source)
        .unwrap_or_else(|e| panic!("{what}: {}", e.emit_to_string(&source)));
    validate(&module);
}

/// The same for a GLSL snippet, in a GLSL 4.50 fragment shader.
fn validate_glsl_snippet(glsl: &str, what: &str) {
    let prefix = snippet_prefix(glsl);
    let source = format!(
        "#version 450\n{glsl}\nlayout(location = 0) in vec2 v_uv;\nlayout(location = 0) out \
         vec4 color;\nvoid main() {{\n    color = vec4({prefix}_radiance(v_uv, vec3(0.0, \
         0.0, 1.0), normalize(vec3(0.3, 0.2, 0.9)), vec3(1.0)), 1.0);\n}}\n"
    );
    let module = naga::front::glsl::Frontend::default()
        .parse(
            &naga::front::glsl::Options::from(naga::ShaderStage::Fragment),
            &source,
        )
        .unwrap_or_else(|e| panic!("{what}: {}", e.emit_to_string(&source)));
    validate(&module);
}

#[test]
fn the_shader_snippets_parse_and_validate_for_every_brdf() {
    use shadingmap::export::snippet::{shader_snippet, ShaderLanguage, SnippetSource};
    let map = small_map(4, 4);
    for brdf in [
        "lambert",
        "phong:exponent=60",
        "blinn:exponent=12",
        "ggx:roughness=0.3",
    ] {
        let brdf: shadingmap::BrdfModel = brdf.parse().unwrap();
        let source = SnippetSource::Full(&map);
        let wgsl = shader_snippet(source, &brdf, None, 1.0, ShaderLanguage::Wgsl);
        assert!(
            wgsl.contains(&format!("{:?}", map.metadata.a_max as f32)),
            "{wgsl}"
        );
        validate_wgsl_snippet(&wgsl, &brdf.to_string());
        let glsl = shader_snippet(source, &brdf, Some(0.5), 2.0, ShaderLanguage::Glsl);
        assert!(glsl.contains("SHADING_MAP_RHO = 0.5;"), "{glsl}");
        validate_glsl_snippet(&glsl, &brdf.to_string());
    }
    // The compressed snippets, for every model, at every precision's format.
    let brdf: shadingmap::BrdfModel = "phong:exponent=20".parse().unwrap();
    for (model, precision) in [
        (CompressionModel::Power, Precision::U8),
        (CompressionModel::PowerFree, Precision::F16),
        (CompressionModel::Quadratic, Precision::F32),
        (CompressionModel::Pca { components: 3 }, Precision::U8),
    ] {
        let compressed = common::compress_one(&map, model, precision).unwrap();
        let source = SnippetSource::Compressed(&compressed);
        let what = format!("{model} {precision}");
        let wgsl = shader_snippet(source, &brdf, None, 1.0, ShaderLanguage::Wgsl);
        validate_wgsl_snippet(&wgsl, &what);
        let glsl = shader_snippet(source, &brdf, None, 1.0, ShaderLanguage::Glsl);
        validate_glsl_snippet(&glsl, &what);
    }
}

#[test]
fn zstd_levels_decompress_to_the_uncompressed_levels() {
    let map = small_map(9, 6);
    let texture = map_texture(&map, MapEncoding::HalfFloat).unwrap();
    let plain = texture.encode(Supercompression::None).unwrap();
    let plain = Reader::new(plain.as_slice()).unwrap();
    for level in [1, 19, 22] {
        let bytes = texture.encode(Supercompression::Zstd { level }).unwrap();
        let reader = Reader::new(bytes.as_slice()).unwrap();
        assert_eq!(
            reader.header().supercompression_scheme,
            Some(ktx2::SupercompressionScheme::Zstandard)
        );
        for (packed, raw) in reader.levels().zip(plain.levels()) {
            assert_eq!(packed.uncompressed_byte_length, raw.data.len() as u64);
            let unpacked = zstd::bulk::decompress(packed.data, raw.data.len()).unwrap();
            assert_eq!(unpacked, raw.data, "zstd level {level}");
        }
    }
    assert!(texture
        .encode(Supercompression::Zstd { level: 23 })
        .is_err());
}

#[test]
fn block_compressed_maps_decode_within_the_error_the_export_reports() {
    use shadingmap::export::textures::{decode_map_layer, map_texture_error, radiance_scale_of};
    for (width, height) in [(16, 16), (5, 3), (1, 1)] {
        let mut map = small_map(width, height);
        // An HDR texel, and a black one.
        map.slices[5].pixels[0] = Vec3::new(40.0, 2.0, 0.5);
        let last = map.slices[2].pixels.len() - 1;
        map.slices[2].pixels[last] = Vec3::ZERO;
        for (encoding, format, worst) in [
            // The HDR texel of 40 shares a 4x4 block with texels of 0.1 to 1, whose steps it
            // makes coarse: on a 5x3 map that block is half the map.
            (MapEncoding::Bc6h, Format::BC6H_UFLOAT_BLOCK, 0.25),
            (MapEncoding::Bc7, Format::BC7_SRGB_BLOCK, 0.05),
            // Linear codes spread over 0..40 (the HDR texel): steps of 0.16 radiance.
            (MapEncoding::Linear8, Format::R8G8B8A8_UNORM, 0.2),
        ] {
            let texture = map_texture(&map, encoding).unwrap();
            let bytes = texture.encode(Supercompression::None).unwrap();
            let reader = Reader::new(bytes.as_slice()).unwrap();
            assert_eq!(reader.header().format, Some(format));
            let block = if format == Format::R8G8B8A8_UNORM {
                1
            } else {
                4
            };
            let texel_bytes = if block == 1 { 4 } else { 16 };
            for (level, data) in reader.levels().enumerate() {
                let (w, h) = ((width >> level).max(1), (height >> level).max(1));
                let expected = w.div_ceil(block) * h.div_ceil(block) * 6 * texel_bytes;
                assert_eq!(
                    data.data.len(),
                    expected as usize,
                    "{encoding:?} level {level}"
                );
            }
            // Decoded as a GPU samples it, the map comes back within the error reported.
            let reported = map_texture_error(&map, &texture, encoding);
            let scale = radiance_scale_of(&map, encoding);
            let mut sum = 0.0f64;
            let mut count = 0usize;
            for (layer, slice) in map.slices.iter().enumerate() {
                let decoded = decode_map_layer(&texture, encoding, scale, layer);
                for (a, b) in slice.pixels.iter().zip(&decoded.pixels) {
                    assert!(b.is_finite());
                    sum += (*a - *b).as_dvec3().length_squared();
                    count += 3;
                }
            }
            let rms = (sum / count as f64).sqrt() / map.metadata.a_max;
            assert!((rms - reported).abs() < 1e-9, "{rms} against {reported}");
            assert!(
                reported < worst,
                "{encoding:?} {width}x{height}: {reported}"
            );
        }
    }
}

#[test]
fn the_export_takes_a_material_folder() {
    let root = tempfile::tempdir().unwrap();
    let capture = root.path().join("capture");
    common::write_lp_capture(&capture, &common::ten_levels(), (24, 24));
    let material = root.path().join("material");
    let text = |p: &std::path::Path| p.to_str().unwrap().to_string();
    let (ok, _, stderr) = common::shadingmap(&[
        "build",
        &text(&capture),
        "-o",
        &text(&material),
        "--size",
        "16",
    ]);
    assert!(ok, "{stderr}");
    let (from_folder, from_file) = (root.path().join("a"), root.path().join("b"));
    for (input, output) in [
        (material.clone(), &from_folder),
        (material.join("shading_map.exr"), &from_file),
    ] {
        let (ok, stdout, stderr) = common::shadingmap(&[
            "export",
            &text(&input),
            "-o",
            &text(output),
            "--gpu-format",
            "bc6h",
        ]);
        assert!(ok, "{stderr}");
        assert!(stdout.contains("RMS error"), "{stdout}");
    }
    for file in ["shading_map.ktx2", "shading_map.exr", "shading_map.wgsl"] {
        assert_eq!(
            std::fs::read(from_folder.join(file)).unwrap(),
            std::fs::read(from_file.join(file)).unwrap(),
            "{file}"
        );
    }
    let (ok, _, stderr) = common::shadingmap(&[
        "export",
        &text(&capture),
        "-o",
        &text(&root.path().join("c")),
    ]);
    assert!(
        !ok && stderr.contains("holds no shading_map.exr"),
        "{stderr}"
    );
}
