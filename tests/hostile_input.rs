//! Hostile and careless input across every command, a test per class of failure: no panic or
//! abort, nothing half-written or overwritten, every output finite, every message clear. The
//! inputs are made here; nothing but the code is committed.

mod common;

use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};

use shadingmap::compress::{compress, write_compressed_map, CompressionModel, Precision};
use shadingmap::{read_shading_map, write_shading_map, SamplePrecision};

/// What a command did.
struct Outcome {
    code: Option<i32>,
    stdout: String,
    stderr: String,
}

fn shadingmap_with(args: &[&str], env: &[(&str, &str)]) -> Outcome {
    let result = Command::new(env!("CARGO_BIN_EXE_shadingmap"))
        .args(args)
        .envs(env.iter().copied())
        .output()
        .unwrap();
    Outcome {
        code: result.status.code(),
        stdout: String::from_utf8_lossy(&result.stdout).into_owned(),
        stderr: String::from_utf8_lossy(&result.stderr).into_owned(),
    }
}

fn shadingmap(args: &[&str]) -> Outcome {
    shadingmap_with(args, &[])
}

fn text(path: &Path) -> &str {
    path.to_str().unwrap()
}

/// Failed with exit status 1 (2 for what the argument parser refuses) and one error line that
/// holds `expected`, says each clause once and is no panic.
fn assert_refused(outcome: &Outcome, expected: &str) {
    assert!(
        matches!(outcome.code, Some(1 | 2)),
        "{:?}: {}",
        outcome.code,
        outcome.stderr
    );
    assert!(!outcome.stderr.contains("panicked"), "{}", outcome.stderr);
    let errors: Vec<&str> = outcome
        .stderr
        .lines()
        .filter(|l| l.starts_with("error:"))
        .collect();
    assert_eq!(errors.len(), 1, "{}", outcome.stderr);
    assert!(
        errors[0].contains(expected),
        "expected {expected:?} in {}",
        outcome.stderr
    );
    let clauses: Vec<&str> = errors[0].split(": ").filter(|c| c.len() > 12).collect();
    for (index, clause) in clauses.iter().enumerate() {
        assert!(
            !clauses[index + 1..].contains(clause),
            "{clause:?} is said twice in {}",
            errors[0]
        );
    }
}

/// A built material of the ten-level capture: (temporary root, capture folder, map file).
fn built_material() -> (tempfile::TempDir, PathBuf, PathBuf) {
    let root = tempfile::tempdir().unwrap();
    let capture = root.path().join("capture");
    common::write_lp_capture(&capture, &common::ten_levels(), (24, 24));
    let output = root.path().join("material");
    let outcome = shadingmap(&["build", text(&capture), "-o", text(&output), "--size", "16"]);
    assert_eq!(outcome.code, Some(0), "{}", outcome.stderr);
    let map = output.join("shading_map.exr");
    (root, capture, map)
}

/// Names of the files and folders directly in `folder` that are temporaries of ours.
fn temporaries_in(folder: &Path) -> Vec<String> {
    std::fs::read_dir(folder)
        .unwrap()
        .flatten()
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .filter(|name| name.starts_with(".tmp-") || name.starts_with(".old-"))
        .collect()
}

// Class 1: panics and aborts.

#[test]
fn light_vectors_of_any_finite_length_build_and_a_bom_is_read() {
    let root = tempfile::tempdir().unwrap();
    let capture = root.path().join("capture");
    common::write_lp_capture(&capture, &common::ten_levels(), (12, 12));
    let light_file = std::fs::read_to_string(capture.join("dirs.lp")).unwrap();
    // Scale every vector toward f32's maximum: its length overflows, its direction does not.
    let mut rows = vec![format!("\u{feff}{}", light_file.lines().next().unwrap())];
    for line in light_file.lines().skip(1) {
        let fields: Vec<&str> = line.split_whitespace().collect();
        let scaled: Vec<String> = fields[1..]
            .iter()
            .map(|v| format!("{:e}", v.parse::<f32>().unwrap() * 3e38))
            .collect();
        rows.push(format!("{} {}", fields[0], scaled.join(" ")));
    }
    std::fs::write(capture.join("dirs.lp"), rows.join("\n")).unwrap();
    let output = root.path().join("out");
    let outcome = shadingmap(&["build", text(&capture), "-o", text(&output), "--size", "8"]);
    assert_eq!(outcome.code, Some(0), "{}", outcome.stderr);
    assert!(
        outcome.stdout.contains("using 10 of 10 images"),
        "{}",
        outcome.stdout
    );
}

#[test]
fn crafted_compressed_maps_are_refused_not_indexed() {
    let (root, _, map_path) = built_material();
    let map = read_shading_map(&map_path).unwrap();
    let honest = compress(
        &map,
        CompressionModel::Pca { components: 2 },
        Precision::F16,
    )
    .unwrap();
    let mut cases = Vec::new();
    let mut short_basis = honest.clone();
    short_basis.metadata.basis[1].truncate(3);
    cases.push(("short-basis", short_basis, "basis curve 1 has 3 samples"));
    let mut more_slices = honest.clone();
    more_slices.metadata.slice_count = 40;
    cases.push(("more-slices", more_slices, "expected 40 finite ones"));
    let mut missing_curve = honest.clone();
    missing_curve.metadata.basis.pop();
    cases.push(("missing-curve", missing_curve, "1 basis curves for pca:2"));
    let mut tiny_a_max = honest.clone();
    tiny_a_max.metadata.a_max = 1e-30;
    cases.push(("tiny-a-max", tiny_a_max, "a_max 1e-30"));
    for (name, crafted, expected) in cases {
        let path = root.path().join(format!("{name}.exr"));
        write_compressed_map(&path, &crafted).unwrap();
        let render = root.path().join(format!("{name}.png"));
        let outcome = shadingmap(&["render", text(&path), "-o", text(&render), "--size", "8"]);
        assert_refused(&outcome, expected);
        assert!(!render.exists());
    }
}

#[test]
fn a_closed_standard_output_ends_quietly_and_a_full_one_is_an_error() {
    let (_root, _, map) = built_material();
    let (reader, writer) = std::io::pipe().unwrap();
    drop(reader);
    let status = Command::new(env!("CARGO_BIN_EXE_shadingmap"))
        .args(["info", text(&map)])
        .stdout(writer)
        .stderr(Stdio::piped())
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&status.stderr);
    assert!(
        stderr.is_empty(),
        "a closed pipe is not worth a message: {stderr}"
    );
    assert_eq!(
        status.status.code(),
        Some(141),
        "SIGPIPE's status, as `seq | head` gives"
    );

    if Path::new("/dev/full").exists() {
        let full = std::fs::OpenOptions::new()
            .write(true)
            .open("/dev/full")
            .unwrap();
        let status = Command::new(env!("CARGO_BIN_EXE_shadingmap"))
            .args(["info", text(&map)])
            .stdout(full)
            .output()
            .unwrap();
        let outcome = Outcome {
            code: status.status.code(),
            stdout: String::new(),
            stderr: String::from_utf8_lossy(&status.stderr).into_owned(),
        };
        assert_refused(&outcome, "cannot write to standard output");
    }
}

#[test]
fn sizes_are_bounded_on_both_sides_and_against_memory() {
    let (root, capture, map) = built_material();
    let output = root.path().join("thin");
    // A 1-pixel-wide crop: the height would follow the aspect to 24 times the width.
    let outcome = shadingmap(&[
        "build",
        text(&capture),
        "-o",
        text(&output),
        "--crop",
        "0,0,1,24",
        "--size",
        "8192",
    ]);
    assert_refused(&outcome, "the height would be 196608");
    assert!(!output.exists());

    let limit = [("SHADINGMAP_MEMORY_LIMIT_MB", "64")];
    let tiled = root.path().join("big.exr");
    let outcome = shadingmap_with(
        &["synth", text(&map), "-o", text(&tiled), "--size", "4096"],
        &limit,
    );
    // The plan's index per texel and the file's half floats: the output is never held as
    // floats.
    assert_refused(
        &outcome,
        "a 4096x4096 synthesis of 8 slices would need 872.4 MB",
    );
    let render = root.path().join("big.png");
    let outcome = shadingmap_with(
        &["render", text(&map), "-o", text(&render), "--size", "8000"],
        &limit,
    );
    assert_refused(&outcome, "a 8000x8000 render would need");
    assert!(!tiled.exists() && !render.exists());
}

// Class 2: half-written or inconsistent output.

#[test]
fn a_rebuild_replaces_the_folder_as_a_whole_and_a_failed_one_changes_nothing() {
    let (root, capture, map) = built_material();
    let material = map.parent().unwrap().to_path_buf();
    let outcome = shadingmap(&[
        "build",
        text(&capture),
        "-o",
        text(&material),
        "--size",
        "16",
        "--slices",
        "4",
    ]);
    assert_eq!(outcome.code, Some(0), "{}", outcome.stderr);
    let slices = std::fs::read_dir(material.join("slices")).unwrap().count();
    assert_eq!(
        slices, 4,
        "the stale slices of the 8-slice build must be gone"
    );
    let record: serde_json::Value =
        serde_json::from_slice(&std::fs::read(material.join("material.json")).unwrap()).unwrap();
    for file in record["files"].as_array().unwrap() {
        let file = file.as_str().unwrap();
        assert!(Path::new(file).is_relative(), "{file}");
        assert!(
            material.join(file).is_file(),
            "{file} is listed but missing"
        );
    }

    let before = common::files_under(&material)
        .iter()
        .map(|f| std::fs::read(f).unwrap())
        .collect::<Vec<_>>();
    let outcome = shadingmap(&[
        "build",
        text(&capture),
        "-o",
        text(&material),
        "--crop",
        "20,20,10,10",
    ]);
    assert_refused(&outcome, "does not fit inside");
    let after = common::files_under(&material)
        .iter()
        .map(|f| std::fs::read(f).unwrap())
        .collect::<Vec<_>>();
    assert!(before == after, "a failed build changed the old folder");
    assert!(temporaries_in(root.path()).is_empty());
}

#[test]
fn a_folder_of_other_files_is_never_replaced() {
    let (root, capture, _) = built_material();
    let documents = root.path().join("documents");
    std::fs::create_dir(&documents).unwrap();
    std::fs::write(documents.join("letter.txt"), "keep me").unwrap();
    let outcome = shadingmap(&["build", text(&capture), "-o", text(&documents)]);
    assert_refused(&outcome, "not an output of this tool");
    assert_eq!(
        std::fs::read_to_string(documents.join("letter.txt")).unwrap(),
        "keep me"
    );
    // Nor the capture itself, whose folder would be replaced by the outputs.
    let outcome = shadingmap(&["build", text(&capture), "-o", text(&capture)]);
    assert_refused(&outcome, "is or holds the input");
    let outcome = shadingmap(&["build", text(&capture), "-o", text(root.path())]);
    assert_refused(&outcome, "is or holds the input");
    assert!(capture.join("dirs.lp").is_file());
}

#[test]
fn side_outputs_are_written_only_with_the_main_one() {
    let (root, _, map) = built_material();
    let heat = root.path().join("heat.png");
    let nowhere = root.path().join("missing").join("deeper");
    // The main output's folder cannot be made: a file stands where it should be.
    std::fs::write(root.path().join("missing"), "a file").unwrap();
    let outcome = shadingmap(&[
        "compress",
        text(&map),
        "-o",
        text(&nowhere.join("c.exr")),
        "--error-map",
        text(&heat),
    ]);
    assert_eq!(outcome.code, Some(1), "{}", outcome.stderr);
    assert!(
        !heat.exists(),
        "the error map was written without its compressed map"
    );

    let preview = root.path().join("tiled");
    let outcome = shadingmap(&[
        "synth",
        text(&map),
        "-o",
        text(&nowhere.join("t.exr")),
        "--same-size",
        "--tiled-preview",
        text(&preview),
    ]);
    assert_eq!(outcome.code, Some(1), "{}", outcome.stderr);
    assert!(
        !preview.exists(),
        "the tiled preview was written without its map"
    );
}

#[test]
fn an_interrupted_build_leaves_no_temporaries() {
    let root = tempfile::tempdir().unwrap();
    let capture = root.path().join("capture");
    common::write_lp_capture(&capture, &common::ten_levels(), (256, 256));
    for (signal, delay_ms) in [("TERM", 150u64), ("INT", 400), ("TERM", 900)] {
        let output = root.path().join(format!("out-{signal}-{delay_ms}"));
        let mut child = Command::new(env!("CARGO_BIN_EXE_shadingmap"))
            .args([
                "build",
                text(&capture),
                "-o",
                text(&output),
                "--size",
                "256",
                "--tile",
            ])
            .stdout(Stdio::null())
            .stderr(Stdio::null())
            .spawn()
            .unwrap();
        std::thread::sleep(std::time::Duration::from_millis(delay_ms));
        let _ = Command::new("kill")
            .args([&format!("-{signal}"), &child.id().to_string()])
            .status();
        let status = child.wait().unwrap();
        assert!(
            temporaries_in(root.path()).is_empty(),
            "{:?}",
            temporaries_in(root.path())
        );
        // Either it finished before the signal (or while the folder was swapped in), whole,
        // or it left nothing.
        if output.exists() {
            let record: serde_json::Value =
                serde_json::from_slice(&std::fs::read(output.join("material.json")).unwrap())
                    .unwrap();
            for file in record["files"].as_array().unwrap() {
                assert!(
                    output.join(file.as_str().unwrap()).is_file(),
                    "{file} is missing"
                );
            }
        } else {
            assert!(!status.success(), "a finished build wrote nothing");
        }
    }
}

// Class 3: the input overwritten.

#[test]
fn no_command_writes_over_its_own_input() {
    let (root, _, map) = built_material();
    let original = std::fs::read(&map).unwrap();
    let link = root.path().join("link.exr");
    std::os::unix::fs::symlink(&map, &link).unwrap();
    let dotted = map
        .parent()
        .unwrap()
        .join("..")
        .join("material")
        .join("shading_map.exr");
    for output in [&map, &link, &dotted] {
        for command in [
            vec!["render", text(&map), "-o", text(output), "--size", "8"],
            vec!["compress", text(&map), "-o", text(output)],
            vec!["synth", text(&map), "-o", text(output), "--same-size"],
        ] {
            assert_refused(&shadingmap(&command), "refusing to overwrite it");
        }
    }
    let compressed = root.path().join("c.exr");
    let outcome = shadingmap(&[
        "compress",
        text(&map),
        "-o",
        text(&compressed),
        "--error-map",
        text(&map),
    ]);
    assert_refused(&outcome, "refusing to overwrite it");
    assert!(
        std::fs::read(&map).unwrap() == original,
        "the input changed"
    );
}

// Class 4: non-finite output.

#[test]
fn renders_and_maps_stay_finite_or_are_refused_with_the_range() {
    let (root, _, map) = built_material();
    let render = root.path().join("r.exr");
    for (option, value, expected) in [
        ("--rho", "1e30", "expected a number above 0, at most 1e6"),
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
    let mut crafted = read_shading_map(&map).unwrap();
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
            assert!(read.planes.iter().flatten().all(|v| v.is_finite()));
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
    let honest = read_shading_map(&map_path).unwrap();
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
            "light angles",
        ),
        (
            vec!["render", m, "-o", o, "--spp", "0"],
            "samples per pixel",
        ),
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
            "--runs 0",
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
        "image04.png: this is a folder: expected an image file",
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
