//! Export (DESIGN.md section 3's `export/`): the shading map and its compressed parameters in
//! the formats engines and tools read, into one folder written as a whole or not at all, with a
//! manifest (`material.json`) of every file and what it holds:
//! - KTX2 ([`textures`], [`ktx2_file`]): the map as a texture array, a layer per slice with its
//!   own mip chain ([`mip_chain`]); the parameters as an array, a layer per parameter;
//! - OpenEXR ([`exr_layers`]): one single-part file, a `LAYER.R/G/B` layer per slice and per
//!   parameter, for Blender and Nuke;
//! - PNG ([`png_maps`]): a file per slice and per parameter map, 8 or 16 bits;
//! - shader snippets ([`snippet`]): the lookup with r for the chosen BRDF, in WGSL and GLSL.

pub mod block_compression;
pub mod exr_layers;
pub mod ktx2_file;
pub mod mip_chain;
pub mod png_maps;
pub mod snippet;
mod snippet_names;
pub mod textures;

use std::path::{Path, PathBuf};
use std::str::FromStr;

use serde::Serialize;

pub use ktx2_file::{Ktx2Texture, Supercompression, DEFAULT_ZSTD_LEVEL};
pub use png_maps::{PlaneRange, PngDepth};
pub use textures::{map_texture, parameter_texture, MapEncoding};

use crate::brdf::BrdfModel;
use crate::compress::{CompressedMap, CompressedMetadata};
use crate::error::{Error, Result};
use crate::io::atomic::write_bytes_atomically;
use crate::pipeline::{replace_material_folder_keeping, MATERIAL_RECORD};
use crate::shading_map::{AzimuthSectors, ShadingMap, ShadingMapMetadata};
use snippet::{shader_snippet, ShaderLanguage, SnippetSource};

/// A format of the export.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum ExportFormat {
    Ktx2,
    Exr,
    Png,
    Shader,
}

impl FromStr for ExportFormat {
    type Err = Error;
    fn from_str(text: &str) -> Result<Self> {
        match text.trim() {
            "ktx2" => Ok(ExportFormat::Ktx2),
            "exr" => Ok(ExportFormat::Exr),
            "png" => Ok(ExportFormat::Png),
            "shader" => Ok(ExportFormat::Shader),
            other => Err(Error::parameter(
                "export format",
                other,
                "ktx2, exr, png or shader",
            )),
        }
    }
}

/// What to export.
#[derive(Debug, Clone, PartialEq)]
pub struct ExportOptions {
    pub formats: Vec<ExportFormat>,
    /// The map's KTX2 encoding.
    pub map_encoding: MapEncoding,
    /// How the KTX2 files' levels are supercompressed.
    pub supercompression: Supercompression,
    pub png_depth: PngDepth,
    /// The BRDF the shader snippets evaluate, and their rho (`None`: the map's).
    pub brdf: BrdfModel,
    pub rho: Option<f32>,
}

impl Default for ExportOptions {
    fn default() -> Self {
        Self {
            formats: vec![
                ExportFormat::Ktx2,
                ExportFormat::Exr,
                ExportFormat::Png,
                ExportFormat::Shader,
            ],
            map_encoding: MapEncoding::HalfFloat,
            supercompression: Supercompression::Zstd {
                level: DEFAULT_ZSTD_LEVEL,
            },
            png_depth: PngDepth::Sixteen,
            brdf: BrdfModel::default(),
            rho: None,
        }
    }
}

/// One file of the export.
#[derive(Debug, Clone, Serialize)]
pub struct ExportedFile {
    /// Relative to the export folder.
    pub file: PathBuf,
    pub format: ExportFormat,
    /// What it holds, in words.
    pub holds: String,
    pub bytes: u64,
    /// For the map's texture: the RMS error its encoding adds to the slices, as a share of
    /// a_max (level 0, every texel and channel), decoded as a GPU samples it.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub rms_error: Option<f64>,
}

/// The manifest, `material.json`.
#[derive(Debug, Clone, Serialize)]
pub struct ExportManifest {
    pub tool: String,
    pub map: ShadingMapMetadata,
    pub width: u32,
    pub height: u32,
    pub compressed: Option<CompressedMetadata>,
    /// The PNG slices' radiance scale: radiance = scale * the sRGB-decoded code.
    pub png_slice_scale: Option<f32>,
    /// Each parameter PNG plane's range: value = low + (high - low) * code / largest code.
    pub png_parameter_ranges: Vec<PlaneRange>,
    pub files: Vec<ExportedFile>,
}

/// ", zstd-supercompressed (level L)" where the levels are.
fn supercompressed(supercompression: Supercompression) -> String {
    match supercompression {
        Supercompression::None => String::new(),
        Supercompression::Zstd { level } => {
            format!(", each level zstd-supercompressed (level {level})")
        }
    }
}

/// Why a material of `sector_count` sectors of light azimuth cannot be exported for engines,
/// or `None` where it can: the one place that says so, for the CLI and the editor. The
/// engines' snippets read one map (they do not blend sectors around the light yet).
pub fn engine_export_refusal(sector_count: usize) -> Option<String> {
    (sector_count > 1).then(|| {
        format!(
            "engines read one map and this material has {sector_count} sectors of light \
             azimuth: the export's textures and shader snippets hold one sector; build with \
             one sector (Azimuth sectors 1) for engines, or write the sectors' material \
             folder (`shadingmap run`, the editor's Export files)"
        )
    })
}

/// Writes the export of `material` (and its compressed maps) into `folder`, as a whole or not
/// at all; replaces an earlier material folder there, never anything else. A material of
/// several sectors is refused ([`engine_export_refusal`]).
pub fn export_material(
    material: &AzimuthSectors,
    compressed: Option<&AzimuthSectors<CompressedMap>>,
    options: &ExportOptions,
    folder: &Path,
) -> Result<ExportManifest> {
    if let Some(why) = engine_export_refusal(material.count()) {
        return Err(Error::parameter(
            "engine export",
            format!("{} azimuth sectors", material.count()),
            why,
        ));
    }
    if let Some(rho) = options.rho {
        crate::values::check_rho(rho)?;
    }
    options.brdf.validate()?;
    if let Some(twice) = options
        .formats
        .iter()
        .enumerate()
        .find(|(index, format)| options.formats[..*index].contains(format))
    {
        return Err(Error::parameter(
            "export formats",
            format!("{:?} twice", twice.1).to_lowercase(),
            "each format once",
        ));
    }
    if options.formats.is_empty() {
        return Err(Error::parameter(
            "export formats",
            "none",
            "at least one of ktx2, exr, png",
        ));
    }
    let (map, compressed) = (material.first(), compressed.map(AzimuthSectors::first));
    // The user's files in an earlier export (an engine's `.meta` beside each asset) are kept.
    let (manifest, _kept) = replace_material_folder_keeping(folder, |temporary| {
        fill_export(map, compressed, options, temporary)
    })?;
    Ok(manifest)
}

fn fill_export(
    map: &ShadingMap,
    compressed: Option<&CompressedMap>,
    options: &ExportOptions,
    folder: &Path,
) -> Result<ExportManifest> {
    let mut manifest = ExportManifest {
        tool: format!("shadingmap {}", env!("CARGO_PKG_VERSION")),
        map: map.metadata.clone(),
        width: map.width(),
        height: map.height(),
        compressed: compressed.map(|c| c.metadata.clone()),
        png_slice_scale: None,
        png_parameter_ranges: Vec::new(),
        files: Vec::new(),
    };
    let mut record =
        |file: &Path, format: ExportFormat, holds: String, rms_error: Option<f64>| -> Result<()> {
            let bytes = std::fs::metadata(file)
                .map_err(|e| Error::Write {
                    path: file.to_path_buf(),
                    message: e.to_string(),
                })?
                .len();
            manifest.files.push(ExportedFile {
                file: file.strip_prefix(folder).unwrap_or(file).to_path_buf(),
                format,
                holds,
                bytes,
                rms_error,
            });
            Ok(())
        };
    let slices = map.slice_count();
    for &format in &options.formats {
        match format {
            ExportFormat::Ktx2 => {
                let path = folder.join("shading_map.ktx2");
                let texture = map_texture(map, options.map_encoding)?;
                texture.write(&path, options.supercompression)?;
                let error = textures::map_texture_error(map, &texture, options.map_encoding);
                let encoding = options.map_encoding.describe();
                record(
                    &path,
                    format,
                    format!(
                        "the shading map: a 2D texture array of {slices} layers (layer i = slice \
                         i), {encoding}, a full mip chain per layer{}",
                        supercompressed(options.supercompression)
                    ),
                    Some(error),
                )?;
                if let Some(compressed) = compressed {
                    let path = folder.join("compressed.ktx2");
                    parameter_texture(compressed).write(&path, options.supercompression)?;
                    record(
                        &path,
                        format,
                        format!(
                            "the {} parameters at {}: a 2D texture array, layer p = parameter p \
                             of R, G, B; value = offset + scale * stored",
                            compressed.metadata.model, compressed.metadata.precision
                        ),
                        None,
                    )?;
                }
            }
            ExportFormat::Exr => {
                let path = folder.join("shading_map.exr");
                exr_layers::write_exr_layers(&path, map, compressed)?;
                record(
                    &path,
                    format,
                    format!(
                        "one single-part OpenEXR, half floats where the values are (32-bit \
                         otherwise): layers slice_00 .. slice_{:02} (channels slice_NN.R/G/B){}; \
                         metadata in the `shadingmap` attributes",
                        slices - 1,
                        if compressed.is_some() {
                            " and param_0 .. (the compressed parameters)"
                        } else {
                            ""
                        }
                    ),
                    None,
                )?;
            }
            ExportFormat::Shader => {
                let scale = textures::radiance_scale_of(map, options.map_encoding);
                let mut sources =
                    vec![(SnippetSource::Full(map), "shading_map", "shading_map.ktx2")];
                if let Some(compressed) = compressed {
                    sources.push((
                        SnippetSource::Compressed(compressed),
                        "compressed",
                        "compressed.ktx2 (decoding its parameters)",
                    ));
                }
                for (source, stem, reads) in sources {
                    let source_scale = match source {
                        SnippetSource::Full(_) => scale,
                        SnippetSource::Compressed(_) => 1.0,
                    };
                    for (language, extension, what) in [
                        (ShaderLanguage::Wgsl, "wgsl", "WGSL"),
                        (ShaderLanguage::Glsl, "glsl", "GLSL 4.50"),
                    ] {
                        let path = folder.join(format!("{stem}.{extension}"));
                        let text = shader_snippet(
                            source,
                            &options.brdf,
                            options.rho,
                            source_scale,
                            language,
                        );
                        write_bytes_atomically(&path, text.as_bytes())?;
                        record(
                            &path,
                            format,
                            format!(
                                "{what}: shading_map_radiance(uv, view, light, incident), the \
                                 lookup with r for {} reading {reads}",
                                options.brdf
                            ),
                            None,
                        )?;
                    }
                }
            }
            ExportFormat::Png => {
                let slice_folder = folder.join("slices");
                create_folder(&slice_folder)?;
                let (files, scale) =
                    png_maps::write_slice_pngs(map, &slice_folder, options.png_depth)?;
                manifest.png_slice_scale = Some(scale);
                for (index, file) in files.iter().enumerate() {
                    record(
                        file,
                        format,
                        format!("slice {index}, sRGB-encoded radiance / png_slice_scale"),
                        None,
                    )?;
                }
                if let Some(compressed) = compressed {
                    let parameter_folder = folder.join("parameters");
                    create_folder(&parameter_folder)?;
                    let (files, ranges) = png_maps::write_parameter_pngs(
                        compressed,
                        &parameter_folder,
                        options.png_depth,
                    )?;
                    manifest.png_parameter_ranges = ranges;
                    for (index, file) in files.iter().enumerate() {
                        record(
                            file,
                            format,
                            format!(
                                "parameter {index} of R, G, B, linear codes over \
                                 png_parameter_ranges"
                            ),
                            None,
                        )?;
                    }
                }
            }
        }
    }
    let json = serde_json::to_string_pretty(&manifest).expect("plain data serializes");
    write_bytes_atomically(&folder.join(MATERIAL_RECORD), json.as_bytes())?;
    Ok(manifest)
}

fn create_folder(folder: &Path) -> Result<()> {
    std::fs::create_dir_all(folder).map_err(|e| Error::Write {
        path: folder.to_path_buf(),
        message: e.to_string(),
    })
}
