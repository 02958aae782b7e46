//! Projects: one document with every setting of a material's pipeline, and one staged run that
//! keeps each stage's result until a setting it depends on changes. The CLI's `build` and `run`
//! and the editor are all shells over this.

pub mod build;
pub mod document;
pub mod progress;
pub mod run;

pub use build::{build_material, make_material, make_material_with_progress, MadeMaterial};
pub use document::{CompressionSettings, Project, PROJECT_VERSION};
pub use progress::{Progress, StepCount};
pub use run::{ExportChoice, ProjectOutputs, ProjectRun, ProjectStage};
