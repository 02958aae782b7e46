//! shadingmap: "Decoupling BRDFs from Surface Mesostructures" (Kautz, Sattler, Sarlette,
//! Klein, Seidel; Graphics Interface 2004).
//!
//! A few photos of a flat material under a light at several elevations become a *shading map*:
//! slices whose average radiance rises linearly. Any BRDF then picks the slice per pixel through
//! r = rho * f_r * cos(theta_i). Data flows one way: [`capture`] -> [`shading_map`] ->
//! [`compress`] -> [`lookup`] -> [`render`]; [`pipeline`] runs the stages end to end.

pub mod bench;
pub mod brdf;
pub mod capture;
pub mod color;
pub mod compress;
pub mod error;
pub mod io;
pub mod linear_image;
pub mod lookup;
pub mod material;
pub mod pipeline;
pub mod principal_components;
pub mod project;
pub mod render;
pub mod sample;
pub mod serde_text;
pub mod shading_map;
pub mod synth;

pub use brdf::BrdfModel;
pub use capture::{load_capture, Capture, CaptureOptions, LightSelection};
pub use compress::{compress, CompressedMap, CompressionModel, Precision};
pub use error::{Error, Result};
pub use linear_image::LinearImage;
pub use lookup::{lookup, AboveMax, Technique};
pub use material::{read_material, Material};
pub use pipeline::{build_material, BuildOptions, BuildReport};
pub use render::{render, RenderSettings, SceneKind, ToneMapping};
pub use shading_map::{linearize, read_shading_map, write_shading_map, ShadingMap, ShadingSource};
