//! `shadingmap export`: a map or a project's material into the formats engines and tools read.

use std::path::Path;

use anyhow::{bail, Context, Result};
use shadingmap::export::{
    engine_export_refusal, export_material, ExportOptions, PngDepth, Supercompression,
};
use shadingmap::{compress, read_shading_map, CancelToken, Project, ProjectRun, ProjectStage};

use crate::args::{ExportArgs, SupercompressionArg};
use crate::output::{say, write_json_if};
use crate::outputs::Outputs;
use crate::spinner;

pub fn export(args: ExportArgs) -> Result<()> {
    // Walked once: whether the input is a material's own record decides what is read.
    let record = record_folder(&args.input).map(Path::to_path_buf);
    let outputs = match &record {
        Some(folder) => Outputs::default().reading_folder(folder),
        None => Outputs::default().reading(&args.input),
    };
    outputs
        .folder_of(
            "--output",
            &args.output,
            shadingmap::pipeline::is_material_folder,
            crate::outputs::MATERIAL_WORDS,
        )
        .file("--json", &args.report.json, &["json"])
        .write(|| export_checked(args, record.as_deref()))
}

/// The material folder whose own record `input` is (`MATERIAL/material.json`): it names the
/// folder, not a project.
fn record_folder(input: &Path) -> Option<&Path> {
    let folder = match input.parent()? {
        folder if folder.as_os_str().is_empty() => Path::new("."),
        folder => folder,
    };
    (input.file_name()? == "material.json"
        && shadingmap::pipeline::is_material_folder(folder).is_ok())
    .then_some(folder)
}

/// `record`: the material folder whose record the input is, if it is one.
fn export_checked(args: ExportArgs, record: Option<&Path>) -> Result<()> {
    crate::args::refuse_repeats("--format", &args.format, |f| {
        format!("{f:?}").to_lowercase()
    })?;
    let is_project = args.input.extension().is_some_and(|e| e == "json");
    let (map, compressed, render) = if let Some(folder) = record {
        folder_material(folder)?
    } else if is_project {
        project_material(&args.input)?
    } else if args.input.is_dir() {
        folder_material(&args.input)?
    } else {
        (read_shading_map(&args.input)?, None, None)
    };
    if let Some(why) = engine_export_refusal(map.count()) {
        bail!("cannot export {}: {why}", args.input.display());
    }
    // --model chooses (or replaces) the compression; a project's own applies otherwise.
    let compressed = match (args.model, compressed) {
        (Some(model), _) => Some(compress(&map, model, args.precision)?),
        (None, compressed) => compressed,
    };
    let options = ExportOptions {
        formats: args.format.clone(),
        map_encoding: args.gpu_format,
        supercompression: match args.supercompression {
            SupercompressionArg::Zstd => Supercompression::Zstd {
                level: args.zstd_level,
            },
            SupercompressionArg::None => Supercompression::None,
        },
        png_depth: match args.png_bits {
            8 => PngDepth::Eight,
            16 => PngDepth::Sixteen,
            bits => bail!("--png-bits {bits}: expected 8 or 16"),
        },
        brdf: args
            .brdf
            .or(render.as_ref().map(|r| r.brdf))
            .unwrap_or_default(),
        rho: args.rho.or(render.and_then(|r| r.rho)),
    };
    let manifest = export_material(&map, compressed.as_ref(), &options, &args.output)?;
    for file in &manifest.files {
        say!(
            "wrote {} ({} bytes): {}{}",
            args.output.join(&file.file).display(),
            file.bytes,
            file.holds,
            match file.rms_error {
                Some(rms) => format!("; RMS error {rms:.5} of a_max against the map"),
                None => String::new(),
            }
        );
    }
    say!("wrote {}", args.output.join("material.json").display());
    write_json_if(args.report.json.as_deref(), &manifest)
}

/// What a project gives the export: its map as stored, its compressed map (if any) and its
/// render settings (the BRDF and rho of the snippets).
type ProjectMaterial = (
    shadingmap::AzimuthSectors,
    Option<shadingmap::AzimuthSectors<shadingmap::CompressedMap>>,
    Option<shadingmap::RenderSettings>,
);

/// A material folder's map (`shading_map.exr`) and, where `run` compressed it, its
/// `compressed.exr`.
fn folder_material(folder: &Path) -> Result<ProjectMaterial> {
    let map_path = folder.join("shading_map.exr");
    if !map_path.exists() {
        bail!(
            "cannot export {}: the folder holds no shading_map.exr; expected a material folder \
             (written by `shadingmap build` or `run`), a map file or a project",
            folder.display()
        );
    }
    let map = read_shading_map(&map_path)?;
    let compressed_path = folder.join("compressed.exr");
    let compressed = compressed_path
        .exists()
        .then(|| shadingmap::compress::read_compressed_map(&compressed_path))
        .transpose()?;
    Ok((map, compressed, None))
}

/// Runs a project through compression.
fn project_material(path: &Path) -> Result<ProjectMaterial> {
    let project = Project::read(path)?;
    let mut run = ProjectRun::new();
    let bar = spinner("running the project");
    let outcome = run.run_through(
        &project,
        ProjectStage::Compress,
        &|progress: shadingmap::Progress| bar.set_message(progress.describe()),
        &CancelToken::default(),
    );
    bar.finish_and_clear();
    outcome.with_context(|| format!("cannot run {}", path.display()))?;
    let map = run.shading_map().expect("the run made the map").clone();
    Ok((map, run.compressed().cloned(), Some(project.render)))
}
