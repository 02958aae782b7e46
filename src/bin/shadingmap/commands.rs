//! The commands but `bench`: each turns its arguments into the library's settings, calls the
//! library and prints what it did.

use std::path::Path;
use std::time::Instant;

use anyhow::Result;
use indicatif::{ProgressBar, ProgressStyle};

use shadingmap::pipeline::is_material_folder;
use shadingmap::{
    build_material, parse_size, read_material, read_shading_map, write_exr_rgb, write_png_rgb8,
    write_sample_capture, BuildOptions, BuildReport, Camera, CancelToken, CaptureOptions, CropRect,
    Encoding, Light, LightSelection, MapSummary, Material, Progress, Project, ProjectRun,
    Projection, RenderSettings, SampleLighting, SamplePrecision, SliceCount, SynthesisOptions,
    ToneMapping, DEFAULT_SIZE,
};

use crate::args::{BuildArgs, GenerateArgs, InfoArgs, RenderArgs, RunArgs, SliceCountArg};
use crate::output::{say, say_text, write_json, write_json_if};
use crate::outputs::{Outputs, MATERIAL_WORDS};
use crate::spinner;

fn build_options(args: &BuildArgs) -> Result<BuildOptions> {
    let tile = match (args.tile, &args.tile_size) {
        (false, _) => None,
        (true, Some(size)) => {
            let (width, height) = parse_size(size)?;
            Some(SynthesisOptions::new(width, height))
        }
        (true, None) => {
            let width = args.size.unwrap_or(DEFAULT_SIZE);
            Some(SynthesisOptions::new(width, width))
        }
    };
    Ok(BuildOptions {
        capture: CaptureOptions {
            encoding: if args.linear {
                Encoding::Linear
            } else {
                Encoding::Srgb
            },
            selection: if args.all_lights || args.azimuth_sectors.makes_sectors() {
                LightSelection::All
            } else {
                LightSelection::Arc {
                    azimuth_deg: args.azimuth,
                    tolerance_deg: args.arc_tolerance,
                }
            },
            overrides: args
                .exclude
                .iter()
                .map(|file| shadingmap::capture::ImageOverride {
                    file: file.clone(),
                    exclude: true,
                    elevation_deg: None,
                    azimuth_deg: None,
                })
                .collect(),
        },
        crop: args.crop.as_deref().map(CropRect::parse).transpose()?,
        size: args.size,
        slices: match (args.slices, args.max_error) {
            (SliceCountArg::Auto, Some(fewest_within)) => {
                SliceCount::FewestWithin { fewest_within }
            }
            (SliceCountArg::Auto, None) => {
                anyhow::bail!("--slices auto needs --max-error E, the RMS the map may stray")
            }
            (SliceCountArg::Fixed(_), Some(_)) => {
                anyhow::bail!("--max-error goes with --slices auto; a fixed count needs none")
            }
            (SliceCountArg::Fixed(count), None) => SliceCount::Fixed(count),
        },
        precision: if args.float {
            SamplePrecision::Float
        } else {
            SamplePrecision::Half
        },
        tile,
        azimuth_sectors: args.azimuth_sectors,
        sector_fit: args.sector_fit,
        ..BuildOptions::default()
    })
}

pub fn build(args: BuildArgs) -> Result<()> {
    Outputs::default()
        .reading_folder(&args.capture)
        .folder_of("--output", &args.output, is_material_folder, MATERIAL_WORDS)
        .file("--save-project", &args.save_project, &["json"])
        .file("--json", &args.report.json, &["json"])
        .write(|| build_checked(args))
}

fn build_checked(args: BuildArgs) -> Result<()> {
    let options = build_options(&args)?;
    if let Some(project) = &args.save_project {
        let inside = std::path::absolute(project)?.starts_with(std::path::absolute(&args.output)?);
        if inside {
            anyhow::bail!(
                "invalid --save-project {}: it lies inside the output folder {}, which each \
                 build replaces as a whole; expected a file outside it",
                project.display(),
                args.output.display()
            );
        }
    }
    let started = Instant::now();
    let bar = spinner("loading capture");
    let progress = |progress: Progress| bar.set_message(progress.describe());
    let outcome = build_material(&args.capture, &args.output, &options, &progress);
    bar.finish_and_clear();
    let report = outcome.map_err(|e| naming(e.into(), "cannot build", &args.capture))?;
    print_build(&report, &args.output, (started, "in"))?;
    if let Some(path) = &args.save_project {
        let project = Project {
            capture: args.capture.clone(),
            build: options,
            ..Project::default()
        };
        project.write(path)?;
        say!("wrote {}", path.display());
    }
    write_json_if(args.report.json.as_deref(), &report)
}

/// The error, with "VERB PATH" before it unless it already names the path: each clause once.
fn naming(error: anyhow::Error, verb: &str, path: &Path) -> anyhow::Error {
    if error.to_string().contains(&path.display().to_string()) {
        error
    } else {
        error.context(format!("{verb} {}", path.display()))
    }
}

/// What a build did: warnings, the tiling, the lights, the map and the files; `timed` is when
/// the work started and the words before its time.
fn print_build(report: &BuildReport, output: &Path, timed: (Instant, &str)) -> Result<()> {
    for warning in &report.warnings {
        crate::output::warning!("{warning}");
    }
    // In the order the work happened: the lights chosen, then the tiling.
    say!("{}", report.selection.describe());
    if let Some(tile) = &report.tile {
        say!("{}", tile.describe());
    }
    if let Some(choice) = &report.slice_choice {
        say!(
            "{} slices: the fewest whose map reproduces the photographs within RMS {} (it \
             strays {:.6}; tried {})",
            choice.slices,
            choice.max_rms,
            choice.rms,
            choice
                .tried
                .iter()
                .map(|(slices, rms)| format!("{slices}: {rms:.6}"))
                .collect::<Vec<_>>()
                .join(", ")
        );
    }
    say!(
        "{}x{} texels, {} slices, a_max {:.5}, rho {:.4}, {} {:.2} s",
        report.size[0],
        report.size[1],
        report.slices,
        report.a_max,
        report.rho,
        timed.1,
        timed.0.elapsed().as_secs_f64()
    );
    if let Some(fit) = &report.capture_brdf {
        say!(
            "the capture's BRDF (render --brdf capture): {} with rho {:.4}{}, giving the \
             photographs' average radiances back within RMS {:.1}% of a_max",
            fit.brdf,
            fit.rho,
            if fit.azimuth_gains.is_empty() {
                String::new()
            } else {
                format!(
                    " and gains by light azimuth (0, 45, ... deg) {:.2?}",
                    fit.azimuth_gains
                )
            },
            fit.residual * 100.0
        );
    }
    for file in report.files.iter().filter(|f| !f.starts_with("slices")) {
        say!("wrote {}", output.join(file).display());
    }
    let slices = output.join("slices");
    let written = report
        .files
        .iter()
        .filter(|f| f.starts_with("slices"))
        .count();
    if let Some(choice) = &report.sector_count_choice {
        say!("picked {}", choice.describe());
    }
    match report.azimuth_sectors.len() {
        0 => say!("wrote {written} slice PNGs in {}", slices.display()),
        sectors => say!(
            "wrote {written} slice PNGs in {}, a folder per sector of {sectors} azimuth sectors \
             centred at {} deg",
            slices.display(),
            report
                .azimuth_sectors
                .iter()
                .map(|sector| format!("{:.0}", sector.centre_deg))
                .collect::<Vec<_>>()
                .join(", ")
        ),
    }
    Ok(())
}

pub fn run(args: RunArgs) -> Result<()> {
    Outputs::default()
        .reading(&args.project)
        .folder_of("--output", &args.output, is_material_folder, MATERIAL_WORDS)
        .file("--json", &args.report.json, &["json"])
        .write(|| run_checked(args))
}

fn run_checked(args: RunArgs) -> Result<()> {
    let project = Project::read(&args.project)?;
    let started = Instant::now();
    let bar = spinner("loading capture");
    let mut run = ProjectRun::new();
    let outcome = run.run(
        &project,
        &|progress: Progress| bar.set_message(progress.describe()),
        &CancelToken::default(),
    );
    bar.finish_and_clear();
    outcome.map_err(|e| naming(e.into(), "cannot run", &args.project))?;
    let outputs = run.write(&project, &args.output)?;
    // The report lists every file of the folder (the compressed map and the render too).
    // The time is the whole run's: the render and the compression too.
    print_build(&outputs.report, &args.output, (started, "every stage in"))?;
    write_json_if(args.report.json.as_deref(), &outputs.report)
}

fn render_settings(args: &RenderArgs, material: &Material) -> Result<RenderSettings> {
    let (brdf, capture_rho, light_azimuth_gains) = args.brdf.resolve(material)?;
    let (width, height) = parse_size(&args.size)?;
    let mut camera = Camera::for_scene(args.scene);
    if let Some(fov) = args.fov {
        camera.projection = Projection::Perspective {
            vertical_fov_deg: fov,
        };
    }
    if let Some(elevation) = args.view_elevation {
        camera.elevation_deg = elevation;
    }
    if let Some(azimuth) = args.view_azimuth {
        camera.azimuth_deg = azimuth;
    }
    let lights = if args.lights.is_empty() {
        vec![Light::directional_with_intensity(
            args.light_elevation,
            args.light_azimuth,
            args.light_intensity,
        )?]
    } else {
        args.lights.clone()
    };
    Ok(RenderSettings {
        width,
        height,
        samples_per_pixel: args.spp,
        scene: args.scene,
        camera,
        lights,
        brdf,
        technique: args.technique,
        above_max: args.above,
        rho: args.rho.or(capture_rho),
        light_azimuth_gains,
        uv_repeat: args.repeat,
        mipmaps: args.mipmaps,
        ..RenderSettings::default()
    })
}

pub fn render(args: RenderArgs) -> Result<()> {
    Outputs::default()
        .reading(&args.map)
        .file("--output", &args.output, &["png", "exr"])
        .write(|| render_checked(args))
}

fn render_checked(args: RenderArgs) -> Result<()> {
    let map = read_material(&args.map)?;
    let settings = render_settings(&args, &map)?;
    let tone = ToneMapping {
        exposure_stops: args.exposure,
        curve: args.tone,
    };
    tone.validate()?;
    let started = Instant::now();
    let rendered = if args.gpu {
        let bar = spinner("rendering");
        let rendered = render_gpu(&map, &settings);
        bar.finish_and_clear();
        rendered
    } else {
        let bar = crate::quiet_if_asked(ProgressBar::new(settings.height as u64));
        bar.set_style(
            ProgressStyle::with_template("{bar:40} {pos}/{len} rows {elapsed}")
                .expect("static template"),
        );
        let rendered =
            shadingmap::render::cpu::render_with_progress(&map, &settings, &|done, _| {
                bar.set_position(done as u64)
            });
        bar.finish_and_clear();
        rendered
            .map(|image| (image, "the CPU".to_string()))
            .map_err(Into::into)
    };
    let (image, renderer) = rendered?;
    let seconds = started.elapsed().as_secs_f64();
    let is_exr = args
        .output
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("exr"));
    if is_exr {
        write_exr_rgb(&args.output, &image)?;
    } else {
        write_png_rgb8(
            &args.output,
            image.width,
            image.height,
            &tone.to_srgb8(&image),
        )?;
    }
    say!(
        "rendered {}x{} at {} spp with {} on {renderer} in {seconds:.3} s; wrote {}",
        image.width,
        image.height,
        args.spp,
        settings.brdf,
        args.output.display()
    );
    Ok(())
}

#[cfg(feature = "gpu")]
fn render_gpu(
    map: &Material,
    settings: &RenderSettings,
) -> Result<(shadingmap::LinearImage, String)> {
    use anyhow::Context;
    shadingmap::render::gpu::render_material_headless(map, settings)?.context(
        "no GPU adapter found: install a Vulkan driver (Mesa's lavapipe: apt-get install \
         mesa-vulkan-drivers) or render without --gpu",
    )
}

#[cfg(not(feature = "gpu"))]
fn render_gpu(_: &Material, _: &RenderSettings) -> Result<(shadingmap::LinearImage, String)> {
    anyhow::bail!("this build has no GPU renderer: build with `--features gpu`")
}

pub fn info(args: InfoArgs) -> Result<()> {
    let reading_standard_input = args.map.as_os_str() == "-";
    Outputs::default()
        .reading_if((!reading_standard_input).then_some(args.map.as_path()))
        .file("--json", &args.report.json, &["json"])
        .write(|| {
            let map = if reading_standard_input {
                read_standard_input_map()?
            } else {
                read_shading_map(&args.map)?
            };
            let summary = MapSummary::of(&map);
            match &args.report.json {
                Some(path) => write_json(path, &summary),
                None => {
                    say_text!("{}", summary.describe());
                    Ok(())
                }
            }
        })
}

/// A map piped in (`shadingmap info - < map.exr`): copied to a temporary file first, as the
/// EXR reader seeks.
fn read_standard_input_map() -> Result<shadingmap::AzimuthSectors> {
    // No map larger than the memory available could be read: a stream past that (`info - <
    // /dev/zero`) is refused there, not copied until the disk is full.
    let limit = shadingmap::memory_budget::available_bytes()?;
    // A scratch file of ours, made new, removed afterwards or by an interrupt, and reclaimed
    // by a later run if this one is killed.
    let folder = std::env::temp_dir();
    let like = Path::new("standard-input.exr");
    let map = shadingmap::io::atomic::with_scratch_file(&folder, like, |path| {
        let copied = std::fs::OpenOptions::new()
            .write(true)
            .create_new(true)
            .open(path)
            .and_then(|mut file| {
                std::io::copy(
                    &mut std::io::Read::take(std::io::stdin().lock(), limit.saturating_add(1)),
                    &mut file,
                )
            });
        match copied.map_err(anyhow::Error::from)? {
            0 => Err(anyhow::anyhow!(
                "standard input is empty: expected a shading-map EXR piped in (`info - < map.exr`)"
            )),
            bytes if bytes > limit => Err(anyhow::anyhow!(
                "standard input holds more than {}, the memory available: no map that large \
                 could be read (expected a shading-map EXR)",
                shadingmap::memory_budget::describe_bytes(limit)
            )),
            _ => read_shading_map(path).map_err(|e| {
                anyhow::anyhow!(
                    "{}",
                    e.to_string()
                        .replace(&path.display().to_string(), "standard input")
                )
            }),
        }
    });
    map
}

pub fn generate(args: GenerateArgs) -> Result<()> {
    Outputs::default()
        .folder("--output", &args.output)
        .write(|| generate_checked(args))
}

fn generate_checked(args: GenerateArgs) -> Result<()> {
    let lighting = if args.dome {
        SampleLighting::Dome
    } else {
        SampleLighting::Arc
    };
    let files = write_sample_capture(args.sample, args.size, lighting, &args.output)?;
    say!("wrote {} files into {}", files.len(), args.output.display());
    Ok(())
}
