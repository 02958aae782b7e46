//! Round three of hostile input: special files as outputs and inputs, side outputs that fail,
//! leftovers of killed runs, and garbage that used to be taken quietly.

use super::{assert_refused, built_material, shadingmap, shadingmap_with, text};
use crate::common;

use std::io::Read;
use std::os::unix::fs::FileTypeExt;
use std::path::Path;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

fn make_fifo(path: &Path) {
    let status = Command::new("mkfifo").arg(path).status().unwrap();
    assert!(status.success(), "mkfifo {}", path.display());
}

/// Runs the command with a deadline: a read that blocks fails the test instead of hanging it.
fn shadingmap_within(args: &[&str], deadline: Duration) -> super::Outcome {
    let mut child = Command::new(env!("CARGO_BIN_EXE_shadingmap"))
        .args(args)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let started = Instant::now();
    while child.try_wait().unwrap().is_none() {
        if started.elapsed() > deadline {
            let _ = child.kill();
            panic!("{args:?} still ran after {deadline:?}: a read blocked");
        }
        std::thread::sleep(Duration::from_millis(20));
    }
    let output = child.wait_with_output().unwrap();
    super::Outcome {
        code: output.status.code(),
        stdout: String::from_utf8_lossy(&output.stdout).into_owned(),
        stderr: String::from_utf8_lossy(&output.stderr).into_owned(),
    }
}

const PNG_SIGNATURE: &[u8] = b"\x89PNG\r\n\x1a\n";

#[test]
fn special_files_as_outputs_are_written_through_and_links_kept() {
    let (root, capture, map) = built_material();
    let render = |output: &str| {
        let outcome = Command::new(env!("CARGO_BIN_EXE_shadingmap"))
            .args(["render", text(&map), "-o", output, "--size", "8"])
            .output()
            .unwrap();
        assert!(outcome.status.success(), "{outcome:?}");
        outcome
    };

    // A device stays a device.
    render("/dev/null");
    assert!(std::fs::metadata("/dev/null")
        .unwrap()
        .file_type()
        .is_char_device());

    // Standard output, as `-` and as /dev/stdout: the picture there, the words on stderr.
    for output in ["-", "/dev/stdout"] {
        let outcome = render(output);
        assert!(outcome.stdout.starts_with(PNG_SIGNATURE), "{output}");
        let stderr = String::from_utf8_lossy(&outcome.stderr);
        assert!(stderr.contains("rendered 8x8"), "{stderr}");
    }

    // A FIFO is written through to its reader and stays a FIFO.
    let fifo = root.path().join("pipe.png");
    make_fifo(&fifo);
    let reader = {
        let fifo = fifo.clone();
        std::thread::spawn(move || {
            let mut bytes = Vec::new();
            std::fs::File::open(fifo)
                .unwrap()
                .read_to_end(&mut bytes)
                .unwrap();
            bytes
        })
    };
    render(text(&fifo));
    assert!(reader.join().unwrap().starts_with(PNG_SIGNATURE));
    assert!(std::fs::metadata(&fifo).unwrap().file_type().is_fifo());

    // A link to a file, and a link to a folder, stay links; what they name is written.
    let real = root.path().join("real.png");
    let link = root.path().join("link.png");
    std::fs::write(&real, b"old").unwrap();
    std::os::unix::fs::symlink(&real, &link).unwrap();
    render(text(&link));
    assert!(link.symlink_metadata().unwrap().file_type().is_symlink());
    assert!(std::fs::read(&real).unwrap().starts_with(PNG_SIGNATURE));

    let real_folder = root.path().join("real-material");
    let folder_link = root.path().join("material-link");
    std::os::unix::fs::symlink(&real_folder, &folder_link).unwrap();
    for _ in 0..2 {
        let outcome = shadingmap(&[
            "build",
            text(&capture),
            "-o",
            text(&folder_link),
            "--size",
            "16",
        ]);
        assert_eq!(outcome.code, Some(0), "{}", outcome.stderr);
        let kept = folder_link.symlink_metadata().unwrap();
        assert!(
            kept.file_type().is_symlink(),
            "the folder link was replaced"
        );
        assert!(real_folder.join("material.json").is_file());
    }
}

#[test]
fn special_files_as_inputs_are_refused_without_blocking() {
    let (root, capture, map) = built_material();
    let fifo = root.path().join("pipe.exr");
    make_fifo(&fifo);
    let out = root.path().join("out.exr");
    let png = root.path().join("out.png");
    let deadline = Duration::from_secs(60);
    for command in [
        vec!["render", text(&fifo), "-o", text(&png), "--size", "8"],
        vec!["info", text(&fifo)],
        vec!["compress", text(&fifo), "-o", text(&out)],
        vec!["synth", text(&fifo), "-o", text(&out), "--same-size"],
        vec!["render", "/dev/zero", "-o", text(&png), "--size", "8"],
    ] {
        let outcome = shadingmap_within(&command, deadline);
        assert_refused(&outcome, "not a regular file");
    }

    // One of a capture's photographs, its light file, a project and a mask.
    let pipes = root.path().join("pipes");
    std::fs::create_dir(&pipes).unwrap();
    let photograph_pipe = root.path().join("photograph-pipe");
    common::write_lp_capture(&photograph_pipe, &common::ten_levels(), (24, 24));
    std::fs::remove_file(photograph_pipe.join("image03.png")).unwrap();
    make_fifo(&photograph_pipe.join("image03.png"));
    let light_pipe = root.path().join("light-pipe");
    common::write_lp_capture(&light_pipe, &common::ten_levels(), (24, 24));
    std::fs::remove_file(light_pipe.join("dirs.lp")).unwrap();
    make_fifo(&light_pipe.join("dirs.lp"));
    let project = pipes.join("project.json");
    make_fifo(&project);
    let mask = pipes.join("mask.png");
    make_fifo(&mask);
    let material = root.path().join("m");
    for command in [
        vec!["build", text(&photograph_pipe), "-o", text(&material)],
        vec!["build", text(&light_pipe), "-o", text(&material)],
        vec!["run", text(&project), "-o", text(&material)],
        vec![
            "synth",
            text(&map),
            "-o",
            text(&out),
            "--same-size",
            "--mask",
            text(&mask),
        ],
    ] {
        let outcome = shadingmap_within(&command, deadline);
        assert_refused(&outcome, "not a regular file");
        assert!(!material.exists() && !out.exists());
    }
    let _ = capture;
}

#[test]
fn a_failing_side_output_or_standard_output_leaves_no_output() {
    let (root, capture, map) = built_material();
    let missing = root.path().join("missing");

    // Checked before the work: the main output is not written.
    let compressed = root.path().join("c.exr");
    let outcome = shadingmap(&[
        "compress",
        text(&map),
        "-o",
        text(&compressed),
        "--error-map",
        text(&missing.join("heat.png")),
    ]);
    assert_refused(&outcome, "does not exist");
    assert!(!compressed.exists());

    let material = root.path().join("new-material");
    let outcome = shadingmap(&[
        "build",
        text(&capture),
        "-o",
        text(&material),
        "--size",
        "16",
        "--save-project",
        text(&missing.join("p.json")),
    ]);
    assert_refused(&outcome, "does not exist");
    assert!(!material.exists());

    // A side output into a part of a material, or inside another output's folder.
    let slices = map.parent().unwrap().join("slices");
    let before: Vec<_> = std::fs::read_dir(&slices).unwrap().flatten().collect();
    let tiled = root.path().join("t.exr");
    let outcome = shadingmap(&[
        "synth",
        text(&map),
        "-o",
        text(&tiled),
        "--same-size",
        "--tiled-preview",
        text(&slices),
    ]);
    assert_refused(&outcome, "inside the material folder");
    assert_eq!(std::fs::read_dir(&slices).unwrap().count(), before.len());
    let preview = root.path().join("preview");
    let outcome = shadingmap(&[
        "synth",
        text(&map),
        "-o",
        text(&tiled),
        "--same-size",
        "--tiled-preview",
        text(&preview),
        "--source-map",
        text(&preview.join("source.png")),
    ]);
    assert_refused(&outcome, "inside the --tiled-preview folder");
    assert!(!tiled.exists() && !preview.exists());

    // A full standard output: the command fails and writes nothing.
    let full = std::fs::OpenOptions::new()
        .write(true)
        .open("/dev/full")
        .unwrap();
    let outcome = Command::new(env!("CARGO_BIN_EXE_shadingmap"))
        .args([
            "compress",
            text(&map),
            "-o",
            text(&compressed),
            "--error-map",
            text(&root.path().join("heat.png")),
        ])
        .stdout(full)
        .output()
        .unwrap();
    assert_eq!(outcome.status.code(), Some(1), "{outcome:?}");
    assert!(!compressed.exists() && !root.path().join("heat.png").exists());
}

#[test]
fn a_killed_runs_leftovers_are_reclaimed_and_long_names_written() {
    let (root, _, map) = built_material();
    let mut child = Command::new("true").spawn().unwrap();
    let dead = child.id();
    child.wait().unwrap();
    let leftovers = [
        root.path().join(format!(".smtmp-{dead}-0.exr")),
        root.path().join(format!(".tmp-{dead}-2-shading_map.exr")),
    ];
    for leftover in &leftovers {
        std::fs::write(leftover, vec![0u8; 4096]).unwrap();
    }
    let someone_elses = root.path().join(".smtmp-notes.exr");
    std::fs::write(&someone_elses, b"keep").unwrap();
    // A 255-byte name, the longest the file system takes.
    let long = root.path().join(format!("{}.exr", "m".repeat(251)));
    let outcome = shadingmap(&["compress", text(&map), "-o", text(&long)]);
    assert_eq!(outcome.code, Some(0), "{}", outcome.stderr);
    assert!(long.is_file());
    if !Path::new(&format!("/proc/{dead}")).exists() {
        for leftover in &leftovers {
            assert!(!leftover.exists(), "{} was left", leftover.display());
        }
    }
    assert!(someone_elses.exists());
}

#[test]
fn garbage_that_was_taken_quietly_is_refused() {
    let (root, capture, map) = built_material();
    let png = root.path().join("r.png");
    for limit in ["abc", "-1", "0", ""] {
        let outcome = shadingmap_with(
            &["render", text(&map), "-o", text(&png), "--size", "8"],
            &[("SHADINGMAP_MEMORY_LIMIT_MB", limit)],
        );
        assert_refused(&outcome, "SHADINGMAP_MEMORY_LIMIT_MB");
    }
    let outcome = shadingmap(&["compress", text(&map), "-o", text(&png)]);
    assert_refused(&outcome, "expected a .exr file name");
    assert!(!png.exists());
    let outcome = shadingmap(&["render", text(&map), "-o", text(&root.path().join("r.jpg"))]);
    assert_refused(&outcome, "expected a .png or .exr file name");
    let outcome = shadingmap(&[
        "render",
        text(&map),
        "-o",
        text(&png),
        "--brdf",
        "phong:exponent=20,exponent=3",
    ]);
    assert_refused(&outcome, "given twice");

    // One image named twice in a light file.
    let lights = std::fs::read_to_string(capture.join("dirs.lp")).unwrap();
    let first_row = lights.lines().nth(1).unwrap().to_string();
    std::fs::write(capture.join("dirs.lp"), format!("{lights}{first_row}\n")).unwrap();
    let outcome = shadingmap(&["build", text(&capture), "-o", text(&root.path().join("x"))]);
    assert_refused(&outcome, "is already named on line 2");

    // An unknown field inside a nested object of a project.
    std::fs::write(capture.join("dirs.lp"), &lights).unwrap();
    let project = super::saved_project(root.path(), &capture);
    let mut document: serde_json::Value =
        serde_json::from_slice(&std::fs::read(&project).unwrap()).unwrap();
    document["render"]["camera"]["zoom_typo"] = serde_json::json!(2);
    std::fs::write(&project, serde_json::to_vec(&document).unwrap()).unwrap();
    let outcome = shadingmap(&["run", text(&project), "-o", text(&root.path().join("z"))]);
    assert_refused(&outcome, "unknown field `zoom_typo`");
}

#[test]
fn one_value_one_range_in_every_command() {
    let (root, _, map) = built_material();
    let out = root.path().join("export");
    for rho in ["NaN", "0", "1e11"] {
        let outcome = shadingmap(&["export", text(&map), "-o", text(&out), "--rho", rho]);
        assert_refused(&outcome, "from 1e-30 to 1e10");
        assert!(!out.exists());
    }
    let png = root.path().join("r.png");
    let outcome = shadingmap(&[
        "render",
        text(&map),
        "-o",
        text(&png),
        "--light-elevation",
        "95",
    ]);
    assert_refused(&outcome, "-90 to 90 degrees");
    let capture = root.path().join("capture");
    for (option, value, expected) in [
        ("--arc-azimuth", "NaN", "a finite angle"),
        ("--arc-tolerance", "0", "above 0 and at most 180"),
    ] {
        let outcome = shadingmap(&["eval", "--holdout", text(&capture), option, value]);
        assert_refused(&outcome, expected);
    }
}

#[test]
fn a_decompression_bomb_is_refused_before_it_is_decoded() {
    let root = tempfile::tempdir().unwrap();
    let capture = root.path().join("bomb");
    common::write_lp_capture(&capture, &common::ten_levels(), (24, 24));
    // A PNG whose header claims 30000x30000 RGB pixels, with a few kilobytes of data.
    let chunk = |kind: &[u8], data: &[u8]| {
        let mut bytes = (data.len() as u32).to_be_bytes().to_vec();
        bytes.extend_from_slice(kind);
        bytes.extend_from_slice(data);
        let crc = crc_update(crc_update(0xFFFF_FFFF, kind), data);
        bytes.extend_from_slice(&(!crc).to_be_bytes());
        bytes
    };
    let mut header = Vec::new();
    header.extend_from_slice(&30000u32.to_be_bytes());
    header.extend_from_slice(&30000u32.to_be_bytes());
    header.extend_from_slice(&[8, 2, 0, 0, 0]);
    // A stored (uncompressed) deflate block of zeros inside a zlib stream: a row and a bit.
    let zeros = vec![0u8; 4096];
    let mut idat = vec![0x78, 0x01, 0x01];
    idat.extend_from_slice(&(zeros.len() as u16).to_le_bytes());
    idat.extend_from_slice(&(!(zeros.len() as u16)).to_le_bytes());
    idat.extend_from_slice(&zeros);
    let mut png = PNG_SIGNATURE.to_vec();
    png.extend(chunk(b"IHDR", &header));
    png.extend(chunk(b"IDAT", &idat));
    png.extend(chunk(b"IEND", &[]));
    std::fs::write(capture.join("image04.png"), &png).unwrap();
    // Refused from its header, before gigabytes are allocated and zeroed.
    let outcome = shadingmap(&["build", text(&capture), "-o", text(&root.path().join("m"))]);
    assert_refused(&outcome, "decompression bomb");
}

/// The CRC-32 that PNG chunks end with, a byte at a time (a test needs no crate for it).
fn crc_update(mut crc: u32, bytes: &[u8]) -> u32 {
    for &byte in bytes {
        crc ^= byte as u32;
        for _ in 0..8 {
            crc = if crc & 1 == 1 {
                0xEDB8_8320 ^ (crc >> 1)
            } else {
                crc >> 1
            };
        }
    }
    crc
}

#[test]
fn messages_name_the_real_cause_and_stay_short() {
    let (root, _, map) = built_material();
    // A compressed map where a full map is expected is called what it is.
    let compressed = root.path().join("c.exr");
    let outcome = shadingmap(&["compress", text(&map), "-o", text(&compressed)]);
    assert_eq!(outcome.code, Some(0), "{}", outcome.stderr);
    let outcome = shadingmap(&["info", text(&compressed)]);
    assert_refused(&outcome, "it is a compressed map");
    // A 100 KB name is not echoed whole.
    let long = "n".repeat(100_000);
    let outcome = shadingmap(&["info", &long]);
    assert_refused(&outcome, "bytes left out");
    assert!(
        outcome.stderr.len() < 2000,
        "{} bytes",
        outcome.stderr.len()
    );
    // The bench run away from the repository names what it misses.
    let outcome = Command::new(env!("CARGO_BIN_EXE_shadingmap"))
        .args([
            "bench",
            "compress",
            "--runs",
            "1",
            "--data",
            "/no/such/data",
        ])
        .current_dir(root.path())
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&outcome.stderr);
    assert_eq!(outcome.status.code(), Some(1), "{stderr}");
    assert!(
        stderr.contains("run the bench from the repository's root"),
        "{stderr}"
    );
}

#[test]
fn the_second_round_of_outputs_is_refused_before_the_work() {
    let (root, capture, map) = built_material();
    let run = |args: &[&str]| {
        Command::new(env!("CARGO_BIN_EXE_shadingmap"))
            .args(args)
            .current_dir(root.path())
            .output()
            .unwrap()
    };
    let stderr_of =
        |output: &std::process::Output| String::from_utf8_lossy(&output.stderr).into_owned();
    let m = text(&map);
    let c = text(&capture);

    // A side output onto an input: the capture's light file, the mask.
    let lights = capture.join("dirs.lp");
    let before = std::fs::read(&lights).unwrap();
    let outcome = shadingmap(&[
        "build",
        c,
        "-o",
        text(&root.path().join("n")),
        "--save-project",
        text(&lights),
    ]);
    assert_refused(&outcome, "refusing to overwrite it");
    assert!(!root.path().join("n").exists());
    let slices = map.parent().unwrap().join("slices");
    let mask = root.path().join("mask.png");
    std::fs::copy(slices.join("slice_05.png"), &mask).unwrap();
    let mask_bytes = std::fs::read(&mask).unwrap();
    let outcome = shadingmap(&[
        "synth",
        m,
        "-o",
        text(&root.path().join("s.exr")),
        "--same-size",
        "--mask",
        text(&mask),
        "--source-map",
        text(&mask),
    ]);
    assert_refused(&outcome, "refusing to overwrite it");
    assert_eq!(std::fs::read(&mask).unwrap(), mask_bytes);
    assert_eq!(std::fs::read(&lights).unwrap(), before);

    // Names the write would fail on only after the work.
    let compressed = root.path().join("c.exr");
    for (side, expected) in [
        (root.path().join("e.png/"), "it ends with /"),
        (
            root.path().join(format!("{}.png", "e".repeat(260))),
            "bytes long",
        ),
        (
            std::path::PathBuf::from("/dev/full"),
            "No space left on device",
        ),
    ] {
        let outcome = shadingmap(&[
            "compress",
            m,
            "-o",
            text(&compressed),
            "--error-map",
            text(&side),
        ]);
        assert_refused(&outcome, expected);
        assert!(
            !compressed.exists(),
            "{} left the main output",
            side.display()
        );
    }
    std::fs::create_dir(root.path().join("sub")).unwrap();
    let outcome = run(&["build", c, "-o", "sub/../new/..", "--size", "16"]);
    assert_eq!(outcome.status.code(), Some(1));
    assert!(
        stderr_of(&outcome).contains("the working folder"),
        "{}",
        stderr_of(&outcome)
    );
    assert!(!root.path().join("new").exists());
    let outcome = run(&["build", c, "-o", "-", "--size", "16"]);
    assert!(
        stderr_of(&outcome).contains("cannot hold a folder"),
        "{}",
        stderr_of(&outcome)
    );

    // Standard output redirected to a file is appended to, not replaced.
    let appended = root.path().join("appended");
    std::fs::write(&appended, b"HEADER\n").unwrap();
    let status = Command::new(env!("CARGO_BIN_EXE_shadingmap"))
        .args(["render", m, "-o", "-", "--size", "8"])
        .stdout(
            std::fs::OpenOptions::new()
                .append(true)
                .open(&appended)
                .unwrap(),
        )
        .stderr(Stdio::null())
        .status()
        .unwrap();
    assert!(status.success());
    let bytes = std::fs::read(&appended).unwrap();
    assert!(bytes.starts_with(b"HEADER\n") && bytes[7..].starts_with(PNG_SIGNATURE));
}

#[test]
fn one_photograph_under_two_names_and_odd_descriptions_are_refused() {
    let (root, capture, _) = built_material();
    let lights = std::fs::read_to_string(capture.join("dirs.lp")).unwrap();
    let row = lights.lines().nth(1).unwrap().to_string();
    std::fs::write(capture.join("dirs.lp"), format!("{lights}./{row}\n")).unwrap();
    let out = root.path().join("x");
    let outcome = shadingmap(&["build", text(&capture), "-o", text(&out)]);
    assert_refused(&outcome, "names one image twice");
    std::fs::write(capture.join("dirs.lp"), &lights).unwrap();
    // A capture.json that is a FIFO is named as one, not passed over for dirs.lp.
    make_fifo(&capture.join("capture.json"));
    let outcome = shadingmap_within(
        &["build", text(&capture), "-o", text(&out)],
        Duration::from_secs(60),
    );
    assert_refused(&outcome, "capture.json: it is a named pipe");
    assert!(!out.exists());
    // Control characters in a name are shown escaped; a huge value in clap's own error is cut.
    let outcome = shadingmap(&["info", "a\u{1b}[31mred\nerror: forged"]);
    assert_refused(&outcome, "\\u{1b}[31mred\\nerror: forged");
    let outcome = shadingmap(&["info", "x", "--no-such-option", &"v".repeat(100_000)]);
    assert!(
        outcome.stderr.len() < 4000,
        "{} bytes",
        outcome.stderr.len()
    );
}
