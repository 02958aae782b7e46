//! Maps per sector of light azimuth (beyond the paper), end to end: built from a generated dome,
//! written to one file and read back, refused by readers of one map, rendered so that shadows
//! turn with the light (CPU, and the GPU preview against it), made tileable jointly, and
//! measured against the procedural ground truth.

mod common;

use std::path::{Path, PathBuf};

use glam::Vec2;
use shadingmap::capture::{CapturedImage, LightDirection};
use shadingmap::evaluation::{evaluate_sector_truth, SectorTruthOptions};
use shadingmap::ground_truth::SampleKind;
use shadingmap::pipeline::{make_material, BuildOptions};
use shadingmap::shading_map::{linearize_sectors, ShadingSource};
use shadingmap::{
    compress_sectors, read_azimuth_sectors, read_compressed_map, read_compressed_sectors,
    read_material, read_shading_map, render, synthesize_sectors, write_azimuth_sectors,
    write_compressed_sectors, write_sample_capture, write_shading_map, AzimuthSectors, CancelToken,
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
        azimuth_sectors: count,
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
    make_material(&capture, &sector_options(count, size), &|_| {})
        .unwrap()
        .0
}

#[test]
fn a_sector_file_reads_back_and_one_map_readers_refuse_it_clearly() {
    let sectors = built(4, 24);
    assert_eq!(sectors.centres_deg(), &[0.0, 90.0, 180.0, 270.0]);
    let folder = tempfile::tempdir().unwrap();
    let path = folder.path().join("sectors.exr");
    write_azimuth_sectors(&path, &sectors, SamplePrecision::Float).unwrap();
    assert_eq!(read_azimuth_sectors(&path).unwrap(), sectors);
    match read_material(&path).unwrap() {
        Material::Sectors(read) => assert_eq!(read.count(), 4),
        other => panic!("expected sectors, read {other:?}"),
    }
    let refused = read_shading_map(&path).unwrap_err().to_string();
    assert!(
        refused.contains("4 azimuth sectors") && refused.contains("expected a map of one sector"),
        "{refused}"
    );
    let (ok, _, stderr) = common::shadingmap(&[
        "compress",
        path.to_str().unwrap(),
        "--model",
        "auto",
        "--max-error",
        "0.01",
        "-o",
        folder.path().join("c.exr").to_str().unwrap(),
    ]);
    assert!(!ok && stderr.contains("4 azimuth sectors"), "{stderr}");

    // One sector is the paper's map, in the paper's file, byte for byte.
    let one = built(1, 24);
    let (sector_path, map_path) = (folder.path().join("one.exr"), folder.path().join("map.exr"));
    write_azimuth_sectors(&sector_path, &one, SamplePrecision::Half).unwrap();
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
        azimuth_sectors: 4,
        ..BuildOptions::default()
    };
    let refused = make_material(&capture, &arc, &|_| {})
        .unwrap_err()
        .to_string();
    assert!(
        refused.contains("every light above the horizon"),
        "{refused}"
    );
    for count in [0, 65] {
        let refused = make_material(&capture, &sector_options(count, 16), &|_| {})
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
        // The scene's azimuth counts from +z toward +x; the plane's tangent frame has +u along
        // +x and -v along -z, so scene azimuth 90 is tangent azimuth 0, and scene 0 is 270.
        lights: vec![shadingmap::Light::directional(40.0, azimuth_deg)],
        camera: shadingmap::Camera {
            elevation_deg: 90.0,
            ..shadingmap::Camera::for_scene(SceneKind::Plane)
        },
        ..RenderSettings::default()
    };
    for (scene_azimuth, sector) in [(90.0, 0), (180.0, 1), (270.0, 2), (0.0, 3)] {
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
    let east = render(&sectors, &plane(90.0)).unwrap();
    let west = render(&sectors, &plane(270.0)).unwrap();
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
        lights: vec![shadingmap::Light::directional(30.0, 120.0)],
        ..RenderSettings::default()
    };
    let full = render(&sectors, &settings).unwrap();
    for model in ["power", "power-free", "quadratic", "pca:3"] {
        let model = model.parse::<CompressionModel>().unwrap();
        let compressed = compress_sectors(&sectors, model, Precision::F16).unwrap();
        for (fitted, map) in compressed.maps().iter().zip(sectors.maps()) {
            assert_eq!(
                *fitted,
                shadingmap::compress(map, model, Precision::F16).unwrap()
            );
        }
        write_compressed_sectors(&path, &compressed).unwrap();
        assert_eq!(read_compressed_sectors(&path).unwrap(), compressed);
        let Material::CompressedSectors(read) = read_material(&path).unwrap() else {
            panic!("{model}: expected compressed sectors");
        };
        let image = render(&read, &settings).unwrap();
        let error = (full.pixels.iter().zip(&image.pixels))
            .map(|(a, b)| (*a - *b).length_squared() as f64)
            .sum::<f64>()
            / full.pixels.len() as f64;
        assert!(error.sqrt() < 0.05, "{model}: rms {}", error.sqrt());
    }
    let refused = read_compressed_map(&path).unwrap_err().to_string();
    assert!(
        refused.contains("4 compressed azimuth sectors"),
        "{refused}"
    );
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
    let synthesis = synthesize_sectors(
        &sectors,
        &options,
        None,
        &|_, _| {},
        &CancelToken::default(),
    )
    .unwrap();
    assert_eq!(synthesis.sectors.centres_deg(), sectors.centres_deg());
    for (tiled, exemplar) in synthesis.sectors.maps().iter().zip(sectors.maps()) {
        assert_eq!((tiled.width(), tiled.height()), (48, 40));
        assert_eq!(tiled.metadata, exemplar.metadata);
        for (slice_tiled, slice_exemplar) in tiled.slices.iter().zip(&exemplar.slices) {
            for (texel, &source) in slice_tiled.pixels.iter().zip(&synthesis.source) {
                assert_eq!(*texel, slice_exemplar.pixels[source as usize]);
            }
        }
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

#[cfg(feature = "gpu")]
#[test]
fn the_gpu_preview_blends_sectors_as_the_cpu_does() {
    use shadingmap::render::gpu::{GpuContext, GpuRenderer};
    let Some(context) = GpuContext::headless().expect("a GPU device") else {
        if std::env::var_os("SHADINGMAP_CI").is_some() {
            panic!("no GPU adapter: CI installs Mesa's lavapipe, so one must exist");
        }
        eprintln!("SKIPPED: no GPU adapter (install mesa-vulkan-drivers for lavapipe)");
        return;
    };
    let sectors = built(4, 64);
    let renderer = GpuRenderer::new(&context).unwrap();
    let material = renderer.upload_sectors(&sectors).unwrap();
    // Every compressed model, each sector decoded in the shader with its own scales and basis.
    let compressed: Vec<_> = ["power", "quadratic", "pca:3"]
        .iter()
        .map(|model| {
            let model = model.parse::<CompressionModel>().unwrap();
            let sectors = compress_sectors(&sectors, model, Precision::U8).unwrap();
            let material = renderer.upload_compressed_sectors(&sectors).unwrap();
            (sectors, material)
        })
        .collect();
    let tone = shadingmap::ToneMapping::default();
    let cases = [20.0, 75.0, 135.0, 200.0, 250.0, 330.0].map(|azimuth| (azimuth, None));
    let compressed_cases = [(75.0, Some(0)), (200.0, Some(1)), (300.0, Some(2))];
    for (azimuth, model) in cases.into_iter().chain(compressed_cases) {
        let settings = RenderSettings {
            width: 160,
            height: 160,
            lights: vec![shadingmap::Light::directional(35.0, azimuth)],
            ..RenderSettings::default()
        };
        let (cpu, gpu) = match model {
            Some(index) => {
                let (sectors, material) = &compressed[index];
                (
                    render(sectors, &settings),
                    renderer.render(material, &settings),
                )
            }
            None => (
                render(&sectors, &settings),
                renderer.render(&material, &settings),
            ),
        };
        let (cpu, gpu) = (tone.to_srgb8(&cpu.unwrap()), tone.to_srgb8(&gpu.unwrap()));
        let mut differences: Vec<u8> = cpu.iter().zip(&gpu).map(|(a, b)| a.abs_diff(*b)).collect();
        let mean = differences.iter().map(|&d| d as f64).sum::<f64>() / differences.len() as f64;
        differences.sort_unstable();
        let p99 = differences[(differences.len() - 1) * 99 / 100];
        assert!(
            mean <= 1.0 && p99 <= 4,
            "light azimuth {azimuth} (compressed model {model:?}): mean {mean:.3}/255, p99 {p99}/255"
        );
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
    let read = |name: &str| read_azimuth_sectors(&folder.path().join(name).join("shading_map.exr"));
    let written = read("run").unwrap();
    assert_eq!(written, read("build").unwrap());
    assert_eq!(written.count(), 4);
    assert_eq!(written.maps()[0].width(), 32);
    let compressed = read_compressed_sectors(&folder.path().join("run/compressed.exr")).unwrap();
    assert_eq!(compressed.count(), 4);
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
    write_azimuth_sectors(&honest, &sectors, SamplePrecision::Half).unwrap();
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
            read_azimuth_sectors(&path).map(|_| ()),
            read_material(&path).map(|_| ()),
            read_shading_map(&path).map(|_| ()),
        ] {
            let message = refused.unwrap_err().to_string();
            assert!(message.contains(expected), "{crafted_centres}: {message}");
        }
    }

    let capture = dome_capture(&folder.path().join("dome"), 16);
    let mut budget = sector_options(4, 16);
    budget.max_slice_error = Some(0.01);
    let refused = make_material(&capture, &budget, &|_| {})
        .unwrap_err()
        .to_string();
    assert!(
        refused.contains("a fixed slice count for 4 azimuth sectors"),
        "{refused}"
    );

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
        let (one_arc, report) = make_material(&common::bundled_sample(), &arc, &|_| {}).unwrap();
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
    use shadingmap::shading_map::write_gathered_sectors;
    use shadingmap::synth::metrics::{gathered_seam_scores, seam_scores};
    use shadingmap::synth::plan_sector_synthesis;
    let folder = tempfile::tempdir().unwrap();
    let options = SynthesisOptions {
        patch: 12,
        overlap: 3,
        ..SynthesisOptions::new(50, 36)
    };
    for count in [1, 4] {
        let sectors = built(count, 28);
        let plan = plan_sector_synthesis(
            &sectors,
            &options,
            None,
            &|_, _| {},
            &CancelToken::default(),
        )
        .unwrap();
        let synthesis = synthesize_sectors(
            &sectors,
            &options,
            None,
            &|_, _| {},
            &CancelToken::default(),
        )
        .unwrap();
        assert_eq!(plan.source, synthesis.source);
        let (planned, gathered) = (
            folder.path().join("planned.exr"),
            folder.path().join("gathered.exr"),
        );
        write_gathered_sectors(
            &planned,
            &sectors,
            &plan.source,
            (50, 36),
            SamplePrecision::Half,
        )
        .unwrap();
        write_azimuth_sectors(&gathered, &synthesis.sectors, SamplePrecision::Half).unwrap();
        assert_eq!(
            std::fs::read(&planned).unwrap(),
            std::fs::read(&gathered).unwrap(),
            "{count} sectors"
        );
        assert_eq!(
            gathered_seam_scores(&sectors.maps()[0], &plan.source, (50, 36)),
            seam_scores(&synthesis.sectors.maps()[0])
        );
        let wrong = write_gathered_sectors(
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

/// One captured image of `width` x `height` texels lit from (`azimuth_deg`, `elevation_deg`),
/// its texels `value(x, y)`.
fn captured(
    azimuth_deg: f32,
    elevation_deg: f32,
    (width, height): (u32, u32),
    value: impl Fn(u32, u32) -> f32,
) -> CapturedImage {
    let mut image = LinearImage::new(width, height);
    for y in 0..height {
        for x in 0..width {
            image.pixels[(y * width + x) as usize] = glam::Vec3::splat(value(x, y));
        }
    }
    CapturedImage {
        path: format!("{azimuth_deg}-{elevation_deg}.exr").into(),
        light: LightDirection {
            elevation_deg,
            azimuth_deg,
        },
        image,
    }
}

/// Least-squares sectors on the hard cases: every texel finite and never negative, every
/// slice at its target average (where the fit's undershoot is clamped, scaled back to it),
/// whatever the lights leave empty, for 2 and 64 slices, up to 64 sectors, 1x1 to odd sizes.
#[test]
fn fitted_sectors_stay_finite_and_keep_their_targets_on_hard_captures() {
    let ring = |size: (u32, u32), value: &dyn Fn(usize, u32, u32) -> f32| -> Vec<CapturedImage> {
        (0..12)
            .map(|index| {
                let (azimuth, elevation) = (index as f32 * 30.0, 15.0 + (index % 4) as f32 * 20.0);
                captured(azimuth, elevation, size, |x, y| value(index, x, y))
            })
            .collect()
    };
    let shadowed = |index: usize, x: u32, y: u32| {
        let lit = !(x + y + index as u32).is_multiple_of(3);
        (0.1 + 0.05 * (index % 4) as f32) * if lit { 1.0 } else { 0.02 }
    };
    let cases: Vec<(&str, Vec<CapturedImage>)> = vec![
        ("a shadowed ring", ring((5, 3), &shadowed)),
        ("an all-black image", {
            let mut images = ring((4, 4), &shadowed);
            images[5] = captured(150.0, 35.0, (4, 4), |_, _| 0.0);
            images
        }),
        ("one image 500 times brighter", {
            let mut images = ring((4, 4), &shadowed);
            images[7] = captured(210.0, 75.0, (4, 4), |x, y| 50.0 * (1 + (x + y) % 2) as f32);
            images
        }),
        (
            "HDR from 1e-6 to 1e5",
            ring((3, 5), &|index, x, y| {
                if (x + y + index as u32).is_multiple_of(2) {
                    1e5
                } else {
                    1e-6
                }
            }),
        ),
        (
            "1x1 texels",
            ring((1, 1), &|index, _, _| 0.1 + index as f32 * 0.01),
        ),
        (
            "lights on one half of the circle",
            ring((4, 2), &shadowed)
                .into_iter()
                .filter(|image| image.light.azimuth_deg < 180.0)
                .collect(),
        ),
        (
            "a single arc",
            (0..5)
                .map(|index| {
                    captured(40.0, 10.0 + index as f32 * 18.0, (3, 3), |x, _| {
                        (index + 1) as f32 * 0.1 * (1 + x) as f32
                    })
                })
                .collect(),
        ),
    ];
    for (case, images) in &cases {
        let references: Vec<&CapturedImage> = images.iter().collect();
        for (slices, sectors) in [(2, 8), (8, 3), (64, 16), (8, 64)] {
            let fitted =
                linearize_sectors(&references, slices, sectors, 0.0, SectorFit::LeastSquares)
                    .unwrap_or_else(|error| panic!("{case}: {error}"));
            let a_max = fitted.a_max() as f64;
            for (sector, map) in fitted.maps().iter().enumerate() {
                for slice in &map.slices {
                    assert!(
                        slice
                            .pixels
                            .iter()
                            .all(|p| p.is_finite() && p.min_element() >= 0.0),
                        "{case}, {slices} slices, sector {sector}: {:?}",
                        slice.pixels
                    );
                }
                for (measured, target) in map
                    .measured_slice_radiances()
                    .iter()
                    .zip(&map.metadata.slice_radiances)
                {
                    assert!(
                        (measured - target).abs() <= 1e-4 * a_max,
                        "{case}, {slices} slices, {sectors} sectors, sector {sector}: slice \
                         average {measured} against {target}"
                    );
                }
            }
        }
    }
    // Nothing lit: the fit refuses it as Eq. 1 does.
    let black: Vec<CapturedImage> = (0..4)
        .map(|index| captured(index as f32 * 90.0, 40.0, (2, 2), |_, _| 0.0))
        .collect();
    let references: Vec<&CapturedImage> = black.iter().collect();
    let refused = linearize_sectors(&references, 8, 4, 0.0, SectorFit::LeastSquares)
        .unwrap_err()
        .to_string();
    assert!(refused.contains("black"), "{refused}");
}

/// `build --azimuth-sectors auto` picks the count of the least leave-one-out error, says so,
/// records every candidate's score in material.json and makes that many sectors; it takes
/// the least-squares fit only, and the editor's project does the same.
#[test]
fn the_sector_count_is_picked_by_leave_one_out() {
    let folder = tempfile::tempdir().unwrap();
    let capture = dome_capture(folder.path(), 24);
    let out = folder.path().join("auto");
    let (ok, stdout, stderr) = common::shadingmap(&[
        "build",
        capture.to_str().unwrap(),
        "-o",
        out.to_str().unwrap(),
        "--size",
        "24",
        "--azimuth-sectors",
        "auto",
    ]);
    assert!(ok, "{stderr}");
    let record: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("material.json")).unwrap()).unwrap();
    let choice = &record["sector_count_choice"];
    let scores = choice["scores"].as_array().unwrap();
    assert_eq!(scores.len(), 5, "{choice}");
    let value = |s: &serde_json::Value, key: &str| s[key].as_f64().unwrap();
    let best = scores
        .iter()
        .min_by(|a, b| value(a, "leave_one_out_rms").total_cmp(&value(b, "leave_one_out_rms")))
        .unwrap();
    let least = choice["least_error_count"].as_u64().unwrap();
    assert_eq!(best["count"].as_u64().unwrap(), least);
    // The pick: the smallest count no worse than the least one's beyond the noise.
    let within_noise = scores
        .iter()
        .filter(|s| s["count"].as_u64().unwrap() <= least)
        .filter(|s| value(s, "excess_over_least") <= value(s, "noise"))
        .map(|s| s["count"].as_u64().unwrap())
        .min()
        .unwrap();
    let count = choice["count"].as_u64().unwrap() as usize;
    assert_eq!(within_noise as usize, count, "{choice}");
    assert_eq!(value(best, "excess_over_least"), 0.0);
    assert!(
        stdout.contains(&format!("picked {count} azimuth sectors")),
        "{stdout}"
    );
    let sectors = read_azimuth_sectors(&out.join("shading_map.exr")).unwrap();
    assert_eq!(sectors.count(), count);
    assert_eq!(record["azimuth_sectors"].as_array().unwrap().len(), count);

    let (ok, _, stderr) = common::shadingmap(&[
        "build",
        capture.to_str().unwrap(),
        "-o",
        folder.path().join("refused").to_str().unwrap(),
        "--azimuth-sectors",
        "auto",
        "--sector-fit",
        "per-sector",
    ]);
    assert!(
        !ok && stderr.contains("least-squares to pick the sector count"),
        "{stderr}"
    );
    assert!(!folder.path().join("refused").exists());

    let options = BuildOptions {
        azimuth_sectors_auto: true,
        ..sector_options(1, 24)
    };
    let (made, report) = make_material(&capture, &options, &|_| {}).unwrap();
    assert_eq!(made.count(), count);
    assert_eq!(report.sector_count_choice.unwrap().count, count);
}
