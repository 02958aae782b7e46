//! The command line end to end: generate, build, info, render, and help for every command.

use crate::common;

use std::path::Path;

fn text(path: &Path) -> &str {
    path.to_str().unwrap()
}

#[test]
fn every_command_has_help() {
    for command in [
        vec!["--help"],
        vec!["build", "--help"],
        vec!["render", "--help"],
        vec!["info", "--help"],
        vec!["generate", "--help"],
    ] {
        let (success, stdout, _) = common::shadingmap(&command);
        assert!(
            success && stdout.contains("Usage:"),
            "{command:?}: {stdout}"
        );
    }
}

#[test]
fn every_command_has_a_version_completions_and_a_man_page() {
    let version = env!("CARGO_PKG_VERSION");
    for command in ["build", "render", "export", "synth", "compress"] {
        let (success, stdout, _) = common::shadingmap(&[command, "--version"]);
        assert!(success && stdout.contains(version), "{command}: {stdout}");
    }
    for shell in ["bash", "zsh", "fish"] {
        let (success, stdout, stderr) = common::shadingmap(&["completions", shell]);
        assert!(success, "{stderr}");
        assert!(
            stdout.contains("shadingmap") && stdout.contains("export"),
            "{shell}"
        );
    }
    let (success, stdout, _) = common::shadingmap(&["man"]);
    assert!(success && stdout.contains(".TH shadingmap 1"), "{stdout}");
    assert!(stdout.contains("build"));
}

#[test]
fn quiet_says_nothing_but_what_went_wrong() {
    let root = tempfile::tempdir().unwrap();
    let capture = root.path().join("capture");
    common::write_lp_capture(&capture, &common::ten_levels(), (24, 24));
    let output = root.path().join("material");
    let (success, stdout, stderr) =
        common::shadingmap(&["build", text(&capture), "-o", text(&output), "-q"]);
    assert!(success, "{stderr}");
    assert!(stdout.is_empty(), "{stdout}");
    assert!(output.join("material.json").is_file());
    let (success, _, stderr) = common::shadingmap(&["--quiet", "info", text(&capture)]);
    assert!(!success && stderr.contains("error:"), "{stderr}");
}

#[test]
fn info_reads_a_map_from_standard_input() {
    let root = tempfile::tempdir().unwrap();
    let capture = root.path().join("capture");
    common::write_lp_capture(&capture, &common::ten_levels(), (24, 24));
    let output = root.path().join("material");
    let (success, _, stderr) =
        common::shadingmap(&["build", text(&capture), "-o", text(&output), "--size", "16"]);
    assert!(success, "{stderr}");
    let map = std::fs::File::open(output.join("shading_map.exr")).unwrap();
    let piped = std::process::Command::new(env!("CARGO_BIN_EXE_shadingmap"))
        .args(["info", "-"])
        .stdin(map)
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&piped.stdout);
    assert!(piped.status.success(), "{piped:?}");
    assert!(stdout.starts_with("16x16 texels"), "{stdout}");
}

#[test]
fn a_reader_that_goes_away_keeps_the_outputs_and_two_standard_outputs_are_refused() {
    let root = tempfile::tempdir().unwrap();
    let capture = root.path().join("capture");
    common::write_lp_capture(&capture, &common::ten_levels(), (24, 24));
    let output = root.path().join("material");
    // `build ... | grep -q wrote`: the reader leaves at once; the build still lands whole.
    let mut child = std::process::Command::new(env!("CARGO_BIN_EXE_shadingmap"))
        .args(["build", text(&capture), "-o", text(&output), "--size", "16"])
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::null())
        .spawn()
        .unwrap();
    drop(child.stdout.take());
    let status = child.wait().unwrap();
    assert!(matches!(status.code(), Some(0 | 141)), "{status:?}");
    assert!(output.join("material.json").is_file());
    assert!(output.join("shading_map.exr").is_file());
    let map = output.join("shading_map.exr");
    let (success, _, stderr) = common::shadingmap(&[
        "compress",
        text(&map),
        "-o",
        "-",
        "--error-map",
        "/dev/stdout",
    ]);
    assert!(
        !success && stderr.contains("already goes to standard output"),
        "{stderr}"
    );
}

#[test]
fn generate_build_info_and_render_work_together() {
    let folder = tempfile::tempdir().unwrap();
    let capture = folder.path().join("capture");
    let material = folder.path().join("material");
    let (success, _, stderr) =
        common::shadingmap(&["generate", "weave", "-o", text(&capture), "--size", "64"]);
    assert!(success, "{stderr}");
    assert!(capture.join("capture.json").is_file());

    let (success, stdout, stderr) = common::shadingmap(&[
        "build",
        text(&capture),
        "-o",
        text(&material),
        "--size",
        "48",
        "--slices",
        "6",
    ]);
    assert!(success, "{stderr}");
    assert!(stdout.contains("using 10 of 10 images"), "{stdout}");
    for file in [
        "shading_map.exr",
        "material.json",
        "preview.png",
        "slices/slice_05.png",
    ] {
        assert!(material.join(file).is_file(), "{file} missing");
    }
    let record: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(material.join("material.json")).unwrap())
            .unwrap();
    assert_eq!(record["slices"], 6);
    assert_eq!(record["size"], serde_json::json!([48, 48]));
    assert_eq!(record["source_images"].as_array().unwrap().len(), 10);

    let map = material.join("shading_map.exr");
    let (success, stdout, _) = common::shadingmap(&["info", text(&map), "--json"]);
    assert!(success);
    let info: serde_json::Value = serde_json::from_str(&stdout).unwrap();
    assert_eq!(info["slices"], 6);
    assert_eq!(info["width"], 48);
    let (success, stdout, _) = common::shadingmap(&["info", text(&map)]);
    assert!(success && stdout.contains("a_max"), "{stdout}");

    for (name, extra) in [
        (
            "sphere.png",
            vec!["--size", "32", "--brdf", "phong:exponent=60"],
        ),
        (
            "plane.png",
            vec![
                "--size",
                "32",
                "--scene",
                "plane",
                "--technique",
                "angular",
                "--fov",
                "40",
            ],
        ),
        ("sphere.exr", vec!["--technique", "lit", "--size", "40x24"]),
    ] {
        let output = folder.path().join(name);
        let mut arguments = vec!["render", text(&map), "-o", text(&output), "--spp", "1"];
        arguments.extend(extra);
        let (success, stdout, stderr) = common::shadingmap(&arguments);
        assert!(success, "{name}: {stderr}");
        assert!(stdout.contains("rendered"), "{stdout}");
        assert!(output.is_file());
    }
    let exr = shadingmap::io::exr_image::read_exr_rgb(&folder.path().join("sphere.exr")).unwrap();
    assert_eq!((exr.width, exr.height), (40, 24));

    // Compress, with a heat map, and render the compressed map.
    let compressed = folder.path().join("compressed.exr");
    let heat = folder.path().join("heat.png");
    let (success, stdout, stderr) = common::shadingmap(&[
        "compress",
        text(&map),
        "-o",
        text(&compressed),
        "--model",
        "power-free",
        "--precision",
        "u8",
        "--error-map",
        text(&heat),
    ]);
    assert!(success, "{stderr}");
    assert!(
        stdout.contains("rms") && compressed.is_file() && heat.is_file(),
        "{stdout}"
    );
    let render_output = folder.path().join("from-compressed.png");
    let (success, _, stderr) = common::shadingmap(&[
        "render",
        text(&compressed),
        "-o",
        text(&render_output),
        "--size",
        "24",
        "--spp",
        "1",
    ]);
    assert!(success && render_output.is_file(), "{stderr}");
    let (success, _, stderr) = common::shadingmap(&[
        "compress",
        text(&map),
        "-o",
        text(&folder.path().join("x.exr")),
        "--model",
        "pca:12",
    ]);
    assert!(
        !success && stderr.contains("at most the slice count"),
        "{stderr}"
    );

    // A bad BRDF fails with its expected syntax and writes nothing.
    let output = folder.path().join("never.png");
    let (success, _, stderr) = common::shadingmap(&[
        "render",
        text(&map),
        "-o",
        text(&output),
        "--brdf",
        "velvet",
    ]);
    assert!(!success && stderr.contains("expected lambert"), "{stderr}");
    assert!(!output.exists());
}

#[test]
#[ignore = "slow tier: cargo test -- --include-ignored"]
fn the_real_captures_build_with_their_quirks() {
    for name in ["realrti-item1", "realrti-item4"] {
        let Some(capture) = common::shared_capture(name) else {
            continue;
        };
        let folder = tempfile::tempdir().unwrap();
        let (success, stdout, stderr) = common::shadingmap(&[
            "build",
            text(&capture),
            "-o",
            text(folder.path()),
            "--size",
            "96",
        ]);
        assert!(success, "{name}: {stderr}");
        assert!(stdout.contains("the arc at azimuth"), "{stdout}");
        let (success, stdout, stderr) = common::shadingmap(&[
            "build",
            text(&capture),
            "-o",
            text(folder.path()),
            "--size",
            "64",
            "--all-lights",
        ]);
        assert!(success, "{name}: {stderr}");
        assert!(stdout.contains("using all"), "{stdout}");
    }
}

#[test]
fn json_means_the_same_for_every_command() {
    let folder = tempfile::tempdir().unwrap();
    let capture = folder.path().join("capture");
    common::write_lp_capture(&capture, &common::ten_levels(), (24, 24));
    let material = folder.path().join("material");
    let parse = |stdout: &str| -> serde_json::Value {
        serde_json::from_str(stdout).unwrap_or_else(|e| panic!("{e}: {stdout}"))
    };

    // To standard output: only the report goes there, the words go to standard error.
    let (success, stdout, stderr) = common::shadingmap(&[
        "build",
        text(&capture),
        "-o",
        text(&material),
        "--size",
        "16",
        "--json",
    ]);
    assert!(success, "{stderr}");
    let build = parse(&stdout);
    assert_eq!(build["slices"], 8);
    assert!(build["files"]
        .as_array()
        .unwrap()
        .contains(&"shading_map.exr".into()));
    assert!(stderr.contains("wrote"), "{stderr}");

    let map = material.join("shading_map.exr");
    let compressed = folder.path().join("c.exr");
    let (success, stdout, stderr) =
        common::shadingmap(&["compress", text(&map), "-o", text(&compressed), "--json"]);
    assert!(success, "{stderr}");
    let report = parse(&stdout);
    assert_eq!(report["model"], "power");
    assert!(report["rms"].as_f64().unwrap() > 0.0);

    // To a file, beside the words; and what -q silences is the words, not the data.
    let manifest = folder.path().join("export.json");
    let (success, stdout, stderr) = common::shadingmap(&[
        "export",
        text(&material),
        "-o",
        text(&folder.path().join("export")),
        &format!("--json={}", manifest.display()),
    ]);
    assert!(success, "{stderr}");
    assert!(stdout.contains("wrote"), "{stdout}");
    let exported = parse(&std::fs::read_to_string(&manifest).unwrap());
    assert!(!exported["files"].as_array().unwrap().is_empty());
    let (success, stdout, stderr) = common::shadingmap(&["info", text(&map), "--json", "-q"]);
    assert!(success, "{stderr}");
    assert_eq!(parse(&stdout)["slices"], 8);
}

#[test]
fn errors_are_coloured_on_a_terminal_only_and_never_with_no_color() {
    // `script` gives the command a terminal (util-linux; where it is missing, say so).
    if std::process::Command::new("script")
        .arg("--version")
        .output()
        .is_err()
    {
        eprintln!("skipped: no `script` to give the command a terminal");
        return;
    }
    let on_a_terminal_with = |arguments: &str, no_color: Option<&str>| {
        let mut command = std::process::Command::new("script");
        command
            .args(["-qec"])
            .arg(format!("{} {arguments}", env!("CARGO_BIN_EXE_shadingmap")))
            .arg("/dev/null")
            .env("TERM", "xterm")
            .env_remove("NO_COLOR");
        if let Some(value) = no_color {
            command.env("NO_COLOR", value);
        }
        let output = command.output().unwrap();
        String::from_utf8_lossy(&output.stdout).into_owned()
    };
    let on_a_terminal = |no_color| on_a_terminal_with("info /nonexistent.exr", no_color);
    let coloured = on_a_terminal(None);
    assert!(coloured.contains("\u{1b}[1;31merror:"), "{coloured:?}");
    // The argument parser's errors too.
    let parser = on_a_terminal_with("info --no-such-option", None);
    assert!(
        parser.contains("\u{1b}[1;31merror:\u{1b}[0m unexpected argument"),
        "{parser:?}"
    );
    let plain = on_a_terminal(Some("1"));
    assert!(
        plain.contains("error:") && !plain.contains('\u{1b}'),
        "{plain:?}"
    );
    // Piped, never.
    let (_, _, stderr) = common::shadingmap(&["info", "/nonexistent.exr"]);
    assert!(stderr.starts_with("error:"), "{stderr:?}");
}
