//! The shading-map EXR file: written and read back exactly, and refused when broken.

use crate::common;

use shadingmap::pipeline::BuildOptions;
use shadingmap::shading_map::{read_shading_map, write_shading_map, SamplePrecision};
use shadingmap::ShadingMap;

fn sample_map() -> ShadingMap {
    let options = BuildOptions {
        size: Some(61),
        slices: shadingmap::SliceCount::Fixed(6),
        ..BuildOptions::default()
    };
    common::one_map(&common::bundled_sample(), &options, &|_| {})
        .unwrap()
        .0
}

#[test]
fn a_float_file_round_trips_bit_for_bit() {
    let map = sample_map();
    let folder = tempfile::tempdir().unwrap();
    let path = folder.path().join("map.exr");
    write_shading_map(&path, &map, SamplePrecision::Float).unwrap();
    let back = read_shading_map(&path)
        .unwrap()
        .into_one("one map")
        .unwrap();
    assert_eq!(back, map);
}

#[test]
fn a_half_file_round_trips_exactly_once_quantized() {
    let map = sample_map();
    let folder = tempfile::tempdir().unwrap();
    let first = folder.path().join("first.exr");
    write_shading_map(&first, &map, SamplePrecision::Half).unwrap();
    let quantized = read_shading_map(&first)
        .unwrap()
        .into_one("one map")
        .unwrap();
    assert_eq!(quantized.metadata, map.metadata);
    for (a, b) in quantized.slices.iter().zip(&map.slices) {
        for (p, q) in a.pixels.iter().zip(&b.pixels) {
            // Half floats keep 11 significant bits.
            assert!((*p - *q).abs().max_element() <= q.abs().max_element() / 1024.0 + 1e-7);
        }
    }
    let second = folder.path().join("second.exr");
    write_shading_map(&second, &quantized, SamplePrecision::Half).unwrap();
    assert_eq!(
        read_shading_map(&second)
            .unwrap()
            .into_one("one map")
            .unwrap(),
        quantized
    );
}

#[test]
fn files_that_are_not_shading_maps_are_refused_with_a_reason() {
    let folder = tempfile::tempdir().unwrap();
    let garbage = folder.path().join("garbage.exr");
    std::fs::write(&garbage, b"not an exr at all").unwrap();
    let message = read_shading_map(&garbage).unwrap_err().to_string();
    assert!(message.contains("expected a shading-map EXR"), "{message}");

    // A plain RGB EXR has no metadata.
    let plain = folder.path().join("plain.exr");
    let map = sample_map();
    shadingmap::io::exr_image::write_exr_rgb(&plain, &map.slices[3]).unwrap();
    let message = read_shading_map(&plain).unwrap_err().to_string();
    assert!(message.contains("no shadingmap metadata"), "{message}");

    let missing = folder.path().join("missing.exr");
    assert!(read_shading_map(&missing).is_err());
}

#[test]
fn values_beyond_the_half_range_are_kept_by_writing_floats() {
    let mut map = sample_map();
    map.slices[5].pixels[7] = glam::Vec3::splat(1e5);
    let folder = tempfile::tempdir().unwrap();
    let path = folder.path().join("hdr.exr");
    write_shading_map(&path, &map, SamplePrecision::Half).unwrap();
    assert_eq!(
        read_shading_map(&path)
            .unwrap()
            .into_one("one map")
            .unwrap(),
        map
    );
}

/// OpenEXR's own library (its command-line tools, `apt install openexr`) decodes the ZIP blocks
/// this tool deflates itself (`src/io/exr_zip.rs`) to the samples we read back: each part is
/// split out by `exrmultipart` (`exrmaketiled -p` read part 0 whatever it was given, here) and
/// rewritten uncompressed by `exrmaketiled`, which decodes every block. Half and float files,
/// 61x61 (the last block holds 13 lines). Skipped without the tools; CI (`SHADINGMAP_CI`)
/// installs them and fails without them.
#[test]
fn openexrs_own_library_decodes_the_files_to_the_same_samples() {
    use exr::prelude::*;
    if std::process::Command::new("exrmaketiled").output().is_err() {
        let message = "OpenEXR's tools are not installed (apt install openexr)";
        assert!(std::env::var_os("SHADINGMAP_CI").is_none(), "{message}");
        eprintln!("SKIPPED: {message}");
        return;
    }
    let mut bright = sample_map();
    bright.slices[2].pixels[7] = glam::Vec3::new(1e5, 0.5, 0.0);
    let folder = tempfile::tempdir().unwrap();
    for (name, map, float) in [("half", sample_map(), false), ("float", bright, true)] {
        let path = folder.path().join(format!("{name}.exr"));
        write_shading_map(&path, &map, SamplePrecision::Half).unwrap();
        let ours = read_shading_map(&path)
            .unwrap()
            .into_one("one map")
            .unwrap();
        let run = |command: &mut std::process::Command| {
            let output = command.output().unwrap();
            assert!(output.status.success(), "{command:?}: {output:?}");
        };
        run(std::process::Command::new("exrmultipart")
            .arg("-separate")
            .arg("-i")
            .arg(&path)
            .arg("-o")
            .arg(folder.path().join(name)));
        for (index, slice) in ours.slices.iter().enumerate() {
            let part = folder.path().join(format!("{name}.{}.exr", index + 1));
            let plain = folder.path().join(format!("{name}-plain-{index}.exr"));
            run(std::process::Command::new("exrmaketiled")
                .arg(&part)
                .arg(&plain)
                .args(["-z", "none"]));
            let decoded = read()
                .no_deep_data()
                .largest_resolution_level()
                .all_channels()
                .first_valid_layer()
                .all_attributes()
                .from_file(&plain)
                .unwrap();
            let channels = &decoded.layer_data.channel_data.list;
            let names: Vec<String> = channels.iter().map(|c| c.name.to_string()).collect();
            assert_eq!(names, ["B", "G", "R"]);
            for (component, channel) in [2, 1, 0].into_iter().zip(channels) {
                let samples: Vec<f32> = match (&channel.sample_data, float) {
                    (FlatSamples::F16(values), false) => {
                        values.iter().map(|v| v.to_f32()).collect()
                    }
                    (FlatSamples::F32(values), true) => values.clone(),
                    (other, _) => panic!("{name}: unexpected samples {other:?}"),
                };
                let expected: Vec<f32> = slice.pixels.iter().map(|p| p[component]).collect();
                assert_eq!(
                    samples, expected,
                    "{name} slice {index} channel {component}"
                );
            }
        }
    }
}
