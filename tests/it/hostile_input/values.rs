//! Hostile values: NaN and out-of-range numbers in options, images, maps and their metadata;
//! messages that fit their cause; captures that will build badly; a GPU of OpenGL only.

use super::*;

#[test]
fn renders_and_maps_stay_finite_or_are_refused_with_the_range() {
    let (root, _, map) = built_material();
    let render = root.path().join("r.exr");
    for (option, value, expected) in [
        ("--rho", "1e30", "expected a number from 1e-30 to 1e10"),
        (
            "--rho",
            "1e-300",
            "invalid rho 1e-300: expected a number from 1e-30 to 1e10",
        ),
        ("--rho", "-3", "invalid rho -3"),
        ("--light-intensity", "1e30", "expected 0 to 1e6"),
        ("--light", "directional:45,30,1e30", "expected 0 to 1e6"),
        ("--light", "point:1e30,0,0", "finite coordinates within 1e6"),
    ] {
        let outcome = shadingmap(&["render", text(&map), "-o", text(&render), option, value]);
        assert_refused(&outcome, expected);
    }
    // The largest accepted factors still render finite radiance.
    let outcome = shadingmap(&[
        "render",
        text(&map),
        "-o",
        text(&render),
        "--size",
        "8",
        "--rho",
        "1e6",
        "--light-intensity",
        "1e6",
    ]);
    assert_eq!(outcome.code, Some(0), "{}", outcome.stderr);
    let image = shadingmap::io::exr_image::read_exr_rgb(&render).unwrap();
    assert!(image.pixels.iter().all(|p| p.is_finite()));

    // A map whose metadata holds a tiny a_max is refused where it is read.
    let mut crafted = read_shading_map(&map).unwrap().into_one("one map").unwrap();
    crafted.metadata.a_max = 1e-30;
    let scale = 1e-30 / crafted.metadata.slice_radiances.last().unwrap();
    for radiance in &mut crafted.metadata.slice_radiances {
        *radiance *= scale;
    }
    let crafted_path = root.path().join("tiny.exr");
    write_shading_map(&crafted_path, &crafted, SamplePrecision::Float).unwrap();
    let outcome = shadingmap(&["render", text(&crafted_path), "-o", text(&render)]);
    assert_refused(&outcome, "a_max 1e-30");
}

#[test]
fn hdr_captures_near_the_float_limit_are_refused_and_the_brightest_accepted_round_trip() {
    for (level, accepted) in [(3e38f32, false), (5e8, true)] {
        let root = tempfile::tempdir().unwrap();
        let capture = root.path().join("capture");
        common::write_exr_capture(&capture, level);
        let output = root.path().join("out");
        let outcome = shadingmap(&["build", text(&capture), "-o", text(&output), "--size", "8"]);
        if !accepted {
            assert_refused(&outcome, "at most 1e9");
            continue;
        }
        assert_eq!(outcome.code, Some(0), "{}", outcome.stderr);
        let map = output.join("shading_map.exr");
        for precision in ["f32", "f16", "u8"] {
            let compressed = root.path().join(format!("c-{precision}.exr"));
            let outcome = shadingmap(&[
                "compress",
                text(&map),
                "-o",
                text(&compressed),
                "--precision",
                precision,
            ]);
            assert_eq!(outcome.code, Some(0), "{}", outcome.stderr);
            let read = shadingmap::compress::read_compressed_map(&compressed).unwrap();
            assert!(read.first().planes.iter().flatten().all(|v| v.is_finite()));
            let render = root.path().join(format!("r-{precision}.exr"));
            let outcome = shadingmap(&[
                "render",
                text(&compressed),
                "-o",
                text(&render),
                "--size",
                "8",
            ]);
            assert_eq!(outcome.code, Some(0), "{}", outcome.stderr);
        }
    }
}

// Class 5: accepted but wrong.

#[test]
fn truncated_images_are_errors_in_every_format() {
    for extension in ["png", "jpg", "exr"] {
        // Cut a third off, or only the last few bytes (a PNG's IEND CRC, a JPEG's end marker).
        for cut in [1usize, 4, 0] {
            let root = tempfile::tempdir().unwrap();
            let capture = root.path().join("capture");
            common::write_capture_as(&capture, extension);
            let victim = capture.join(format!("image03.{extension}"));
            let mut bytes = std::fs::read(&victim).unwrap();
            let keep = if cut == 0 {
                bytes.len() * 2 / 3
            } else {
                bytes.len() - cut
            };
            bytes.truncate(keep);
            std::fs::write(&victim, bytes).unwrap();
            let output = root.path().join("out");
            let outcome = shadingmap(&["build", text(&capture), "-o", text(&output)]);
            assert_refused(&outcome, &format!("image03.{extension}"));
            assert!(!output.exists());
        }
    }
}

#[test]
fn map_metadata_that_disagrees_with_itself_or_the_data_is_refused() {
    let (root, _, map_path) = built_material();
    let honest = read_shading_map(&map_path)
        .unwrap()
        .into_one("one map")
        .unwrap();
    let mut cases: Vec<(&str, shadingmap::ShadingMap, &str)> = Vec::new();
    let mut rho = honest.clone();
    rho.metadata.rho = 0.0;
    cases.push(("rho", rho, "rho 0"));
    let mut falling = honest.clone();
    falling.metadata.slice_radiances.swap(2, 3);
    cases.push(("falling", falling, "slice 2 radiance"));
    let mut fewer = honest.clone();
    let a_max = fewer.metadata.a_max;
    fewer.metadata.slice_radiances = (0..7).map(|i| i as f64 * a_max / 6.0).collect();
    cases.push((
        "fewer",
        fewer,
        "holds 8 slice layers but its metadata names 7",
    ));
    let mut sources = honest.clone();
    sources.metadata.source_radiances.pop();
    cases.push(("sources", sources, "source elevations but"));
    for (name, crafted, expected) in cases {
        let path = root.path().join(format!("{name}.exr"));
        write_shading_map(&path, &crafted, SamplePrecision::Half).unwrap();
        assert_refused(&shadingmap(&["info", text(&path)]), expected);
    }
}

#[test]
fn nan_and_out_of_range_options_are_refused_by_name() {
    let (root, capture, map) = built_material();
    let out = root.path().join("never");
    let o = text(&out);
    let (c, m) = (text(&capture), text(&map));
    let cases: Vec<(Vec<&str>, &str)> = vec![
        (vec!["render", m, "-o", o, "--exposure", "nan"], "exposure"),
        (
            vec!["render", m, "-o", o, "--view-elevation", "nan"],
            "view elevation",
        ),
        (
            vec!["render", m, "-o", o, "--view-elevation", "120"],
            "view elevation",
        ),
        (vec!["render", m, "-o", o, "--fov", "nan"], "field of view"),
        (vec!["render", m, "-o", o, "--repeat", "nan"], "uv repeat"),
        (
            vec!["render", m, "-o", o, "--light-azimuth", "inf"],
            "light azimuth",
        ),
        (
            vec!["render", m, "-o", o, "--light-elevation", "91"],
            "light elevation",
        ),
        (
            vec!["render", m, "-o", o, "--spp", "0"],
            "0 is not in 1..=1024",
        ),
        (vec!["render", m, "-o", o, "--spp", "-1"], "1..=1024"),
        (vec!["render", m, "-o", o, "--size", "0"], "size"),
        (
            vec!["build", c, "-o", o, "--arc-tolerance", "nan"],
            "arc tolerance",
        ),
        (
            vec!["build", c, "-o", o, "--arc-tolerance", "0"],
            "arc tolerance",
        ),
        (vec!["build", c, "-o", o, "--azimuth", "nan"], "arc azimuth"),
        (vec!["build", c, "-o", o, "--size", "1"], "size"),
        (
            vec!["synth", m, "-o", o, "--overlap", "0"],
            "patch and overlap",
        ),
        (
            vec!["synth", m, "-o", o, "--overlap", "40"],
            "patch and overlap",
        ),
        (vec!["synth", m, "-o", o, "--size", "3"], "output size"),
        (
            vec!["synth", m, "-o", o, "--tolerance", "nan"],
            "choice tolerance",
        ),
        (
            vec!["synth", m, "-o", o, "--tolerance", "1.5"],
            "choice tolerance",
        ),
        (
            vec!["generate", "weave", "-o", o, "--size", "5"],
            "sample size",
        ),
        (
            vec![
                "bench", "compress", "--map", m, "--models", "pca:9", "--runs", "1",
            ],
            "needs at least 9 slices",
        ),
        (
            vec!["bench", "compress", "--map", m, "--runs", "0"],
            "0 is not in 1..=1000",
        ),
    ];
    for (args, expected) in cases {
        let outcome = shadingmap(&args);
        assert_refused(&outcome, expected);
        assert!(!out.exists(), "{args:?} wrote its output");
    }
}

// Class 6: unclear messages, and captures that will build badly.

#[test]
fn messages_fit_their_cause() {
    let root = tempfile::tempdir().unwrap();
    // Lights at the horizon are not "off the arc".
    let horizon = root.path().join("horizon");
    common::write_lp_capture(&horizon, &common::ten_levels(), (8, 8));
    let flat: Vec<String> = std::fs::read_to_string(horizon.join("dirs.lp"))
        .unwrap()
        .lines()
        .enumerate()
        .map(|(i, line)| {
            let name = line.split_whitespace().next().unwrap();
            if i == 0 {
                line.to_string()
            } else {
                format!("{name} 1 0 0")
            }
        })
        .collect();
    std::fs::write(horizon.join("dirs.lp"), flat.join("\n")).unwrap();
    let out = root.path().join("out");
    let outcome = shadingmap(&["build", text(&horizon), "-o", text(&out)]);
    assert_refused(&outcome, "only 0 of 10 lights");
    assert!(!outcome.stderr.contains("arc"), "{}", outcome.stderr);

    // An image where a capture folder was expected: said once, with the path once.
    let image = horizon.join("image00.png");
    let outcome = shadingmap(&["build", text(&image), "-o", text(&out)]);
    assert_refused(&outcome, "not a folder");
    assert_eq!(
        outcome.stderr.matches(text(&image)).count(),
        1,
        "{}",
        outcome.stderr
    );

    // The editor asked to open something where no display is: said so, nothing built instead.
    let outcome = shadingmap_with(
        &["edit", text(&horizon)],
        &[("DISPLAY", ""), ("WAYLAND_DISPLAY", "")],
    );
    assert_refused(&outcome, "cannot open");
    assert!(!Path::new("out/weave").exists() || outcome.stdout.is_empty());

    // A folder where an image was named.
    let folder_named = root.path().join("folder-named");
    common::write_lp_capture(&folder_named, &common::ten_levels(), (8, 8));
    std::fs::remove_file(folder_named.join("image04.png")).unwrap();
    std::fs::create_dir(folder_named.join("image04.png")).unwrap();
    let outcome = shadingmap(&["build", text(&folder_named), "-o", text(&out)]);
    assert_refused(
        &outcome,
        "image04.png: it is a folder, not a regular file: expected an image file",
    );

    // A mask is not a capture.
    let material = root.path().join("material");
    let good = root.path().join("good");
    common::write_lp_capture(&good, &common::ten_levels(), (16, 16));
    assert_eq!(
        shadingmap(&["build", text(&good), "-o", text(&material), "--size", "16"]).code,
        Some(0)
    );
    let mask = root.path().join("mask.json");
    std::fs::write(&mask, "[{\"points\": 3}]").unwrap();
    let outcome = shadingmap(&[
        "synth",
        text(&material.join("shading_map.exr")),
        "-o",
        text(&root.path().join("t.exr")),
        "--mask",
        text(&mask),
    ]);
    assert_refused(&outcome, "mask ");
    assert!(!outcome.stderr.contains("capture"), "{}", outcome.stderr);
}

#[test]
fn captures_that_will_build_badly_are_warned_about() {
    let root = tempfile::tempdir().unwrap();
    let identical = root.path().join("identical");
    let same: Vec<(f32, f32)> = (0..4).map(|i| (0.5, 20.0 + 20.0 * i as f32)).collect();
    common::write_lp_capture(&identical, &same, (16, 16));
    let outcome = shadingmap(&[
        "build",
        text(&identical),
        "-o",
        text(&root.path().join("a")),
        "--size",
        "64",
    ]);
    assert!(
        outcome.stderr.contains("all 4 images are identical"),
        "{}",
        outcome.stderr
    );
    assert!(
        outcome.stderr.contains("upscaled 4.0x"),
        "{}",
        outcome.stderr
    );

    let saturated = root.path().join("saturated");
    let bright: Vec<(f32, f32)> = (0..4)
        .map(|i| (0.5 + i as f32, 20.0 + 20.0 * i as f32))
        .collect();
    common::write_lp_capture(&saturated, &bright, (16, 16));
    let outcome = shadingmap(&[
        "build",
        text(&saturated),
        "-o",
        text(&root.path().join("b")),
        "--size",
        "16",
    ]);
    assert!(
        outcome.stderr.contains("clipped at the brightest code"),
        "{}",
        outcome.stderr
    );
}

// Class 8: the GPU path on other drivers.

#[test]
fn the_gpu_renders_on_opengl_where_only_that_is_there() {
    let (root, _, map) = built_material();
    let gl = root.path().join("gl.exr");
    let outcome = shadingmap_with(
        &[
            "render",
            text(&map),
            "-o",
            text(&gl),
            "--gpu",
            "--size",
            "32",
        ],
        &[("WGPU_BACKEND", "gl")],
    );
    if outcome.stderr.contains("no GPU adapter") || outcome.stderr.contains("this build has no") {
        eprintln!(
            "skipped: no OpenGL adapter here ({})",
            outcome.stderr.trim()
        );
        return;
    }
    assert_eq!(outcome.code, Some(0), "{}", outcome.stderr);
    let cpu = root.path().join("cpu.exr");
    let outcome = shadingmap(&["render", text(&map), "-o", text(&cpu), "--size", "32"]);
    assert_eq!(outcome.code, Some(0), "{}", outcome.stderr);
    let (gl, cpu) = (
        shadingmap::io::exr_image::read_exr_rgb(&gl).unwrap(),
        shadingmap::io::exr_image::read_exr_rgb(&cpu).unwrap(),
    );
    let mean_difference: f32 = gl
        .pixels
        .iter()
        .zip(&cpu.pixels)
        .map(|(a, b)| (*a - *b).abs().max_element())
        .sum::<f32>()
        / gl.pixels.len() as f32;
    assert!(
        mean_difference < 0.01,
        "GL and CPU renders differ by {mean_difference}"
    );
}
