//! The editor, driven as a user drives it, rendered headless by egui_kittest with wgpu (Mesa's
//! lavapipe in CI): a snapshot of every step with the bundled sample, and interactions that
//! build, tile, compress, change the BRDF, undo, save and export.

use crate::common;
mod day;
mod steps;

use std::path::Path;
use std::time::{Duration, Instant};

use egui_kittest::kittest::Queryable;
use egui_kittest::Harness;
use shadingmap::gui::steps::Step;
use shadingmap::gui::{EditorApp, EditorOptions};
use shadingmap::{Project, SynthesisOptions};

/// The editor on `project`, 1280x800, or None (with a message) where no adapter exists.
fn editor(project: Project) -> Option<Harness<'static, EditorApp>> {
    editor_with(project, false)
}

/// [`editor`], where `tofu` lets text draw glyphs no font has as boxes (egui_file's titles start
/// with an emoji that egui's bundled fonts lack) instead of failing the test.
fn editor_with(project: Project, tofu: bool) -> Option<Harness<'static, EditorApp>> {
    if !adapter_exists() {
        return None;
    }
    let folder = tempfile::tempdir().unwrap().keep();
    let path = folder.join("project.json");
    project.write(&path).unwrap();
    Some(editor_opening_path(path, tofu))
}

/// Whether a GPU adapter exists (in CI one must; elsewhere its absence skips, with a message).
fn adapter_exists() -> bool {
    if shadingmap::GpuContext::headless().unwrap().is_none() {
        if std::env::var_os("SHADINGMAP_CI").is_some() {
            panic!("no GPU adapter: CI installs Mesa's lavapipe, so one must exist");
        }
        eprintln!("SKIPPED: no GPU adapter (install mesa-vulkan-drivers for lavapipe)");
        return false;
    }
    true
}

/// The editor started on `path` as `shadingmap edit PATH` starts it, 1280x800, settled.
fn editor_opening_path(path: std::path::PathBuf, tofu: bool) -> Harness<'static, EditorApp> {
    let mut builder = Harness::builder().with_size(egui::vec2(1280.0, 800.0));
    if tofu {
        builder = builder.allow_missing_glyphs();
    }
    let mut harness = builder.wgpu().build_eframe(move |cc| {
        EditorApp::new(
            cc,
            EditorOptions {
                open: Some(path),
                ..EditorOptions::default()
            },
        )
    });
    settle(&mut harness);
    harness
}

/// A small project on the bundled sample, so every stage runs in well under a second.
fn small_project() -> Project {
    let mut project = Project::for_capture(common::bundled_sample());
    project.build.size = Some(96);
    project.build.slices = shadingmap::SliceCount::Fixed(6);
    project.build.preview_size = 48;
    project
}

/// A project on the generated weave photographed over a dome, `side` texels, without the
/// preview render: what the sector tests build.
fn dome_project(side: u32) -> Project {
    let folder = tempfile::tempdir().unwrap().keep();
    shadingmap::write_sample_capture(
        shadingmap::SampleKind::Weave,
        side,
        shadingmap::SampleLighting::Dome,
        &folder,
    )
    .unwrap();
    let mut project = Project::for_capture(folder);
    project.build.size = Some(side);
    project.build.preview_size = 0;
    project
}

/// Steps the app until the worker is idle and the results match the settings.
fn settle(harness: &mut Harness<'_, EditorApp>) {
    let started = Instant::now();
    loop {
        harness.step();
        if harness.state().is_settled() {
            harness.run_steps(3);
            return;
        }
        assert!(
            started.elapsed() < Duration::from_secs(120),
            "the editor's worker did not finish"
        );
        std::thread::sleep(Duration::from_millis(20));
    }
}

fn go_to(harness: &mut Harness<'_, EditorApp>, step: Step) {
    // The first widget with the step's name is its entry in the steps panel.
    harness
        .get_all_by_label(step.name())
        .next()
        .expect("the step is listed")
        .click();
    harness.run_steps(2);
    assert_eq!(harness.state().step, step);
}

/// The mean absolute difference of two renders' RGB bytes.
fn difference(a: &image::RgbaImage, b: &image::RgbaImage) -> f64 {
    let total: u64 = a
        .pixels()
        .zip(b.pixels())
        .map(|(p, q)| (0..3).map(|c| p[c].abs_diff(q[c]) as u64).sum::<u64>())
        .sum();
    total as f64 / (a.width() * a.height() * 3) as f64
}

#[test]
#[ignore = "slow tier: cargo test -- --include-ignored"]
fn every_step_shows_the_sample() {
    let mut project = small_project();
    project.build.tile = Some(SynthesisOptions {
        patch: 32,
        overlap: 8,
        ..SynthesisOptions::new(128, 128)
    });
    let Some(mut harness) = editor(project) else {
        return;
    };
    let report = harness
        .state()
        .results
        .run
        .report
        .clone()
        .expect("the sample built");
    assert_eq!(report.source_images.len(), 10);
    assert!(harness.state().results.run.compressed.is_some());
    let mut failures = Vec::new();
    for step in Step::ALL {
        go_to(&mut harness, step);
        harness.run_steps(2);
        if let Err(error) = harness.try_snapshot(format!("editor-{}", step.name().to_lowercase())) {
            failures.push(error.to_string());
        }
    }
    assert!(failures.is_empty(), "{failures:#?}");
}

#[test]
#[ignore = "slow tier: cargo test -- --include-ignored"]
fn a_new_brdf_changes_the_preview_and_undo_brings_the_old_one_back() {
    let Some(mut harness) = editor(small_project()) else {
        return;
    };
    go_to(&mut harness, Step::Preview);
    let before = harness.render().unwrap();
    let original = harness.state().project.render.brdf;

    harness.state_mut().project.render.brdf = "phong:exponent=400".parse().unwrap();
    harness.run_steps(3);
    let after = harness.render().unwrap();
    assert!(
        difference(&before, &after) > 0.05,
        "the preview did not change: {}",
        difference(&before, &after)
    );
    // Undo waits for the edit to settle (egui's undoer), as a user's pause does.
    std::thread::sleep(Duration::from_millis(1100));
    harness.run_steps(3);
    harness.state_mut().undo();
    harness.run_steps(3);
    assert_eq!(harness.state().project.render.brdf, original);
}

#[test]
#[ignore = "slow tier: cargo test -- --include-ignored"]
fn cropping_rebuilds_and_tiling_runs_on_the_worker() {
    let Some(mut harness) = editor(small_project()) else {
        return;
    };
    go_to(&mut harness, Step::Crop);
    // A drag across the image draws a square crop.
    let image = harness
        .state()
        .results
        .run
        .sources
        .first()
        .map(|(_, image)| (image.width, image.height))
        .unwrap();
    assert_eq!(image, (512, 512));
    harness.state_mut().project.build.crop = Some(shadingmap::CropRect {
        x: 40,
        y: 60,
        width: 300,
        height: 300,
    });
    settle(&mut harness);
    let report = harness.state().results.run.report.clone().unwrap();
    assert_eq!(report.crop.x, 40);
    assert_eq!(report.size, [96, 96]);

    go_to(&mut harness, Step::Tile);
    harness.get_by_label("Make it tileable").click();
    harness.run_steps(2);
    assert!(harness.state().project.build.tile.is_some());
    settle(&mut harness);
    let tile = harness
        .state()
        .results
        .run
        .report
        .as_ref()
        .and_then(|r| r.tile.clone())
        .expect("the map was made tileable");
    assert_eq!(tile.size, [96, 96]);
    assert!(tile.seam_scores.iter().all(|s| s.is_finite()));
}

#[test]
#[ignore = "slow tier: cargo test -- --include-ignored"]
fn saving_writes_a_project_that_run_turns_into_the_export_files() {
    let Some(mut harness) = editor(small_project()) else {
        return;
    };
    let folder = tempfile::tempdir().unwrap();
    let project_path = folder.path().join("saved.json");
    harness.state_mut().project.render.brdf = "ggx:roughness=0.3".parse().unwrap();
    harness.state_mut().save(Some(project_path.clone()));
    assert!(!harness.state().has_unsaved_changes());

    let exported = folder.path().join("exported");
    go_to(&mut harness, Step::Export);
    harness.state_mut().views.export_folder = exported.display().to_string();
    harness.get_by_label("Export files").click();
    let started = Instant::now();
    while harness.state().results.exported.is_empty() {
        harness.step();
        assert!(started.elapsed() < Duration::from_secs(120), "no export");
        std::thread::sleep(Duration::from_millis(20));
    }

    let by_run = folder.path().join("run");
    let status = std::process::Command::new(env!("CARGO_BIN_EXE_shadingmap"))
        .args(["run", project_path.to_str().unwrap(), "-o"])
        .arg(&by_run)
        .status()
        .unwrap();
    assert!(status.success());
    for file in [
        "shading_map.exr",
        "compressed.exr",
        "render.png",
        "preview.png",
    ] {
        assert_eq!(
            std::fs::read(exported.join(file)).unwrap(),
            std::fs::read(by_run.join(file)).unwrap(),
            "{file} differs"
        );
    }
}

#[test]
#[ignore = "slow tier: cargo test -- --include-ignored"]
fn a_corrupt_light_file_is_a_message_not_a_crash() {
    let Some(mut harness) = editor(small_project()) else {
        return;
    };
    let folder = tempfile::tempdir().unwrap();
    common::write_png(
        &folder.path().join("a.png"),
        &common::patterned_image(8, 8, 0.5),
    );
    std::fs::write(folder.path().join("dirs.lp"), "2\na.png 0.1 nonsense 0.9\n").unwrap();
    harness.state_mut().open(folder.path());
    settle_or_fail(&mut harness);
    let error = harness
        .state()
        .status
        .error
        .clone()
        .expect("an error is shown");
    assert!(error.contains("dirs.lp"), "{error}");
    assert!(harness
        .query_all_by_label_contains("dirs.lp")
        .next()
        .is_some());
}

/// How many capture images the last run used.
fn source_image_count(harness: &Harness<'_, EditorApp>) -> usize {
    let report = harness.state().results.run.report.as_ref();
    report.map_or(0, |r| r.source_images.len())
}

/// Steps until the worker is idle (its run may fail).
fn settle_or_fail(harness: &mut Harness<'_, EditorApp>) {
    let started = Instant::now();
    harness.run_steps(2);
    while harness.state().worker.is_busy() {
        harness.step();
        assert!(started.elapsed() < Duration::from_secs(60));
        std::thread::sleep(Duration::from_millis(20));
    }
    harness.run_steps(2);
}

#[test]
#[ignore = "slow tier: cargo test -- --include-ignored"]
fn a_dropped_folder_opens_it() {
    let Some(mut harness) = editor(small_project()) else {
        return;
    };
    let leather = common::root().join("assets/captures/leather");
    harness
        .input_mut()
        .dropped_files
        .push(std::sync::Arc::new(DroppedPath(leather.clone())));
    harness.run_steps(2);
    assert_eq!(harness.state().project.capture, leather);
    settle(&mut harness);
    assert_eq!(source_image_count(&harness), 10);
    // Its light description, or one of its photographs, stands for the folder.
    let weave = common::root().join("assets/captures/weave");
    for file in ["capture.json", "light_03.png"] {
        harness.state_mut().open(&weave.join(file));
        assert_eq!(harness.state().project.capture, weave, "{file}");
        assert!(harness.state().status.error.is_none(), "{file}");
    }
}

/// A file or folder dropped on the window, as the windowing system hands it over.
#[derive(Debug)]
struct DroppedPath(std::path::PathBuf);

impl egui::DroppedFile for DroppedPath {
    fn path(&self) -> &Path {
        &self.0
    }
    fn bytes(&self) -> Result<Vec<u8>, String> {
        std::fs::read(&self.0).map_err(|e| e.to_string())
    }
}

#[test]
#[ignore = "slow tier: cargo test -- --include-ignored"]
fn an_image_left_out_in_the_table_is_left_out_of_the_map_and_comes_back() {
    let Some(mut harness) = editor(small_project()) else {
        return;
    };
    go_to(&mut harness, Step::Import);
    harness
        .get_by_role_and_label(egui::accesskit::Role::CheckBox, "light_03.png")
        .click();
    settle(&mut harness);
    let report = harness.state().results.run.report.clone().unwrap();
    assert_eq!(report.source_images.len(), 9);
    assert!(report
        .source_images
        .iter()
        .all(|image| image.file != Path::new("light_03.png")));
    harness.get_by_label("Use again").click();
    settle(&mut harness);
    assert_eq!(source_image_count(&harness), 10);
    assert!(harness.state().project.build.capture.overrides.is_empty());
}

#[test]
#[ignore = "slow tier: cargo test -- --include-ignored"]
fn the_compress_step_compares_the_models_in_a_table() {
    let Some(mut harness) = editor(small_project()) else {
        return;
    };
    go_to(&mut harness, Step::Compress);
    harness.get_by_label("with the paper's (slow)").click();
    harness.run_steps(1);
    harness.get_by_label("Compare models").click();
    let started = Instant::now();
    while harness.state().results.comparison.is_empty() {
        harness.step();
        assert!(
            started.elapsed() < Duration::from_secs(120),
            "no comparison"
        );
        std::thread::sleep(Duration::from_millis(20));
    }
    harness.run_steps(2);
    let rows = harness.state().results.comparison.clone();
    assert_eq!(
        rows.len(),
        7,
        "every fast model, then the paper's: {rows:?}"
    );
    assert_eq!(rows.last().unwrap().model.to_string(), "paper");
    assert!(rows
        .iter()
        .all(|row| row.rms.is_finite() && row.bytes_per_texel > 0));
    let rms = |name: &str| {
        rows.iter()
            .find(|r| r.model.to_string() == name)
            .unwrap()
            .rms
    };
    assert!(rms("pca:4") < rms("pca:2"), "{rows:?}");
    // The same model solved fast is never worse than the paper's brute force.
    assert!(rms("power") <= rms("paper") * 1.001, "{rows:?}");
    assert!(
        harness.query_by_label("pca:4").is_some(),
        "the table shows the rows"
    );
}

#[test]
#[ignore = "slow tier: cargo test -- --include-ignored"]
fn a_right_drag_on_the_sphere_moves_the_light_to_the_pointer() {
    let Some(mut harness) = editor(small_project()) else {
        return;
    };
    go_to(&mut harness, Step::Preview);
    let camera_before = harness.state().project.render.camera;
    // The window's middle lies in the 3D view, between the step list and the settings.
    let (start, end) = (egui::pos2(560.0, 400.0), egui::pos2(480.0, 330.0));
    let button = |pos, pressed| egui::Event::PointerButton {
        pos,
        button: egui::PointerButton::Secondary,
        pressed,
        modifiers: egui::Modifiers::NONE,
    };
    harness.event(egui::Event::PointerMoved(start));
    harness.event(button(start, true));
    harness.run_steps(2);
    for t in 1..=6 {
        let pos = start + (end - start) * (t as f32 / 6.0);
        harness.event(egui::Event::PointerMoved(pos));
        harness.run_steps(1);
    }
    harness.event(button(end, false));
    harness.run_steps(2);

    let state = harness.state();
    let (direction, _) = state.project.render.lights[0].vector_and_colour();
    // Dragged up and to the left of where it began: the light comes from the upper left.
    assert!(direction.x < 0.0 && direction.y > 0.0, "{direction}");
    assert!((direction.length() - 1.0).abs() < 1e-4);
    assert_eq!(
        state.project.render.camera, camera_before,
        "a right-drag must not orbit"
    );
}

#[test]
#[ignore = "slow tier: cargo test -- --include-ignored"]
fn masks_are_drawn_on_the_crop_and_scrolling_zooms_it() {
    let Some(mut harness) = editor(small_project()) else {
        return;
    };
    go_to(&mut harness, Step::Crop);
    harness.get_by_label("Mask: avoid").click();
    harness.run_steps(2);
    let click = |harness: &mut Harness<'_, EditorApp>, pos: egui::Pos2| {
        harness.event(egui::Event::PointerMoved(pos));
        for pressed in [true, false] {
            harness.event(egui::Event::PointerButton {
                pos,
                button: egui::PointerButton::Primary,
                pressed,
                modifiers: egui::Modifiers::NONE,
            });
            harness.run_steps(1);
        }
        // Apart in time, so no two clicks make a double-click.
        std::thread::sleep(Duration::from_millis(400));
        harness.run_steps(1);
    };
    for pos in [(450.0, 300.0), (650.0, 300.0), (650.0, 500.0)] {
        click(&mut harness, egui::pos2(pos.0, pos.1));
    }
    harness.get_by_label("Close polygon").click();
    harness.run_steps(2);
    let mask = harness.state().project.build.tile_mask.clone();
    let Some(shadingmap::synth::MaskSource::Polygons(polygons)) = mask else {
        panic!("no polygon mask: {mask:?}");
    };
    assert_eq!(polygons.len(), 1);
    assert!(!polygons[0].include, "drawn with the avoid tool");
    assert_eq!(polygons[0].points.len(), 3);
    // In the map's texels (96 wide), inside the map: the clicks lay inside the crop.
    for point in &polygons[0].points {
        assert!(
            (0.0..=96.0).contains(&point[0]) && (0.0..=96.0).contains(&point[1]),
            "{point:?}"
        );
    }
    settle(&mut harness);

    harness.event(egui::Event::PointerMoved(egui::pos2(550.0, 400.0)));
    for _ in 0..4 {
        harness.event(egui::Event::MouseWheel {
            unit: egui::MouseWheelUnit::Point,
            delta: egui::vec2(0.0, 60.0),
            modifiers: egui::Modifiers::NONE,
            phase: egui::TouchPhase::Move,
            source: egui::MouseWheelSource::Wheel,
        });
        harness.run_steps(2);
    }
    harness.run_steps(10);
    assert!(
        harness.state().views.crop_zoom > 1.2,
        "{}",
        harness.state().views.crop_zoom
    );
}
