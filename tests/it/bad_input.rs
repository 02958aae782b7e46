//! Bad input through the command line: each case fails with a one-line reason that says what
//! was wrong, and writes nothing.

use crate::common;

use std::path::Path;
use std::process::Command;

use exr::prelude::*;

/// Runs `shadingmap build CAPTURE -o OUT ARGS`; returns (success, stdout, stderr).
fn build(capture: &Path, output: &Path, extra: &[&str]) -> (bool, String, String) {
    let result = Command::new(env!("CARGO_BIN_EXE_shadingmap"))
        .arg("build")
        .arg(capture)
        .arg("-o")
        .arg(output)
        .args(extra)
        .output()
        .unwrap();
    (
        result.status.success(),
        String::from_utf8_lossy(&result.stdout).into_owned(),
        String::from_utf8_lossy(&result.stderr).into_owned(),
    )
}

/// The build fails, says `expected` in its one error line, and leaves nothing behind.
fn assert_refused(capture: &Path, extra: &[&str], expected: &str) {
    let output_root = tempfile::tempdir().unwrap();
    let output = output_root.path().join("out");
    let (success, _, stderr) = build(capture, &output, extra);
    assert!(!success, "the build should fail");
    let errors: Vec<&str> = stderr.lines().filter(|l| l.starts_with("error:")).collect();
    assert_eq!(errors.len(), 1, "{stderr}");
    assert!(
        errors[0].contains(expected),
        "expected {expected:?} in {stderr}"
    );
    assert!(!stderr.contains("panicked"), "{stderr}");
    assert!(
        common::files_under(output_root.path()).is_empty(),
        "wrote files"
    );
}

#[test]
fn an_empty_folder() {
    let folder = tempfile::tempdir().unwrap();
    assert_refused(folder.path(), &[], "no capture.json or dirs.lp");
}

#[test]
fn a_folder_that_does_not_exist() {
    assert_refused(Path::new("/nonexistent/capture"), &[], "not a folder");
}

#[test]
fn a_single_image() {
    let folder = tempfile::tempdir().unwrap();
    common::write_lp_capture(folder.path(), &[(0.5, 45.0)], (16, 16));
    assert_refused(folder.path(), &[], "at least 2 images");
}

#[test]
fn images_of_different_sizes() {
    let folder = tempfile::tempdir().unwrap();
    common::write_lp_capture(folder.path(), &common::ten_levels(), (16, 16));
    common::write_png(
        &folder.path().join("image03.png"),
        &common::patterned_image(16, 15, 0.4),
    );
    assert_refused(folder.path(), &[], "must share one size");
}

/// One rule for every selection: the missing image is left out, by name, and the rest build;
/// `--exclude` leaves one out by hand, and naming an image the light file lacks is refused.
#[test]
fn a_light_file_naming_a_missing_image_leaves_it_out() {
    let folder = tempfile::tempdir().unwrap();
    common::write_lp_capture(folder.path(), &common::ten_levels(), (16, 16));
    std::fs::remove_file(folder.path().join("image04.png")).unwrap();
    for extra in [&[][..], &["--all-lights"], &["--exclude", "image05.png"]] {
        let output = tempfile::tempdir().unwrap();
        let (success, _, stderr) = build(folder.path(), output.path(), extra);
        assert!(success, "{extra:?}: {stderr}");
        assert!(
            stderr.contains("image04.png, which does not exist: left out"),
            "{extra:?}: {stderr}"
        );
        let record: serde_json::Value = serde_json::from_str(
            &std::fs::read_to_string(output.path().join("material.json")).unwrap(),
        )
        .unwrap();
        let used = record["source_images"].as_array().unwrap().len();
        assert_eq!(used, if extra.len() == 2 { 8 } else { 9 }, "{extra:?}");
    }
    assert_refused(folder.path(), &["--exclude", "image99.png"], "image99.png");
}

#[test]
fn a_light_file_whose_count_disagrees_with_its_rows_still_builds() {
    let folder = tempfile::tempdir().unwrap();
    common::write_lp_capture(folder.path(), &common::ten_levels(), (16, 16));
    let light_file = folder.path().join("dirs.lp");
    let text = std::fs::read_to_string(&light_file).unwrap();
    std::fs::write(&light_file, text.replacen("10\n", "12  \n\n", 1)).unwrap();
    let output = tempfile::tempdir().unwrap();
    let (success, _, stderr) = build(folder.path(), output.path(), &[]);
    assert!(success, "{stderr}");
    assert!(stderr.contains("count line says 12"), "{stderr}");
    assert!(output.path().join("shading_map.exr").is_file());
}

#[test]
fn a_corrupt_png() {
    let folder = tempfile::tempdir().unwrap();
    common::write_lp_capture(folder.path(), &common::ten_levels(), (16, 16));
    let mut bytes = std::fs::read(folder.path().join("image02.png")).unwrap();
    bytes.truncate(bytes.len() / 2);
    std::fs::write(folder.path().join("image02.png"), bytes).unwrap();
    assert_refused(folder.path(), &[], "cannot decode image");
}

fn write_exr_capture(folder: &Path, poison: f32) {
    let mut images = Vec::new();
    for (index, elevation) in [20.0f32, 50.0, 80.0].into_iter().enumerate() {
        let name = format!("light{index}.exr");
        let level = 0.2 + index as f32 * 0.5;
        let channels = SpecificChannels::rgb(move |position: Vec2<usize>| {
            let value = if index == 1 && position.x() == 3 && position.y() == 2 {
                poison
            } else {
                level
            };
            (value, value, value)
        });
        Image::from_channels((8, 8), channels)
            .write()
            .to_file(folder.join(&name))
            .unwrap();
        images.push(format!(
            "{{\"file\": \"{name}\", \"elevation_deg\": {elevation}}}"
        ));
    }
    let description = format!("{{\"images\": [{}]}}", images.join(","));
    std::fs::write(folder.join("capture.json"), description).unwrap();
}

#[test]
fn an_exr_with_nan_or_negative_radiance() {
    for (poison, shown) in [(f32::NAN, "NaN"), (-0.5, "-0.5")] {
        let folder = tempfile::tempdir().unwrap();
        write_exr_capture(folder.path(), poison);
        assert_refused(
            folder.path(),
            &[],
            &format!("pixel (3, 2) channel R is {shown}"),
        );
    }
    // The same capture without the poison builds: HDR input works.
    let folder = tempfile::tempdir().unwrap();
    write_exr_capture(folder.path(), 3.0);
    let output = tempfile::tempdir().unwrap();
    let (success, _, stderr) = build(folder.path(), output.path(), &[]);
    assert!(success, "{stderr}");
}

#[test]
fn an_all_black_capture() {
    let folder = tempfile::tempdir().unwrap();
    common::write_lp_capture(
        folder.path(),
        &[(0.0, 20.0), (0.0, 50.0), (0.0, 80.0)],
        (16, 16),
    );
    assert_refused(folder.path(), &[], "the capture is black");
}

#[test]
fn a_crop_outside_the_image() {
    let folder = tempfile::tempdir().unwrap();
    common::write_lp_capture(folder.path(), &common::ten_levels(), (16, 16));
    assert_refused(
        folder.path(),
        &["--crop", "8,8,10,4"],
        "does not fit inside the 16x16 image",
    );
    assert_refused(folder.path(), &["--crop", "8,8"], "X,Y,W,H");
}

#[test]
fn one_slice() {
    let folder = tempfile::tempdir().unwrap();
    common::write_lp_capture(folder.path(), &common::ten_levels(), (16, 16));
    assert_refused(
        folder.path(),
        &["--slices", "1"],
        "slice count 1: expected 2 to 256",
    );
}

#[test]
fn a_corrupt_light_file_or_description() {
    let folder = tempfile::tempdir().unwrap();
    common::write_lp_capture(folder.path(), &common::ten_levels(), (16, 16));
    std::fs::write(
        folder.path().join("dirs.lp"),
        "2\nimage00.png 0.1 0.2\nimage01.png 0 0 1\n",
    )
    .unwrap();
    assert_refused(folder.path(), &[], "line 2");
    std::fs::write(
        folder.path().join("capture.json"),
        "{\"images\": [{\"file\": 3}]}",
    )
    .unwrap();
    assert_refused(folder.path(), &[], "capture description");
}
