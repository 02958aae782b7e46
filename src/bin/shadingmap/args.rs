//! The command line's arguments (clap); the library's own types parse them where it has one.

use std::path::PathBuf;

use clap::{Parser, Subcommand};

use shadingmap::brdf::BRDF_SYNTAX;
use shadingmap::export::ExportFormat;
use shadingmap::render::scene::LIGHT_SYNTAX;
use shadingmap::{
    AboveMax, BrdfModel, CompressionModel, Light, PatchSearch, Precision, SampleKind, SceneKind,
    SeamCut, Technique, ToneCurve, DEFAULT_SLICES,
};

#[derive(Parser)]
#[command(
    name = "shadingmap",
    version,
    propagate_version = true,
    about = "Turn photos of a flat material into a relightable shading map (Kautz et al., GI 2004)"
)]
pub struct Cli {
    /// Without a command: open the editor on the bundled sample (where the build has it).
    #[command(subcommand)]
    pub command: Option<Command>,
    /// Say nothing but warnings and errors (what a command wrote goes unsaid).
    #[arg(short, long, global = true)]
    pub quiet: bool,
}

#[derive(Subcommand)]
pub enum Command {
    /// Open the editor on a project file or a capture folder (default: the last project, or
    /// the bundled sample).
    Edit(EditArgs),
    /// Build a shading map from a capture folder (images + dirs.lp or capture.json).
    Build(BuildArgs),
    /// Run a saved project: build, tile, compress and render as it says.
    Run(RunArgs),
    /// Render a shading map on a sphere or a plane with any BRDF.
    Render(RenderArgs),
    /// Print a shading map's size, slices, a_max and slice radiances.
    Info(InfoArgs),
    /// Generate a procedural capture (8-bit sRGB PNGs and capture.json).
    Generate(GenerateArgs),
    /// Compress a shading map into a few parameters per texel and channel (paper section 5).
    Compress(CompressArgs),
    /// Measure speed against error: `bench compress`, `synth`, `synth-sizes`, `synth-search`,
    /// `render`, `build` or `editor`.
    #[cfg(feature = "lab")]
    Bench(BenchArgs),
    /// Make a shading map tile seamlessly, at any size, by joint patch-based synthesis.
    Synth(SynthArgs),
    /// Measure accuracy: the four lookups against ground truth, or held-out real photographs.
    #[cfg(feature = "lab")]
    Eval(EvalArgs),
    /// Export a map or a project's material for engines and tools: KTX2, OpenEXR, PNG.
    Export(ExportArgs),
    /// Print a shell's completions for shadingmap (bash, zsh, fish, elvish, powershell).
    Completions(CompletionsArgs),
    /// Print shadingmap's man page (roff), for `man -l -` or a man folder.
    Man,
}

#[derive(clap::Args)]
pub struct CompletionsArgs {
    pub shell: clap_complete::Shell,
}

#[derive(clap::Args, Default)]
pub struct EditArgs {
    /// A project file (.json) or a capture folder.
    pub open: Option<PathBuf>,
    /// Close after this many frames (for smoke tests and frame reports).
    #[arg(long)]
    pub quit_after_frames: Option<u64>,
    /// Write frame-time statistics (JSON) here when the editor closes.
    #[arg(long)]
    pub frame_report: Option<PathBuf>,
    /// The step to show first: import, crop, linearize, tile, compress, preview or export.
    #[arg(long)]
    pub step: Option<String>,
    /// The Crop view's zoom at start, 1 (fits) to 32 (`bench editor`).
    #[arg(long, hide = true, value_parser = parse_f32)]
    pub crop_zoom: Option<f32>,
    /// Open a bare window with one empty panel instead of the editor: the yardstick of
    /// `bench editor`.
    #[arg(long, hide = true)]
    pub bare: bool,
}

#[derive(clap::Args)]
pub struct RunArgs {
    /// A project file (JSON, from `build --save-project` or the editor).
    pub project: PathBuf,
    /// Output folder: the material folder, compressed.exr and render.png.
    #[arg(short, long)]
    pub output: PathBuf,
    #[command(flatten)]
    pub report: JsonReport,
}

/// `--json`, the same for every command: the command's report, machine-readable.
#[derive(clap::Args, Default)]
pub struct JsonReport {
    /// Write the report as JSON: to standard output (what the command says then goes to
    /// standard error), or with `--json=FILE` to FILE.
    #[arg(
        long,
        value_name = "FILE",
        num_args = 0..=1,
        require_equals = true,
        default_missing_value = "-"
    )]
    pub json: Option<PathBuf>,
}

#[derive(clap::Args)]
pub struct SynthArgs {
    /// A shading map (.exr written by `shadingmap build`): the exemplar.
    pub map: PathBuf,
    /// Output shading map (.exr).
    #[arg(short, long)]
    pub output: PathBuf,
    /// Output size W or WxH (default: the exemplar's size).
    #[arg(long, conflicts_with = "same_size")]
    pub size: Option<String>,
    /// Keep the exemplar's size: make it tile without resizing.
    #[arg(long)]
    pub same_size: bool,
    /// Patch side in texels.
    #[arg(long, default_value_t = 64)]
    pub patch: u32,
    /// Overlap between patches in texels.
    #[arg(long, default_value_t = 16)]
    pub overlap: u32,
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// How patches are cut into each other: dp (minimum-error paths by dynamic programming)
    /// or graph-cut (a minimum cut through the whole overlap).
    #[arg(long, value_enum, default_value = "dp")]
    pub seams: SeamCut,
    /// How each patch's origin is searched: coarse-to-fine (block means, then the best few
    /// refined texel by texel) or exhaustive (every origin on every texel: the reference).
    #[arg(long, value_enum, default_value = "coarse-to-fine")]
    pub search: PatchSearch,
    /// Draw each patch among the candidates whose match is within this share of the best, e.g.
    /// 0.03 (0: always the best match). More variety on irregular materials; on regular ones
    /// (a weave) a near-best patch can land off the period.
    #[arg(long, default_value_t = 0.0, value_parser = parse_f64)]
    pub tolerance: f64,
    /// Source mask: an image (white = use) or a JSON list of polygons
    /// [{"points": [[x, y], ...], "include": true|false}].
    #[arg(long)]
    pub mask: Option<PathBuf>,
    /// Also write the slices tiled 2x2 as PNGs into this folder, to look for seams.
    #[arg(long)]
    pub tiled_preview: Option<PathBuf>,
    /// Also write where each output texel came from: a 16-bit PNG of the output's size, red
    /// the source texel's x and green its y.
    #[arg(long)]
    pub source_map: Option<PathBuf>,
}

#[cfg(feature = "lab")]
#[derive(Clone, Copy, clap::ValueEnum)]
pub enum Suite {
    /// Every compression model and precision on each input (maps of 512x512).
    Compress,
    /// Tileable synthesis on each input (maps of 256x256), beside texture-synthesis if found.
    Synth,
    /// Tileable synthesis at production sizes (256 -> 512 up to 1024 -> 4096): seconds, peak
    /// memory and quality, coarse-to-fine against exhaustive, one thread against all.
    SynthSizes,
    /// The coarse-to-fine search against the exhaustive optimum on the same canvas, placement
    /// by placement (maps of 256x256 and 512x512 into 512x512), at several search breadths
    /// with what each costs to 512 and to 4096.
    SynthSearch,
    /// CPU render time (800x800, 4 spp) and GPU frame times (512 and 1024) on the sample.
    Render,
    /// Builds from generated captures (10 JPEGs up to 6000x4000; 10 and 60 24-megapixel JPEGs
    /// and 16-bit PNGs into 512 and 2048 maps): seconds, the decoding floor and peak memory.
    Build,
    /// The editor's frame times (Preview, Tile, Crop at full zoom, while the worker builds)
    /// against a bare eframe window's, each in a window of its own; needs a display (xvfb-run).
    Editor,
}

#[cfg(feature = "lab")]
#[derive(clap::Args)]
pub struct BenchArgs {
    #[arg(value_enum)]
    pub suite: Suite,
    #[command(flatten)]
    pub report: JsonReport,
    /// Measure this shading map only (default: the bundled sample and the shared captures).
    #[arg(long)]
    pub map: Option<PathBuf>,
    /// Write a plot of error against time (PNG).
    #[arg(long)]
    pub plot: Option<PathBuf>,
    /// Write the tables as Markdown.
    #[arg(long)]
    pub markdown: Option<PathBuf>,
    /// Runs per measurement (the median is reported).
    #[arg(long, default_value_t = 3, value_parser =
        clap::builder::TypedValueParser::map(clap::value_parser!(u64).range(1..=1000), |runs| {
            runs as usize
        }))]
    pub runs: usize,
    /// Comma-separated models (default: all).
    #[arg(long, value_delimiter = ',')]
    pub models: Option<Vec<CompressionModel>>,
    /// Where the shared real captures are.
    #[arg(long, default_value = "../shared/data")]
    pub data: PathBuf,
    /// The texture-synthesis command line for `bench synth` (default: found on the PATH).
    #[arg(long)]
    pub peer: Option<PathBuf>,
    /// `bench editor`: frames each window draws (default: 100 a run, 300 with the default
    /// 3 runs). Fewer only check that it runs: the worker's build at start takes about 10.
    #[arg(long, value_parser = clap::value_parser!(u64).range(20..=100_000))]
    pub frames: Option<u64>,
}

#[derive(clap::Args)]
pub struct ExportArgs {
    /// A material folder (from `shadingmap build` or `run`), a shading map (.exr) or a project
    /// file (.json).
    pub input: PathBuf,
    /// The export folder: the files and their manifest, material.json.
    #[arg(short, long)]
    pub output: PathBuf,
    /// Comma-separated formats: ktx2, exr, png, shader.
    #[arg(long, value_delimiter = ',', default_value = "ktx2,exr,png,shader")]
    pub format: Vec<ExportFormat>,
    /// The BRDF the shader snippets evaluate (default: a project's, else phong).
    #[arg(long)]
    pub brdf: Option<BrdfModel>,
    /// rho of the shader snippets (default: a project's, else the map's).
    #[arg(long, allow_negative_numbers = true, value_parser = parse_rho)]
    pub rho: Option<f32>,
    /// Compress with this model too (paper | power | power-free | quadratic | pca:K); a
    /// project's own compression applies otherwise.
    #[arg(long)]
    pub model: Option<CompressionModel>,
    #[arg(long, value_enum, default_value = "f16")]
    pub precision: Precision,
    /// The map's KTX2 format: rgba16f (8 bytes a texel), rgba8 or rgba8-srgb (4, radiance /
    /// radiance_scale), bc6h (1, HDR) or bc7 (1, sRGB, radiance / radiance_scale).
    #[arg(long, default_value = "rgba16f")]
    pub gpu_format: shadingmap::MapEncoding,
    /// KTX2 supercompression of every level: zstd or none.
    #[arg(long, default_value = "zstd")]
    pub supercompression: SupercompressionArg,
    /// The zstd level, 1 (fast) to 22 (small).
    #[arg(long, default_value_t = shadingmap::export::DEFAULT_ZSTD_LEVEL,
        value_parser = clap::value_parser!(i32).range(1..=22))]
    pub zstd_level: i32,
    /// Bits a channel of the PNGs: 8 or 16.
    #[arg(long, default_value_t = 16)]
    pub png_bits: u8,
    #[command(flatten)]
    pub report: JsonReport,
}

/// `--supercompression`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum SupercompressionArg {
    Zstd,
    None,
}

#[cfg(feature = "lab")]
#[derive(clap::Args)]
pub struct EvalArgs {
    /// Hold out the images of this real capture (a folder with dirs.lp) in turn, instead of
    /// comparing with the procedural ground truth.
    #[arg(long)]
    pub holdout: Option<PathBuf>,
    #[command(flatten)]
    pub report: JsonReport,
    /// Write the contact sheet (truth, the four techniques, their errors) into this folder.
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Texels across each material's map (default 128), or the capture's map (default: its
    /// largest centred square, at most 128).
    #[arg(long)]
    pub size: Option<u32>,
    /// Slices of the maps.
    #[arg(long, default_value_t = 8)]
    pub slices: usize,
    /// Comma-separated materials (default: weave, leather, stone, wood, metal).
    #[arg(long, value_delimiter = ',')]
    pub materials: Option<Vec<SampleKind>>,
    /// The held-out capture's arc: its azimuth in degrees (default: the one holding the most
    /// lights).
    #[arg(long, value_parser = parse_f32)]
    pub arc_azimuth: Option<f32>,
    /// How far from the arc's azimuth a light may lie, in degrees.
    #[arg(long, default_value_t = 15.0, value_parser = parse_f32)]
    pub arc_tolerance: f32,
    /// With --holdout: the sector counts of the azimuth-sector table, each image left out of
    /// the whole dome.
    #[arg(long, value_delimiter = ',', default_values_t = [1, 2, 4, 8])]
    pub azimuth_sectors: Vec<usize>,
    /// How maps of more than one sector are made, comma-separated: least-squares (every slice
    /// of every sector fitted to every image), per-sector (Eq. 1 within each sector).
    #[arg(long, value_delimiter = ',', default_values_t = shadingmap::SectorFit::ALL)]
    pub sector_fit: Vec<shadingmap::SectorFit>,
    /// Compare maps per sector of light azimuth (--azimuth-sectors) with the procedural ground
    /// truth photographed over a dome and lit between its lamps, instead of the four lookups.
    #[arg(long, conflicts_with = "holdout")]
    pub sectors: bool,
}

#[derive(clap::Args)]
pub struct CompressArgs {
    /// A shading map (.exr written by `shadingmap build`).
    pub map: PathBuf,
    /// Output: an EXR of parameter maps, readable by `shadingmap render`.
    #[arg(short, long)]
    pub output: PathBuf,
    /// paper | power | power-free | quadratic | pca:K, or `auto`: the smallest model and
    /// precision within --max-error.
    #[arg(long, default_value = "power")]
    pub model: ModelChoiceArg,
    #[arg(long, value_enum, default_value = "f16")]
    pub precision: Precision,
    /// With --model auto: the RMS the compressed map may stray from the full one (linear
    /// radiance, 0..1 for 8-bit captures), e.g. 0.01.
    #[arg(long, value_parser = parse_f64)]
    pub max_error: Option<f64>,
    /// Also write a per-texel RMS heat map (PNG; white at the 99.9th percentile).
    #[arg(long)]
    pub error_map: Option<PathBuf>,
    #[command(flatten)]
    pub report: JsonReport,
}

#[derive(clap::Args)]
pub struct BuildArgs {
    /// Capture folder.
    pub capture: PathBuf,
    /// Output folder: shading_map.exr, material.json, slices/, preview.png.
    #[arg(short, long)]
    pub output: PathBuf,
    /// Width of the map in texels; the height follows the crop's aspect [default: 512, or the
    /// crop's width where that is smaller: a default build never upscales the photographs].
    #[arg(long)]
    pub size: Option<u32>,
    /// Number of slices N (slice 0 is black), or `auto`: the fewest whose map reproduces the
    /// photographs within --max-error.
    #[arg(long, default_value_t = SliceCountArg::Fixed(DEFAULT_SLICES))]
    pub slices: SliceCountArg,
    /// With --slices auto: the RMS the map may stray from the photographs it was made of
    /// (linear radiance, 0..1 for 8-bit images), e.g. 0.01.
    #[arg(long, value_parser = parse_f64)]
    pub max_error: Option<f64>,
    /// Crop rectangle X,Y,W,H in source pixels (default: the largest centred square).
    #[arg(long)]
    pub crop: Option<String>,
    /// 8/16-bit images hold linear values, not sRGB.
    #[arg(long)]
    pub linear: bool,
    /// Use every image above the horizon instead of one arc of a dome.
    #[arg(long, conflicts_with = "azimuth")]
    pub all_lights: bool,
    /// Azimuth of the arc in degrees (default: the arc holding the most lights).
    #[arg(long, allow_hyphen_values = true, value_parser = parse_f32)]
    pub azimuth: Option<f32>,
    /// Half-width of the arc in degrees.
    #[arg(long, default_value_t = 15.0, value_parser = parse_f32)]
    pub arc_tolerance: f32,
    /// Leave this image of the light file out (repeat for more): a bad photograph, or one kept
    /// back to compare a render against.
    #[arg(long, value_name = "FILE")]
    pub exclude: Vec<PathBuf>,
    /// Store slices as 32-bit floats instead of half floats.
    #[arg(long)]
    pub float: bool,
    /// Make the map tileable by joint synthesis (see `shadingmap synth`).
    #[arg(long)]
    pub tile: bool,
    /// Size of the tileable map, W or WxH (default: the map's own size).
    #[arg(long, requires = "tile")]
    pub tile_size: Option<String>,
    /// Also save these settings as a project file (for `shadingmap run` and the editor).
    #[arg(long)]
    pub save_project: Option<PathBuf>,
    #[command(flatten)]
    pub report: JsonReport,
    /// Shading maps per sector of light azimuth, from a dome (beyond the paper): K maps, each
    /// from the lights around its azimuth, blended by the light's azimuth when rendered, so
    /// shadows turn with the light. Takes every light above the horizon. 1: the paper's map.
    /// `auto` picks the count (2, 4, 8, 16 or 24) whose least-squares sectors predict each
    /// image best from the others.
    #[arg(long, default_value = "1", conflicts_with = "azimuth")]
    pub azimuth_sectors: shadingmap::SectorCount,
    /// How more than one sector is made: least-squares (every slice of every sector fitted at
    /// once to every image, as the renderers read them) or per-sector (Eq. 1 within each
    /// sector, from the lights in it).
    #[arg(long, default_value_t = shadingmap::SectorFit::LeastSquares)]
    pub sector_fit: shadingmap::SectorFit,
}

#[derive(clap::Args)]
pub struct RenderArgs {
    /// A shading map (from `shadingmap build`) or a compressed one (from `shadingmap compress`).
    pub map: PathBuf,
    /// Output image: .exr for linear radiance, otherwise a tone-mapped sRGB PNG.
    #[arg(short, long)]
    pub output: PathBuf,
    #[arg(long, value_enum, default_value = "sphere")]
    pub scene: SceneKind,
    /// BRDF model and parameters; `capture`: the BRDF and rho fitted to the photographs the map
    /// was built from, so a render under a photograph's light has its brightness.
    #[arg(long, default_value = "phong", help = format!("BRDF: {BRDF_SYNTAX} (capture: the one fitted to the map's photographs, with its rho)"))]
    pub brdf: shadingmap::BrdfChoice,
    #[arg(long, value_enum, default_value = "r")]
    pub technique: Technique,
    /// Light elevation in degrees above the material's plane (90: straight above).
    #[arg(long, default_value_t = 45.0, allow_hyphen_values = true, value_parser = parse_f32)]
    pub light_elevation: f32,
    /// Light azimuth in degrees, as the capture's dirs.lp counts it: counter-clockwise seen from
    /// above from the image's right edge (0: right, 90: top, 180: left, -90: bottom edge, where
    /// the camera stands; the sphere's front faces it). A dirs.lp row with `--scene plane
    /// --view-elevation 90` lights the plane as that photograph was lit.
    #[arg(long, default_value_t = shadingmap::render::scene::DEFAULT_LIGHT_AZIMUTH_DEG, allow_hyphen_values = true, value_parser = parse_f32)]
    pub light_azimuth: f32,
    /// Light intensity.
    #[arg(long, default_value_t = 1.0, value_parser = parse_f32)]
    pub light_intensity: f32,
    /// One or more lights, replacing the one above (repeat the option for more).
    #[arg(long = "light", help = format!("A light: {LIGHT_SYNTAX}; repeat for more (replaces --light-elevation/--light-azimuth)"))]
    pub lights: Vec<Light>,
    /// Image size W or WxH.
    #[arg(long, default_value = "512")]
    pub size: String,
    /// Samples per pixel.
    #[arg(long, default_value_t = 4, allow_negative_numbers = true, value_parser = clap::value_parser!(u32)
        .range(1..=shadingmap::render::scene::MAX_SAMPLES_PER_PIXEL as i64))]
    pub spp: u32,
    /// Exposure in stops.
    #[arg(long, default_value_t = 0.0, allow_hyphen_values = true, value_parser = parse_f32)]
    pub exposure: f32,
    #[arg(long, value_enum, default_value = "filmic")]
    pub tone: ToneCurve,
    /// Shade factor rho of r = rho f_r cos (default: the map's own).
    #[arg(long, allow_negative_numbers = true, value_parser = parse_rho)]
    pub rho: Option<f32>,
    /// Above a_max: clamp at the brightest slice, or scale it by r / a_max.
    #[arg(long, value_enum, default_value = "scale")]
    pub above: AboveMax,
    /// How often the material repeats around the sphere (or across the plane).
    #[arg(long, default_value_t = 2.0, value_parser = parse_f32)]
    pub repeat: f32,
    /// Perspective camera with this vertical field of view in degrees (default: orthographic).
    #[arg(long, value_parser = parse_f32)]
    pub fov: Option<f32>,
    /// Camera elevation in degrees (default: 0 for the sphere, 35 for the plane).
    #[arg(long, allow_hyphen_values = true, value_parser = parse_f32)]
    pub view_elevation: Option<f32>,
    /// Camera azimuth in degrees, counted as --light-azimuth (default -90: from the image's
    /// bottom edge, so the plane is seen upright).
    #[arg(long, allow_hyphen_values = true, value_parser = parse_f32)]
    pub view_azimuth: Option<f32>,
    /// Render on the GPU (wgpu; needs the `gpu` feature); prints the adapter used.
    #[arg(long)]
    pub gpu: bool,
    /// With --gpu: filter each pixel's texture footprint through the layers' mip chains.
    #[arg(long, requires = "gpu")]
    pub mipmaps: bool,
}

#[derive(clap::Args)]
pub struct InfoArgs {
    /// A shading map (.exr), or - to read it from standard input.
    pub map: PathBuf,
    #[command(flatten)]
    pub report: JsonReport,
}

#[derive(clap::Args)]
pub struct GenerateArgs {
    /// Which procedural material: weave, leather, stone, wood or metal.
    pub sample: SampleKind,
    /// Output folder.
    #[arg(short, long)]
    pub output: PathBuf,
    /// Image size in pixels (square).
    #[arg(long, default_value_t = 512)]
    pub size: u32,
    /// Light it from a dome (the arc and six rings of twelve lights) instead of one arc.
    #[arg(long)]
    pub dome: bool,
}

/// `--slices`: a count, or `auto`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum SliceCountArg {
    Fixed(usize),
    Auto,
}

impl std::str::FromStr for SliceCountArg {
    type Err = String;
    fn from_str(text: &str) -> Result<Self, String> {
        match text.trim() {
            "auto" => Ok(SliceCountArg::Auto),
            number => number
                .parse()
                .map(SliceCountArg::Fixed)
                .map_err(|_| format!("expected a slice count or `auto`, not `{number}`")),
        }
    }
}

impl std::fmt::Display for SliceCountArg {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            SliceCountArg::Fixed(count) => write!(f, "{count}"),
            SliceCountArg::Auto => f.write_str("auto"),
        }
    }
}

/// `--model`: a compression model, or `auto`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ModelChoiceArg {
    Model(CompressionModel),
    Auto,
}

impl std::str::FromStr for ModelChoiceArg {
    type Err = shadingmap::Error;
    fn from_str(text: &str) -> Result<Self, Self::Err> {
        match text.trim() {
            "auto" => Ok(ModelChoiceArg::Auto),
            model => model.parse().map(ModelChoiceArg::Model),
        }
    }
}

/// `--rho`, checked as typed (an f32 would turn 1e-300 into 0 before any check saw it).
fn parse_rho(text: &str) -> Result<f32, String> {
    shadingmap::values::rho_from_text(text).map_err(|e| e.to_string())
}

/// A number option, parsed wide: a value beyond the type's range (`--light-elevation 1e300`,
/// which would become inf) or so small it would become 0 (`--arc-tolerance 1e-300`) is named
/// as typed, not as what it rounds to. NaN and infinity pass, for the option's own range check
/// to name.
fn parse_wide(text: &str, largest: f64, smallest: f64) -> Result<f64, String> {
    let value: f64 = text
        .trim()
        .parse()
        .map_err(|_| format!("{text} is not a number"))?;
    let magnitude = value.abs();
    if value.is_finite() && (magnitude > largest || magnitude != 0.0 && magnitude < smallest) {
        return Err(format!(
            "{text} is beyond the numbers it takes: expected 0 or a magnitude from {smallest:.1e} \
             to {largest:.1e} (and the option's own range, in --help)"
        ));
    }
    Ok(value)
}

fn parse_f32(text: &str) -> Result<f32, String> {
    parse_wide(text, f32::MAX as f64, f32::MIN_POSITIVE as f64).map(|value| value as f32)
}

fn parse_f64(text: &str) -> Result<f64, String> {
    // Beyond 1e30 no option of ours means anything; a message need not print 300 digits.
    parse_wide(text, 1e30, f64::MIN_POSITIVE)
}

/// Refuses a comma-separated option that names one value twice (`--materials weave,weave`):
/// it would measure or write the same thing twice under one name.
pub fn refuse_repeats<T: PartialEq>(
    option: &str,
    values: &[T],
    name: impl Fn(&T) -> String,
) -> anyhow::Result<()> {
    for (index, value) in values.iter().enumerate() {
        if values[..index].contains(value) {
            anyhow::bail!(
                "{option} names {} twice: expected each value at most once",
                name(value)
            );
        }
    }
    Ok(())
}
