//! The `shadingmap` command line: a thin shell over the library.

use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

use anyhow::{Context, Result};
use clap::{Parser, Subcommand, ValueEnum};
use indicatif::{ProgressBar, ProgressStyle};

use shadingmap::brdf::{BrdfModel, BRDF_SYNTAX};
use shadingmap::capture::crop::CropRect;
use shadingmap::capture::{CaptureOptions, Encoding, LightSelection};
use shadingmap::compress::fit_error::{fit_errors, heat_map_rgb8};
use shadingmap::compress::{write_compressed_map, CompressionModel, Precision};
use shadingmap::export::exr_image::write_exr_rgb;
use shadingmap::export::png_image::write_png_rgb8;
use shadingmap::lookup::{AboveMax, Technique};
use shadingmap::pipeline::{build_material, BuildOptions, BuildStage, DEFAULT_SLICES};
use shadingmap::read_material;
use shadingmap::render::scene::{Camera, Light, Projection, LIGHT_SYNTAX};
use shadingmap::render::{RenderSettings, SceneKind, ToneCurve, ToneMapping};
use shadingmap::sample::{write_sample_capture, SampleKind};
use shadingmap::shading_map::slice_images::write_slice_pngs;
use shadingmap::shading_map::{read_shading_map, write_shading_map, SamplePrecision, ShadingMap};
use shadingmap::synth::metrics::seam_score;
use shadingmap::synth::{synthesize, tile_map, CancelToken, SourceMask, SynthesisOptions};

#[derive(Parser)]
#[command(
    name = "shadingmap",
    version,
    about = "Turn photos of a flat material into a relightable shading map (Kautz et al., GI 2004)"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Build a shading map from a capture folder (images + dirs.lp or capture.json).
    Build(BuildArgs),
    /// Render a shading map on a sphere or a plane with any BRDF.
    Render(RenderArgs),
    /// Print a shading map's size, slices, a_max and slice radiances.
    Info(InfoArgs),
    /// Generate a procedural capture (8-bit sRGB PNGs and capture.json).
    Generate(GenerateArgs),
    /// Compress a shading map into a few parameters per texel and channel (paper section 5).
    Compress(CompressArgs),
    /// Measure speed against error: `bench compress`.
    Bench(BenchArgs),
    /// Make a shading map tile seamlessly, at any size, by joint patch-based synthesis.
    Synth(SynthArgs),
}

#[derive(clap::Args)]
struct SynthArgs {
    /// A shading map (.exr written by `shadingmap build`): the exemplar.
    map: PathBuf,
    /// Output shading map (.exr).
    #[arg(short, long)]
    output: PathBuf,
    /// Output size W or WxH (default: the exemplar's size).
    #[arg(long, conflicts_with = "same_size")]
    size: Option<String>,
    /// Keep the exemplar's size: make it tile without resizing.
    #[arg(long)]
    same_size: bool,
    /// Patch side in texels.
    #[arg(long, default_value_t = 64)]
    patch: u32,
    /// Overlap between patches in texels.
    #[arg(long, default_value_t = 16)]
    overlap: u32,
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// How patches are cut into each other: dp (minimum-error paths by dynamic programming)
    /// or graph-cut (a minimum cut through the whole overlap).
    #[arg(long, default_value = "dp")]
    seams: shadingmap::synth::SeamCut,
    /// Source mask: an image (white = use) or a JSON list of polygons
    /// [{"points": [[x, y], ...], "include": true|false}].
    #[arg(long)]
    mask: Option<PathBuf>,
    /// Also write the slices tiled 2x2 as PNGs into this folder, to look for seams.
    #[arg(long)]
    tiled_preview: Option<PathBuf>,
}

#[derive(Clone, Copy, ValueEnum)]
enum Suite {
    /// Every compression model and precision on each input (maps of 512x512).
    Compress,
    /// Tileable synthesis on each input (maps of 256x256), beside texture-synthesis if found.
    Synth,
    /// CPU render time (800x800, 4 spp) and GPU frame times (512 and 1024) on the sample.
    Render,
}

#[derive(clap::Args)]
struct BenchArgs {
    #[arg(value_enum)]
    suite: Suite,
    /// Write the report as JSON.
    #[arg(long)]
    json: Option<PathBuf>,
    /// Measure this shading map only (default: the bundled sample and the shared captures).
    #[arg(long)]
    map: Option<PathBuf>,
    /// Write a plot of error against time (PNG).
    #[arg(long)]
    plot: Option<PathBuf>,
    /// Write the tables as Markdown.
    #[arg(long)]
    markdown: Option<PathBuf>,
    /// Runs per measurement (the median is reported).
    #[arg(long, default_value_t = 3)]
    runs: usize,
    /// Comma-separated models (default: all).
    #[arg(long)]
    models: Option<String>,
    /// Where the shared real captures are.
    #[arg(long, default_value = "../shared/data")]
    data: PathBuf,
    /// The texture-synthesis command line for `bench synth` (default: found on the PATH).
    #[arg(long)]
    peer: Option<PathBuf>,
}

#[derive(clap::Args)]
struct CompressArgs {
    /// A shading map (.exr written by `shadingmap build`).
    map: PathBuf,
    /// Output: an EXR of parameter maps, readable by `shadingmap render`.
    #[arg(short, long)]
    output: PathBuf,
    /// paper | power | power-free | quadratic | pca:K
    #[arg(long, default_value = "power")]
    model: String,
    /// f32 | f16 | u8
    #[arg(long, default_value = "f16")]
    precision: String,
    /// Also write a per-texel RMS heat map (PNG; white at the 99.9th percentile).
    #[arg(long)]
    error_map: Option<PathBuf>,
}

#[derive(clap::Args)]
struct BuildArgs {
    /// Capture folder.
    capture: PathBuf,
    /// Output folder: shading_map.exr, material.json, slices/, preview.png.
    #[arg(short, long)]
    output: PathBuf,
    /// Width of the map in texels; the height follows the crop's aspect [default: 512].
    #[arg(long)]
    size: Option<u32>,
    /// Number of slices N (slice 0 is black).
    #[arg(long, default_value_t = DEFAULT_SLICES)]
    slices: usize,
    /// Crop rectangle X,Y,W,H in source pixels (default: the largest centred square).
    #[arg(long)]
    crop: Option<String>,
    /// 8/16-bit images hold linear values, not sRGB.
    #[arg(long)]
    linear: bool,
    /// Use every image above the horizon instead of one arc of a dome.
    #[arg(long, conflicts_with = "azimuth")]
    all_lights: bool,
    /// Azimuth of the arc in degrees (default: the arc holding the most lights).
    #[arg(long, allow_hyphen_values = true)]
    azimuth: Option<f32>,
    /// Half-width of the arc in degrees.
    #[arg(long, default_value_t = 15.0)]
    arc_tolerance: f32,
    /// Store slices as 32-bit floats instead of half floats.
    #[arg(long)]
    float: bool,
    /// Make the map tileable by joint synthesis (see `shadingmap synth`).
    #[arg(long)]
    tile: bool,
    /// Size of the tileable map, W or WxH (default: the map's own size).
    #[arg(long, requires = "tile")]
    tile_size: Option<String>,
}

#[derive(Clone, Copy, ValueEnum)]
enum TechniqueArg {
    /// The paper's lookup with r = rho f_r cos.
    R,
    /// The lookup with the final radiance r * L_i.
    Li,
    /// The layer chosen by the light's angle to the normal.
    Angular,
    /// One slice used as a texture, times r * L_i.
    Lit,
}

#[derive(clap::Args)]
struct RenderArgs {
    /// A shading map (from `shadingmap build`) or a compressed one (from `shadingmap compress`).
    map: PathBuf,
    /// Output image: .exr for linear radiance, otherwise a tone-mapped sRGB PNG.
    #[arg(short, long)]
    output: PathBuf,
    #[arg(long, value_enum, default_value = "sphere")]
    scene: SceneArg,
    /// BRDF model and parameters.
    #[arg(long, default_value = "phong", help = format!("BRDF: {BRDF_SYNTAX}"))]
    brdf: String,
    #[arg(long, value_enum, default_value = "r")]
    technique: TechniqueArg,
    /// Light elevation in degrees above the horizontal.
    #[arg(long, default_value_t = 45.0, allow_hyphen_values = true)]
    light_elevation: f32,
    /// Light azimuth in degrees around the vertical axis (0: from the camera's side).
    #[arg(long, default_value_t = 30.0, allow_hyphen_values = true)]
    light_azimuth: f32,
    /// Light intensity.
    #[arg(long, default_value_t = 1.0)]
    light_intensity: f32,
    /// One or more lights, replacing the one above (repeat the option for more).
    #[arg(long = "light", help = format!("A light: {LIGHT_SYNTAX}; repeat for more (replaces --light-elevation/--light-azimuth)"))]
    lights: Vec<String>,
    /// Image size W or WxH.
    #[arg(long, default_value = "512")]
    size: String,
    /// Samples per pixel.
    #[arg(long, default_value_t = 4)]
    spp: u32,
    /// Exposure in stops.
    #[arg(long, default_value_t = 0.0, allow_hyphen_values = true)]
    exposure: f32,
    #[arg(long, value_enum, default_value = "filmic")]
    tone: ToneArg,
    /// Shade factor rho of r = rho f_r cos (default: the map's own).
    #[arg(long)]
    rho: Option<f32>,
    /// Above a_max: clamp at the brightest slice, or scale it by r / a_max.
    #[arg(long, value_enum, default_value = "scale")]
    above: AboveArg,
    /// How often the material repeats around the sphere (or across the plane).
    #[arg(long, default_value_t = 2.0)]
    repeat: f32,
    /// Perspective camera with this vertical field of view in degrees (default: orthographic).
    #[arg(long)]
    fov: Option<f32>,
    /// Camera elevation in degrees (default: 0 for the sphere, 35 for the plane).
    #[arg(long, allow_hyphen_values = true)]
    view_elevation: Option<f32>,
    /// Render on the GPU (wgpu; needs the `gpu` feature); prints the adapter used.
    #[arg(long)]
    gpu: bool,
    /// With --gpu: filter each pixel's texture footprint through the layers' mip chains.
    #[arg(long, requires = "gpu")]
    mipmaps: bool,
}

#[derive(Clone, Copy, ValueEnum)]
enum SceneArg {
    Sphere,
    Plane,
}

#[derive(Clone, Copy, ValueEnum)]
enum ToneArg {
    Filmic,
    Clamp,
}

#[derive(Clone, Copy, ValueEnum)]
enum AboveArg {
    Clamp,
    Scale,
}

#[derive(clap::Args)]
struct InfoArgs {
    /// A shading map (.exr).
    map: PathBuf,
    /// Print JSON instead of text.
    #[arg(long)]
    json: bool,
}

#[derive(clap::Args)]
struct GenerateArgs {
    /// Which procedural material.
    #[arg(value_parser = ["weave", "leather"])]
    sample: String,
    /// Output folder.
    #[arg(short, long)]
    output: PathBuf,
    /// Image size in pixels (square).
    #[arg(long, default_value_t = 512)]
    size: u32,
}

fn main() {
    let cli = Cli::parse();
    let outcome = match cli.command {
        Command::Build(args) => build(args),
        Command::Render(args) => render(args),
        Command::Info(args) => info(args),
        Command::Generate(args) => generate(args),
        Command::Compress(args) => compress(args),
        Command::Bench(args) => bench(args),
        Command::Synth(args) => synth(args),
    };
    if let Err(error) = outcome {
        eprintln!("error: {error:#}");
        std::process::exit(1);
    }
}

fn spinner(message: &str) -> ProgressBar {
    let bar = ProgressBar::new_spinner();
    bar.set_style(
        ProgressStyle::with_template("{spinner} {msg} {elapsed}").expect("static template"),
    );
    bar.enable_steady_tick(Duration::from_millis(100));
    bar.set_message(message.to_string());
    bar
}

fn build(args: BuildArgs) -> Result<()> {
    let selection = if args.all_lights {
        LightSelection::All
    } else {
        LightSelection::Arc {
            azimuth_deg: args.azimuth,
            tolerance_deg: args.arc_tolerance,
        }
    };
    let options = BuildOptions {
        capture: CaptureOptions {
            encoding: if args.linear {
                Encoding::Linear
            } else {
                Encoding::Srgb
            },
            selection,
        },
        crop: args.crop.as_deref().map(CropRect::parse).transpose()?,
        size: args.size,
        slices: args.slices,
        precision: if args.float {
            SamplePrecision::Float
        } else {
            SamplePrecision::Half
        },
        tile: match (args.tile, &args.tile_size) {
            (false, _) => None,
            (true, Some(size)) => {
                let (width, height) = parse_size(size)?;
                Some(SynthesisOptions::new(width, height))
            }
            (true, None) => {
                let width = args.size.unwrap_or(shadingmap::pipeline::DEFAULT_SIZE);
                Some(SynthesisOptions::new(width, width))
            }
        },
        ..BuildOptions::default()
    };
    let started = Instant::now();
    let bar = spinner("loading capture");
    let progress = |stage: BuildStage| {
        bar.set_message(match stage {
            BuildStage::Loading => "loading capture",
            BuildStage::Resampling => "cropping and resampling",
            BuildStage::Linearizing => "linearizing",
            BuildStage::Previewing => "rendering preview",
            BuildStage::Writing => "writing",
            BuildStage::Tiling => "making it tile",
        })
    };
    let outcome = build_material(&args.capture, &args.output, &options, &progress);
    bar.finish_and_clear();
    let report = outcome.with_context(|| format!("cannot build {}", args.capture.display()))?;
    for warning in &report.warnings {
        eprintln!("warning: {warning}");
    }
    if let Some(tile) = &report.tile {
        println!(
            "made tileable at {}x{} (patch {}, overlap {}); wrap seam scores {}",
            tile.size[0],
            tile.size[1],
            tile.patch,
            tile.overlap,
            tile.seam_scores
                .iter()
                .map(|s| format!("{s:.2}"))
                .collect::<Vec<_>>()
                .join(" ")
        );
    }
    println!("{}", report.selection.describe());
    println!(
        "{}x{} texels, {} slices, a_max {:.5}, rho {:.4}, in {:.2} s",
        report.size[0],
        report.size[1],
        report.slices,
        report.a_max,
        report.rho,
        started.elapsed().as_secs_f64()
    );
    for file in &report.files {
        if file
            .parent()
            .and_then(Path::file_name)
            .is_some_and(|n| n == "slices")
        {
            continue;
        }
        println!("wrote {}", file.display());
    }
    println!(
        "wrote {} slice PNGs in {}",
        report.slices,
        args.output.join("slices").display()
    );
    Ok(())
}

fn parse_size(text: &str) -> Result<(u32, u32)> {
    let parse = |part: &str| -> Result<u32> {
        part.trim()
            .parse::<u32>()
            .with_context(|| format!("invalid size {text:?}: expected W or WxH in pixels"))
    };
    match text.split_once(['x', 'X']) {
        Some((w, h)) => Ok((parse(w)?, parse(h)?)),
        None => {
            let side = parse(text)?;
            Ok((side, side))
        }
    }
}

fn render(args: RenderArgs) -> Result<()> {
    let map = read_material(&args.map)?;
    let brdf: BrdfModel = args.brdf.parse()?;
    let (width, height) = parse_size(&args.size)?;
    let scene = match args.scene {
        SceneArg::Sphere => SceneKind::Sphere,
        SceneArg::Plane => SceneKind::Plane,
    };
    let mut camera = Camera::for_scene(scene);
    if let Some(fov) = args.fov {
        camera.projection = Projection::Perspective {
            vertical_fov_deg: fov,
        };
    }
    if let Some(elevation) = args.view_elevation {
        camera.elevation_deg = elevation;
    }
    let lights: Vec<Light> = if args.lights.is_empty() {
        vec![format!(
            "directional:{},{},{}",
            args.light_elevation, args.light_azimuth, args.light_intensity
        )
        .parse()?]
    } else {
        args.lights
            .iter()
            .map(|spec| spec.parse())
            .collect::<Result<_, _>>()?
    };
    let settings = RenderSettings {
        width,
        height,
        samples_per_pixel: args.spp,
        scene,
        camera,
        lights,
        brdf,
        technique: match args.technique {
            TechniqueArg::R => Technique::LookupWithR,
            TechniqueArg::Li => Technique::LookupWithLi,
            TechniqueArg::Angular => Technique::Angular,
            TechniqueArg::Lit => Technique::LitTexture,
        },
        above_max: match args.above {
            AboveArg::Clamp => AboveMax::Clamp,
            AboveArg::Scale => AboveMax::Scale,
        },
        rho: args.rho,
        uv_repeat: args.repeat,
        mipmaps: args.mipmaps,
        ..RenderSettings::default()
    };
    let started = Instant::now();
    let bar = spinner("rendering");
    let (image, renderer) = if args.gpu {
        render_gpu(&map, &settings)?
    } else {
        (shadingmap::render(&map, &settings), "the CPU".to_string())
    };
    bar.finish_and_clear();
    let image = image?;
    let seconds = started.elapsed().as_secs_f64();
    let is_exr = args
        .output
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("exr"));
    if is_exr {
        write_exr_rgb(&args.output, &image)?;
    } else {
        let tone = ToneMapping {
            exposure_stops: args.exposure,
            curve: match args.tone {
                ToneArg::Filmic => ToneCurve::Filmic,
                ToneArg::Clamp => ToneCurve::Clamp,
            },
        };
        write_png_rgb8(&args.output, width, height, &tone.to_srgb8(&image))?;
    }
    println!(
        "rendered {width}x{height} at {} spp with {} on {renderer} in {seconds:.3} s; wrote {}",
        args.spp,
        settings.brdf,
        args.output.display()
    );
    Ok(())
}

fn describe(map: &ShadingMap) -> String {
    let measured = map.measured_slice_radiances();
    let mut text = format!(
        "{}x{} texels, {} slices, a_max {:.6}, rho {:.5}\nslice  target r_i   measured\n",
        map.width(),
        map.height(),
        map.slice_count(),
        map.metadata.a_max,
        map.metadata.rho
    );
    for (index, (target, measured)) in map
        .metadata
        .slice_radiances
        .iter()
        .zip(&measured)
        .enumerate()
    {
        text.push_str(&format!("{index:5}  {target:10.6}  {measured:10.6}\n"));
    }
    text.push_str(&format!(
        "source elevations (deg): {}",
        map.metadata
            .source_elevations_deg
            .iter()
            .map(|e| format!("{e:.1}"))
            .collect::<Vec<_>>()
            .join(", ")
    ));
    text
}

fn info(args: InfoArgs) -> Result<()> {
    let map = read_shading_map(&args.map)?;
    if args.json {
        let value = serde_json::json!({
            "width": map.width(),
            "height": map.height(),
            "slices": map.slice_count(),
            "a_max": map.metadata.a_max,
            "rho": map.metadata.rho,
            "slice_radiances": map.metadata.slice_radiances,
            "measured_slice_radiances": map.measured_slice_radiances(),
            "source_elevations_deg": map.metadata.source_elevations_deg,
            "source_radiances": map.metadata.source_radiances,
        });
        println!("{}", serde_json::to_string_pretty(&value)?);
    } else {
        println!("{}", describe(&map));
    }
    Ok(())
}

fn generate(args: GenerateArgs) -> Result<()> {
    let kind: SampleKind = args.sample.parse()?;
    let files = write_sample_capture(kind, args.size, &args.output)?;
    println!("wrote {} files into {}", files.len(), args.output.display());
    Ok(())
}

fn compress(args: CompressArgs) -> Result<()> {
    let model: CompressionModel = args.model.parse()?;
    let precision: Precision = args.precision.parse()?;
    let map = read_shading_map(&args.map)?;
    let started = Instant::now();
    let bar = spinner(&format!("fitting {model}"));
    let compressed = shadingmap::compress(&map, model, precision);
    bar.finish_and_clear();
    let compressed = compressed?;
    let seconds = started.elapsed().as_secs_f64();
    let (error, heat) = fit_errors(&map, &compressed);
    if let Some(path) = &args.error_map {
        let mut sorted = heat.clone();
        sorted.sort_by(f32::total_cmp);
        let scale = sorted[((sorted.len() - 1) as f64 * 0.999) as usize].max(f32::MIN_POSITIVE);
        write_png_rgb8(
            path,
            map.width(),
            map.height(),
            &heat_map_rgb8(&heat, scale),
        )?;
        println!("wrote {} (white at RMS {scale:.5})", path.display());
    }
    write_compressed_map(&args.output, &compressed)?;
    println!(
        "{model} at {precision}: {} bytes per texel (full map at f16: {}), rms {:.6}, max error {:.6}, \
         PSNR {:.2} dB, fitted in {seconds:.3} s; wrote {}",
        compressed.bytes_per_texel(),
        map.slice_count() * 3 * 2,
        error.rms,
        error.max_error,
        error.psnr_db,
        args.output.display()
    );
    Ok(())
}

fn bench(args: BenchArgs) -> Result<()> {
    if let Suite::Synth = args.suite {
        return bench_synth(args);
    }
    if let Suite::Render = args.suite {
        return bench_render(args);
    }
    if args.runs < 3 {
        eprintln!("warning: medians of fewer than 3 runs are noisy");
    }
    let models: Vec<CompressionModel> = match &args.models {
        Some(list) => list.split(',').map(str::parse).collect::<Result<_, _>>()?,
        None => CompressionModel::all(),
    };
    let (inputs, notes) = bench_inputs(&args, 512, &[SampleKind::Weave])?;
    for note in &notes {
        eprintln!("note: {note}");
    }
    println!(
        "{:<16} {:<11} {:<4} {:>9} {:>10} {:>10} {:>8} {:>6}",
        "input", "model", "prec", "seconds", "rms", "max err", "PSNR dB", "B/tex"
    );
    let report =
        shadingmap::bench::compress::bench_compress(&inputs, &models, args.runs, &|row| {
            println!(
                "{:<16} {:<11} {:<4} {:>9.4} {:>10.6} {:>10.6} {:>8.2} {:>6}",
                row.input,
                row.model,
                row.precision,
                row.seconds,
                row.rms,
                row.max_error,
                row.psnr_db,
                row.bytes_per_texel
            );
        })?;
    for read in &report.read_once {
        println!(
            "{}: reading the map once ({} MB) takes {:.4} s",
            read.input,
            read.bytes / 1_000_000,
            read.seconds
        );
    }
    for best in &report.best {
        println!(
            "{}: at {} bytes per texel, {} {} is most accurate (rms {:.6})",
            best.input, best.bytes_per_texel, best.model, best.precision, best.rms
        );
    }
    if let Some(path) = &args.json {
        write_json(path, &report)?;
    }
    if let Some(path) = &args.markdown {
        shadingmap::export::atomic::write_bytes_atomically(path, report.markdown().as_bytes())?;
        println!("wrote {}", path.display());
    }
    if let Some(path) = &args.plot {
        shadingmap::bench::plot::plot_error_against_time(&report.rows, path)?;
        println!("wrote {}", path.display());
    }
    Ok(())
}

fn synth(args: SynthArgs) -> Result<()> {
    let exemplar = read_shading_map(&args.map)?;
    let (width, height) = match (&args.size, args.same_size) {
        (Some(size), _) => parse_size(size)?,
        _ => (exemplar.width(), exemplar.height()),
    };
    let mask = args
        .mask
        .as_deref()
        .map(|path| SourceMask::read(path, exemplar.width(), exemplar.height()))
        .transpose()?;
    let options = SynthesisOptions {
        patch: args.patch,
        overlap: args.overlap,
        seed: args.seed,
        seams: args.seams,
        ..SynthesisOptions::new(width, height)
    };
    let started = Instant::now();
    let bar = ProgressBar::new(1);
    bar.set_style(
        ProgressStyle::with_template("{bar:40} {pos}/{len} patches {elapsed}")
            .expect("static template"),
    );
    let progress = |done: usize, total: usize| {
        bar.set_length(total as u64);
        bar.set_position(done as u64);
    };
    let outcome = synthesize(
        &exemplar,
        &options,
        mask.as_ref(),
        &progress,
        &CancelToken::default(),
    );
    bar.finish_and_clear();
    let synthesis = outcome?;
    let seconds = started.elapsed().as_secs_f64();
    write_shading_map(&args.output, &synthesis.map, SamplePrecision::Half)?;
    let seams: Vec<String> = (1..synthesis.map.slice_count())
        .map(|s| format!("{:.2}", seam_score(&synthesis.map, s)))
        .collect();
    println!(
        "synthesized {width}x{height} from {}x{} (patch {}, overlap {}) in {seconds:.2} s; wrap seam \
         scores per slice {}; wrote {}",
        exemplar.width(),
        exemplar.height(),
        synthesis.patch,
        synthesis.overlap,
        seams.join(" "),
        args.output.display()
    );
    if let Some(folder) = &args.tiled_preview {
        let tiled = tile_map(&synthesis.map, 2, 2);
        let files = write_slice_pngs(&tiled, folder, 1.0)?;
        println!(
            "wrote {} tiled slices into {}",
            files.len(),
            folder.display()
        );
    }
    Ok(())
}

/// The bench's inputs, built at `size` (with a spinner): `--map`, or the bundled `samples` and
/// the shared captures found under `--data`. Run from the repository's root, where assets/ and
/// ../shared/data are.
fn bench_inputs(
    args: &BenchArgs,
    size: u32,
    samples: &[SampleKind],
) -> Result<(Vec<shadingmap::bench::BenchInput>, Vec<String>)> {
    let bar = spinner("building inputs");
    let outcome = shadingmap::bench::default_inputs(
        Path::new("."),
        &args.data,
        args.map.as_deref(),
        size,
        samples,
    );
    bar.finish_and_clear();
    Ok(outcome?)
}

fn bench_synth(args: BenchArgs) -> Result<()> {
    let (inputs, notes) = bench_inputs(&args, 256, &[SampleKind::Weave, SampleKind::Leather])?;
    for note in &notes {
        eprintln!("note: {note}");
    }
    let peer = shadingmap::bench::synth::find_peer(args.peer.as_deref());
    println!(
        "{:<16} {:<31} {:>9} {:>8} {:>6} {:>7} {:>9} {:>9}",
        "input", "method", "size", "seconds", "seam", "exact", "radiance", "coherence"
    );
    let report =
        shadingmap::bench::synth::bench_synth(&inputs, args.runs, peer.as_deref(), &|row| {
            println!(
                "{:<16} {:<31} {:>9} {:>8.3} {:>6.3} {:>7.4} {:>9.5} {:>9.3}",
                row.input,
                row.method,
                format!("{}x{}", row.out_width, row.out_height),
                row.seconds,
                row.seam_score,
                row.exact_texels,
                row.radiance_error,
                row.coherence
            );
        })?;
    for note in &report.notes {
        println!("note: {note}");
    }
    if let Some(path) = &args.json {
        write_json(path, &report)?;
    }
    Ok(())
}

type Rendered = (shadingmap::Result<shadingmap::LinearImage>, String);

#[cfg(feature = "gpu")]
fn render_gpu(map: &shadingmap::Material, settings: &RenderSettings) -> Result<Rendered> {
    use shadingmap::render::gpu::{GpuContext, GpuRenderer};
    let Some(context) = GpuContext::headless()? else {
        anyhow::bail!("no GPU adapter found: install a Vulkan driver (Mesa's lavapipe: apt-get install mesa-vulkan-drivers) or render without --gpu");
    };
    let renderer = GpuRenderer::new(&context)?;
    let material = renderer.upload_material(map)?;
    Ok((renderer.render(&material, settings), context.describe()))
}

#[cfg(not(feature = "gpu"))]
fn render_gpu(_: &shadingmap::Material, _: &RenderSettings) -> Result<Rendered> {
    anyhow::bail!("this build has no GPU renderer: build with `--features gpu`")
}

fn bench_render(args: BenchArgs) -> Result<()> {
    let (inputs, _) = bench_inputs(&args, 512, &[SampleKind::Weave])?;
    let input = &inputs[0];
    let report = shadingmap::bench::render::bench_render(input, 100, &|row| {
        println!(
            "{:<4} {:<48} {:>5}x{:<5} {:>3} spp  {:>9.5} s  ({} runs)",
            row.renderer, row.adapter, row.width, row.height, row.spp, row.seconds, row.frames
        );
    })?;
    for memory in &report.texture_memory {
        println!("{:<44} {:>10} bytes", memory.material, memory.bytes);
    }
    for note in &report.notes {
        println!("note: {note}");
    }
    if let Some(path) = &args.json {
        write_json(path, &report)?;
    }
    Ok(())
}

/// Writes a report as pretty JSON, atomically, and says so.
fn write_json(path: &Path, report: &impl serde::Serialize) -> Result<()> {
    let json = serde_json::to_string_pretty(report)?;
    shadingmap::export::atomic::write_bytes_atomically(path, json.as_bytes())?;
    println!("wrote {}", path.display());
    Ok(())
}
