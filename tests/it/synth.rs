//! Joint tileable synthesis: seams, exactness and radiances on the sample and a real capture;
//! determinism; and the hard cases.

use crate::common;

use glam::Vec3;
use shadingmap::pipeline::BuildOptions;
use shadingmap::shading_map::{ShadingMap, ShadingMapMetadata};
use shadingmap::synth::metrics::measure;
use shadingmap::synth::{
    audit_search, synthesize, CancelToken, MaskPolygon, PatchSearch, SeamCut, SearchBreadth,
    SourceMask, SynthesisOptions,
};
use shadingmap::{Error, LinearImage};

fn built(folder: &std::path::Path, size: u32, slices: usize) -> ShadingMap {
    let options = BuildOptions {
        size: Some(size),
        slices: shadingmap::SliceCount::Fixed(slices),
        ..BuildOptions::default()
    };
    common::one_map(folder, &options, &|_| {}).unwrap().0
}

fn run(
    map: &ShadingMap,
    options: &SynthesisOptions,
    mask: Option<&SourceMask>,
) -> shadingmap::Result<shadingmap::synth::Synthesis> {
    synthesize(map, options, mask, &|_, _| {}, &CancelToken::default())
}

/// The targets of the synthesis issue: seams like the interior (at most 1.1 on every slice), at
/// least 95% exact texels, slice radiances within 2%.
fn assert_tileable(input: &ShadingMap, options: &SynthesisOptions) {
    let synthesis = run(input, options, None).unwrap();
    assert_eq!(
        (
            synthesis.material.first().width(),
            synthesis.material.first().height()
        ),
        (options.width, options.height)
    );
    let metrics = measure(input, synthesis.material.first(), &synthesis.source, 7);
    assert!(
        metrics.worst_seam() <= 1.1,
        "seams {:?}",
        metrics.seam_scores
    );
    assert!(
        metrics.exact_texels >= 0.95,
        "exact {}",
        metrics.exact_texels
    );
    assert!(
        metrics.worst_radiance_error() <= 0.02,
        "radiances {:?}",
        metrics.radiance_errors
    );
    assert!(metrics.coherence.is_finite() && metrics.coherence > 0.0);
}

#[test]
#[ignore = "slow tier: cargo test -- --include-ignored"]
fn the_sample_becomes_a_larger_tileable_map() {
    let input = built(&common::bundled_sample(), 128, 8);
    assert_tileable(
        &input,
        &SynthesisOptions {
            patch: 48,
            overlap: 12,
            ..SynthesisOptions::new(256, 256)
        },
    );
    // The same-size mode: make the exemplar itself tile.
    assert_tileable(
        &input,
        &SynthesisOptions {
            patch: 48,
            overlap: 12,
            ..SynthesisOptions::new(128, 128)
        },
    );
    // Graph-cut seams, at an odd non-square size: as tileable, and deterministic.
    let graph_cut = SynthesisOptions {
        patch: 48,
        overlap: 12,
        seams: SeamCut::GraphCut,
        ..SynthesisOptions::new(250, 190)
    };
    assert_tileable(&input, &graph_cut);
    let once = run(&input, &graph_cut, None).unwrap().source;
    let on_one_thread = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .unwrap()
        .install(|| run(&input, &graph_cut, None).unwrap().source);
    assert_eq!(once, on_one_thread);
    // Graph cuts and paths cut differently.
    let paths = run(
        &input,
        &SynthesisOptions {
            seams: SeamCut::DynamicProgramming,
            ..graph_cut.clone()
        },
        None,
    )
    .unwrap()
    .source;
    assert_ne!(once, paths);
}

#[test]
#[ignore = "slow tier: cargo test -- --include-ignored"]
fn the_leather_sample_becomes_tileable() {
    // Random cells: tiling is not free. The configuration, 256x256 to 512x512.
    let input = built(&common::root().join("assets/captures/leather"), 256, 8);
    assert_tileable(&input, &SynthesisOptions::new(512, 512));
}

#[test]
#[ignore = "slow tier: cargo test -- --include-ignored"]
fn a_real_capture_becomes_tileable() {
    let Some(folder) = common::shared_capture("realrti-item1") else {
        return;
    };
    // The configuration: a 256x256 crop to a 512x512 tileable map.
    let input = built(&folder, 256, 8);
    assert_tileable(&input, &SynthesisOptions::new(512, 512));
}

/// The coarse-to-fine search against the exhaustive reference on the same seed: the issue's
/// rule, seams and coherence within 2% (lower is better for both). Both take their best match
/// (a choice tolerance of 0, the default): with a draw among near-best candidates the two draw
/// from different candidates and their tiles differ by the seeds' own spread, which says
/// nothing of the search. The inputs take both pyramids: 4x4 then 2x2 blocks (a 128x128
/// exemplar), and 8x8, 4x4, 2x2 (320x320, whose 4x4 grid holds more origins than the coarsest
/// level scores). The fast search is also the same on one thread and on three, with a draw.
#[test]
#[ignore = "slow tier: cargo test -- --include-ignored"]
fn the_fast_search_keeps_the_exhaustive_search_quality() {
    for (input_size, output_size) in [(128, 256), (320, 192)] {
        let input = built(&common::bundled_sample(), input_size, 8);
        let measured = |search: PatchSearch, choice_tolerance: f64, threads: usize| {
            let options = SynthesisOptions {
                search,
                choice_tolerance,
                ..SynthesisOptions::new(output_size, output_size)
            };
            let synthesis = rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .unwrap()
                .install(|| run(&input, &options, None).unwrap());
            let metrics = measure(&input, synthesis.material.first(), &synthesis.source, 7);
            (synthesis.source, metrics.worst_seam(), metrics.coherence)
        };
        let (reference, reference_seam, reference_coherence) =
            measured(PatchSearch::Exhaustive, 0.0, 2);
        let (fast, seam, coherence) = measured(PatchSearch::CoarseToFine, 0.0, 1);
        eprintln!(
            "{input_size} -> {output_size}: seam {seam:.4} against {reference_seam:.4}, \
             coherence {coherence:.4} against {reference_coherence:.4}"
        );
        assert!(
            seam <= reference_seam * 1.02,
            "seam {seam} against {reference_seam}"
        );
        assert!(
            coherence <= reference_coherence * 1.02,
            "coherence {coherence} against {reference_coherence}"
        );
        let same = fast.iter().zip(&reference).filter(|(a, b)| a == b).count();
        eprintln!(
            "  {same} of {} texels copied from the same place",
            fast.len()
        );
        assert_eq!(
            measured(PatchSearch::CoarseToFine, 0.03, 1).0,
            measured(PatchSearch::CoarseToFine, 0.03, 3).0
        );
    }
}

/// The quality rule on the objective both searches minimize, placement by placement on the
/// same canvas (seams and coherence of two whole syntheses differ by more from seed to seed
/// than the searches do): the fast picks' summed objective within 2% of the exhaustive
/// optima's, on the samples at their full 512x512, where the search takes its widest blocks
/// and misses the optimum at some placements (`bench synth-search`).
#[test]
#[ignore = "slow tier: cargo test -- --include-ignored"]
fn the_fast_search_is_within_the_rule_of_the_optimum_at_every_placement() {
    for (sample, name) in [
        (common::bundled_sample(), "weave"),
        (common::root().join("assets/captures/leather"), "leather"),
    ] {
        let input = built(&sample, 512, 8);
        let options = SynthesisOptions::new(320, 320);
        let (plan, fast) = audit_search(&input, &options, SearchBreadth::default()).unwrap();
        eprintln!(
            "{name}: objective {:.4} over the optimum, optimum found at {:.1}% of {} \
             placements, p95 {:.4}",
            fast.objective_ratio,
            fast.optimal_share * 100.0,
            fast.placements,
            fast.ratio_p95
        );
        assert!(fast.placements > 0);
        // The fast pick is one of the exhaustive search's candidates: never better.
        assert!(fast.objective_ratio >= 1.0 - 1e-9 && fast.ratio_p95 >= 1.0 - 1e-9);
        assert!(fast.objective_ratio <= 1.02, "{name}: {fast:?}");
        // The audited synthesis is the synthesis: auditing changes no pick.
        assert_eq!(plan.source, run(&input, &options, None).unwrap().source);
    }
    // The audit's own yardstick, on a smaller canvas (it does not depend on the size, and
    // at 512 it doubled the test's minutes): the exhaustive search audited against itself
    // finds the optimum everywhere, and a search that keeps too few candidates misses.
    let input = built(&common::bundled_sample(), 320, 8);
    let small = SynthesisOptions::new(192, 192);
    let exhaustive = SynthesisOptions {
        search: PatchSearch::Exhaustive,
        ..small.clone()
    };
    let (_, reference) = audit_search(&input, &exhaustive, SearchBreadth::default()).unwrap();
    assert!(reference.placements > 0);
    assert_eq!(reference.optimal_share, 1.0);
    assert!((reference.objective_ratio - 1.0).abs() < 1e-12);
    let narrow = SearchBreadth {
        kept_per_level: 1,
        refined: 1,
    };
    let (_, missed) = audit_search(&input, &small, narrow).unwrap();
    assert!(missed.optimal_share < 1.0, "{missed:?}");
    assert!(missed.objective_ratio > 1.0, "{missed:?}");
}

#[test]
fn the_same_seed_gives_the_same_map_on_any_thread_count() {
    let input = built(&common::bundled_sample(), 96, 4);
    let options = SynthesisOptions {
        patch: 32,
        overlap: 8,
        seed: 42,
        ..SynthesisOptions::new(150, 110)
    };
    let on = |threads: usize| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap()
            .install(|| run(&input, &options, None).unwrap().source)
    };
    let one = on(1);
    assert_eq!(one, on(2));
    assert_eq!(one, on(5));
    let other = run(
        &input,
        &SynthesisOptions {
            seed: 43,
            ..options.clone()
        },
        None,
    )
    .unwrap()
    .source;
    assert_ne!(one, other);
}

#[test]
fn odd_sizes_small_exemplars_uniform_exemplars_and_two_slices_work() {
    let input = built(&common::bundled_sample(), 64, 2);
    for (width, height) in [(203, 97), (67, 131), (8, 8)] {
        let synthesis = run(
            &input,
            &SynthesisOptions {
                patch: 24,
                overlap: 6,
                ..SynthesisOptions::new(width, height)
            },
            None,
        )
        .unwrap();
        assert_eq!(
            synthesis.material.first().slices[1].pixels.len(),
            (width * height) as usize
        );
        assert!(synthesis.source.iter().all(|&s| s < 64 * 64));
    }
    // An exemplar smaller than the patch: the patch shrinks to fit.
    let small = built(&common::bundled_sample(), 20, 8);
    let synthesis = run(&small, &SynthesisOptions::new(64, 64), None).unwrap();
    assert!(synthesis.patch <= 20);
    // A uniform exemplar: every candidate ties; the result is still complete and repeatable.
    let uniform = ShadingMap {
        slices: (0..3)
            .map(|i| LinearImage {
                width: 32,
                height: 32,
                pixels: vec![Vec3::splat(i as f32 * 0.2); 32 * 32],
            })
            .collect(),
        metadata: ShadingMapMetadata {
            a_max: 0.4,
            slice_radiances: vec![0.0, 0.2, 0.4],
            source_elevations_deg: vec![],

            source_azimuths_deg: vec![],
            source_radiances: vec![],
            rho: 1.0,
        },
    };
    let options = SynthesisOptions {
        patch: 16,
        overlap: 4,
        ..SynthesisOptions::new(48, 40)
    };
    let first = run(&uniform, &options, None).unwrap();
    assert_eq!(first.source, run(&uniform, &options, None).unwrap().source);
    assert!(first.material.first().slices[2]
        .pixels
        .iter()
        .all(|p| *p == Vec3::splat(0.4)));
}

#[test]
fn masks_keep_patches_inside_and_refuse_too_little() {
    let input = built(&common::bundled_sample(), 64, 4);
    // Only the left half may be used.
    let left = MaskPolygon {
        points: vec![[0.0, 0.0], [32.0, 0.0], [32.0, 64.0], [0.0, 64.0]],
        include: true,
    };
    let mask = SourceMask::from_polygons(64, 64, &[left]).unwrap();
    let options = SynthesisOptions {
        patch: 16,
        overlap: 4,
        ..SynthesisOptions::new(80, 80)
    };
    let synthesis = run(&input, &options, Some(&mask)).unwrap();
    assert!(
        synthesis.source.iter().all(|&s| s % 64 < 32),
        "a texel came from outside the mask"
    );
    // A mask that leaves too little, and a 1-texel-wide region: clear errors.
    let sliver = MaskPolygon {
        points: vec![[10.0, 0.0], [11.0, 0.0], [11.0, 64.0], [10.0, 64.0]],
        include: true,
    };
    let thin = SourceMask::from_polygons(64, 64, &[sliver]).unwrap();
    assert_eq!(thin.allowed.iter().filter(|&&a| a).count(), 64);
    let corner = MaskPolygon {
        points: vec![[0.0, 0.0], [8.0, 0.0], [8.0, 8.0], [0.0, 8.0]],
        include: true,
    };
    let tiny = SourceMask::from_polygons(64, 64, &[corner]).unwrap();
    for mask in [thin, tiny] {
        let message = run(&input, &options, Some(&mask))
            .err()
            .expect("too little mask")
            .to_string();
        assert!(message.contains("at least one 16x16 patch"), "{message}");
    }
    // A mask of the wrong size.
    assert!(run(&input, &options, Some(&SourceMask::full(10, 10))).is_err());
}

#[test]
fn progress_is_reported_and_cancel_stops() {
    let input = built(&common::bundled_sample(), 64, 4);
    let options = SynthesisOptions {
        patch: 16,
        overlap: 4,
        ..SynthesisOptions::new(96, 96)
    };
    let calls = std::sync::Mutex::new(Vec::new());
    synthesize(
        &input,
        &options,
        None,
        &|done, total| calls.lock().unwrap().push((done, total)),
        &CancelToken::default(),
    )
    .unwrap();
    let calls = calls.into_inner().unwrap();
    let total = calls.last().unwrap().1;
    assert_eq!(calls.len(), total);
    assert_eq!(calls.last().unwrap().0, total);
    let cancel = CancelToken::default();
    cancel.cancel();
    assert!(matches!(
        synthesize(&input, &options, None, &|_, _| {}, &cancel),
        Err(Error::Cancelled)
    ));
    // Impossible parameters.
    for bad in [
        SynthesisOptions {
            overlap: 0,
            ..options.clone()
        },
        SynthesisOptions {
            overlap: 12,
            patch: 16,
            ..options.clone()
        },
        SynthesisOptions::new(4, 100),
    ] {
        assert!(run(&input, &bad, None)
            .err()
            .unwrap()
            .to_string()
            .contains("expected"));
    }
}

/// `synth --source-map`: every output texel's code is where it was copied from, exactly, so
/// the output's slices can be rebuilt from the exemplar through it and the repetition the
/// command prints follows from it.
#[test]
fn the_source_map_says_where_every_texel_came_from() {
    use shadingmap::synth::Repetition;
    use shadingmap::{read_shading_map, write_shading_map, SamplePrecision};
    let exemplar = built(&common::bundled_sample(), 64, 4);
    let folder = tempfile::tempdir().unwrap();
    let map = folder.path().join("map.exr");
    write_shading_map(&map, &exemplar, SamplePrecision::Half).unwrap();
    let exemplar = read_shading_map(&map).unwrap().first().clone();
    let (tiled, source_map) = (
        folder.path().join("tiled.exr"),
        folder.path().join("source.png"),
    );
    let text = |path: &std::path::Path| path.to_str().unwrap().to_string();
    let arguments = [
        "synth".to_string(),
        text(&map),
        "-o".into(),
        text(&tiled),
        "--size".into(),
        "96x80".into(),
        "--patch".into(),
        "24".into(),
        "--overlap".into(),
        "6".into(),
        "--source-map".into(),
        text(&source_map),
    ];
    let arguments: Vec<&str> = arguments.iter().map(String::as_str).collect();
    let (ok, stdout, stderr) = common::shadingmap(&arguments);
    assert!(ok, "{stderr}");
    assert!(stdout.contains("wrote the source map"), "{stdout}");
    let codes = image::open(&source_map).unwrap().into_rgb16();
    assert_eq!(codes.dimensions(), (96, 80));
    let output = read_shading_map(&tiled).unwrap().first().clone();
    let mut source = Vec::new();
    for (i, code) in codes.pixels().enumerate() {
        let [x, y, blue] = code.0;
        assert_eq!(blue, 0);
        assert!((x as u32) < exemplar.width() && (y as u32) < exemplar.height());
        let from = (y as u32 * exemplar.width() + x as u32) as usize;
        for (out, input) in output.slices.iter().zip(&exemplar.slices) {
            assert_eq!(
                out.pixels[i], input.pixels[from],
                "texel {i} from ({x}, {y})"
            );
        }
        source.push(from as u32);
    }
    let repetition = Repetition::of(&source, exemplar.width(), exemplar.height());
    assert!(stdout.contains(&repetition.describe()), "{stdout}");
    // One path for two outputs is refused before anything is written.
    let mut same = arguments.clone();
    let last = same.len() - 1;
    let tiled_text = text(&tiled);
    same[last] = &tiled_text;
    std::fs::remove_file(&tiled).unwrap();
    let (ok, _, stderr) = common::shadingmap(&same);
    assert!(!ok && stderr.contains("also the output"), "{stderr}");
    assert!(!tiled.exists());
}
