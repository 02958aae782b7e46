//! An artist's day in the editor (issue 24's bugs), each driven as a user drives it: open over
//! unsaved work, type a path, cancel, drag a crop on a slow frame, open something that is not
//! there, compress a sector material, and point the frame report at the project.

use super::*;
use egui::accesskit::Role;
use egui_kittest::kittest::NodeT;

/// A project file beside the harness's, with settings of its own.
fn other_project(folder: &Path) -> (std::path::PathBuf, Project) {
    let mut project = small_project();
    project.build.slices = shadingmap::SliceCount::Fixed(5);
    project.render.brdf = "ggx:roughness=0.4".parse().unwrap();
    let path = folder.join("other.json");
    project.write(&path).unwrap();
    (path, project)
}

/// The edit a user makes, left long enough for the undo history to take it (egui's undoer
/// keeps a state once it has been still for a second).
fn edit_and_pause(harness: &mut Harness<'_, EditorApp>, edit: impl FnOnce(&mut Project)) {
    edit(&mut harness.state_mut().project);
    harness.run_steps(2);
    std::thread::sleep(Duration::from_millis(1100));
    harness.run_steps(3);
}

#[test]
#[ignore = "slow tier: cargo test -- --include-ignored"]
fn opening_over_unsaved_work_asks_and_starts_a_history_of_its_own() {
    let Some(mut harness) = editor(small_project()) else {
        return;
    };
    let first_path = harness.state().project_path.clone().unwrap();
    let first_on_disk = std::fs::read(&first_path).unwrap();
    edit_and_pause(&mut harness, |p| {
        p.build.slices = shadingmap::SliceCount::Fixed(7)
    });
    assert!(harness.state().has_unsaved_changes());

    let folder = tempfile::tempdir().unwrap();
    let (other_path, other) = other_project(folder.path());
    // Cancel keeps the work where it is.
    harness.state_mut().open(&other_path);
    harness.run_steps(2);
    harness.get_by_label("Cancel").click();
    harness.run_steps(2);
    assert_eq!(
        harness.state().project.build.slices,
        shadingmap::SliceCount::Fixed(7)
    );
    assert_eq!(harness.state().project_path.as_ref(), Some(&first_path));

    harness.state_mut().open(&other_path);
    harness.run_steps(2);
    assert_eq!(
        harness.state().project.build.slices,
        shadingmap::SliceCount::Fixed(7),
        "the open must wait for the answer"
    );
    harness.get_by_label("Open without saving").click();
    harness.run_steps(2);
    assert_eq!(harness.state().project_path.as_ref(), Some(&other_path));
    assert_eq!(harness.state().project, other);
    assert!(harness.state().title().contains("other.json"));

    // Undo has nothing of the first document to bring back into this one.
    harness.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::Z);
    harness.run_steps(3);
    assert_eq!(
        harness.state().project,
        other,
        "undo reached the old document"
    );
    harness.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::S);
    harness.run_steps(2);
    assert_eq!(Project::read(&other_path).unwrap(), other);
    assert_eq!(std::fs::read(&first_path).unwrap(), first_on_disk);
}

/// Enter takes the choice that loses nothing (save, then open); Escape cancels.
#[test]
#[ignore = "slow tier: cargo test -- --include-ignored"]
fn enter_in_the_unsaved_changes_question_saves_then_opens_and_escape_cancels() {
    let Some(mut harness) = editor(small_project()) else {
        return;
    };
    let first_path = harness.state().project_path.clone().unwrap();
    edit_and_pause(&mut harness, |p| {
        p.build.slices = shadingmap::SliceCount::Fixed(7)
    });
    assert!(harness.state().has_unsaved_changes());
    let folder = tempfile::tempdir().unwrap();
    let (other_path, other) = other_project(folder.path());
    harness.state_mut().open(&other_path);
    harness.run_steps(2);
    harness.key_press(egui::Key::Escape);
    harness.run_steps(2);
    assert!(
        harness.state().dialog.is_none(),
        "Escape closes the question"
    );
    assert_eq!(harness.state().project_path.as_ref(), Some(&first_path));
    assert_eq!(
        harness.state().project.build.slices,
        shadingmap::SliceCount::Fixed(7)
    );

    harness.state_mut().open(&other_path);
    harness.run_steps(2);
    harness.key_press(egui::Key::Enter);
    harness.run_steps(3);
    assert_eq!(
        Project::read(&first_path).unwrap().build.slices,
        shadingmap::SliceCount::Fixed(7),
        "saved first"
    );
    assert_eq!(harness.state().project_path.as_ref(), Some(&other_path));
    assert_eq!(harness.state().project, other);
}

#[test]
#[ignore = "slow tier: cargo test -- --include-ignored"]
fn the_capture_folder_field_keeps_what_is_typed_and_opens_it_on_enter() {
    let Some(mut harness) = editor(small_project()) else {
        return;
    };
    go_to(&mut harness, Step::Import);
    let leather = common::root().join("assets/captures/leather");
    let field = harness.get_by_role_and_label(
        Role::TextInput,
        "Capture folder (or drop one on the window):",
    );
    field.focus();
    harness.run_steps(1);
    harness.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::A);
    harness.run_steps(1);
    // A character a frame, as a person types.
    let text = leather.display().to_string();
    for character in text.chars() {
        harness.event(egui::Event::Text(character.to_string()));
        harness.run_steps(1);
    }
    assert_eq!(
        harness.state().project.capture,
        common::bundled_sample(),
        "nothing opens while typing"
    );
    harness.key_press(egui::Key::Enter);
    harness.run_steps(2);
    assert_eq!(harness.state().project.capture, leather);
}

#[test]
#[ignore = "slow tier: cargo test -- --include-ignored"]
fn cancel_stops_the_run_and_keeps_the_last_results_until_a_setting_changes() {
    let Some(mut harness) = editor(small_project()) else {
        return;
    };
    let generation = harness.state().results.generation;
    let finished = harness.state().results.run.report.clone().unwrap();
    // A synthesis long enough to be cancelled while it runs.
    harness.state_mut().project.build.tile = Some(SynthesisOptions {
        patch: 24,
        overlap: 6,
        ..SynthesisOptions::new(2048, 2048)
    });
    let started = Instant::now();
    while harness
        .state()
        .status
        .running
        .map(|progress| progress.stage)
        != Some(shadingmap::ProjectStage::Tile)
    {
        harness.step();
        assert!(started.elapsed() < Duration::from_secs(60), "no tiling");
        std::thread::sleep(Duration::from_millis(5));
    }
    harness.get_by_label("Cancel").click();
    let started = Instant::now();
    while harness.state().worker.is_busy() {
        harness.step();
        assert!(started.elapsed() < Duration::from_secs(60), "not cancelled");
        std::thread::sleep(Duration::from_millis(20));
    }
    // Many frames later the cancelled run has not started again.
    for _ in 0..30 {
        harness.step();
        std::thread::sleep(Duration::from_millis(20));
        assert!(
            !harness.state().worker.is_busy(),
            "Cancel restarted the run"
        );
    }
    let state = harness.state();
    assert_eq!(state.results.generation, generation);
    assert_eq!(
        state.results.run.report.as_ref().unwrap().size,
        finished.size
    );
    assert_eq!(
        state.status.message.as_deref(),
        Some(shadingmap::gui::app::CANCELLED_MESSAGE)
    );
    assert!(harness
        .query_all_by_label_contains("cancelled")
        .next()
        .is_some());
    // A new setting runs.
    harness.state_mut().project.build.tile = None;
    settle(&mut harness);
    assert_eq!(harness.state().results.generation, generation + 1);
}

/// A primary drag on the crop view: pressed at `press`, first seen moving at `first_move`
/// (where a slow frame lets egui notice the drag), released at `release`.
fn drag_crop(
    harness: &mut Harness<'_, EditorApp>,
    press: egui::Pos2,
    first_move: egui::Pos2,
    release: egui::Pos2,
) -> shadingmap::CropRect {
    let button = |pos, pressed| egui::Event::PointerButton {
        pos,
        button: egui::PointerButton::Primary,
        pressed,
        modifiers: egui::Modifiers::NONE,
    };
    harness.event(egui::Event::PointerMoved(press));
    harness.run_steps(1);
    harness.event(button(press, true));
    harness.run_steps(1);
    for pos in [first_move, release] {
        harness.event(egui::Event::PointerMoved(pos));
        harness.run_steps(1);
    }
    harness.event(button(release, false));
    harness.run_steps(2);
    harness
        .state()
        .project
        .build
        .crop
        .expect("a crop was drawn")
}

#[test]
#[ignore = "slow tier: cargo test -- --include-ignored"]
fn a_crop_drag_starts_where_the_button_went_down() {
    let Some(mut harness) = editor(small_project()) else {
        return;
    };
    go_to(&mut harness, Step::Crop);
    harness.get_by_label("Square").click();
    harness.run_steps(2);
    assert!(!harness.state().views.crop_square);
    let (press, release) = (egui::pos2(450.0, 250.0), egui::pos2(700.0, 560.0));
    let quick = drag_crop(&mut harness, press, press + egui::vec2(8.0, 8.0), release);
    let slow = drag_crop(&mut harness, press, press + egui::vec2(60.0, 45.0), release);
    assert_eq!(
        (slow.x, slow.y),
        (quick.x, quick.y),
        "the crop's corner followed the first move, not the press"
    );
    assert!(slow.width.abs_diff(quick.width) <= 1 && slow.height.abs_diff(quick.height) <= 1);
}

/// The editor started as `shadingmap edit PATH` would start it.
fn editor_opening(path: &Path) -> Option<Harness<'static, EditorApp>> {
    adapter_exists().then(|| editor_opening_path(path.to_path_buf(), false))
}

#[test]
#[ignore = "slow tier: cargo test -- --include-ignored"]
fn a_failed_open_changes_nothing_and_its_error_stays_until_dismissed() {
    let folder = tempfile::tempdir().unwrap();
    let missing = folder.path().join("missing.json");
    let Some(mut harness) = editor_opening(&missing) else {
        return;
    };
    // The sample built meanwhile; the error is still there to read.
    std::thread::sleep(Duration::from_millis(1500));
    harness.run_steps(5);
    let error = harness
        .state()
        .status
        .error
        .clone()
        .expect("the error stays");
    assert!(error.contains("missing.json"), "{error}");
    assert!(harness
        .query_all_by_label_contains("missing.json")
        .next()
        .is_some());

    // A folder that is no capture: the document, its results and the recent list stay.
    let not_a_capture = folder.path().join("empty");
    std::fs::create_dir(&not_a_capture).unwrap();
    let before = harness.state().project.clone();
    let recent = harness.state().recent_captures.clone();
    let generation = harness.state().results.generation;
    harness.state_mut().open(&not_a_capture);
    settle(&mut harness);
    let state = harness.state();
    assert_eq!(state.project, before);
    assert_eq!(state.recent_captures, recent);
    assert_eq!(state.results.generation, generation);
    let error = state.status.error.clone().expect("an error is shown");
    assert!(error.contains("empty"), "{error}");
    harness.get_by_label("Dismiss").click();
    harness.run_steps(2);
    assert!(harness.state().status.error.is_none());
}

#[test]
#[ignore = "slow tier: cargo test -- --include-ignored"]
fn a_sector_material_compresses_compares_and_searches_and_engine_export_says_why_not() {
    let mut project = dome_project(32);
    project.build.capture.selection = shadingmap::LightSelection::All;
    project.build.azimuth_sectors = shadingmap::SectorCount::Fixed(4);
    let Some(mut harness) = editor(project) else {
        return;
    };
    go_to(&mut harness, Step::Compress);
    let state = harness.state();
    assert!(
        state.project.compression.is_some(),
        "projects compress by default"
    );
    assert_eq!(
        state.results.run.fit.len(),
        4,
        "one fit per sector ({:?})",
        state.status.run_error
    );
    assert!(harness
        .query_all_by_label_contains("tick \"Compress the map\"")
        .next()
        .is_none());
    assert!(harness.query_by_label("rms").is_some());
    // The comparison and the search fit every sector, as the compression does.
    harness.get_by_label("Compare models").click();
    settle_or_fail(&mut harness);
    let rows = &harness.state().results.comparison;
    assert!(
        rows.len() >= 4,
        "{rows:?} ({:?})",
        harness.state().status.error
    );
    assert!(rows.iter().all(|row| row.rms.is_finite() && row.rms > 0.0));
    harness.state_mut().views.model_budget = 0.02;
    harness.get_by_label("Smallest that looks the same").click();
    settle_or_fail(&mut harness);
    let message = harness.state().status.message.clone().unwrap_or_default();
    assert!(
        message.contains("the smallest within RMS 0.02"),
        "{message:?}"
    );
    settle(&mut harness);
    assert_eq!(harness.state().results.run.fit.len(), 4);
    go_to(&mut harness, Step::Export);
    let engines = harness.get_by_label("Export for engines");
    assert!(engines.accesskit_node().is_disabled());
    go_to(&mut harness, Step::Preview);
    assert!(!harness
        .get_by_label("Show the compressed map")
        .accesskit_node()
        .is_disabled());
}

#[test]
#[ignore = "slow tier: cargo test -- --include-ignored"]
fn a_frame_report_onto_the_opened_project_or_a_folder_is_refused() {
    let folder = tempfile::tempdir().unwrap();
    let project = folder.path().join("project.json");
    small_project().write(&project).unwrap();
    let before = std::fs::read(&project).unwrap();
    let project_text = project.to_str().unwrap();
    let folder_text = folder.path().to_str().unwrap();
    for (report, what) in [
        (project_text, "it is the input"),
        (folder_text, "it is a folder"),
    ] {
        let (ok, _, stderr) = common::shadingmap(&[
            "edit",
            project_text,
            "--frame-report",
            report,
            "--quit-after-frames",
            "1",
        ]);
        // Refused for what it is, display or not (not for a missing display).
        assert!(!ok, "{what}: accepted as a frame report");
        assert!(stderr.contains(what), "{stderr}");
    }
    assert_eq!(std::fs::read(&project).unwrap(), before);
}

#[test]
#[ignore = "slow tier: cargo test -- --include-ignored"]
fn reopening_a_project_returns_to_its_step_and_view() {
    let Some(mut harness) = editor(small_project()) else {
        return;
    };
    let first = harness.state().project_path.clone().unwrap();
    go_to(&mut harness, Step::Preview);
    harness
        .get_by_label("Split view: compare a second BRDF")
        .click();
    harness.run_steps(2);
    harness.state_mut().views.preview.second_brdf = "ggx:roughness=0.2".parse().unwrap();
    let folder = tempfile::tempdir().unwrap();
    let (other, _) = other_project(folder.path());
    harness.state_mut().open(&other);
    harness.run_steps(2);
    go_to(&mut harness, Step::Crop);
    harness.state_mut().open(&first);
    harness.run_steps(2);
    let state = harness.state();
    assert_eq!(state.project_path.as_ref(), Some(&first));
    assert_eq!(state.step, Step::Preview);
    assert!(state.views.preview.split);
    assert_eq!(
        state.views.preview.second_brdf.to_string(),
        "ggx:roughness=0.2"
            .parse::<shadingmap::BrdfModel>()
            .unwrap()
            .to_string()
    );
}
