//! Compression: every model fits, stores and decodes; the fast power fit is never worse than the
//! paper's brute force; the hard cases stay finite with K in range; files round-trip; renders
//! from compressed maps look like the full map.

use crate::common;

use glam::Vec3;
use proptest::prelude::*;
use shadingmap::compress::fast_power::{fit_power, Kernel, PowerBatch, LANES};
use shadingmap::compress::fit_error::fit_errors;
use shadingmap::compress::power_fit::{
    fit_paper, fit_power_free, power_error, PowerTables, K_MAX, K_MIN,
};
use shadingmap::compress::{
    compress, read_compressed_map, write_compressed_map, CompressionModel, Precision,
};
use shadingmap::pipeline::BuildOptions;
use shadingmap::shading_map::{ShadingMap, ShadingMapMetadata};
use shadingmap::{read_material, render, LinearImage, RenderSettings, ShadingSource, ToneMapping};

fn sample_map(size: u32) -> ShadingMap {
    let options = BuildOptions {
        size: Some(size),
        ..BuildOptions::default()
    };
    common::one_map(&common::bundled_sample(), &options, &|_| {})
        .unwrap()
        .0
}

/// A map whose texel t, slice i, holds `curves[t][i]` in every channel.
fn map_of_curves(curves: &[Vec<f32>]) -> ShadingMap {
    let n = curves[0].len();
    let slices: Vec<LinearImage> = (0..n)
        .map(|i| LinearImage {
            width: curves.len() as u32,
            height: 1,
            pixels: curves.iter().map(|c| Vec3::splat(c[i])).collect(),
        })
        .collect();
    let a_max = slices[n - 1].average_radiance().max(1e-6);
    ShadingMap {
        metadata: ShadingMapMetadata {
            a_max,
            slice_radiances: (0..n).map(|i| i as f64 * a_max / (n - 1) as f64).collect(),
            source_elevations_deg: vec![],

            source_azimuths_deg: vec![],
            source_radiances: vec![],
            rho: 1.0,
        },
        slices,
    }
}

fn hard_curves(n: usize) -> Vec<Vec<f32>> {
    let ramp = |f: &dyn Fn(f32) -> f32| -> Vec<f32> {
        (0..n).map(|i| f(i as f32 / (n - 1) as f32)).collect()
    };
    vec![
        vec![0.0; n],                                   // black
        ramp(&|r| if r < 1.0 { 0.5 * r } else { 0.0 }), // top slice zero
        ramp(&|r| (r * 3.0).sin().max(0.0)),            // shadowed at high light
        ramp(&|r| (r * 2.5).min(1.0)),                  // saturated LDR
        ramp(&|r| 1e5 * r.powi(3)),                     // very bright
        ramp(&|r| 1e-6 * r),                            // very dark
        ramp(&|r| {
            if r > 0.0 {
                f32::MIN_POSITIVE * 0.5
            } else {
                0.0
            }
        }), // denormals
        ramp(&|r| if r == 1.0 { 1.0 } else { 0.0 }),    // a single bright slice
    ]
}

#[test]
fn every_model_stays_finite_and_in_range_on_the_hard_cases() {
    for n in [2usize, 3, 8, 64] {
        let map = map_of_curves(&hard_curves(n));
        let mut models = CompressionModel::all();
        models.retain(|m| !matches!(m, CompressionModel::Pca { components } if *components > n));
        for model in models {
            for precision in Precision::ALL {
                let compressed = common::compress_one(&map, model, precision).unwrap();
                for plane in &compressed.planes {
                    assert!(
                        plane.iter().all(|v| v.is_finite()),
                        "{model} {precision} N={n}"
                    );
                }
                if model.is_power() {
                    for exponents in &compressed.planes[3..6] {
                        for &k in exponents {
                            let slack = if precision == Precision::F32 {
                                1e-6
                            } else {
                                0.01
                            };
                            assert!(
                                (K_MIN - slack) as f32 <= k && k <= (K_MAX + slack) as f32,
                                "{model}: K = {k}"
                            );
                        }
                    }
                }
                let errors = fit_errors(&map, &compressed);
                assert!(errors.total.rms.is_finite() && errors.total.max_error.is_finite());
                assert!(errors.per_texel.iter().all(|e| e.is_finite()));
                for layer in [0.0, 0.5, (n - 1) as f32, n as f32 * 3.0] {
                    let value = compressed.sample_layer(glam::Vec2::new(0.3, 0.5), layer);
                    assert!(value.is_finite() && value.min_element() >= 0.0);
                }
            }
        }
    }
}

#[test]
fn the_fast_fit_matches_or_beats_the_paper_on_every_texel_of_the_sample() {
    let map = sample_map(48);
    let tables = PowerTables::new(map.slice_count());
    let mut worse = 0;
    for texel in 0..(48 * 48) {
        for channel in 0..3 {
            let samples: Vec<f64> = map
                .slices
                .iter()
                .map(|s| s.pixels[texel][channel] as f64)
                .collect();
            let paper = power_error(&samples, fit_paper(&samples));
            let fast = power_error(&samples, fit_power(&tables, &samples));
            let free = power_error(&samples, fit_power_free(&tables, &samples));
            let rounding = 1e-9 * samples.iter().map(|s| s * s).sum::<f64>() + 1e-15;
            if fast > paper + rounding {
                worse += 1;
            }
            assert!(
                free <= paper + rounding,
                "power-free {free} > paper {paper} on {samples:?}"
            );
        }
    }
    assert_eq!(
        worse, 0,
        "{worse} texel channels where power is worse than paper"
    );
}

/// Every texel channel of the sample and the hard cases, LANES to a batch, fitted by every
/// kernel this CPU runs and curve by curve: all give the same bits, so a lane's fit does not
/// depend on its neighbours and the AVX2 kernel is the portable one, faster.
#[test]
fn every_kernel_and_every_lane_gives_the_same_fit() {
    use rand::{Rng, SeedableRng};
    let map = sample_map(32);
    let mut kernels = vec![Kernel::Portable];
    if Kernel::detect() != Kernel::Portable {
        kernels.push(Kernel::detect());
    } else {
        eprintln!("only the portable kernel runs on this CPU");
    }
    let mut random = rand_chacha::ChaCha8Rng::seed_from_u64(7);
    // N = 8 from the sample; every N, the short and the long series, from random curves (some
    // non-monotone, at scales from 1e-6 to 1e5) and the hard cases.
    for n in [2, 3, 8, 9, 64, 256] {
        let mut curves: Vec<Vec<f64>> = if n == map.slice_count() {
            (0..32 * 32 * 3)
                .map(|item| {
                    map.slices
                        .iter()
                        .map(|s| s.pixels[item / 3][item % 3] as f64)
                        .collect()
                })
                .collect()
        } else {
            Vec::new()
        };
        for _ in 0..200 {
            let scale = 10f64.powi(random.random_range(-6..=5));
            let exponent = random.random_range(0.2..8.0);
            let noise = random.random_range(0.0..0.5);
            curves.push(
                (0..n)
                    .map(|i| {
                        let r = i as f64 / (n - 1) as f64;
                        scale * (r.powf(exponent) + noise * random.random_range(0.0..1.0) * r)
                    })
                    .collect(),
            );
        }
        curves.extend(
            hard_curves(n)
                .into_iter()
                .map(|c| c.into_iter().map(f64::from).collect()),
        );
        let tables = PowerTables::new(n);
        let singles: Vec<_> = curves.iter().map(|c| fit_power(&tables, c)).collect();
        for &kernel in &kernels {
            let mut batch = PowerBatch::with_kernel(n, kernel);
            for (chunk, expected) in curves.chunks(LANES).zip(singles.chunks(LANES)) {
                let rows: Vec<[f64; LANES]> = (0..n)
                    .map(|slice| std::array::from_fn(|lane| chunk[lane % chunk.len()][slice]))
                    .collect();
                let fits = batch.fit(&tables, &rows);
                for (fit, single) in fits.iter().zip(expected) {
                    assert_eq!(fit.k.to_bits(), single.k.to_bits(), "{kernel:?}, N = {n}");
                    assert_eq!(
                        fit.exponent.to_bits(),
                        single.exponent.to_bits(),
                        "{kernel:?}, N = {n}: {fit:?} vs {single:?}"
                    );
                }
            }
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(400))]
    #[test]
    fn random_curves_fit_finitely_and_never_worse_than_the_paper(
        samples in (2usize..40).prop_flat_map(|n| prop::collection::vec(0.0f64..1.0, n)),
        scale in prop::sample::select(vec![1e-6, 1e-3, 1.0, 1e3, 1e5]),
    ) {
        let samples: Vec<f64> = samples.iter().map(|s| s * scale).collect();
        let tables = PowerTables::new(samples.len());
        let paper = fit_paper(&samples);
        let fast = fit_power(&tables, &samples);
        let free = fit_power_free(&tables, &samples);
        for fit in [paper, fast, free] {
            prop_assert!(fit.k.is_finite() && fit.exponent.is_finite());
            prop_assert!((K_MIN..=K_MAX).contains(&fit.exponent));
        }
        let rounding = 1e-9 * samples.iter().map(|s| s * s).sum::<f64>() + 1e-300;
        prop_assert!(power_error(&samples, fast) <= power_error(&samples, paper) + rounding);
        prop_assert!(power_error(&samples, free) <= power_error(&samples, paper) + rounding);
    }
}

#[test]
fn power_free_and_richer_models_beat_the_paper_on_the_sample() {
    let map = sample_map(64);
    let rms = |model| {
        fit_errors(&map, &compress(&map, model, Precision::F32).unwrap())
            .total
            .rms
    };
    let paper = rms(CompressionModel::Paper);
    let power = rms(CompressionModel::Power);
    assert!(
        power <= paper * (1.0 + 1e-6),
        "power {power} vs paper {paper}"
    );
    assert!(rms(CompressionModel::PowerFree) < paper);
    // PCA with every component is lossless up to float rounding.
    let all = rms(CompressionModel::Pca {
        components: map.slice_count(),
    });
    assert!(all < 1e-5, "{all}");
}

#[test]
fn compressed_files_round_trip_and_render() {
    let map = sample_map(40);
    let folder = tempfile::tempdir().unwrap();
    for model in CompressionModel::all() {
        for precision in Precision::ALL {
            let compressed = common::compress_one(&map, model, precision).unwrap();
            let path = folder
                .path()
                .join(format!("{model}-{precision}.exr").replace(':', "_"));
            write_compressed_map(&path, &compressed).unwrap();
            let back = read_compressed_map(&path)
                .unwrap()
                .into_one("one map")
                .unwrap();
            assert_eq!(back.metadata, compressed.metadata, "{model} {precision}");
            for (a, b) in back.planes.iter().zip(&compressed.planes) {
                for (x, y) in a.iter().zip(b) {
                    assert!(
                        (x - y).abs() <= 1e-6 * y.abs().max(1.0),
                        "{model} {precision}: {x} vs {y}"
                    );
                }
            }
            assert!(matches!(
                read_material(&path).unwrap(),
                shadingmap::Material::Compressed(_)
            ));
        }
    }
}

/// A render from each compressed model differs from the full map's by no more than its own
/// measured error allows: the mean absolute difference of the linear images stays within the
/// model's RMS (a lookup averages at most a few texels and two layers, and the sphere's pixels
/// see about a_max at most).
#[test]
fn renders_from_compressed_maps_look_like_the_full_map() {
    let map = sample_map(96);
    let settings = RenderSettings {
        width: 96,
        height: 96,
        samples_per_pixel: 1,
        ..RenderSettings::default()
    };
    let reference = render(&map, &settings).unwrap();
    let tone = ToneMapping::default();
    for model in CompressionModel::all() {
        let compressed = compress(&map, model, Precision::F16).unwrap();
        let error = fit_errors(&map, &compressed).total;
        let image = render(&compressed, &settings).unwrap();
        let mean: f64 = image
            .pixels
            .iter()
            .zip(&reference.pixels)
            .map(|(a, b)| ((*a - *b).abs().element_sum() / 3.0) as f64)
            .sum::<f64>()
            / image.pixels.len() as f64;
        assert!(
            mean <= error.rms,
            "{model}: mean render difference {mean:.5} > rms {:.5}",
            error.rms
        );
        // And the picture is not black or blown out: it tone-maps to the same mean brightness.
        let brightness =
            |image: &LinearImage| tone.to_srgb8(image).iter().map(|&b| b as f64).sum::<f64>();
        let ratio = brightness(&image) / brightness(&reference);
        assert!(
            (0.8..1.25).contains(&ratio),
            "{model}: brightness ratio {ratio}"
        );
    }
}

#[test]
fn impossible_models_are_refused() {
    let map = sample_map(16);
    let message = compress(
        &map,
        CompressionModel::Pca { components: 9 },
        Precision::F32,
    )
    .unwrap_err()
    .to_string();
    assert!(message.contains("at most the slice count"), "{message}");
    for text in ["pca:0", "pca:x", "cubic"] {
        assert!(text.parse::<CompressionModel>().is_err());
    }
    assert!("f8".parse::<Precision>().is_err());
}
