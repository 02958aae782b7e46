//! The later steps driven as a user drives them: the in-window browser, the budgets, export
//! for engines, azimuth sectors in the preview and the Linearize step, the tile slider.

use super::*;

#[test]
#[ignore = "slow tier: cargo test -- --include-ignored"]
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
#[ignore = "slow tier: cargo test -- --include-ignored"]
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
    assert_eq!(
        harness.state().project.build.slices,
        shadingmap::SliceCount::FewestWithin {
            fewest_within: budget
        }
    );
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
#[ignore = "slow tier: cargo test -- --include-ignored"]
fn export_for_engines_writes_the_formats_engines_read() {
    let Some(mut harness) = editor(small_project()) else {
        return;
    };
    go_to(&mut harness, Step::Export);
    let folder = tempfile::tempdir().unwrap();
    let target = folder.path().join("engine");
    harness.state_mut().views.export_folder = target.display().to_string();
    // PNGs off: the other three formats only; the map in BC7 without zstd, picked in the
    // step's GPU format choice and its supercompression tick.
    harness.state_mut().views.engine_formats[2] = false;
    harness
        .get_by_role_and_label(egui::accesskit::Role::ComboBox, "KTX2 map as:")
        .click();
    harness.run_steps(2);
    harness
        .get_by_label("bc7: BC7 sRGB, radiance / radiance_scale")
        .click();
    harness.run_steps(2);
    harness
        .get_by_label("zstd supercompression of the KTX2 levels")
        .click();
    harness.run_steps(2);
    assert_eq!(
        harness.state().views.engine_encoding,
        shadingmap::MapEncoding::Bc7
    );
    assert!(
        !harness.state().views.engine_zstd,
        "the tick turned zstd off"
    );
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
    assert_eq!(reader.header().format, Some(ktx2::Format::BC7_SRGB_BLOCK));
    assert_eq!(reader.header().supercompression_scheme, None);
    let wgsl = std::fs::read_to_string(target.join("shading_map.wgsl")).unwrap();
    assert!(wgsl.contains(&harness.state().project.render.brdf.to_string()));
}

/// A dome built into sectors of light azimuth: the preview's shadows turn with the light, where
/// the paper's one map, seen from above under a Lambertian light at one elevation, cannot tell
/// one azimuth from another.
#[test]
#[ignore = "slow tier: cargo test -- --include-ignored"]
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
        project.build.azimuth_sectors = shadingmap::SectorCount::of(sectors);
        let Some(mut harness) = editor(project.clone()) else {
            return;
        };
        let material = harness.state().results.run.map.clone().expect("built");
        assert_eq!(material.sector_count(), sectors);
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
#[ignore = "slow tier: cargo test -- --include-ignored"]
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
    assert_eq!(build.azimuth_sectors, shadingmap::SectorCount::Auto);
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
#[ignore = "slow tier: cargo test -- --include-ignored"]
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

/// *Use the capture's BRDF* takes the BRDF and rho fitted to the photographs, which the
/// material knows, and says it is the capture's once taken; undo gives the earlier look back.
#[test]
#[ignore = "slow tier: cargo test -- --include-ignored"]
fn the_preview_takes_the_captures_own_brdf() {
    let Some(mut harness) = editor(small_project()) else {
        return;
    };
    go_to(&mut harness, Step::Preview);
    let before = harness.state().project.render.clone();
    let fit = harness
        .state()
        .results
        .run
        .map
        .as_ref()
        .and_then(|material| shadingmap::shading_map::ShadingSource::capture_brdf(&**material))
        .expect("a built material knows its photographs");
    harness.get_by_label("Use the capture's BRDF").click();
    harness.run_steps(3);
    let render = &harness.state().project.render;
    assert_eq!((render.brdf, render.rho), (fit.brdf, Some(fit.rho)));
    harness.get_by_label("the capture's");
    harness.state_mut().undo();
    harness.run_steps(2);
    assert_eq!(harness.state().project.render, before);
}
