//! Compression (paper section 5, Eq. 4): per texel and colour channel, the N samples are
//! replaced by a few parameters of a model, fitted, quantized and decoded on lookup.

pub mod budget;
pub mod compressed_map;
pub mod fast_power;
pub mod file;
pub mod fit_error;
pub mod linear_fit;
pub mod model;
pub mod power_fit;
pub mod quantize;

pub use budget::{smallest_model, ModelChoice, SmallestModel};
pub use compressed_map::{compress, fit, CompressedMap, CompressedMetadata, FittedMap};
pub use file::{read_compressed_map, write_compressed_map};
pub use fit_error::{error_heat_map, fit_errors, FitError, FitErrors};
pub use model::{CompressionModel, Precision};
