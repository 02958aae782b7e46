//! Projects: the document's defaults, validation and file round trip; a run that keeps each
//! stage until a setting it depends on changes; and `shadingmap run` reproducing `build --tile`,
//! `compress` and `render` file for file.

use crate::common;

use std::path::{Path, PathBuf};
use std::process::Command;

use shadingmap::capture::crop::CropRect;
use shadingmap::capture::ImageOverride;
use shadingmap::compress::CompressionModel;
use shadingmap::project::{CompressionSettings, Project, ProjectRun, ProjectStage};
use shadingmap::synth::{CancelToken, MaskPolygon, MaskSource, SynthesisOptions};
use shadingmap::BrdfModel;

fn shadingmap(arguments: &[&str]) -> String {
    let output = Command::new(env!("CARGO_BIN_EXE_shadingmap"))
        .args(arguments)
        .output()
        .unwrap();
    assert!(
        output.status.success(),
        "{arguments:?}: {}",
        String::from_utf8_lossy(&output.stderr)
    );
    String::from_utf8_lossy(&output.stdout).into_owned()
}

fn text(path: &Path) -> &str {
    path.to_str().unwrap()
}

/// A small project on the bundled sample: quick to run, every stage on.
fn small_project() -> Project {
    let mut project = Project::for_capture(common::bundled_sample());
    project.build.size = Some(48);
    project.build.slices = shadingmap::SliceCount::Fixed(4);
    project.build.preview_size = 32;
    project.build.tile = Some(SynthesisOptions {
        patch: 16,
        overlap: 4,
        ..SynthesisOptions::new(64, 64)
    });
    project.render.width = 40;
    project.render.height = 40;
    project.render.samples_per_pixel = 1;
    project
}

fn run(session: &mut ProjectRun, project: &Project) -> Vec<ProjectStage> {
    session
        .run(project, &|_| {}, &CancelToken::default())
        .unwrap()
}

#[test]
fn a_run_remakes_only_the_stages_whose_settings_changed() {
    use ProjectStage::*;
    let mut project = small_project();
    let mut session = ProjectRun::new();
    assert_eq!(
        run(&mut session, &project),
        vec![Capture, Resample, Linearize, Tile, Preview, Compress, Render]
    );
    assert_eq!(run(&mut session, &project), vec![], "nothing changed");

    project.render.brdf = "phong:exponent=60".parse::<BrdfModel>().unwrap();
    let before = session.rendered().unwrap().clone();
    assert_eq!(run(&mut session, &project), vec![Render]);
    assert_ne!(
        session.rendered().unwrap(),
        &before,
        "the BRDF changed the image"
    );

    project.tone.exposure_stops = 1.0;
    assert_eq!(
        run(&mut session, &project),
        vec![],
        "tone mapping is applied when written"
    );

    project.compression = Some(CompressionSettings {
        model: CompressionModel::Pca { components: 2 },
        ..CompressionSettings::default()
    });
    assert_eq!(run(&mut session, &project), vec![Compress, Render]);

    project.build.tile.as_mut().unwrap().seed = 7;
    assert_eq!(
        run(&mut session, &project),
        vec![Tile, Preview, Compress, Render]
    );

    project.build.crop = Some(CropRect {
        x: 0,
        y: 0,
        width: 300,
        height: 300,
    });
    assert_eq!(
        run(&mut session, &project),
        vec![Resample, Linearize, Tile, Preview, Compress, Render]
    );

    project.compression = None;
    assert_eq!(run(&mut session, &project), vec![Render]);
    assert!(session.compressed().is_none());
}

#[test]
fn a_failed_stage_is_tried_again_and_keeps_what_came_before() {
    let mut project = small_project();
    let mut session = ProjectRun::new();
    run(&mut session, &project);
    // A mask that leaves no patch: tiling fails, the stages before it stay.
    project.build.tile_mask = Some(MaskSource::Polygons(vec![MaskPolygon {
        points: vec![[0.0, 0.0], [2.0, 0.0], [2.0, 2.0]],
        include: true,
    }]));
    let error = session
        .run(&project, &|_| {}, &CancelToken::default())
        .unwrap_err();
    assert!(error.to_string().contains("expected"), "{error}");
    project.build.tile_mask = None;
    assert_eq!(
        run(&mut session, &project),
        vec![
            ProjectStage::Tile,
            ProjectStage::Preview,
            ProjectStage::Compress,
            ProjectStage::Render
        ]
    );
}

#[test]
fn a_cancelled_run_stops_between_stages() {
    let cancel = CancelToken::default();
    cancel.cancel();
    let error = ProjectRun::new()
        .run(&small_project(), &|_| {}, &cancel)
        .unwrap_err();
    assert!(matches!(error, shadingmap::Error::Cancelled), "{error}");
}

#[test]
fn the_file_round_trips_with_paths_relative_to_it() {
    let folder = tempfile::tempdir().unwrap();
    let mut project = small_project();
    project.build.capture.overrides = vec![ImageOverride {
        file: "light_03.png".into(),
        exclude: true,
        elevation_deg: None,
        azimuth_deg: None,
    }];
    let mask = folder.path().join("masks/mask.json");
    project.build.tile_mask = Some(MaskSource::File(mask.clone()));
    let path = folder.path().join("projects/weave.json");
    std::fs::create_dir_all(path.parent().unwrap()).unwrap();
    project.write(&path).unwrap();

    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&path).unwrap()).unwrap();
    assert_eq!(json["version"], 2);
    assert_eq!(json["build"]["tile_mask"]["file"], "../masks/mask.json");
    let capture = PathBuf::from(json["capture"].as_str().unwrap());
    assert!(capture.is_relative(), "{capture:?}");
    assert_eq!(json["compression"]["model"], "power");
    assert!(json["render"]["brdf"]
        .as_str()
        .unwrap()
        .starts_with("phong:"));

    let read = Project::read(&path).unwrap();
    assert_eq!(
        read.capture.canonicalize().unwrap(),
        project.capture.canonicalize().unwrap()
    );
    let Some(MaskSource::File(read_mask)) = &read.build.tile_mask else {
        panic!("the mask was lost");
    };
    assert_eq!(std::path::absolute(read_mask).unwrap(), mask);
    let mut expected = project.clone();
    expected.capture = read.capture.clone();
    expected.build.tile_mask = read.build.tile_mask.clone();
    assert_eq!(read, expected);
}

#[test]
fn an_override_leaves_an_image_out_or_corrects_its_light() {
    let mut project = small_project();
    project.build.tile = None;
    let mut session = ProjectRun::new();
    run(&mut session, &project);
    assert_eq!(session.report().unwrap().source_images.len(), 10);
    project.build.capture.overrides = vec![
        ImageOverride {
            file: "light_00.png".into(),
            exclude: true,
            elevation_deg: None,
            azimuth_deg: None,
        },
        ImageOverride {
            file: "light_05.png".into(),
            exclude: false,
            elevation_deg: Some(61.5),
            azimuth_deg: None,
        },
    ];
    run(&mut session, &project);
    let report = session.report().unwrap();
    assert_eq!(report.source_images.len(), 9);
    assert!(report
        .source_images
        .iter()
        .all(|image| image.file != Path::new("light_00.png")));
    let corrected = report
        .source_images
        .iter()
        .find(|image| image.file == Path::new("light_05.png"))
        .unwrap();
    assert_eq!(corrected.elevation_deg, 61.5);

    project.build.capture.overrides[0].file = "no_such_image.png".into();
    let error = session
        .run(&project, &|_| {}, &CancelToken::default())
        .unwrap_err()
        .to_string();
    assert!(
        error.contains("no_such_image.png") && error.contains("expected"),
        "{error}"
    );
}

#[test]
fn impossible_settings_are_refused_naming_the_setting() {
    let folder = tempfile::tempdir().unwrap();
    let cases: [(&str, serde_json::Value); 8] = [
        ("version", serde_json::json!({"version": 3, "capture": "c"})),
        ("capture", serde_json::json!({"version": 1})),
        (
            "slice count",
            serde_json::json!({"capture": "c", "build": {"slices": 1}}),
        ),
        (
            "size",
            serde_json::json!({"capture": "c", "build": {"size": 100000}}),
        ),
        (
            "render",
            serde_json::json!({"capture": "c", "render": {"samples_per_pixel": 0}}),
        ),
        (
            "exposure",
            serde_json::json!({"capture": "c", "tone": {"exposure_stops": 1e9}}),
        ),
        (
            "BRDF",
            serde_json::json!({"capture": "c", "render": {"brdf": "metal"}}),
        ),
        (
            "unknown field",
            serde_json::json!({"capture": "c", "bulid": {}}),
        ),
    ];
    for (expected, json) in cases {
        let path = folder.path().join("project.json");
        std::fs::write(&path, json.to_string()).unwrap();
        let error = Project::read(&path).unwrap_err().to_string();
        assert!(
            error.contains(expected) && error.contains("expected"),
            "{json}: {error}"
        );
    }
    std::fs::write(folder.path().join("bad.json"), b"\xff\x00{").unwrap();
    assert!(Project::read(&folder.path().join("bad.json")).is_err());
}

#[test]
fn the_counts_read_as_written_and_from_files_of_the_earlier_form() {
    use shadingmap::{SectorCount, SliceCount};
    let folder = tempfile::tempdir().unwrap();
    let path = folder.path().join("project.json");
    let read = |build: serde_json::Value| {
        let json = serde_json::json!({"capture": "c", "build": build});
        std::fs::write(&path, json.to_string()).unwrap();
        Project::read(&path)
    };
    // Files written before the counts were enums: a budget and a flag beside the counts.
    let earlier = read(serde_json::json!({
        "slices": 6, "max_slice_error": 0.02, "azimuth_sectors": 4, "azimuth_sectors_auto": true,
        "capture": {"selection": "all"}
    }))
    .unwrap();
    assert_eq!(
        earlier.build.slices,
        SliceCount::FewestWithin {
            fewest_within: 0.02
        }
    );
    assert_eq!(earlier.build.azimuth_sectors, SectorCount::Auto);
    let plain = read(serde_json::json!({"slices": 6, "max_slice_error": null,
        "azimuth_sectors": 1, "azimuth_sectors_auto": false}))
    .unwrap();
    assert_eq!(plain.build.slices, SliceCount::Fixed(6));
    assert_eq!(plain.build.azimuth_sectors, SectorCount::One);
    // Today's form, as a person reads it, round trips.
    let mut project = earlier.clone();
    project.build.azimuth_sectors = SectorCount::Fixed(8);
    for (sectors, text) in [
        (SectorCount::Fixed(8), "8"),
        (SectorCount::Auto, "\"auto\""),
    ] {
        project.build.azimuth_sectors = sectors;
        project.write(&path).unwrap();
        let written = std::fs::read_to_string(&path).unwrap();
        assert!(written.contains("\"fewest_within\": 0.02"), "{written}");
        assert!(
            written.contains(&format!("\"azimuth_sectors\": {text}")),
            "{written}"
        );
        assert!(!written.contains("max_slice_error"), "{written}");
        assert_eq!(Project::read(&path).unwrap().build, project.build);
    }
    // Neither form: refused, saying what each setting takes.
    for (build, expected) in [
        (serde_json::json!({"slices": "many"}), "a slice count or"),
        (
            serde_json::json!({"slices": {"within": 0.1}}),
            "a slice count or",
        ),
        (serde_json::json!({"azimuth_sectors": "most"}), "or auto"),
        (
            serde_json::json!({"slices": {"fewest_within": -1.0}}),
            "max slice error",
        ),
    ] {
        let error = read(build.clone()).unwrap_err().to_string();
        assert!(error.contains(expected), "{build}: {error}");
    }
}

/// Every file under `folder`, relative to it, sorted.
fn files_under(folder: &Path) -> Vec<PathBuf> {
    let mut files = Vec::new();
    let mut pending = vec![folder.to_path_buf()];
    while let Some(current) = pending.pop() {
        for entry in std::fs::read_dir(&current).unwrap() {
            let path = entry.unwrap().path();
            if path.is_dir() {
                pending.push(path);
            } else {
                files.push(path.strip_prefix(folder).unwrap().to_path_buf());
            }
        }
    }
    files.sort();
    files
}

#[test]
fn run_reproduces_build_tile_compress_and_render_file_for_file() {
    let folder = tempfile::tempdir().unwrap();
    let (by_hand, by_project) = (folder.path().join("by-hand"), folder.path().join("run"));
    let project = folder.path().join("weave.json");
    let capture = common::bundled_sample();
    shadingmap(&[
        "build",
        text(&capture),
        "-o",
        text(&by_hand),
        "--size",
        "64",
        "--slices",
        "6",
        "--tile",
        "--tile-size",
        "96x80",
        "--save-project",
        text(&project),
    ]);
    let map = by_hand.join("shading_map.exr");
    let compressed = by_hand.join("compressed.exr");
    shadingmap(&["compress", text(&map), "-o", text(&compressed)]);
    shadingmap(&[
        "render",
        text(&compressed),
        "-o",
        text(&by_hand.join("render.png")),
    ]);

    let stdout = shadingmap(&["run", text(&project), "-o", text(&by_project)]);
    assert!(stdout.contains("made tileable at 96x80"), "{stdout}");
    assert!(stdout.contains("render.png"), "{stdout}");

    let files = files_under(&by_hand);
    assert_eq!(files, files_under(&by_project));
    assert!(files.len() >= 10, "{files:?}");
    for file in &files {
        let (a, b) = (
            std::fs::read(by_hand.join(file)).unwrap(),
            std::fs::read(by_project.join(file)).unwrap(),
        );
        if file == Path::new("material.json") {
            // The record names the capture as each was given it, and its own folder's files.
            let strip = |bytes: &[u8]| {
                let mut record: serde_json::Value = serde_json::from_slice(bytes).unwrap();
                let object = record.as_object_mut().unwrap();
                let capture = PathBuf::from(object.remove("capture").unwrap().as_str().unwrap());
                object.remove("files");
                (record, capture.canonicalize().unwrap())
            };
            assert_eq!(strip(&a), strip(&b));
        } else {
            assert!(a == b, "{} differs", file.display());
        }
    }
}

#[test]
fn the_documented_example_is_a_valid_project() {
    let page = std::fs::read_to_string(common::root().join("docs/command-line.md")).unwrap();
    let section = &page[page.find("## Projects").expect("a Projects section")..];
    let start = section.find("```json\n").expect("a JSON example") + 8;
    let example = &section[start..start + section[start..].find("```").unwrap()];
    let folder = tempfile::tempdir().unwrap();
    let path = folder.path().join("example.json");
    std::fs::write(&path, example).unwrap();
    let project = Project::read(&path).unwrap();
    assert_eq!(project.build.size, Some(256));
    assert_eq!(project.build.capture.overrides.len(), 1);
    assert_eq!(
        project.render.brdf.to_string(),
        "phong:exponent=60,diffuse=0.6,specular=0.4"
    );
    assert!(matches!(
        project.build.tile_mask,
        Some(MaskSource::File(ref mask)) if mask == &folder.path().join("mask.json")
    ));
}

#[test]
fn an_export_writes_only_the_chosen_outputs_and_lists_exactly_those() {
    let project = small_project();
    let mut session = ProjectRun::new();
    run(&mut session, &project);
    let root = tempfile::tempdir().unwrap();
    let folder = root.path().join("export");
    let all = session.write(&project, &folder).unwrap();
    assert!(folder.join("slices").is_dir() && folder.join("render.png").is_file());
    let choice = shadingmap::ExportChoice {
        slices: false,
        render: false,
        ..Default::default()
    };
    let chosen = session.write_chosen(&project, &folder, choice).unwrap();
    assert!(chosen.files.len() < all.files.len());
    let mut written = files_under(&folder);
    let mut listed = chosen.files.clone();
    written.sort();
    listed.sort();
    // The folder was replaced as a whole: the first export's slices and render are gone.
    assert_eq!(written, listed);
    assert!(!folder.join("slices").exists() && !folder.join("render.png").exists());
    assert!(folder.join("shading_map.exr").is_file() && folder.join("preview.png").is_file());
}

/// A version 1 file counted the camera's azimuth from the sphere's front; read today, the
/// camera stands where it stood (the front is -90 now), and a file that left the camera out
/// keeps the default.
#[test]
fn a_version_1_file_keeps_its_camera_where_it_was() {
    let folder = tempfile::tempdir().unwrap();
    let path = folder.path().join("old.json");
    let camera = serde_json::json!({"projection": "orthographic", "elevation_deg": 10.0,
                                    "azimuth_deg": 30.0, "half_extent": 1.08});
    std::fs::write(
        &path,
        serde_json::json!({"version": 1, "capture": "c", "render": {"camera": camera}}).to_string(),
    )
    .unwrap();
    let project = Project::read(&path).unwrap();
    assert_eq!(project.version, 2);
    assert_eq!(project.render.camera.azimuth_deg, -60.0);
    let old_direction = shadingmap::render::scene::direction_from_angles(10.0, -60.0);
    let (s, c) = (30f32.to_radians().sin(), 30f32.to_radians().cos());
    let expected = glam::Vec3::new(
        10f32.to_radians().cos() * s,
        10f32.to_radians().sin(),
        10f32.to_radians().cos() * c,
    );
    assert!(
        (old_direction - expected).length() < 1e-5,
        "{old_direction} against {expected}"
    );
    std::fs::write(&path, r#"{"version": 1, "capture": "c"}"#).unwrap();
    assert_eq!(
        Project::read(&path).unwrap().render.camera,
        shadingmap::Camera::for_scene(shadingmap::SceneKind::Sphere)
    );
}
