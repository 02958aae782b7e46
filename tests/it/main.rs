//! The integration tests, one binary with a module per area, so that the wgpu and eframe stack
//! links once rather than once per file.
//!
//! Two tiers from the same build: `cargo test` runs every module's logic on small inputs in
//! under a minute; the slow tier (the editor, the GPU, the real captures, production sizes)
//! carries `#[ignore = "slow tier: ..."]` and runs as well with `cargo test -- --include-ignored`,
//! which `.ci/run` does.

mod common;

mod bad_input;
mod brdf;
mod capture;
mod cli;
mod compress;
#[cfg(feature = "gui")]
mod editor;
#[cfg(feature = "lab")]
mod evaluation;
mod export;
mod fuzz_parsers;
#[cfg(feature = "gpu")]
mod gpu;
mod ground_truth;
mod hard_cases;
mod hostile_input;
mod linearization;
mod lookup;
mod map_file;
mod project;
mod relight;
mod render;
#[cfg(feature = "lab")]
mod sectors;
mod synth;
