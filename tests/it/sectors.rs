//! Maps per sector of light azimuth (beyond the paper), end to end: built from a generated dome,
//! written to one file and read back, refused by readers of one map, rendered so that shadows
//! turn with the light (CPU, and the GPU preview against it), made tileable jointly, and
//! measured against the procedural ground truth.

use crate::common;
mod fitting;
#[cfg(feature = "gpu")]
mod gpu;
mod tiling;

use std::path::{Path, PathBuf};

use glam::Vec2;
use shadingmap::capture::{CapturedImage, LightDirection};
use shadingmap::evaluation::{evaluate_sector_truth, SectorTruthOptions};
use shadingmap::ground_truth::SampleKind;
use shadingmap::pipeline::BuildOptions;
use shadingmap::project::{make_material, MadeMaterial};
use shadingmap::shading_map::{linearize_sectors, ShadingSource};
use shadingmap::{
    compress, make_tileable, read_compressed_map, read_material, read_shading_map, render,
    write_compressed_map, write_sample_capture, write_shading_map, AzimuthSectors, CancelToken,
    CaptureOptions, CompressionModel, LightSelection, LinearImage, Material, Precision,
    RenderSettings, SampleLighting, SamplePrecision, SceneKind, SectorFit, SynthesisOptions,
};

/// The weave sample photographed over a dome (the arc and 72 lamps) into `folder`.
fn dome_capture(folder: &Path, size: u32) -> PathBuf {
    write_sample_capture(SampleKind::Weave, size, SampleLighting::Dome, folder).unwrap();
    folder.to_path_buf()
}

fn sector_options(count: usize, size: u32) -> BuildOptions {
    BuildOptions {
        size: Some(size),
        azimuth_sectors: shadingmap::SectorCount::of(count),
        capture: CaptureOptions {
            selection: LightSelection::All,
            ..CaptureOptions::default()
        },
        ..BuildOptions::default()
    }
}

fn built(count: usize, size: u32) -> AzimuthSectors {
    let folder = tempfile::tempdir().unwrap();
    let capture = dome_capture(folder.path(), size);
    make_material(&capture, &sector_options(count, size))
        .unwrap()
        .material
}

#[test]
fn a_sector_file_reads_back_and_every_command_takes_it() {
    let sectors = built(4, 24);
    assert_eq!(sectors.centres_deg(), &[0.0, 90.0, 180.0, 270.0]);
    let folder = tempfile::tempdir().unwrap();
    let path = folder.path().join("sectors.exr");
    write_shading_map(&path, &sectors, SamplePrecision::Float).unwrap();
    assert_eq!(read_shading_map(&path).unwrap(), sectors);
    match read_material(&path).unwrap() {
        Material::Full(read) => assert_eq!(read.count(), 4),
        other => panic!("expected full sectors, read {other:?}"),
    }
    // The smallest model within a budget, with its error map, over every sector: one model
    // for all, as the file holds them, within the budget over all their texels.
    let (compressed_path, heat_path) =
        (folder.path().join("c.exr"), folder.path().join("heat.png"));
    let (ok, stdout, stderr) = common::shadingmap(&[
        "compress",
        path.to_str().unwrap(),
        "--model",
        "auto",
        "--max-error",
        "0.01",
        "--error-map",
        heat_path.to_str().unwrap(),
        "-o",
        compressed_path.to_str().unwrap(),
    ]);
    assert!(ok, "{stderr}");
    assert!(stdout.contains("per sector, 4 sectors"), "{stdout}");
    let compressed = read_compressed_map(&compressed_path).unwrap();
    assert_eq!(compressed.count(), 4);
    let shadingmap::FitErrors {
        total: error,
        per_texel,
    } = shadingmap::fit_errors(&sectors, &compressed);
    assert!(error.rms <= 0.01, "rms {}", error.rms);
    assert_eq!(per_texel.len(), 24 * 24);
    assert_eq!(image::image_dimensions(&heat_path).unwrap(), (24, 24));
    // Each sector's error counts: the per-texel RMS over all sectors is at least each
    // sector's own RMS over them divided by the sector count's root.
    for (map, fitted) in sectors.maps().iter().zip(compressed.maps()) {
        let own = shadingmap::fit_errors(map, fitted).total;
        assert!(
            own.rms <= error.rms * 2.0 + 1e-9,
            "{} vs {}",
            own.rms,
            error.rms
        );
    }

    // One sector is the paper's map, in the paper's file, byte for byte.
    let one = built(1, 24);
    let (sector_path, map_path) = (folder.path().join("one.exr"), folder.path().join("map.exr"));
    write_shading_map(&sector_path, &one, SamplePrecision::Half).unwrap();
    write_shading_map(&map_path, &one.maps()[0], SamplePrecision::Half).unwrap();
    assert_eq!(
        std::fs::read(&sector_path).unwrap(),
        std::fs::read(&map_path).unwrap()
    );
    assert!(matches!(
        read_material(&map_path).unwrap(),
        Material::Full(_)
    ));
}

#[test]
fn sectors_need_lights_from_every_azimuth_and_a_sane_count() {
    let folder = tempfile::tempdir().unwrap();
    let capture = dome_capture(folder.path(), 16);
    let arc = BuildOptions {
        azimuth_sectors: shadingmap::SectorCount::Fixed(4),
        ..BuildOptions::default()
    };
    let refused = make_material(&capture, &arc).unwrap_err().to_string();
    assert!(
        refused.contains("every light above the horizon"),
        "{refused}"
    );
    for count in [0, 65] {
        let refused = make_material(&capture, &sector_options(count, 16))
            .unwrap_err()
            .to_string();
        assert!(
            refused.contains("azimuth sectors")
                && refused.contains("1 (the paper's one map) to 64"),
            "{refused}"
        );
    }
}

/// A light at a sector's centre reads that sector alone; halfway, the mean of two; the light
/// turning half a circle changes the render, where the paper's map cannot tell.
#[test]
fn the_render_reads_the_sector_the_light_comes_from() {
    let sectors = built(4, 32);
    let plane = |azimuth_deg: f32| RenderSettings {
        width: 48,
        height: 48,
        scene: SceneKind::Plane,
        // The scene counts azimuth as the capture does, and the plane's tangent frame carries
        // the image's axes (+u along +x, up the image along -z): scene and sector azimuths agree.
        lights: vec![shadingmap::Light::directional(40.0, azimuth_deg)],
        camera: shadingmap::Camera {
            elevation_deg: 90.0,
            ..shadingmap::Camera::for_scene(SceneKind::Plane)
        },
        ..RenderSettings::default()
    };
    for (scene_azimuth, sector) in [(0.0, 0), (90.0, 1), (180.0, 2), (270.0, 3)] {
        let whole = render(&sectors, &plane(scene_azimuth)).unwrap();
        let alone = render(&sectors.maps()[sector], &plane(scene_azimuth)).unwrap();
        let largest = whole
            .pixels
            .iter()
            .zip(&alone.pixels)
            .map(|(a, b)| (*a - *b).abs().max_element())
            .fold(0.0f32, f32::max);
        assert!(largest < 1e-5, "sector {sector}: {largest}");
    }
    let uv = Vec2::new(0.3, 0.6);
    let between = sectors.sample_layer_toward(uv, 3.5, 45.0);
    let mean =
        (sectors.maps()[0].sample_layer(uv, 3.5) + sectors.maps()[1].sample_layer(uv, 3.5)) / 2.0;
    assert!((between - mean).abs().max_element() < 1e-6);
    let east = render(&sectors, &plane(0.0)).unwrap();
    let west = render(&sectors, &plane(180.0)).unwrap();
    let change = east
        .pixels
        .iter()
        .zip(&west.pixels)
        .map(|(a, b)| (*a - *b).abs().max_element() as f64)
        .sum::<f64>()
        / east.pixels.len() as f64;
    assert!(change > 1e-3, "shadows did not turn: mean change {change}");
}

/// Every compressed model fits each sector alone; the file holds them all, reads back, renders
/// close to the full sectors, and one-sector readers refuse it clearly.
#[test]
fn every_compressed_model_fits_per_sector() {
    let sectors = built(4, 24);
    let folder = tempfile::tempdir().unwrap();
    let path = folder.path().join("compressed.exr");
    let settings = RenderSettings {
        width: 64,
        height: 64,
        lights: vec![shadingmap::Light::directional(30.0, 30.0)],
        ..RenderSettings::default()
    };
    let full = render(&sectors, &settings).unwrap();
    for model in ["power", "power-free", "quadratic", "pca:3"] {
        let model = model.parse::<CompressionModel>().unwrap();
        let compressed = compress(&sectors, model, Precision::F16).unwrap();
        for (fitted, map) in compressed.maps().iter().zip(sectors.maps()) {
            assert_eq!(
                fitted,
                compress(map, model, Precision::F16).unwrap().first()
            );
        }
        write_compressed_map(&path, &compressed).unwrap();
        assert_eq!(read_compressed_map(&path).unwrap(), compressed);
        let Material::Compressed(read) = read_material(&path).unwrap() else {
            panic!("{model}: expected compressed sectors");
        };
        assert_eq!(read.count(), 4);
        let image = render(&read, &settings).unwrap();
        let error = (full.pixels.iter().zip(&image.pixels))
            .map(|(a, b)| (*a - *b).length_squared() as f64)
            .sum::<f64>()
            / full.pixels.len() as f64;
        assert!(error.sqrt() < 0.05, "{model}: rms {}", error.sqrt());
    }
}

/// Joint synthesis: every output texel takes one exemplar texel in all sectors, and the result
/// keeps the sectors' frame and metadata.
#[test]
fn sectors_are_made_tileable_jointly() {
    let sectors = built(4, 40);
    let options = SynthesisOptions {
        patch: 16,
        overlap: 4,
        ..SynthesisOptions::new(48, 40)
    };
    let synthesis = make_tileable(&sectors, &options).unwrap();
    assert_eq!(synthesis.material.centres_deg(), sectors.centres_deg());
    for (tiled, exemplar) in synthesis.material.maps().iter().zip(sectors.maps()) {
        assert_eq!((tiled.width(), tiled.height()), (48, 40));
        assert_eq!(tiled.metadata, exemplar.metadata);
        for (slice_tiled, slice_exemplar) in tiled.slices.iter().zip(&exemplar.slices) {
            for (texel, &source) in slice_tiled.pixels.iter().zip(&synthesis.source) {
                assert_eq!(*texel, slice_exemplar.pixels[source as usize]);
            }
        }
    }
}

/// `synth --tiled-preview` of a sector map writes each sector's slices tiled 2x2 in a folder of
/// its own, and a second run replaces them.
#[test]
fn a_tiled_preview_of_sectors_has_a_folder_per_sector() {
    let sectors = built(4, 24);
    let folder = tempfile::tempdir().unwrap();
    let map = folder.path().join("sectors.exr");
    write_shading_map(&map, &sectors, SamplePrecision::Half).unwrap();
    let preview = folder.path().join("preview");
    for run in 0..2 {
        let seed = run.to_string();
        let (ok, stdout, stderr) = common::shadingmap(&[
            "synth",
            map.to_str().unwrap(),
            "-o",
            folder.path().join("tiled.exr").to_str().unwrap(),
            "--size",
            "32",
            "--patch",
            "12",
            "--overlap",
            "3",
            "--seed",
            &seed,
            "--tiled-preview",
            preview.to_str().unwrap(),
        ]);
        assert!(ok, "run {run}: {stderr}");
        assert!(stdout.contains("a folder per sector of 4"), "{stdout}");
    }
    let tiled = read_shading_map(&folder.path().join("tiled.exr")).unwrap();
    assert_eq!(tiled.count(), 4);
    for sector in 0..4 {
        let slice = preview.join(format!("sector_{sector:02}/slice_07.png"));
        assert_eq!(
            image::image_dimensions(&slice).unwrap(),
            (64, 64),
            "{slice:?}"
        );
    }
}

/// Against the procedural BTF lit between a dome's lamps: eight sectors predict the weave's
/// shadows far better than one map of the whole dome or the paper's map from one arc.
#[test]
fn eight_sectors_beat_one_map_against_ground_truth() {
    let options = SectorTruthOptions {
        size: 48,
        materials: vec![SampleKind::Weave, SampleKind::Stone],
        sector_counts: vec![1, 8],
        ..SectorTruthOptions::default()
    };
    let report = evaluate_sector_truth(&options, &|_| {}).unwrap();
    for material in ["weave", "stone"] {
        let median = |map: &str| {
            report
                .rows
                .iter()
                .find(|row| row.material == material && row.map == map)
                .unwrap()
                .median_rms
        };
        let (one, eight, off_arc) = (
            median("1 sector"),
            median("8 sectors"),
            median("arc map off it"),
        );
        assert!(
            eight < 0.6 * one && eight < 0.6 * off_arc,
            "{material}: 8 sectors {eight}, one map {one}, arc map off its arc {off_arc}"
        );
        assert!(median("arc map on its arc") < off_arc);
    }
    for row in &report.rows {
        assert!(row.median_rms.is_finite() && row.error.rms.is_finite());
    }
}

/// A project of 4 sectors runs through every stage and writes what `build` writes, with the
/// compressed sectors beside it; export for engines refuses it clearly.
#[test]
fn a_project_of_sectors_writes_what_build_writes() {
    let folder = tempfile::tempdir().unwrap();
    let capture = dome_capture(&folder.path().join("dome"), 24);
    let mut project = shadingmap::Project::for_capture(capture.clone());
    project.build = sector_options(4, 24);
    project.build.tile = Some(SynthesisOptions {
        patch: 12,
        overlap: 3,
        ..SynthesisOptions::new(32, 32)
    });
    project.compression = Some(shadingmap::CompressionSettings {
        model: CompressionModel::Quadratic,
        precision: Precision::F16,
    });
    let mut run = shadingmap::ProjectRun::new();
    run.run(&project, &|_| {}, &CancelToken::default()).unwrap();
    let outputs = run.write(&project, &folder.path().join("run")).unwrap();
    assert_eq!(outputs.report.azimuth_sectors.len(), 4);
    assert!(outputs
        .files
        .iter()
        .any(|f| f.starts_with("slices/sector_03")));
    shadingmap::build_material(
        &capture,
        &folder.path().join("build"),
        &project.build,
        &|_| {},
    )
    .unwrap();
    let read = |name: &str| read_shading_map(&folder.path().join(name).join("shading_map.exr"));
    let written = read("run").unwrap();
    assert_eq!(written, read("build").unwrap());
    assert_eq!(written.count(), 4);
    assert_eq!(written.maps()[0].width(), 32);
    let compressed = read_compressed_map(&folder.path().join("run/compressed.exr")).unwrap();
    assert_eq!(compressed.count(), 4);
    let exported = folder.path().join("engines");
    let (ok, _, stderr) = common::shadingmap(&[
        "export",
        folder.path().join("run/shading_map.exr").to_str().unwrap(),
        "-o",
        exported.to_str().unwrap(),
    ]);
    assert!(
        !ok && stderr.contains("4 sectors of light azimuth"),
        "{stderr}"
    );
    assert!(!exported.exists());
}

/// Sector files whose metadata disagrees with their layers or with itself are refused with a
/// message naming what disagrees, by every reader; options that cannot make sectors are refused
/// before any work, and a capture of one arc is warned about.
#[test]
fn crafted_sector_files_and_impossible_options_are_refused() {
    use exr::prelude::*;
    let sectors = built(4, 16);
    let folder = tempfile::tempdir().unwrap();
    let honest = folder.path().join("honest.exr");
    write_shading_map(&honest, &sectors, SamplePrecision::Half).unwrap();
    let image = read()
        .no_deep_data()
        .largest_resolution_level()
        .all_channels()
        .all_layers()
        .all_attributes()
        .from_file(&honest)
        .unwrap();
    let text = match image.layer_data[0]
        .attributes
        .other
        .get(&Text::from("shadingmap"))
    {
        Some(AttributeValue::Text(text)) => text.to_string(),
        other => panic!("no metadata: {other:?}"),
    };
    let cases = [
        (
            "[0.0,90.0,180.0,270.0]",
            "[0.0,120.0,240.0]",
            "in 3 sector(s)",
        ),
        (
            "[0.0,90.0,180.0,270.0]",
            "[0.0,10.0,180.0,270.0]",
            "degrees apart",
        ),
        (
            "[0.0,90.0,180.0,270.0]",
            "[0.0,90.0,null,270.0]",
            "corrupt metadata",
        ),
    ];
    for (index, (honest_centres, crafted_centres, expected)) in cases.into_iter().enumerate() {
        assert!(text.contains(honest_centres), "{text}");
        let mut crafted = image.clone();
        crafted.layer_data[0].attributes.other.insert(
            Text::from("shadingmap"),
            AttributeValue::Text(Text::from(
                text.replace(honest_centres, crafted_centres).as_str(),
            )),
        );
        let path = folder.path().join(format!("crafted-{index}.exr"));
        crafted.write().to_file(&path).unwrap();
        for refused in [
            read_material(&path).map(|_| ()),
            read_shading_map(&path).map(|_| ()),
        ] {
            let message = refused.unwrap_err().to_string();
            assert!(message.contains(expected), "{crafted_centres}: {message}");
        }
    }

    let mut arc = sector_options(4, 16);
    arc.capture.selection = LightSelection::All;
    for (fit, warning) in [
        (
            SectorFit::LeastSquares,
            "of 4 azimuth sectors hold lights (the lights do not spread",
        ),
        (
            SectorFit::PerSector,
            "all 4 azimuth sectors hold the same 10 images",
        ),
    ] {
        arc.sector_fit = fit;
        let MadeMaterial {
            material: one_arc,
            report,
        } = make_material(&common::bundled_sample(), &arc).unwrap();
        assert_eq!(one_arc.count(), 4);
        assert!(
            report.warnings.iter().any(|w| w.contains(warning)),
            "{fit}: {:?}",
            report.warnings
        );
    }
}

/// The synthesis's file written from its plan alone (never holding the output as floats) is the
/// file of the gathered maps, byte for byte, for one map and for sectors; its seam scores too.
#[test]
fn a_synthesis_written_from_its_plan_is_the_gathered_file() {
    use shadingmap::shading_map::write_gathered_map;
    use shadingmap::synth::metrics::{gathered_seam_scores, seam_scores};
    use shadingmap::synth::plan_synthesis;
    let folder = tempfile::tempdir().unwrap();
    let options = SynthesisOptions {
        patch: 12,
        overlap: 3,
        ..SynthesisOptions::new(50, 36)
    };
    for count in [1, 4] {
        let sectors = built(count, 28);
        let plan = plan_synthesis(
            &sectors,
            &options,
            None,
            &|_, _| {},
            &CancelToken::default(),
        )
        .unwrap();
        let synthesis = make_tileable(&sectors, &options).unwrap();
        assert_eq!(plan.source, synthesis.source);
        let (planned, gathered) = (
            folder.path().join("planned.exr"),
            folder.path().join("gathered.exr"),
        );
        write_gathered_map(
            &planned,
            &sectors,
            &plan.source,
            (50, 36),
            SamplePrecision::Half,
        )
        .unwrap();
        write_shading_map(&gathered, &synthesis.material, SamplePrecision::Half).unwrap();
        assert_eq!(
            std::fs::read(&planned).unwrap(),
            std::fs::read(&gathered).unwrap(),
            "{count} sectors"
        );
        assert_eq!(
            gathered_seam_scores(&sectors.maps()[0], &plan.source, (50, 36)),
            seam_scores(&synthesis.material.maps()[0])
        );
        let wrong = write_gathered_map(
            &planned,
            &sectors,
            &plan.source[1..],
            (50, 36),
            SamplePrecision::Half,
        );
        assert!(wrong
            .unwrap_err()
            .to_string()
            .contains("one index per output texel"));
    }
}

/// A slice error budget picks the fewest slices whose sectors reproduce every photograph, each
/// read at its own light's azimuth, within it; the sectors beat the one map of the same dome
/// at the same count, so they need no more slices than it.
#[test]
fn a_slice_budget_picks_the_sectors_slice_count() {
    let folder = tempfile::tempdir().unwrap();
    let capture = dome_capture(folder.path(), 16);
    let images = shadingmap::pipeline::resample_capture(
        &shadingmap::load_capture(&capture, &sector_options(4, 16).capture).unwrap(),
        None,
        Some(16),
    )
    .unwrap()
    .images;
    for budget in [0.05, 0.02] {
        let mut options = sector_options(4, 16);
        options.slices = shadingmap::SliceCount::FewestWithin {
            fewest_within: budget,
        };
        let MadeMaterial {
            material: sectors,
            report,
        } = make_material(&capture, &options).unwrap();
        let choice = report
            .slice_choice
            .clone()
            .expect("the budget's choice is recorded");
        assert_eq!(sectors.count(), 4);
        assert_eq!(sectors.slice_count(), choice.slices);
        assert_eq!(report.slices, choice.slices);
        assert!(choice.rms <= budget, "{choice:?}");
        let rms = shadingmap::shading_map::reproduction_error(&images, &sectors);
        assert!((rms - choice.rms).abs() < 1e-9, "{rms} vs {choice:?}");
        // One fewer slice misses the budget (the search stops at the first within it).
        if let Some(&(fewer, missed)) = choice.tried.iter().rev().nth(1) {
            assert_eq!(fewer, choice.slices - 1);
            assert!(missed > budget, "{choice:?}");
        }
        let mut one_map = options.clone();
        one_map.azimuth_sectors = shadingmap::SectorCount::One;
        match make_material(&capture, &one_map) {
            Ok(one) => {
                let one_choice = one.report.slice_choice.expect("one map's choice");
                assert!(
                    choice.slices <= one_choice.slices,
                    "sectors {choice:?}, one map {one_choice:?}"
                );
            }
            // One map of every light cannot reach what the sectors reach.
            Err(error) => assert!(
                error.to_string().contains("an RMS some slice count"),
                "{error}"
            ),
        }
    }
}
