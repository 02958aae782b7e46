//! The editor, driven as a user drives it, rendered headless by egui_kittest with wgpu (Mesa's
//! lavapipe in CI): a snapshot of every step with the bundled sample, and interactions that
//! build, tile, compress, change the BRDF, undo, save and export.

#![cfg(feature = "gui")]

mod common;
#[path = "editor/day.rs"]
mod day;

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
    project.build.slices = 6;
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

#[test]
fn the_in_window_browser_opens_a_capture_folder() {
    let Some(mut harness) = editor_with(small_project(), true) else {
        return;
    };
    let leather = common::root().join("assets/captures/leather");
    harness.state_mut().file_dialogs.browse(
        shadingmap::gui::file_dialogs::Purpose::Open,
        true,
        Some(&leather),
    );
    harness.run_steps(3);
    harness.get_by_label("Choose").click();
    harness.run_steps(3);
    assert!(!harness.state().file_dialogs.is_open());
    let opened = harness.state().project.capture.clone();
    assert_eq!(
        opened.canonicalize().unwrap(),
        leather.canonicalize().unwrap()
    );
    settle(&mut harness);
    assert!(
        harness.state().results.run.report.is_some(),
        "the chosen capture was built"
    );
}

#[test]
fn the_budgets_pick_the_fewest_slices_and_the_smallest_model_that_look_the_same() {
    let Some(mut harness) = editor(small_project()) else {
        return;
    };
    go_to(&mut harness, Step::Linearize);
    harness
        .get_by_label("Fewest slices that look the same")
        .click();
    settle(&mut harness);
    let budget = shadingmap::gui::steps::DEFAULT_BUDGET;
    assert_eq!(harness.state().project.build.max_slice_error, Some(budget));
    let report = harness.state().results.run.report.clone().unwrap();
    let choice = report.slice_choice.expect("the budget picked the count");
    assert!(choice.rms <= budget, "{choice:?}");
    assert_eq!(report.slices, choice.slices);
    assert!(choice.tried[..choice.tried.len() - 1]
        .iter()
        .all(|&(_, rms)| rms > budget));

    go_to(&mut harness, Step::Compress);
    harness.get_by_label("Smallest that looks the same").click();
    settle(&mut harness);
    let state = harness.state();
    let compression = state.project.compression.expect("a model was picked");
    let message = state.status.message.clone().unwrap_or_default();
    assert!(message.contains("the smallest within"), "{message}");
    let (error, _, _) = state.results.run.fit.first().expect("the picked model ran");
    assert!(
        error.rms <= state.views.model_budget,
        "{compression:?}: {}",
        error.rms
    );
}

#[test]
fn export_for_engines_writes_the_formats_engines_read() {
    let Some(mut harness) = editor(small_project()) else {
        return;
    };
    go_to(&mut harness, Step::Export);
    let folder = tempfile::tempdir().unwrap();
    let target = folder.path().join("engine");
    harness.state_mut().views.export_folder = target.display().to_string();
    // PNGs off: the other three formats only.
    harness.state_mut().views.engine_formats[2] = false;
    harness.run_steps(2);
    harness.get_by_label("Export for engines").click();
    settle(&mut harness);
    let exported = harness.state().results.exported.clone();
    assert!(
        harness.state().status.error.is_none(),
        "{:?}",
        harness.state().status.error
    );
    for file in [
        "shading_map.ktx2",
        "compressed.ktx2",
        "shading_map.exr",
        "shading_map.wgsl",
    ] {
        assert!(target.join(file).is_file(), "{file} in {exported:?}");
        assert!(
            exported.contains(&target.join(file)),
            "{file} in {exported:?}"
        );
    }
    assert!(!target.join("slices").exists(), "PNGs were not asked for");
    let bytes = std::fs::read(target.join("shading_map.ktx2")).unwrap();
    let reader = ktx2::Reader::new(bytes.as_slice()).unwrap();
    assert_eq!(reader.header().layer_count, 6);
    let wgsl = std::fs::read_to_string(target.join("shading_map.wgsl")).unwrap();
    assert!(wgsl.contains(&harness.state().project.render.brdf.to_string()));
}

/// A dome built into sectors of light azimuth: the preview's shadows turn with the light, where
/// the paper's one map, seen from above under a Lambertian light at one elevation, cannot tell
/// one azimuth from another.
#[test]
fn the_preview_turns_shadows_with_the_light_from_azimuth_sectors() {
    let mut project = dome_project(48);
    project.build.capture.selection = shadingmap::LightSelection::All;
    project.render.scene = shadingmap::SceneKind::Plane;
    project.render.camera = shadingmap::Camera {
        elevation_deg: 90.0,
        ..shadingmap::Camera::for_scene(shadingmap::SceneKind::Plane)
    };
    project.render.brdf = "lambert".parse().unwrap();
    let mut change = Vec::new();
    for sectors in [1, 4] {
        project.build.azimuth_sectors = sectors;
        let Some(mut harness) = editor(project.clone()) else {
            return;
        };
        let material = harness.state().results.run.map.clone().expect("built");
        assert_eq!(
            matches!(*material, shadingmap::Material::Sectors(_)),
            sectors > 1
        );
        go_to(&mut harness, Step::Preview);
        let mut frames = Vec::new();
        for azimuth in [90.0, 270.0] {
            harness.state_mut().project.render.lights =
                vec![shadingmap::Light::directional(35.0, azimuth)];
            harness.run_steps(3);
            frames.push(harness.render().unwrap());
        }
        change.push(difference(&frames[0], &frames[1]));
    }
    eprintln!(
        "mean change from a light turned half a circle: one map {:.3}/255, 4 sectors {:.3}/255",
        change[0], change[1]
    );
    assert!(
        change[0] < 0.05 && change[1] > 1.0,
        "mean change from a light turned half a circle: one map {}, 4 sectors {}",
        change[0],
        change[1]
    );
}

/// *pick the count* on a dome: the project asks for the count, every light and the
/// least-squares fit, the run picks one by leave-one-out, and the step says which.
#[test]
fn the_linearize_step_picks_the_sector_count() {
    let mut project = dome_project(24);
    project.build.sector_fit = shadingmap::SectorFit::PerSector;
    let Some(mut harness) = editor(project) else {
        return;
    };
    go_to(&mut harness, Step::Linearize);
    harness.get_by_label("pick the count").click();
    harness.run_steps(2);
    let build = harness.state().project.build.clone();
    assert!(build.azimuth_sectors_auto);
    assert_eq!(build.capture.selection, shadingmap::LightSelection::All);
    assert_eq!(build.sector_fit, shadingmap::SectorFit::LeastSquares);
    settle(&mut harness);
    let report = harness.state().results.run.report.clone().unwrap();
    let choice = report.sector_count_choice.expect("the count was picked");
    assert_eq!(report.azimuth_sectors.len(), choice.count);
    let said = format!("picked {}", choice.describe());
    harness.get_by_label(&said);
}

#[test]
fn a_dragged_tile_slider_shows_retiled_maps_while_it_moves() {
    let mut project = small_project();
    project.build.tile = Some(SynthesisOptions::new(256, 256));
    let Some(mut harness) = editor(project) else {
        return;
    };
    go_to(&mut harness, Step::Tile);
    // A drag changes the setting every frame, faster than a retile finishes; runs that take
    // under `LIVE_RUN_SECONDS` are let finish, so maps arrive while the value moves. (Had
    // each change cancelled the run before, none would arrive until the drag stopped.)
    let before = harness.state().results.generation;
    let started = Instant::now();
    let mut seeds = 0;
    while harness.state().results.generation < before + 2 {
        if let Some(tile) = harness.state_mut().project.build.tile.as_mut() {
            tile.seed += 1;
        }
        seeds += 1;
        harness.step();
        assert!(
            started.elapsed() < Duration::from_secs(60),
            "no retiled map arrived in {seeds} frames of a moving slider"
        );
    }
    // Shown while moving: the map of a seed the slider has already left.
    let shown = harness.state().results.run.report.clone().unwrap();
    let tile = shown.tile.expect("the map was tiled");
    assert_eq!(tile.size, [256, 256]);
    let moving_to = harness.state().project.build.tile.as_ref().unwrap().seed;
    assert!(tile.seed < moving_to);
    // Once the slider stops, the last value's map is the one shown.
    settle(&mut harness);
    let shown = harness.state().results.run.report.clone().unwrap();
    assert_eq!(shown.tile.unwrap().seed, moving_to);
}
