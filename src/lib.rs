//! shadingmap: "Decoupling BRDFs from Surface Mesostructures" (Kautz, Sattler, Sarlette,
//! Klein, Seidel; Graphics Interface 2004).
//!
//! A few photos of a flat material under a light at several elevations become a *shading map*:
//! slices whose average radiance rises linearly. Any BRDF then picks the slice per pixel through
//! r = rho * f_r * cos(theta_i). Data flows one way: [`capture`] -> [`shading_map`] ->
//! [`synth`] -> [`compress`](mod@compress) -> [`lookup`](mod@lookup) ->
//! [`render`](mod@render), over the low layers [`io`], [`color`], [`linear_image`] and
//! [`principal_components`]; no module imports one later in the flow; [`ground_truth`] (the
//! procedural materials the samples photograph) and, with the `lab` feature, `evaluation` and
//! `bench` stand outside it and measure it.
//! [`pipeline`] runs the build's stages end to end and [`project`] runs a whole
//! project, keeping each stage's result; the CLI and the editor are thin shells over both.
//!
//! Everything a user of the library needs is re-exported here, so `use shadingmap::{...}`
//! with flat names is enough.

pub mod banded_solve;
#[cfg(feature = "lab")]
pub mod bench;
pub mod brdf;
pub mod capture;
pub mod color;
pub mod compress;
pub mod dense_solve;
pub mod error;
#[cfg(feature = "lab")]
pub mod evaluation;
pub mod export;
pub mod ground_truth;
#[cfg(feature = "gui")]
pub mod gui;
pub mod io;
pub mod linear_image;
pub mod lookup;
pub mod material;
pub mod memory_budget;
pub mod pipeline;
pub mod principal_components;
pub mod project;
pub mod render;
pub mod sample;
pub mod serde_text;
pub mod shading_map;
pub mod statistics;
pub mod synth;
pub mod values;

pub use brdf::{
    fit_capture_brdf, BlinnPhong, BrdfChoice, BrdfModel, CaptureBrdf, Ggx, Lambert, ModifiedPhong,
};
pub use capture::crop::{parse_size, CropRect};
pub use capture::{
    load_capture, Capture, CaptureOptions, Encoding, ImageOverride, LightSelection, SelectionMode,
    SelectionSummary,
};
pub use compress::{
    compress, error_heat_map, fit_errors, read_compressed_map, smallest_model,
    write_compressed_map, CompressedMap, CompressionModel, FitError, FitErrors, ModelChoice,
    Precision, SmallestModel,
};
pub use error::{Error, Result};
pub use export::{export_material, ExportFormat, ExportManifest, ExportOptions, MapEncoding};
pub use io::exr_image::write_exr_rgb;
pub use io::png_image::write_png_rgb8;
pub use linear_image::LinearImage;
pub use lookup::{lookup, lookup_toward, AboveMax, Technique};
pub use material::{read_material, Material};
pub use pipeline::{
    BuildOptions, BuildReport, SectorCount, SliceCount, TileRecord, DEFAULT_SIZE, DEFAULT_SLICES,
};
pub use project::{
    build_material, make_material, make_material_with_progress, CompressionSettings, ExportChoice,
    MadeMaterial, Progress, Project, ProjectOutputs, ProjectRun, ProjectStage,
};
#[cfg(feature = "gpu")]
pub use render::gpu::{GpuContext, GpuMaterial, GpuRenderer};
pub use render::{
    render, Camera, Light, Projection, RenderSettings, SceneKind, ToneCurve, ToneMapping,
};
pub use sample::{write_sample_capture, SampleKind, SampleLighting};
pub use shading_map::{
    linearize, linearize_sectors, read_shading_map, write_shading_map, AsSectors, AzimuthSectors,
    MapSummary, SamplePrecision, SectorFit, ShadingMap, ShadingSource,
};
pub use synth::{
    make_tileable, synthesize, tile_map, CancelToken, MaskPolygon, MaskSource, PatchSearch,
    SeamCut, SourceMask, SynthesisOptions,
};
