//! Projects: one document with every setting of a material's pipeline, and a run that keeps
//! each stage's result until a setting it depends on changes. The CLI's `run` and the editor
//! are both shells over this.

pub mod document;
pub mod run;

pub use document::{CompressionSettings, Project, PROJECT_VERSION};
pub use run::{ExportChoice, ProjectOutputs, ProjectRun, ProjectStage};
