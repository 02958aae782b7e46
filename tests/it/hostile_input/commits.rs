//! Round three's last holes, around the moment a command puts its outputs in place: files of
//! the user's inside a material folder, folders a failed command made, lines that named
//! outputs before they were made, a standard output closed before the command started, and
//! metadata fields this version does not know.

use super::{assert_refused, built_material, shadingmap, text};

use std::path::Path;
use std::process::Command;

#[test]
fn a_rebuild_keeps_the_files_its_material_does_not_list() {
    let (root, capture, map) = built_material();
    let material = map.parent().unwrap().to_path_buf();
    let retouched = material.join("slices/retouched.psd");
    std::fs::write(&retouched, b"an afternoon's work").unwrap();
    // A step of the run made by hand, then the rebuild: both are kept.
    let compressed = material.join("compressed.exr");
    let outcome = shadingmap(&["compress", text(&map), "-o", text(&compressed)]);
    assert_eq!(outcome.code, Some(0), "{}", outcome.stderr);
    let rebuild = [
        "build",
        text(&capture),
        "-o",
        text(&material),
        "--size",
        "12",
    ];
    let outcome = shadingmap(&rebuild);
    assert_eq!(outcome.code, Some(0), "{}", outcome.stderr);
    assert!(outcome.stderr.contains("kept"), "{}", outcome.stderr);
    assert_eq!(std::fs::read(&retouched).unwrap(), b"an afternoon's work");
    assert!(compressed.is_file());
    let record = std::fs::read_to_string(material.join("material.json")).unwrap();
    assert!(
        !record.contains("retouched"),
        "the record lists the material's own files"
    );
    let rebuilt = shadingmap::read_shading_map(&map).unwrap();
    assert_eq!(rebuilt.first().width(), 12, "the new map is in place");
    // And again: a kept file is kept every time.
    let outcome = shadingmap(&rebuild);
    assert_eq!(outcome.code, Some(0), "{}", outcome.stderr);
    assert_eq!(std::fs::read(&retouched).unwrap(), b"an afternoon's work");

    // An export's folder is the same (an engine's .meta beside each asset).
    let export = root.path().join("export");
    let outcome = shadingmap(&["export", text(&material), "-o", text(&export)]);
    assert_eq!(outcome.code, Some(0), "{}", outcome.stderr);
    let meta = export.join("shading_map.ktx2.meta");
    std::fs::write(&meta, b"the engine's").unwrap();
    let outcome = shadingmap(&["export", text(&material), "-o", text(&export)]);
    assert_eq!(outcome.code, Some(0), "{}", outcome.stderr);
    assert_eq!(std::fs::read(&meta).unwrap(), b"the engine's");

    // A folder without a record of ours is never replaced.
    let documents = root.path().join("documents");
    std::fs::create_dir(&documents).unwrap();
    std::fs::write(documents.join("letter.txt"), b"keep").unwrap();
    let outcome = shadingmap(&[
        "build",
        text(&capture),
        "-o",
        text(&documents),
        "--size",
        "8",
    ]);
    assert_refused(&outcome, "not one this tool wrote");
    assert!(documents.join("letter.txt").is_file());
}

#[test]
fn a_project_runs_folder_lists_every_file_it_holds() {
    let (root, capture, _) = built_material();
    let project = super::saved_project(root.path(), &capture);
    let material = root.path().join("made");
    for _ in 0..2 {
        // The second run replaces the first: every file the first wrote is listed.
        let outcome = shadingmap(&["run", text(&project), "-o", text(&material)]);
        assert_eq!(outcome.code, Some(0), "{}", outcome.stderr);
    }
    assert!(material.join("render.png").is_file());
}

#[test]
fn a_failed_command_leaves_no_folder_it_made_and_says_nothing_was_written() {
    let (root, capture, _) = built_material();
    let deep = root.path().join("made/for/this");
    let outcome = shadingmap(&[
        "build",
        text(&capture),
        "-o",
        text(&deep.join("material")),
        "--size",
        "16",
        "--save-project",
        "/dev/full",
    ]);
    assert_refused(&outcome, "/dev/full");
    assert!(
        !root.path().join("made").exists(),
        "the folders made for the output stay after a failed command"
    );
    assert!(
        !outcome.stdout.contains("wrote"),
        "a line named an output that was never made: {}",
        outcome.stdout
    );
}

/// Runs the binary with its standard output closed (`>&-`), through the shell.
fn with_standard_output_closed(args: &[&str]) -> super::Outcome {
    let output = Command::new("sh")
        .arg("-c")
        .arg("exec \"$0\" \"$@\" >&-")
        .arg(env!("CARGO_BIN_EXE_shadingmap"))
        .args(args)
        .output()
        .unwrap();
    super::Outcome {
        code: output.status.code(),
        stdout: String::new(),
        stderr: String::from_utf8_lossy(&output.stderr).into_owned(),
    }
}

#[test]
fn a_standard_output_closed_at_start_is_no_place_to_write() {
    let (root, capture, map) = built_material();
    // Rust's runtime puts /dev/null in its place: the render would vanish, and succeed.
    let outcome = with_standard_output_closed(&["render", text(&map), "-o", "-", "--size", "8"]);
    assert_refused(&outcome, "standard output is closed");

    // Refused before the work: the lines that say what was written have nowhere to go.
    let material = root.path().join("unsaid");
    let build = [
        "build",
        text(&capture),
        "-o",
        text(&material),
        "--size",
        "16",
    ];
    let outcome = with_standard_output_closed(&build);
    assert_refused(&outcome, "or -q to say nothing");
    assert!(!material.exists());
    let quiet: Vec<&str> = build.iter().copied().chain(["-q"]).collect();
    let outcome = with_standard_output_closed(&quiet);
    assert_eq!(outcome.code, Some(0), "{}", outcome.stderr);
    assert!(material.join("shading_map.exr").is_file());
}

/// Renames a field of a file's JSON metadata in place (the same length, so the header's sizes
/// hold; OpenEXR headers carry no checksum).
fn rename_metadata_field(path: &Path, field: &str, renamed: &str) {
    assert_eq!(field.len(), renamed.len());
    let mut bytes = std::fs::read(path).unwrap();
    let quoted = format!("\"{field}\"");
    let at = bytes
        .windows(quoted.len())
        .position(|w| w == quoted.as_bytes())
        .unwrap_or_else(|| panic!("{field} is not in {}", path.display()));
    bytes[at + 1..at + 1 + renamed.len()].copy_from_slice(renamed.as_bytes());
    std::fs::write(path, bytes).unwrap();
}

#[test]
fn metadata_fields_this_version_does_not_know_are_refused_by_name() {
    let (root, _, map) = built_material();
    let crafted = root.path().join("crafted.exr");
    std::fs::copy(&map, &crafted).unwrap();
    // An optional field: without the check the map reads as if it had none.
    rename_metadata_field(&crafted, "source_azimuths_deg", "source_azimuths_xyz");
    assert_refused(
        &shadingmap(&["info", text(&crafted)]),
        "does not know (source_azimuths_xyz)",
    );

    let compressed = root.path().join("c.exr");
    let outcome = shadingmap(&["compress", text(&map), "-o", text(&compressed)]);
    assert_eq!(outcome.code, Some(0), "{}", outcome.stderr);
    rename_metadata_field(&compressed, "capture_brdf", "capture_brxf");
    let render = root.path().join("r.png");
    let outcome = shadingmap(&["render", text(&compressed), "-o", text(&render)]);
    assert_refused(&outcome, "does not know (capture_brxf)");
    assert!(!render.exists());
}

#[test]
fn a_preview_too_big_for_memory_is_named_as_the_preview_before_the_build() {
    let (root, capture, _) = built_material();
    let project = super::saved_project(root.path(), &capture);
    let mut json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&project).unwrap()).unwrap();
    json["build"]["preview_size"] = 16384.into();
    std::fs::write(&project, json.to_string()).unwrap();
    let outcome = super::shadingmap_with(
        &[
            "run",
            text(&project),
            "-o",
            text(&root.path().join("second")),
        ],
        &[("SHADINGMAP_MEMORY_LIMIT_MB", "500")],
    );
    assert_refused(&outcome, "the 16384x16384 preview (preview_size 16384)");
}
