//! `shadingmap eval`: the comparison with ground truth and the held-out photographs. What must
//! hold: every figure finite, the same at any thread count, an exact prediction where the
//! capture allows one, and clear errors for what cannot be evaluated.

use crate::common;

use std::path::Path;

use glam::Vec3;
use shadingmap::brdf::{BrdfModel, Lambert};
use shadingmap::capture::LightDirection;
use shadingmap::evaluation::holdout::METHODS;
use shadingmap::evaluation::sweep::Predictor;
use shadingmap::evaluation::{
    evaluate_ground_truth, evaluate_holdout, GroundTruthOptions, HoldoutOptions,
};
use shadingmap::ground_truth::photograph::{dome_lights, photograph};
use shadingmap::ground_truth::{Mesostructure, ProceduralMaterial, SampleKind};
use shadingmap::shading_map::sector_fit::sector_map_label;
use shadingmap::{CompressionModel, SectorFit};

fn small_options() -> GroundTruthOptions {
    GroundTruthOptions {
        size: 24,
        materials: vec![SampleKind::Weave, SampleKind::Metal],
        slice_counts: vec![2, 4],
        models: vec![
            CompressionModel::Power,
            CompressionModel::Pca { components: 2 },
        ],
        sheet_tile: 16,
        ..GroundTruthOptions::default()
    }
}

#[test]
fn the_ground_truth_report_is_complete_finite_and_the_same_on_any_thread_count() {
    let run = |threads: usize| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap()
            .install(|| evaluate_ground_truth(&small_options(), &|_| {}).unwrap())
    };
    let one = run(1);
    let three = run(3);
    let json = |report: &shadingmap::evaluation::GroundTruthReport| {
        let mut value = serde_json::to_value(report).unwrap();
        value.as_object_mut().unwrap().remove("seconds");
        value
    };
    assert_eq!(
        json(&one),
        json(&three),
        "figures depend on the thread count"
    );
    // Two materials, two BRDFs, 9 lights x 4 views, five predictors.
    assert_eq!(one.cases.len(), 2 * 2 * 36 * Predictor::ALL.len());
    assert_eq!(one.materials.len(), 2 * 2 * Predictor::ALL.len());
    // Two slice counts and two models at three precisions, per BRDF.
    assert_eq!(one.storage.len(), 2 * (2 + 2 * 3));
    for row in &one.cases {
        assert!(
            row.error.rms.is_finite() && row.error.psnr_db.is_finite(),
            "{row:?}"
        );
    }
    for name in ["light below 20", "view 80", "all"] {
        assert!(one.bands.iter().any(|b| b.band == name), "no band {name}");
    }
    // The lookup with the true average radiance, seen from straight above (where the capture
    // was taken) and lit from its arc, is the method at home: it beats the plain lit texture.
    let at_home = |technique: &str| {
        one.bands
            .iter()
            .find(|b| b.band == "view 0" && b.technique == technique && b.phong_exponent == 5.0)
            .unwrap()
            .error
            .rms
    };
    assert!(at_home("r = true average") < at_home("lit"));
    let sheet = one.contact_sheet.as_ref().unwrap();
    let (width, height, bytes) = sheet.compose();
    // Four rows (materials x BRDFs) of truth, 4 techniques and 4 error maps.
    assert_eq!((width, height), (9 * 18 + 2, 4 * 18 + 2));
    assert!(
        bytes.iter().any(|&b| b > 128),
        "the sheet is dark throughout"
    );
}

/// Writes a dome capture of `material` (8-bit PNGs and dirs.lp) into `folder`: three rings of
/// eight lights and an arc of five at azimuth 0.
fn write_dome(material: &ProceduralMaterial, folder: &Path) {
    let mut lights = dome_lights(3, 8);
    lights.extend(
        [20.0, 35.0, 50.0, 65.0, 80.0].map(|elevation_deg| LightDirection {
            elevation_deg,
            azimuth_deg: 0.0,
        }),
    );
    let mut light_file = format!("{}\n", lights.len());
    for (index, light) in lights.iter().enumerate() {
        let name = format!("dome_{index:02}.png");
        common::write_png(&folder.join(&name), &photograph(material, *light, 2.0));
        let v = light.to_vector();
        light_file.push_str(&format!("{name} {} {} {}\n", v.x, v.y, v.z));
    }
    std::fs::write(folder.join("dirs.lp"), light_file).unwrap();
}

#[test]
fn a_flat_lambertian_capture_is_predicted_from_its_average_alone() {
    // Every photograph of a flat Lambertian surface is the albedo scaled by cos: the shading
    // map predicts any of them, on the arc or off it, up to 8-bit rounding.
    let flat = Mesostructure::from_texels(32, |x, y| {
        let tint = 0.3 + 0.5 * (((x * 5 + y * 3) % 7) as f32 / 6.0);
        (0.0, Vec3::new(tint, 0.8 * tint, 0.5), 0.0)
    });
    let material = ProceduralMaterial::new(flat, BrdfModel::Lambert(Lambert::default()));
    let folder = tempfile::tempdir().unwrap();
    write_dome(&material, folder.path());
    let report = evaluate_holdout(
        &HoldoutOptions::for_capture(folder.path().to_path_buf()),
        &|_| {},
    )
    .unwrap();
    assert!(report.arc_images >= 3, "{report:?}");
    for image in &report.images {
        assert_eq!(image.predictions.len(), METHODS.len(), "{image:?}");
        let map = &image.predictions[0];
        assert_eq!(map.method, "shading map");
        assert!(map.error.psnr_db > 40.0, "{image:?}");
        for prediction in &image.predictions {
            assert!(prediction.error.rms.is_finite(), "{image:?}");
        }
    }
    for set in ["arc", "dome"] {
        assert!(
            report
                .medians
                .iter()
                .any(|m| m.set == set && m.method == "PTM (dome)"),
            "no {set} median"
        );
    }
}

#[test]
fn a_shadowed_material_is_predicted_worse_off_its_arc_and_azimuth_sectors_recover_it() {
    // The weave's shadows fall away from the light: a light at another azimuth casts them
    // elsewhere, which a map made along one arc cannot know (the paper's stated limit). Maps
    // per sector of light azimuth, each made from the lights around it, know where they fall;
    // one map of the whole dome does not.
    let material = SampleKind::Weave.material(48);
    let folder = tempfile::tempdir().unwrap();
    write_dome(&material, folder.path());
    let report = evaluate_holdout(
        &HoldoutOptions::for_capture(folder.path().to_path_buf()),
        &|_| {},
    )
    .unwrap();
    let median = |set: &str| {
        report
            .medians
            .iter()
            .find(|m| m.set == set && m.method == "shading map")
            .unwrap()
            .median_psnr_db
    };
    assert!(median("arc") > median("dome"), "{:?}", report.medians);
    let rms = |set: &str, method: &str| {
        report
            .sectors
            .iter()
            .find(|m| m.set == set && m.method == method)
            .unwrap_or_else(|| panic!("no {set} row for {method}: {:?}", report.sectors))
            .median_rms
    };
    let arc_map = report
        .medians
        .iter()
        .find(|m| m.set == "dome" && m.method == "shading map")
        .unwrap()
        .median_rms;
    for set in ["arc", "dome"] {
        for fit in SectorFit::ALL {
            for count in [1, 2, 4, 8] {
                assert!(rms(set, &sector_map_label(count, fit)).is_finite());
            }
        }
    }
    // This dome has three rings of eight azimuths: eight sectors hold one azimuth's three
    // lights each (two, once one is held out), too few to interpolate shadows in elevation,
    // so the best count is smaller; any count above one must gain on one map of everything,
    // however the sectors are made.
    for fit in SectorFit::ALL {
        let best = [2, 4, 8]
            .map(|count| rms("dome", &sector_map_label(count, fit)))
            .into_iter()
            .fold(f64::INFINITY, f64::min);
        assert!(
            best < 0.75 * rms("dome", "1 sector"),
            "{fit}: {:?}",
            report.sectors
        );
        assert!(
            best < 0.75 * arc_map,
            "{fit}: {arc_map} {:?}",
            report.sectors
        );
    }
}

#[test]
fn the_command_writes_its_tables_json_and_contact_sheet() {
    let folder = tempfile::tempdir().unwrap();
    let json = folder.path().join("eval.json");
    let out = folder.path().join("sheet");
    let (success, stdout, stderr) = common::shadingmap(&[
        "eval",
        "--size",
        "16",
        "--materials",
        "stone",
        &format!("--json={}", json.to_str().unwrap()),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(success, "{stderr}");
    assert!(
        stdout.contains("| technique |") && stdout.contains("| 8 slices |"),
        "{stdout}"
    );
    let report: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    assert_eq!(report["size"], 16);
    let sheet = image::open(out.join("contact-sheet.png")).unwrap();
    assert!(sheet.width() > 9 * 16);
}

#[test]
fn what_cannot_be_evaluated_says_why() {
    let folder = tempfile::tempdir().unwrap();
    let missing = folder.path().join("missing");
    for (arguments, expected) in [
        (vec!["eval", "--size", "3"], "expected 16 to 1024"),
        (
            vec!["eval", "--materials", "silk"],
            "weave, leather, stone, wood or metal",
        ),
        (vec!["eval", "--slices", "1"], "slice count"),
        (
            vec!["eval", "--holdout", missing.to_str().unwrap()],
            "not a folder",
        ),
        (
            vec![
                "eval",
                "--holdout",
                missing.to_str().unwrap(),
                "--azimuth-sectors",
                "4,0",
            ],
            "expected 1 to 64 sectors",
        ),
    ] {
        let (success, _, stderr) = common::shadingmap(&arguments);
        assert!(!success, "{arguments:?} succeeded");
        assert!(stderr.contains(expected), "{arguments:?}: {stderr}");
    }
    // A single arc has no dome for the PTM: the other methods still run.
    let arc = folder.path().join("arc");
    std::fs::create_dir(&arc).unwrap();
    let material = SampleKind::Leather.material(24);
    let mut light_file = String::from("6\n");
    for (index, elevation_deg) in [15.0f32, 30.0, 45.0, 60.0, 75.0, 88.0].iter().enumerate() {
        let light = LightDirection {
            elevation_deg: *elevation_deg,
            azimuth_deg: 0.0,
        };
        let name = format!("arc_{index}.png");
        common::write_png(&arc.join(&name), &photograph(&material, light, 2.0));
        let v = light.to_vector();
        light_file.push_str(&format!("{name} {} {} {}\n", v.x, v.y, v.z));
    }
    std::fs::write(arc.join("dirs.lp"), light_file).unwrap();
    let (success, stdout, stderr) =
        common::shadingmap(&["eval", "--holdout", arc.to_str().unwrap()]);
    assert!(success, "{stderr}");
    assert!(stdout.contains("| arc | 4 |"), "{stdout}");
    // Sectors across from a single arc take the whole arc, and its lights read the sector
    // centred on it: every count predicts it alike. Fitted by least squares, the sectors
    // without lights follow the arc's through the smoothness around the circle (the arc's
    // own sector, pulled by them, fits its lights a little differently at each count), and
    // every count predicts this arc better than the paper's map, which interpolates two
    // images per slice where the fit weighs all of them (0.026 against 0.033).
    let row = |method: &str| {
        stdout
            .lines()
            .find_map(|line| line.strip_prefix(&format!("| {method} |")))
            .unwrap_or_else(|| panic!("no {method} row: {stdout}"))
            .to_string()
    };
    assert_eq!(row("1 sector"), row("8 sectors, Eq. 1 each"));
    let rms = |method: &str| -> f64 {
        let cells = row(method);
        let cell = cells.split('|').next().unwrap();
        cell.split('/').nth(1).unwrap().trim().parse().unwrap()
    };
    for count in [2, 4, 8] {
        let (fitted, paper) = (rms(&format!("{count} sectors")), rms("1 sector"));
        assert!(fitted < paper, "{count} sectors: {fitted} against {paper}");
    }
}

#[test]
fn the_budgets_pick_the_fewest_slices_and_the_smallest_model_that_meet_them() {
    let material = SampleKind::Leather.material(32);
    let images: Vec<shadingmap::capture::CapturedImage> =
        shadingmap::ground_truth::photograph::arc_elevations_deg()
            .into_iter()
            .map(|elevation_deg| {
                let light = LightDirection {
                    elevation_deg,
                    azimuth_deg: 0.0,
                };
                shadingmap::capture::CapturedImage {
                    path: "arc".into(),
                    light,
                    image: photograph(&material, light, 1.0),
                }
            })
            .collect();
    let (linearization, choice) = shadingmap::shading_map::fewest_slices(&images, 0.01).unwrap();
    assert_eq!(linearization.map.slice_count(), choice.slices);
    assert!(choice.rms <= 0.01);
    let (last, earlier) = choice.tried.split_last().unwrap();
    assert_eq!(last.0, choice.slices);
    assert!(
        earlier.iter().all(|&(_, rms)| rms > 0.01),
        "{:?}",
        choice.tried
    );
    let error = shadingmap::shading_map::fewest_slices(&images, 1e-9)
        .unwrap_err()
        .to_string();
    assert!(error.contains("the best is"), "{error}");

    let map = &linearization.map;
    let shadingmap::SmallestModel {
        compressed,
        choice: model,
    } = shadingmap::smallest_model(map, 0.004).unwrap();
    assert!(model.rms <= 0.004);
    assert_eq!(compressed.first().bytes_per_texel(), model.bytes_per_texel);
    let (last, earlier) = model.tried.split_last().unwrap();
    assert_eq!(last.1, model.bytes_per_texel);
    assert!(earlier
        .iter()
        .all(|&(_, bytes, rms)| rms > 0.004 && bytes <= last.1));
    let per_texel = shadingmap::fit_errors(map, &compressed).per_texel;
    assert_eq!(per_texel.len(), (map.width() * map.height()) as usize);
}

#[test]
fn a_generated_dome_is_held_out_on_its_arc_and_off_it() {
    let folder = tempfile::tempdir().unwrap();
    let dome = folder.path().join("dome");
    let (success, _, stderr) = common::shadingmap(&[
        "generate",
        "wood",
        "-o",
        dome.to_str().unwrap(),
        "--size",
        "24",
        "--dome",
    ]);
    assert!(success, "{stderr}");
    let described: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dome.join("capture.json")).unwrap()).unwrap();
    assert_eq!(described["images"].as_array().unwrap().len(), 10 + 6 * 12);
    let (success, stdout, stderr) =
        common::shadingmap(&["eval", "--holdout", dome.to_str().unwrap()]);
    assert!(success, "{stderr}");
    assert!(
        stdout.contains("| arc |") && stdout.contains("| dome |"),
        "{stdout}"
    );
}
