//! The compression models (paper section 5, Eq. 4, and the alternatives we measure it against).

use std::fmt;
use std::str::FromStr;

use serde::{Deserialize, Serialize};

use crate::error::{Error, Result};

/// How each texel's N samples per colour channel are stored.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum CompressionModel {
    /// The paper's: f(r) = k_s r^K, k_s the top slice, K by coarse-to-fine brute force.
    Paper,
    /// The same model and objective, solved fast: tabulated coarse pass, then Newton.
    Power,
    /// f(r) = k r^K with both k and K fitted (k in closed form for each K).
    PowerFree,
    /// f(r) = a + b r + c r^2 by least squares (the one-axis form of polynomial texture maps).
    Quadratic,
    /// `components` basis curves learned over all texels, plus that many weights per channel.
    Pca { components: usize },
}

impl CompressionModel {
    /// Parameters stored per texel and colour channel.
    pub fn parameters_per_channel(self) -> usize {
        match self {
            CompressionModel::Paper | CompressionModel::Power | CompressionModel::PowerFree => 2,
            CompressionModel::Quadratic => 3,
            CompressionModel::Pca { components } => components,
        }
    }

    /// Whether the model evaluates k r^K.
    pub fn is_power(self) -> bool {
        matches!(
            self,
            CompressionModel::Paper | CompressionModel::Power | CompressionModel::PowerFree
        )
    }

    /// Whether the model can be fitted to a map of `slices` slices: a PCA takes at most as
    /// many components as there are slices.
    pub fn fits(self, slices: usize) -> bool {
        match self {
            CompressionModel::Pca { components } => components <= slices,
            _ => true,
        }
    }

    /// The models the bench compares: every kind, PCA at 2, 3 and 4 components.
    pub fn all() -> Vec<CompressionModel> {
        vec![
            CompressionModel::Paper,
            CompressionModel::Power,
            CompressionModel::PowerFree,
            CompressionModel::Quadratic,
            CompressionModel::Pca { components: 2 },
            CompressionModel::Pca { components: 3 },
            CompressionModel::Pca { components: 4 },
        ]
    }
}

impl fmt::Display for CompressionModel {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            CompressionModel::Paper => write!(f, "paper"),
            CompressionModel::Power => write!(f, "power"),
            CompressionModel::PowerFree => write!(f, "power-free"),
            CompressionModel::Quadratic => write!(f, "quadratic"),
            CompressionModel::Pca { components } => write!(f, "pca:{components}"),
        }
    }
}

/// The syntax the command line takes.
pub const MODEL_SYNTAX: &str = "paper | power | power-free | quadratic | pca:K (K from 1 to 16)";

impl FromStr for CompressionModel {
    type Err = Error;
    fn from_str(text: &str) -> Result<Self> {
        match text.trim() {
            "paper" => Ok(CompressionModel::Paper),
            "power" => Ok(CompressionModel::Power),
            "power-free" => Ok(CompressionModel::PowerFree),
            "quadratic" => Ok(CompressionModel::Quadratic),
            other => {
                let components = other
                    .strip_prefix("pca:")
                    .and_then(|k| k.parse::<usize>().ok())
                    .filter(|k| (1..=MAX_PCA_COMPONENTS).contains(k))
                    .ok_or_else(|| Error::parameter("compression model", text, MODEL_SYNTAX))?;
                Ok(CompressionModel::Pca { components })
            }
        }
    }
}

/// The most PCA components: as many parameter planes as the GPU preview binds.
pub const MAX_PCA_COMPONENTS: usize = 16;

/// How parameters are stored.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
#[cfg_attr(feature = "cli", derive(clap::ValueEnum))]
pub enum Precision {
    F32,
    F16,
    /// 8-bit codes with a scale and offset per parameter plane: value = offset + scale * code.
    U8,
}

impl Precision {
    pub const ALL: [Precision; 3] = [Precision::F32, Precision::F16, Precision::U8];

    pub fn bytes(self) -> usize {
        match self {
            Precision::F32 => 4,
            Precision::F16 => 2,
            Precision::U8 => 1,
        }
    }
}

impl fmt::Display for Precision {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Precision::F32 => "f32",
            Precision::F16 => "f16",
            Precision::U8 => "u8",
        })
    }
}

impl FromStr for Precision {
    type Err = Error;
    fn from_str(text: &str) -> Result<Self> {
        match text.trim() {
            "f32" => Ok(Precision::F32),
            "f16" => Ok(Precision::F16),
            "u8" => Ok(Precision::U8),
            _ => Err(Error::parameter("precision", text, "f32, f16 or u8")),
        }
    }
}
