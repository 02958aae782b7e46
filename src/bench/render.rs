//! `shadingmap bench render`: the CPU reference renderer on the paper's offline figure (800x800
//! at 4 samples per pixel; the paper: about 3 minutes on a P4 1.7 GHz), and the GPU preview's
//! frame time at 512x512 and 1024x1024 on whichever adapter is there, with the texture memory
//! of the full map and of each compressed model. Beside them, maps per sector of light azimuth
//! (beyond the paper): the generated weave dome built into K = 1, 2, 4, 8 sectors, each
//! rendered on both, with its texture memory.

use serde::Serialize;

use super::{median_seconds, BenchInput};
use crate::compress::{CompressionModel, Precision};
use crate::error::Result;
use crate::lookup::Technique;
use crate::render::texture_memory::{compressed_map_bytes, full_map_bytes};
use crate::render::{render, RenderSettings};

/// One measured configuration.
#[derive(Debug, Clone, Serialize)]
pub struct RenderRow {
    pub renderer: String,
    pub adapter: String,
    pub width: u32,
    pub height: u32,
    pub spp: u32,
    pub technique: String,
    /// Median seconds per image (CPU: of 5 renders; GPU: of the frames).
    pub seconds: f64,
    pub frames: usize,
}

impl RenderRow {
    /// The row as the terminal shows it while the bench runs.
    pub fn console_line(&self) -> String {
        format!(
            "{:<4} {:<48} {:>5}x{:<5} {:>3} spp  {:>9.5} s  ({} runs)",
            self.renderer,
            self.adapter,
            self.width,
            self.height,
            self.spp,
            self.seconds,
            self.frames
        )
    }
}

/// Texture memory of one way of storing the material.
#[derive(Debug, Clone, Serialize)]
pub struct TextureMemory {
    pub material: String,
    pub bytes: u64,
}

#[derive(Debug, Clone, Serialize)]
pub struct RenderReport {
    pub suite: String,
    pub input: String,
    pub rows: Vec<RenderRow>,
    pub texture_memory: Vec<TextureMemory>,
    /// Maps per sector of light azimuth, K = 1 first (the paper's map of the whole dome).
    pub sectors: Vec<SectorRow>,
    pub notes: Vec<String>,
}

/// One sector count: its render times and memory.
#[derive(Debug, Clone, Serialize)]
pub struct SectorRow {
    pub sectors: usize,
    pub width: u32,
    pub height: u32,
    /// Median seconds of the CPU reference's 800x800 at 4 spp (5 renders).
    pub cpu_seconds: f64,
    /// The GPU preview at 1024x1024, 1 spp (None without an adapter).
    pub gpu_seconds_1024: Option<f64>,
    pub gpu_frames: usize,
    /// Texture memory of the K x N layers with mip chains.
    pub texture_bytes: u64,
}

impl SectorRow {
    pub fn console_line(&self) -> String {
        format!(
            "{:>2} sectors {}x{}: cpu 800x800 4 spp {:.4} s, gpu 1024x1024 {}, {} bytes",
            self.sectors,
            self.width,
            self.height,
            self.cpu_seconds,
            self.gpu_seconds_1024
                .map_or("-".into(), |seconds| format!("{seconds:.5} s")),
            self.texture_bytes
        )
    }
}

/// The sector counts the bench measures.
pub const SECTOR_COUNTS: [usize; 4] = [1, 2, 4, 8];

/// Renders `dome` (a capture with lights at every azimuth) built into each of `counts`
/// sectors at `size`, on the CPU and (where there is an adapter) the GPU.
pub fn bench_sectors(
    dome: &std::path::Path,
    size: u32,
    counts: &[usize],
    frames: usize,
    progress: &dyn Fn(&SectorRow),
) -> Result<Vec<SectorRow>> {
    use crate::capture::{CaptureOptions, LightSelection};
    use crate::pipeline::BuildOptions;
    use crate::project::make_material;
    let mut rows = Vec::new();
    for &count in counts {
        let options = BuildOptions {
            size: Some(size),
            azimuth_sectors: crate::pipeline::SectorCount::of(count),
            capture: CaptureOptions {
                selection: LightSelection::All,
                ..CaptureOptions::default()
            },
            preview_size: 0,
            ..BuildOptions::default()
        };
        let sectors = make_material(dome, &options)?.material;
        let settings = RenderSettings {
            width: 800,
            height: 800,
            samples_per_pixel: 4,
            ..RenderSettings::default()
        };
        render(&sectors, &settings)?;
        let (cpu_seconds, image) = median_seconds(5, || render(&sectors, &settings));
        image?;
        let (gpu_seconds_1024, gpu_frames) = sector_frame_seconds(&sectors, frames)?;
        let map = &sectors.maps()[0];
        let row = SectorRow {
            sectors: count,
            width: map.width(),
            height: map.height(),
            cpu_seconds,
            gpu_seconds_1024,
            gpu_frames,
            texture_bytes: full_map_bytes(map.width(), map.height(), count * map.slice_count()),
        };
        progress(&row);
        rows.push(row);
    }
    Ok(rows)
}

/// The preview's median frame at 1024x1024 (display output, as `gpu_rows` measures it); one
/// sector uploads as the paper's map, so K = 1 is today's preview.
#[cfg(feature = "gpu")]
fn sector_frame_seconds(
    sectors: &crate::shading_map::AzimuthSectors,
    frames: usize,
) -> Result<(Option<f64>, usize)> {
    use crate::render::gpu::{GpuContext, GpuRenderer, Output};
    let Some(context) = GpuContext::headless()? else {
        return Ok((None, 0));
    };
    let renderer = GpuRenderer::new(&context)?;
    let material = renderer.upload_full(sectors)?;
    let settings = RenderSettings {
        width: 1024,
        height: 1024,
        samples_per_pixel: 1,
        ..RenderSettings::default()
    };
    let output = Output::Display(wgpu::TextureFormat::Rgba8UnormSrgb);
    let mut times = renderer.frame_seconds(&material, &settings, output, 10, frames.max(100))?;
    times.sort_by(f64::total_cmp);
    Ok((Some(times[times.len() / 2]), times.len()))
}

#[cfg(not(feature = "gpu"))]
fn sector_frame_seconds(
    _: &crate::shading_map::AzimuthSectors,
    _: usize,
) -> Result<(Option<f64>, usize)> {
    Ok((None, 0))
}

/// Runs the suite on one input.
pub fn bench_render(
    input: &BenchInput,
    frames: usize,
    progress: &dyn Fn(&RenderRow),
) -> Result<RenderReport> {
    let map = &input.map;
    let mut rows = Vec::new();
    let mut notes = Vec::new();
    let settings = RenderSettings {
        width: 800,
        height: 800,
        samples_per_pixel: 4,
        technique: Technique::LookupWithR,
        ..RenderSettings::default()
    };
    render(map, &settings)?;
    let (seconds, image) = median_seconds(5, || render(map, &settings));
    image?;
    let row = RenderRow {
        renderer: "cpu".into(),
        adapter: format!("CPU, {} threads", rayon::current_num_threads()),
        width: 800,
        height: 800,
        spp: 4,
        technique: "r".into(),
        seconds,
        frames: 5,
    };
    progress(&row);
    rows.push(row);
    gpu_rows(input, frames, &mut rows, &mut notes, progress)?;

    let (width, height) = (map.width(), map.height());
    let mut texture_memory = vec![TextureMemory {
        material: format!(
            "full map: {} RGBA16F layers with mip chains",
            map.slice_count()
        ),
        bytes: full_map_bytes(width, height, map.slice_count()),
    }];
    for model in CompressionModel::all() {
        let parameters = model.parameters_per_channel();
        for (precision, format) in [
            (Precision::F32, "RGBA32F"),
            (Precision::F16, "RGBA16F"),
            (Precision::U8, "RGBA8"),
        ] {
            texture_memory.push(TextureMemory {
                material: format!("{model} {precision}: {parameters} {format} layers"),
                bytes: compressed_map_bytes(width, height, parameters, precision),
            });
        }
    }
    Ok(RenderReport {
        suite: "render".into(),
        input: input.name.clone(),
        rows,
        texture_memory,
        sectors: Vec::new(),
        notes,
    })
}

#[cfg(feature = "gpu")]
fn gpu_rows(
    input: &BenchInput,
    frames: usize,
    rows: &mut Vec<RenderRow>,
    notes: &mut Vec<String>,
    progress: &dyn Fn(&RenderRow),
) -> Result<()> {
    use crate::render::gpu::{GpuContext, GpuRenderer, Output};
    let Some(context) = GpuContext::headless()? else {
        notes.push("no GPU adapter: GPU rows left out".into());
        return Ok(());
    };
    let renderer = GpuRenderer::new(&context)?;
    let material = renderer.upload_full(&input.map)?;
    for side in [512u32, 1024] {
        let settings = RenderSettings {
            width: side,
            height: side,
            samples_per_pixel: 1,
            ..RenderSettings::default()
        };
        // What the preview draws: display values into an 8-bit sRGB target.
        let output = Output::Display(wgpu::TextureFormat::Rgba8UnormSrgb);
        let mut times =
            renderer.frame_seconds(&material, &settings, output, 10, frames.max(100))?;
        times.sort_by(f64::total_cmp);
        let row = RenderRow {
            renderer: "gpu".into(),
            adapter: context.describe(),
            width: side,
            height: side,
            spp: 1,
            technique: "r".into(),
            seconds: times[times.len() / 2],
            frames: times.len(),
        };
        progress(&row);
        rows.push(row);
    }
    Ok(())
}

#[cfg(not(feature = "gpu"))]
fn gpu_rows(
    _: &BenchInput,
    _: usize,
    _: &mut Vec<RenderRow>,
    notes: &mut Vec<String>,
    _: &dyn Fn(&RenderRow),
) -> Result<()> {
    notes.push("built without the gpu feature: GPU rows left out".into());
    Ok(())
}
