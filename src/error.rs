//! One error type for the whole library: every variant says what was wrong, where, and what was
//! expected, so the CLI and the editor can show it as one line.

use std::path::PathBuf;

/// Everything that can go wrong in the library.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    #[error("cannot read {path}: {source}")]
    Read {
        path: PathBuf,
        source: std::io::Error,
    },

    #[error("cannot read {path}: {message}")]
    Input { path: PathBuf, message: String },

    #[error("cannot write {path}: {message}")]
    Write { path: PathBuf, message: String },

    #[error("cannot decode image {path}: {message}")]
    ImageDecode { path: PathBuf, message: String },

    #[error("light file {path}, line {line}: {message}")]
    LightFile {
        path: PathBuf,
        line: usize,
        message: String,
    },

    #[error("capture description {path}: {message}")]
    CaptureDescription { path: PathBuf, message: String },

    #[error("mask {path}: {message}")]
    Mask { path: PathBuf, message: String },

    #[error("capture {path}: {message}")]
    Capture { path: PathBuf, message: String },

    #[error(
        "image {path} is {found_width}x{found_height}, but {first_path} is \
         {expected_width}x{expected_height}: all images of a capture must share one size"
    )]
    SizeMismatch {
        path: PathBuf,
        found_width: u32,
        found_height: u32,
        first_path: PathBuf,
        expected_width: u32,
        expected_height: u32,
    },

    #[error(
        "{path}: pixel ({x}, {y}) channel {channel} is {value}; radiance must be finite, \
         non-negative and at most 1e9 (scale an HDR capture's exposure down)"
    )]
    InvalidPixel {
        path: PathBuf,
        x: u32,
        y: u32,
        channel: &'static str,
        value: f32,
    },

    #[error("invalid {name} {value}: expected {expected}")]
    Parameter {
        name: &'static str,
        value: String,
        expected: String,
    },

    #[error(
        "crop {x},{y},{width},{height} does not fit inside the {image_width}x{image_height} \
         image: expected X+W <= {image_width}, Y+H <= {image_height}, W and H > 0"
    )]
    CropOutside {
        x: u32,
        y: u32,
        width: u32,
        height: u32,
        image_width: u32,
        image_height: u32,
    },

    #[error(
        "the capture is black: the brightest image has average radiance {a_max:e}; a shading map \
         needs at least one lit image"
    )]
    BlackCapture { a_max: f64 },

    #[error("shading map file {path}: {message}")]
    MapFile { path: PathBuf, message: String },

    #[error(
        "project{}: {message}",
        path.as_ref().map(|p| format!(" {}", p.display())).unwrap_or_default()
    )]
    Project {
        path: Option<PathBuf>,
        message: String,
    },

    #[error("GPU {operation} failed on {adapter}: {message}")]
    Gpu {
        /// The adapter and its backend, e.g. "llvmpipe (Vulkan, Cpu)".
        adapter: String,
        operation: &'static str,
        message: String,
    },

    #[error(
        "{what} would need {needed} of memory, but {available} is available: choose a smaller \
         size"
    )]
    TooLarge {
        what: String,
        needed: String,
        available: String,
    },

    #[error("{what} holds a non-finite value ({value} at texel {x}, {y}): {advice}")]
    NonFinite {
        what: String,
        x: u32,
        y: u32,
        value: f32,
        advice: String,
    },

    #[error("cancelled")]
    Cancelled,

    /// Standard output's reader went away while an output was written there (`render -o - |
    /// head -c 10`): as `cat` does, the CLI ends quietly with SIGPIPE's status.
    #[error("cannot write {path}: standard output's reader went away")]
    ReaderGone { path: PathBuf },
}

/// The library's result type.
pub type Result<T> = std::result::Result<T, Error>;

impl Error {
    /// An invalid parameter, with what was expected.
    pub fn parameter(
        name: &'static str,
        value: impl std::fmt::Display,
        expected: impl Into<String>,
    ) -> Self {
        Error::Parameter {
            name,
            value: value.to_string(),
            expected: expected.into(),
        }
    }
}
