//! A fourth round of hostile input, run against round three's fixes: outputs that meet through
//! a dangling link or standard output, names that forge lines, streams without end, the
//! evaluation's outputs, numbers rounded before their check, foreign records, zombies.

use super::{assert_refused, built_material, shadingmap, shadingmap_with, text};

use std::io::Read;
use std::process::{Command, Stdio};

#[test]
fn outputs_that_meet_through_a_dangling_link_or_standard_output_are_refused() {
    let (root, _, map) = built_material();
    // err.png names out.exr, which neither exists yet: both would land in one file.
    let out = root.path().join("out.exr");
    let heat = root.path().join("err.png");
    std::os::unix::fs::symlink(&out, &heat).unwrap();
    let outcome = shadingmap(&[
        "compress",
        text(&map),
        "-o",
        text(&out),
        "--error-map",
        text(&heat),
    ]);
    assert_refused(&outcome, "it is also the output");
    assert!(!out.exists());

    // `-o -` where standard output is the input itself (`1<>map.exr`).
    let input = root.path().join("in.exr");
    std::fs::copy(&map, &input).unwrap();
    let before = std::fs::read(&input).unwrap();
    let onto_input = std::fs::OpenOptions::new()
        .read(true)
        .write(true)
        .open(&input)
        .unwrap();
    let output = Command::new(env!("CARGO_BIN_EXE_shadingmap"))
        .args(["render", text(&input), "-o", "-", "--size", "8"])
        .stdout(onto_input)
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert_eq!(output.status.code(), Some(1), "{stderr}");
    assert!(stderr.contains("is the input"), "{stderr}");
    assert_eq!(std::fs::read(&input).unwrap(), before);
}

#[test]
fn a_reader_that_leaves_standard_output_ends_the_command_quietly() {
    let (_root, _, map) = built_material();
    let mut child = Command::new(env!("CARGO_BIN_EXE_shadingmap"))
        .args(["render", text(&map), "-o", "-", "--size", "1024"])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let mut first = [0u8; 8];
    child.stdout.take().unwrap().read_exact(&mut first).unwrap();
    // The pipe's read end is dropped here, with most of the image (far more than a pipe
    // holds) unread.
    let output = child.wait_with_output().unwrap();
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert_eq!(output.status.code(), Some(141), "{stderr}");
    assert!(!stderr.contains("error"), "{stderr}");
}

#[test]
fn names_cannot_forge_lines_or_colours_and_streams_have_an_end() {
    let (root, _, map) = built_material();
    let forged = root.path().join("y\u{1b}[2J\nerror: forged.png");
    let outcome = shadingmap(&["render", text(&map), "-o", text(&forged), "--size", "8"]);
    assert_eq!(outcome.code, Some(0), "{}", outcome.stderr);
    assert!(forged.is_file());
    assert!(!outcome.stdout.contains('\u{1b}'), "{:?}", outcome.stdout);
    assert!(
        !outcome
            .stdout
            .lines()
            .any(|line| line.starts_with("error:")),
        "{:?}",
        outcome.stdout
    );

    // A stream past the memory any map could be read in is refused, not copied to the end.
    let mut child = Command::new(env!("CARGO_BIN_EXE_shadingmap"))
        .args(["info", "-"])
        .env("SHADINGMAP_MEMORY_LIMIT_MB", "1")
        .stdin(std::fs::File::open("/dev/zero").unwrap())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let started = std::time::Instant::now();
    while child.try_wait().unwrap().is_none() {
        if started.elapsed() > std::time::Duration::from_secs(60) {
            let _ = child.kill();
            panic!("info - < /dev/zero still copied after a minute");
        }
        std::thread::sleep(std::time::Duration::from_millis(20));
    }
    let output = child.wait_with_output().unwrap();
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert_eq!(output.status.code(), Some(1), "{stderr}");
    assert!(stderr.contains("the memory available"), "{stderr}");
}

#[test]
fn the_evaluation_writes_by_the_rules_every_command_keeps() {
    let (root, _, map) = built_material();
    let material = map.parent().unwrap();
    let eval = |extra: &[&str]| {
        let mut args = vec!["eval", "--size", "16", "--materials", "stone"];
        args.extend_from_slice(extra);
        shadingmap(&args)
    };
    let outcome = eval(&["--out", text(material)]);
    assert_refused(&outcome, "it holds material.json");
    let outcome = eval(&["--out", "-"]);
    assert_refused(&outcome, "standard output, which cannot hold a folder");
    let json = format!("--json={}", material.join("material.json").display());
    assert_refused(&eval(&[&json]), "it is a part of the material");
    let papers = root.path().join("papers");
    std::fs::create_dir(&papers).unwrap();
    std::fs::write(papers.join("draft.tex"), b"chapter 1").unwrap();
    assert_refused(&eval(&["--out", text(&papers)]), "it holds draft.tex");
    // Values of the held-out arc are checked where no capture is held out too.
    assert_refused(&eval(&["--arc-tolerance", "0"]), "arc tolerance");
    // Fewer slices than a PCA has components: that model is left out, the rest compared.
    let sheet = root.path().join("sheet");
    let outcome = eval(&["--slices", "3", "--out", text(&sheet)]);
    assert_eq!(outcome.code, Some(0), "{}", outcome.stderr);
    assert!(sheet.join("contact-sheet.png").is_file());
    let outcome = eval(&["--slices", "3", "--out", text(&sheet)]);
    assert_eq!(outcome.code, Some(0), "a contact sheet of ours is replaced");
}

#[test]
fn numbers_are_checked_as_typed_and_side_files_stay_out_of_materials() {
    let (root, capture, map) = built_material();
    let render = root.path().join("r.png");
    for (option, value, expected) in [
        (
            "--light-elevation",
            "1e300",
            "1e300 is beyond the numbers it takes",
        ),
        (
            "--exposure",
            "-1e300",
            "-1e300 is beyond the numbers it takes",
        ),
        ("--repeat", "1e38", "invalid uv repeat"),
        (
            "--rho",
            "1.00000001e10",
            "expected a number from 1e-30 to 1e10",
        ),
    ] {
        let outcome = shadingmap(&["render", text(&map), "-o", text(&render), option, value]);
        assert_refused(&outcome, expected);
    }
    let outcome = shadingmap(&[
        "render",
        text(&map),
        "-o",
        text(&render),
        "--rho",
        "1e-30",
        "--size",
        "8",
    ]);
    assert_eq!(
        outcome.code,
        Some(0),
        "the smallest rho, as typed: {}",
        outcome.stderr
    );

    // A project saved into another material's folder would replace its record.
    let other = root.path().join("other");
    let outcome = shadingmap(&["build", text(&capture), "-o", text(&other), "--size", "8"]);
    assert_eq!(outcome.code, Some(0), "{}", outcome.stderr);
    let outcome = shadingmap(&[
        "build",
        text(&capture),
        "-o",
        text(&root.path().join("third")),
        "--size",
        "8",
        "--save-project",
        text(&other.join("material.json")),
    ]);
    assert_refused(&outcome, "it is a part of the material");
    assert!(std::fs::read_to_string(other.join("material.json"))
        .unwrap()
        .contains("\"files\""));

    // A record of someone else's does not make a folder of theirs ours.
    let thesis = root.path().join("thesis");
    std::fs::create_dir_all(thesis.join("docs")).unwrap();
    std::fs::write(thesis.join("docs/thesis.txt"), b"years").unwrap();
    std::fs::write(
        thesis.join("material.json"),
        r#"{"files": ["docs/thesis.txt"]}"#,
    )
    .unwrap();
    let outcome = shadingmap(&["build", text(&capture), "-o", text(&thesis), "--size", "8"]);
    assert_refused(&outcome, "not one this tool wrote");
    assert!(thesis.join("docs/thesis.txt").is_file());

    // A file browser's litter does not make a sample's folder the user's.
    let sample = root.path().join("sample");
    let generate = ["generate", "weave", "--size", "16", "-o", text(&sample)];
    assert_eq!(shadingmap(&generate).code, Some(0));
    std::fs::write(sample.join(".DS_Store"), b"x").unwrap();
    let outcome = shadingmap(&generate);
    assert_eq!(outcome.code, Some(0), "{}", outcome.stderr);
}

#[test]
fn help_into_a_full_or_closed_standard_output_is_an_error() {
    if std::path::Path::new("/dev/full").exists() {
        for args in [
            &["--help"][..],
            &["--version"],
            &["build", "--help"],
            &["man"],
        ] {
            let output = Command::new(env!("CARGO_BIN_EXE_shadingmap"))
                .args(args)
                .stdout(
                    std::fs::OpenOptions::new()
                        .write(true)
                        .open("/dev/full")
                        .unwrap(),
                )
                .output()
                .unwrap();
            assert_eq!(output.status.code(), Some(1), "{args:?}");
        }
    }
    let output = Command::new("sh")
        .args(["-c", "exec \"$0\" completions bash >&-"])
        .arg(env!("CARGO_BIN_EXE_shadingmap"))
        .output()
        .unwrap();
    assert_eq!(output.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&output.stderr).contains("standard output is closed"));
}

#[test]
fn a_zombie_runs_leftovers_are_reclaimed_at_once() {
    let (root, _, map) = built_material();
    // Killed, and not yet waited for: a zombie, whose /proc entry is still there.
    let mut child = Command::new("sleep").arg("30").spawn().unwrap();
    let zombie = child.id();
    child.kill().unwrap();
    std::thread::sleep(std::time::Duration::from_millis(100));
    let leftover = root.path().join(format!(".smtmp-{zombie}-0.exr"));
    std::fs::write(&leftover, vec![0u8; 4096]).unwrap();
    let outcome = shadingmap_with(
        &[
            "compress",
            text(&map),
            "-o",
            text(&root.path().join("c.exr")),
        ],
        &[],
    );
    assert_eq!(outcome.code, Some(0), "{}", outcome.stderr);
    assert!(!leftover.exists(), "a zombie's temporary was left");
    child.wait().unwrap();
}

#[test]
fn round_five_the_words_the_brdf_and_an_empty_stream() {
    let (root, _, map) = built_material();
    // What a command says, where standard output is its input, would overwrite it.
    let input = root.path().join("m.exr");
    std::fs::copy(&map, &input).unwrap();
    let before = std::fs::read(&input).unwrap();
    let onto_input = std::fs::OpenOptions::new()
        .read(true)
        .write(true)
        .open(&input)
        .unwrap();
    let output = Command::new(env!("CARGO_BIN_EXE_shadingmap"))
        .args([
            "compress",
            text(&input),
            "-o",
            text(&root.path().join("c.exr")),
        ])
        .stdout(onto_input)
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert_eq!(output.status.code(), Some(1), "{stderr}");
    assert!(stderr.contains("standard output is the input"), "{stderr}");
    assert_eq!(std::fs::read(&input).unwrap(), before);

    // BRDF parameters read wide: beyond f32, or rounding to 0, named as typed.
    for brdf in ["phong:exponent=1e39", "lambert:albedo=1e-300"] {
        let outcome = shadingmap(&[
            "render",
            text(&map),
            "-o",
            text(&root.path().join("r.png")),
            "--brdf",
            brdf,
        ]);
        assert_refused(&outcome, "within f32's range");
    }

    let output = Command::new(env!("CARGO_BIN_EXE_shadingmap"))
        .args(["info", "-"])
        .stdin(Stdio::null())
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert!(stderr.contains("standard input is empty"), "{stderr}");
}

#[test]
fn round_six_numbers_named_as_typed_lists_without_repeats_and_a_materials_own_record() {
    let (root, capture, map) = built_material();
    let material = map.parent().unwrap();
    let picture = root.path().join("r.png");
    // A light's number that overflows f32 is named, not called bad syntax.
    let outcome = shadingmap(&[
        "render",
        text(&map),
        "-o",
        text(&picture),
        "--light",
        "directional:45,0,1e300",
    ]);
    assert_refused(&outcome, "(1e300 is not)");
    // --exclude of an image the light file does not list is an image to exclude.
    let outcome = shadingmap(&[
        "build",
        text(&capture),
        "-o",
        text(&root.path().join("other")),
        "--exclude",
        "missing.png",
    ]);
    assert_refused(&outcome, "invalid image to exclude missing.png");
    // A list that names one value twice, in every command that takes one.
    let export = root.path().join("export");
    for (args, said) in [
        (
            vec![
                "export",
                text(&map),
                "-o",
                text(&export),
                "--format",
                "shader,shader",
            ],
            "--format names shader twice",
        ),
        (
            vec!["eval", "--materials", "weave,weave", "--size", "16"],
            "--materials names weave twice",
        ),
        (
            vec!["eval", "--sectors", "--azimuth-sectors", "2,2"],
            "--azimuth-sectors names 2 twice",
        ),
        (
            vec![
                "bench",
                "compress",
                "--models",
                "power,power",
                "--map",
                text(&map),
            ],
            "--models names power twice",
        ),
        (
            vec!["bench", "compress", "--frames", "20", "--map", text(&map)],
            "serves `bench editor` only",
        ),
        (
            vec!["eval", "--holdout", text(&capture), "--out", text(&export)],
            "--out belongs to the ground truth",
        ),
        (
            vec![
                "eval",
                "--holdout",
                text(&capture),
                "--out",
                text(&export),
                "--materials",
                "weave",
            ],
            "--out and --materials belong to the ground truth",
        ),
    ] {
        assert_refused(&shadingmap(&args), said);
    }
    assert!(!export.exists());
    // A material folder's own record exports the folder (it is no project).
    let record = material.join("material.json");
    let outcome = shadingmap(&[
        "export",
        text(&record),
        "-o",
        text(&export),
        "--format",
        "shader",
    ]);
    assert_eq!(outcome.code, Some(0), "{}", outcome.stderr);
    assert!(export.join("shading_map.wgsl").is_file());
    // A whole number too large for its field is named with the field's range.
    let project = root.path().join("project.json");
    std::fs::write(
        &project,
        format!(
            r#"{{"version": 2, "capture": {:?}, "build": {{"size": 1180591620717411303424}}}}"#,
            capture
        ),
    )
    .unwrap();
    let outcome = shadingmap(&["run", text(&project), "-o", text(&root.path().join("run"))]);
    assert_refused(&outcome, "expected a whole number from 0 to 4294967295");
}
