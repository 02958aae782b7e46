//! Hostile and careless input across every command, a test per class of failure: no panic or
//! abort, nothing half-written or overwritten, every output finite, every message clear. The
//! inputs are made here; nothing but the code is committed.

use crate::common;
mod commits;
mod files;
mod round_four;
mod values;

use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};

use shadingmap::compress::{write_compressed_map, CompressionModel, Precision};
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

/// A project saved by a build of `capture` (into `root/saved`): `root/p.json`.
fn saved_project(root: &Path, capture: &Path) -> PathBuf {
    let project = root.join("p.json");
    let outcome = shadingmap(&[
        "build",
        text(capture),
        "-o",
        text(&root.join("saved")),
        "--size",
        "16",
        "--save-project",
        text(&project),
    ]);
    assert_eq!(outcome.code, Some(0), "{}", outcome.stderr);
    project
}

/// Names of the files and folders directly in `folder` that are temporaries of ours.
fn temporaries_in(folder: &Path) -> Vec<String> {
    std::fs::read_dir(folder)
        .unwrap()
        .flatten()
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .filter(|name| {
            [".tmp-", ".old-", ".smtmp-", ".smold-"]
                .iter()
                .any(|prefix| name.starts_with(prefix))
        })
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
    let map = read_shading_map(&map_path)
        .unwrap()
        .into_one("one map")
        .unwrap();
    let honest = common::compress_one(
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
    // Plane scales each precision never writes, a basis no eigenvector has, a rho past the
    // limit every command enforces.
    let honest_u8 = common::compress_one(&map, CompressionModel::Paper, Precision::U8).unwrap();
    for (name, scale, expected) in [
        ("negative-scale", -1.0, "a power of two"),
        ("huge-scale", 2f32.powi(100), "a power of two at most"),
        ("u8-negative-scale", -1.0, "for u8 planes"),
        ("u8-huge-scale", 1e38, "for u8 planes"),
        ("u8-denormal-scale", 1e-40, "for u8 planes"),
    ] {
        let mut crafted = match name.starts_with("u8") {
            true => honest_u8.clone(),
            false => honest.clone(),
        };
        crafted.metadata.plane_scales[0].scale = scale;
        cases.push((name, crafted, expected));
    }
    let mut huge_basis = honest.clone();
    huge_basis.metadata.basis[0][0] = 1e38;
    cases.push((
        "huge-basis",
        huge_basis,
        "expected the samples of a unit vector",
    ));
    let mut huge_rho = honest.clone();
    huge_rho.metadata.rho = 1e11;
    cases.push(("huge-rho", huge_rho, "to 1e10"));
    // r^K for K < 0 overflows near black: no fit stores one, every decoded value is finite.
    let mut negative_exponent =
        common::compress_one(&map, CompressionModel::Paper, Precision::F32).unwrap();
    negative_exponent.planes[3][0] = -1e14;
    cases.push((
        "negative-exponent",
        negative_exponent,
        "holds the exponent -1e14",
    ));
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
    assert_refused(&outcome, "not one this tool wrote");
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
