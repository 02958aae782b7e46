//! The shading map (paper section 3.2): linearization (Eq. 1), the type, its EXR file, and
//! maps per sector of light azimuth (beyond the paper).

pub mod exr_file;
pub mod linearize;
pub mod map;
pub mod sector_count;
pub mod sector_fit;
pub mod sectors;
pub mod slice_budget;
pub mod slice_images;
pub mod source;
pub mod summary;

pub use exr_file::{
    as_stored, gathered_file_bytes, read_shading_map, write_gathered_map, write_shading_map,
    SamplePrecision,
};
pub use linearize::{linearize, linearize_to, Linearization, SliceSource};
pub use map::{ShadingMap, ShadingMapMetadata};
pub use sector_fit::SectorFit;
pub use sectors::{linearize_sectors, AsSectors, AzimuthSectors};
pub use slice_budget::{fewest_slices, reproduction_error, SliceChoice};
pub use source::{bilinear_wrapped, sample_bilinear_wrapped, ShadingSource};
pub use summary::MapSummary;
