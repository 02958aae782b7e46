//! `shadingmap bench synth`: joint tileable synthesis on each input, every quality metric, and
//! beside it, where its command line is installed, Embark's texture-synthesis crate on the same
//! job (its `--tiling` on the mean slice, its saved transform then applied to every slice).

use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::Instant;

use serde::Serialize;

use super::{median_seconds, BenchInput};
use crate::color::encode_srgb_u8;
use crate::error::{Error, Result};
use crate::io::image_file::{read_linear_image, Encoding};
use crate::io::png_image::write_png_rgb8;
use crate::linear_image::LinearImage;
use crate::shading_map::ShadingMap;
use crate::synth::metrics::{measure, seam_score};
use crate::synth::{make_tileable, PatchSearch, Repetition, SeamCut, SynthesisOptions};

/// One measured case.
#[derive(Debug, Clone, Serialize)]
pub struct SynthRow {
    pub input: String,
    pub method: String,
    pub out_width: u32,
    pub out_height: u32,
    pub slices: usize,
    pub seconds: f64,
    /// The worst slice's wrap seam score.
    pub seam_score: f64,
    /// The worst slice's interior cut score ([`cut_scores`](crate::synth::cut_seams::cut_scores)):
    /// how much the cuts between patches break the material.
    pub cut_score: f64,
    pub exact_texels: f64,
    /// The worst slice's relative radiance error.
    pub radiance_error: f64,
    pub coherence: f64,
    /// The most copied 32x32 source block's copies over a uniform spread's
    /// ([`Repetition`]).
    pub worst_block: f64,
    /// The share of the source's texels copied at least once.
    pub source_used: f64,
}

impl SynthRow {
    /// The terminal table's header, aligned with [`console_line`](Self::console_line).
    pub fn console_header() -> String {
        format!(
            "{:<16} {:<31} {:>9} {:>8} {:>6} {:>6} {:>7} {:>9} {:>9} {:>6} {:>5}",
            "input",
            "method",
            "size",
            "seconds",
            "seam",
            "cuts",
            "exact",
            "radiance",
            "coherence",
            "block",
            "used"
        )
    }

    /// The row as the terminal table shows it while the bench runs.
    pub fn console_line(&self) -> String {
        format!(
            "{:<16} {:<31} {:>9} {:>8.3} {:>6.3} {:>6.3} {:>7.4} {:>9.5} {:>9.3} {:>6.2} {:>5.2}",
            self.input,
            self.method,
            format!("{}x{}", self.out_width, self.out_height),
            self.seconds,
            self.seam_score,
            self.cut_score,
            self.exact_texels,
            self.radiance_error,
            self.coherence,
            self.worst_block,
            self.source_used
        )
    }
}

/// The report, as `--json` writes it.
#[derive(Debug, Clone, Serialize)]
pub struct SynthReport {
    pub suite: String,
    pub rows: Vec<SynthRow>,
    pub notes: Vec<String>,
}

impl SynthReport {
    /// The rows as docs/tiling.md's table (`bench synth --markdown FILE`); a figure the row
    /// does not have (the peer's single slice) is a dash.
    pub fn markdown(&self) -> String {
        let figure = |value: f64, digits: usize| {
            if value.is_finite() {
                format!("{value:.digits$}")
            } else {
                "-".into()
            }
        };
        let mut text = String::from(
            "| input | method | output | seconds | seam (worst slice) | interior cuts (worst slice) \
             | exact texels | radiance error (worst slice) | coherence | worst block | source used |\n\
             | --- | --- | --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: |\n",
        );
        for row in &self.rows {
            text.push_str(&format!(
                "| {} | {} | {}x{} | {:.3} | {} | {} | {} | {} | {} | {} | {} |\n",
                row.input,
                row.method,
                row.out_width,
                row.out_height,
                row.seconds,
                figure(row.seam_score, 3),
                figure(row.cut_score, 3),
                figure(row.exact_texels, 3),
                figure(row.radiance_error, 4),
                figure(row.coherence, 3),
                figure(row.worst_block, 2),
                if row.source_used.is_finite() {
                    format!("{:.0}%", row.source_used * 100.0)
                } else {
                    "-".into()
                },
            ));
        }
        text
    }
}

/// The slices through 8-bit sRGB and back: what the peer sees and can output.
fn quantized(map: &ShadingMap) -> ShadingMap {
    let slices = map
        .slices
        .iter()
        .map(|slice| LinearImage {
            pixels: slice
                .pixels
                .iter()
                .map(|p| {
                    p.to_array()
                        .map(|c| crate::color::decode_srgb_u8(encode_srgb_u8(c)))
                        .into()
                })
                .collect(),
            ..slice.clone()
        })
        .collect();
    ShadingMap {
        slices,
        metadata: map.metadata.clone(),
    }
}

/// The mean of the lit slices: one image standing for the stack.
fn mean_slice(map: &ShadingMap) -> LinearImage {
    let lit = &map.slices[1..];
    let mut mean = LinearImage::new(map.width(), map.height());
    for slice in lit {
        for (m, p) in mean.pixels.iter_mut().zip(&slice.pixels) {
            *m += *p / lit.len() as f32;
        }
    }
    mean
}

fn single_slice_map(map: &ShadingMap) -> ShadingMap {
    let mean = mean_slice(map);
    let a = mean.average_radiance();
    ShadingMap {
        slices: vec![LinearImage::new(map.width(), map.height()), mean],
        metadata: crate::shading_map::ShadingMapMetadata {
            a_max: a,
            slice_radiances: vec![0.0, a],
            ..map.metadata.clone()
        },
    }
}

fn ours(
    input: &str,
    method: &str,
    map: &ShadingMap,
    options: &SynthesisOptions,
    runs: usize,
) -> Result<SynthRow> {
    let (seconds, synthesis) = median_seconds(runs, || make_tileable(map, options));
    let synthesis = synthesis?;
    let metrics = measure(map, synthesis.material.first(), &synthesis.source, 11);
    let repetition = Repetition::of(&synthesis.source, map.width(), map.height());
    Ok(SynthRow {
        input: input.into(),
        method: method.into(),
        out_width: options.width,
        out_height: options.height,
        slices: map.slice_count(),
        seconds,
        seam_score: metrics.worst_seam(),
        cut_score: metrics.worst_cut(),
        exact_texels: metrics.exact_texels,
        radiance_error: metrics.worst_radiance_error(),
        coherence: metrics.coherence,
        worst_block: repetition.worst_block,
        source_used: repetition.source_used,
    })
}

fn write_srgb(path: &Path, image: &LinearImage) -> Result<()> {
    let bytes: Vec<u8> = image
        .pixels
        .iter()
        .flat_map(|p| p.to_array().map(encode_srgb_u8))
        .collect();
    write_png_rgb8(path, image.width, image.height, &bytes)
}

fn run_peer(peer: &Path, arguments: &[&str]) -> Result<f64> {
    let started = Instant::now();
    let output = Command::new(peer)
        .args(arguments)
        .output()
        .map_err(|e| Error::Write {
            path: peer.to_path_buf(),
            message: format!("cannot run the peer: {e}"),
        })?;
    if !output.status.success() {
        return Err(Error::Write {
            path: peer.to_path_buf(),
            message: format!(
                "the peer failed: {}",
                String::from_utf8_lossy(&output.stderr).trim()
            ),
        });
    }
    Ok(started.elapsed().as_secs_f64())
}

/// The peer's `repeat`: its saved `transform` applied to the image `input`, written to
/// `output`; the seconds it took.
fn run_repeat(peer: &Path, transform: &Path, input: &Path, output: &Path) -> Result<f64> {
    run_peer(
        peer,
        &[
            "--no-progress",
            "--out",
            output.to_str().unwrap_or_default(),
            "repeat",
            "--transform",
            transform.to_str().unwrap_or_default(),
            input.to_str().unwrap_or_default(),
        ],
    )
}

/// The peer on the same job: `--tiling` on the mean slice, then `repeat` of its transform on
/// every slice. Returns the single-slice row and the whole-stack row.
fn peer_rows(
    peer: &Path,
    input: &str,
    map: &ShadingMap,
    width: u32,
    height: u32,
    work: &Path,
) -> Result<(SynthRow, SynthRow)> {
    let size = format!("{width}x{height}");
    let mean = work.join("mean.png");
    write_srgb(&mean, &mean_slice(map))?;
    let transform = work.join("generate.xform");
    let generated = work.join("generated.png");
    let generate_seconds = run_peer(
        peer,
        &[
            "--tiling",
            "--no-progress",
            "--seed",
            "1",
            "--out-size",
            &size,
            "--out",
            generated.to_str().unwrap_or_default(),
            "generate",
            "--save-transform",
            transform.to_str().unwrap_or_default(),
            mean.to_str().unwrap_or_default(),
        ],
    )?;
    let mut repeat_seconds = 0.0;
    let mut slices = vec![LinearImage::new(width, height)];
    for (index, slice) in map.slices.iter().enumerate().skip(1) {
        let source = work.join(format!("slice_{index:02}.png"));
        let output = work.join(format!("out_{index:02}.png"));
        write_srgb(&source, slice)?;
        repeat_seconds += run_repeat(peer, &transform, &source, &output)?;
        slices.push(read_linear_image(&output, Encoding::Srgb)?);
    }
    let reference = quantized(map);
    let output = ShadingMap {
        slices,
        metadata: map.metadata.clone(),
    };
    let source = peer_source(peer, &transform, map, (width, height), work)?;
    let metrics = measure(&reference, &output, &source, 11);
    let repetition = Repetition::of(&source, map.width(), map.height());
    let single_image = read_linear_image(&generated, Encoding::Srgb)?;
    let single = ShadingMap {
        slices: vec![LinearImage::new(width, height), single_image],
        metadata: map.metadata.clone(),
    };
    Ok((
        SynthRow {
            input: input.into(),
            method: "texture-synthesis (mean slice)".into(),
            out_width: width,
            out_height: height,
            slices: 1,
            seconds: generate_seconds,
            seam_score: seam_score(&single, 1),
            cut_score: f64::NAN,
            exact_texels: f64::NAN,
            radiance_error: f64::NAN,
            coherence: f64::NAN,
            worst_block: f64::NAN,
            source_used: f64::NAN,
        },
        SynthRow {
            input: input.into(),
            method: "texture-synthesis + repeat".into(),
            out_width: width,
            out_height: height,
            slices: map.slice_count(),
            seconds: generate_seconds + repeat_seconds,
            seam_score: metrics.worst_seam(),
            cut_score: metrics.worst_cut(),
            exact_texels: metrics.exact_texels,
            radiance_error: metrics.worst_radiance_error(),
            coherence: metrics.coherence,
            worst_block: repetition.worst_block,
            source_used: repetition.source_used,
        },
    ))
}

/// Where each texel of the peer's output came from: its transform applied with `repeat` to two
/// images of the exemplar's size whose texels spell their own coordinates (the low bytes of x
/// and y in red and green, then the high bytes), read back code by code. Matching output
/// vectors to input ones instead misplaces every texel that has an identical twin (most of the
/// weave's), which made the peer's repetition figures up.
fn peer_source(
    peer: &Path,
    transform: &Path,
    map: &ShadingMap,
    (width, height): (u32, u32),
    work: &Path,
) -> Result<Vec<u32>> {
    let (w, h) = (map.width(), map.height());
    let bytes = [0u32, 8].map(|shift| {
        (0..h)
            .flat_map(|y| (0..w).flat_map(move |x| [(x >> shift) as u8, (y >> shift) as u8, 0]))
            .collect::<Vec<u8>>()
    });
    let mut codes = Vec::new();
    for (part, rgb) in bytes.iter().enumerate() {
        let coordinates = work.join(format!("coordinates_{part}.png"));
        let repeated = work.join(format!("coordinates_{part}_out.png"));
        write_png_rgb8(&coordinates, w, h, rgb)?;
        run_repeat(peer, transform, &coordinates, &repeated)?;
        let decoded = image::open(&repeated)
            .map_err(|e| Error::ImageDecode {
                path: repeated.clone(),
                message: e.to_string(),
            })?
            .to_rgb8();
        if decoded.dimensions() != (width, height) {
            return Err(Error::parameter(
                "the peer's output size",
                format!("{:?}", decoded.dimensions()),
                format!("{width}x{height}"),
            ));
        }
        codes.push(decoded.into_raw());
    }
    let (low, high) = (&codes[0], &codes[1]);
    (0..(width * height) as usize)
        .map(|i| {
            let x = low[i * 3] as u32 | (high[i * 3] as u32) << 8;
            let y = low[i * 3 + 1] as u32 | (high[i * 3 + 1] as u32) << 8;
            if x < w && y < h {
                Ok(y * w + x)
            } else {
                Err(Error::parameter(
                    "the peer's transform",
                    format!("a texel from ({x}, {y})"),
                    format!("texels of the {w}x{h} exemplar"),
                ))
            }
        })
        .collect()
}

/// Finds the peer: the given path, or `texture-synthesis` on the PATH.
pub fn find_peer(given: Option<&Path>) -> Option<PathBuf> {
    if let Some(path) = given {
        return path.is_file().then(|| path.to_path_buf());
    }
    std::env::var_os("PATH").and_then(|paths| {
        std::env::split_paths(&paths)
            .map(|folder| folder.join("texture-synthesis"))
            .find(|candidate| candidate.is_file())
    })
}

/// Runs the suite on inputs of 256x256: to 512x512 tileable, same-size tileable, the
/// single-slice job, and the peer where it is found.
pub fn bench_synth(
    inputs: &[BenchInput],
    runs: usize,
    peer: Option<&Path>,
    progress: &dyn Fn(&SynthRow),
) -> Result<SynthReport> {
    let mut rows = Vec::new();
    let mut notes = Vec::new();
    if peer.is_none() {
        notes.push(
            "texture-synthesis was not found: install it with `cargo install --locked texture-synthesis-cli --root DIR` \
             and pass --peer DIR/bin/texture-synthesis; only our rows are reported"
                .into(),
        );
    }
    for input in inputs {
        let map = &input.map;
        let (w, h) = (map.width(), map.height());
        let mut push = |row: SynthRow| {
            progress(&row);
            rows.push(row);
        };
        // Seeds 1 to 3 of the default: repetition and seams vary from seed to seed.
        for seed in 1..=3 {
            push(ours(
                &input.name,
                &if seed == 1 {
                    "quilt".to_string()
                } else {
                    format!("quilt, seed {seed}")
                },
                map,
                &SynthesisOptions {
                    seed,
                    ..SynthesisOptions::new(2 * w, 2 * h)
                },
                runs,
            )?);
        }
        // The reference search, once: it is what the default's quality is held to.
        push(ours(
            &input.name,
            "quilt, exhaustive search",
            map,
            &SynthesisOptions {
                search: PatchSearch::Exhaustive,
                ..SynthesisOptions::new(2 * w, 2 * h)
            },
            1,
        )?);
        // The near-best draw, which breaks a regular weave's threads along its cuts (the
        // interior cut score is what sees it).
        push(ours(
            &input.name,
            "quilt, near-best draw (0.03)",
            map,
            &SynthesisOptions {
                choice_tolerance: 0.03,
                ..SynthesisOptions::new(2 * w, 2 * h)
            },
            runs,
        )?);
        push(ours(
            &input.name,
            "quilt, graph-cut seams",
            map,
            &SynthesisOptions {
                seams: SeamCut::GraphCut,
                ..SynthesisOptions::new(2 * w, 2 * h)
            },
            runs,
        )?);
        push(ours(
            &input.name,
            "quilt (same size)",
            map,
            &SynthesisOptions::new(w, h),
            runs,
        )?);
        push(ours(
            &input.name,
            "quilt (mean slice)",
            &single_slice_map(map),
            &SynthesisOptions::new(2 * w, 2 * h),
            runs,
        )?);
        if let Some(peer) = peer {
            let work = std::env::temp_dir().join(format!(
                "shadingmap-peer-{}-{}",
                std::process::id(),
                input.name
            ));
            std::fs::create_dir_all(&work).map_err(|e| Error::Write {
                path: work.clone(),
                message: e.to_string(),
            })?;
            let outcome = peer_rows(peer, &input.name, map, 2 * w, 2 * h, &work);
            let _ = std::fs::remove_dir_all(&work);
            match outcome {
                Ok((single, stack)) => {
                    push(single);
                    push(stack);
                }
                Err(error) => notes.push(format!("{}: the peer did not run: {error}", input.name)),
            }
        }
    }
    Ok(SynthReport {
        suite: "synth".into(),
        rows,
        notes,
    })
}
