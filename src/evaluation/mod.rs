//! Accuracy in numbers: the paper judges its method by eye (Figures 4 and 6); `shadingmap eval`
//! measures it. Against ground truth ([`synthetic`]): each procedural material's shading map,
//! rendered with the four lookup techniques, beside the material's own BTF, over a sweep of
//! lights and views, slice counts and compressed models. Against real photographs
//! ([`holdout`]): each image left out in turn and predicted from the rest, beside the
//! baselines a user could pick instead ([`baselines`]). Maps per sector of light azimuth against
//! ground truth lit from every side ([`sector_truth`]).

pub mod baselines;
pub mod contact_sheet;
pub mod error_measure;
pub mod holdout;
pub mod light_basis;
pub mod rho;
pub mod sector_truth;
pub mod sweep;
pub mod synthetic;
pub mod tables;
#[cfg(test)]
mod test_images;

pub use error_measure::ErrorMeasure;
pub use holdout::{evaluate_holdout, HoldoutOptions, HoldoutReport};
pub use sector_truth::{evaluate_sector_truth, SectorTruthOptions, SectorTruthReport};
pub use synthetic::{evaluate_ground_truth, GroundTruthOptions, GroundTruthReport};
