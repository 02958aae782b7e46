//! How to build a material (DESIGN section 3's settings of capture, linearize and synthesize):
//! one value per choice, validated once where the options are built or read. The slice count
//! of Eq. 1 and the sector count (beyond the paper) are enums, not a number beside a flag that
//! makes it ignored.

use serde::{Deserialize, Serialize};

use crate::capture::crop::CropRect;
use crate::capture::stack::MAX_SIZE;
use crate::capture::{CaptureOptions, LightSelection};
use crate::error::{Error, Result};
use crate::render::scene::MAX_IMAGE_SIDE;
use crate::shading_map::linearize::{MAX_SLICES, MIN_SLICES};
use crate::shading_map::sector_fit::SectorFit;
use crate::shading_map::sectors::MAX_SECTORS;
use crate::shading_map::slice_budget::check_error_budget;
use crate::shading_map::SamplePrecision;
use crate::synth::{MaskSource, SynthesisOptions};

/// The default slice count, as the paper resamples ten images to eight slices.
pub const DEFAULT_SLICES: usize = 8;

/// How many slices the shading map gets. In a project file: a number, or
/// `{"fewest_within": E}`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(untagged, expecting = "a slice count or {\"fewest_within\": E}")]
pub enum SliceCount {
    /// This many, slice 0 black (the paper: 8).
    Fixed(usize),
    /// The fewest whose map gives back its photographs within this RMS (in the capture's
    /// radiance, 0..1 for 8-bit images).
    FewestWithin { fewest_within: f64 },
}

impl SliceCount {
    /// The fixed count, or `None` where a budget picks it.
    pub fn fixed(self) -> Option<usize> {
        match self {
            SliceCount::Fixed(count) => Some(count),
            SliceCount::FewestWithin { .. } => None,
        }
    }

    /// The error budget, where one picks the count.
    pub fn budget(self) -> Option<f64> {
        match self {
            SliceCount::Fixed(_) => None,
            SliceCount::FewestWithin { fewest_within } => Some(fewest_within),
        }
    }
}

impl Default for SliceCount {
    fn default() -> Self {
        SliceCount::Fixed(DEFAULT_SLICES)
    }
}

/// How many shading maps per sector of light azimuth (beyond the paper). In a project file: a
/// number (1, the paper's one map) or `"auto"`.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub enum SectorCount {
    /// The paper's one map, the same whatever the light's azimuth.
    #[default]
    One,
    /// This many sectors (2 or more); they need lights from every azimuth.
    Fixed(usize),
    /// The count of [`CANDIDATE_SECTOR_COUNTS`](crate::shading_map::sector_count::CANDIDATE_SECTOR_COUNTS)
    /// whose least-squares sectors predict each photograph best from the others.
    Auto,
}

impl SectorCount {
    /// One for 1, else that many sectors.
    pub fn of(count: usize) -> Self {
        if count == 1 {
            SectorCount::One
        } else {
            SectorCount::Fixed(count)
        }
    }

    /// The count asked for, or `None` where it is picked.
    pub fn count(self) -> Option<usize> {
        match self {
            SectorCount::One => Some(1),
            SectorCount::Fixed(count) => Some(count),
            SectorCount::Auto => None,
        }
    }

    /// Whether these are maps per sector (several, or a count to pick), not the paper's one.
    pub fn makes_sectors(self) -> bool {
        self != SectorCount::One
    }
}

impl std::fmt::Display for SectorCount {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            SectorCount::One => f.write_str("1"),
            SectorCount::Fixed(count) => write!(f, "{count}"),
            SectorCount::Auto => f.write_str("auto"),
        }
    }
}

impl std::str::FromStr for SectorCount {
    type Err = Error;
    fn from_str(text: &str) -> Result<Self> {
        match text.trim() {
            "auto" => Ok(SectorCount::Auto),
            number => number.parse().map(SectorCount::of).map_err(|_| {
                Error::parameter(
                    "azimuth sectors",
                    number,
                    format!("a count, 1 (the paper's one map) to {MAX_SECTORS}, or auto"),
                )
            }),
        }
    }
}

/// A sector count as a project file writes it: a number, or the word.
#[derive(Serialize, Deserialize)]
#[serde(untagged, expecting = "a sector count or \"auto\"")]
enum SectorCountText {
    Count(usize),
    Word(String),
}

impl Serialize for SectorCount {
    fn serialize<S: serde::Serializer>(
        &self,
        serializer: S,
    ) -> std::result::Result<S::Ok, S::Error> {
        match self.count() {
            Some(count) => SectorCountText::Count(count),
            None => SectorCountText::Word("auto".into()),
        }
        .serialize(serializer)
    }
}

impl<'de> Deserialize<'de> for SectorCount {
    fn deserialize<D: serde::Deserializer<'de>>(
        deserializer: D,
    ) -> std::result::Result<Self, D::Error> {
        match SectorCountText::deserialize(deserializer)? {
            SectorCountText::Count(count) => Ok(SectorCount::of(count)),
            SectorCountText::Word(word) => word.parse().map_err(serde::de::Error::custom),
        }
    }
}

/// How to build a material.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(from = "OptionsFile")]
pub struct BuildOptions {
    pub capture: CaptureOptions,
    /// `None`: the largest centred square.
    pub crop: Option<CropRect>,
    /// Width of the result (height follows the crop's aspect). `None`:
    /// [`DEFAULT_SIZE`](crate::pipeline::DEFAULT_SIZE), or the crop's width where smaller
    /// ([`default_width`](crate::pipeline::default_width)).
    pub size: Option<u32>,
    pub slices: SliceCount,
    pub precision: SamplePrecision,
    /// Side of the preview sphere image; 0 skips it.
    pub preview_size: u32,
    /// Make the map tileable by synthesis, at this size (None: leave it as captured).
    pub tile: Option<SynthesisOptions>,
    /// Where the synthesis may take patches from (None: anywhere).
    pub tile_mask: Option<MaskSource>,
    /// Maps per sector of light azimuth; more than one needs lights from every azimuth
    /// (`capture.selection` must be `All`), and `Auto` the least-squares fit.
    pub azimuth_sectors: SectorCount,
    /// How more than one sector is made from the dome.
    pub sector_fit: SectorFit,
}

impl Default for BuildOptions {
    fn default() -> Self {
        Self {
            capture: CaptureOptions::default(),
            crop: None,
            size: None,
            slices: SliceCount::default(),
            precision: SamplePrecision::Half,
            preview_size: 384,
            tile: None,
            tile_mask: None,
            azimuth_sectors: SectorCount::One,
            sector_fit: SectorFit::default(),
        }
    }
}

/// The options as a project file holds them: today's fields, and the two that files written
/// before the counts were enums hold beside them (a budget that made `slices` ignored, a flag
/// that made `azimuth_sectors` ignored), read into the enums.
#[derive(Deserialize)]
#[serde(default, deny_unknown_fields)]
struct OptionsFile {
    capture: CaptureOptions,
    crop: Option<CropRect>,
    size: Option<u32>,
    slices: SliceCount,
    precision: SamplePrecision,
    preview_size: u32,
    tile: Option<SynthesisOptions>,
    tile_mask: Option<MaskSource>,
    azimuth_sectors: SectorCount,
    sector_fit: SectorFit,
    max_slice_error: Option<f64>,
    azimuth_sectors_auto: bool,
}

impl Default for OptionsFile {
    fn default() -> Self {
        let options = BuildOptions::default();
        Self {
            capture: options.capture,
            crop: options.crop,
            size: options.size,
            slices: options.slices,
            precision: options.precision,
            preview_size: options.preview_size,
            tile: options.tile,
            tile_mask: options.tile_mask,
            azimuth_sectors: options.azimuth_sectors,
            sector_fit: options.sector_fit,
            max_slice_error: None,
            azimuth_sectors_auto: false,
        }
    }
}

impl From<OptionsFile> for BuildOptions {
    fn from(file: OptionsFile) -> Self {
        Self {
            capture: file.capture,
            crop: file.crop,
            size: file.size,
            slices: match file.max_slice_error {
                Some(fewest_within) => SliceCount::FewestWithin { fewest_within },
                None => file.slices,
            },
            precision: file.precision,
            preview_size: file.preview_size,
            tile: file.tile,
            tile_mask: file.tile_mask,
            azimuth_sectors: if file.azimuth_sectors_auto {
                SectorCount::Auto
            } else {
                file.azimuth_sectors
            },
            sector_fit: file.sector_fit,
        }
    }
}

impl BuildOptions {
    /// Whether these options make maps per sector of light azimuth (several, or a count to
    /// pick), not the paper's one map.
    pub fn makes_sectors(&self) -> bool {
        self.azimuth_sectors.makes_sectors()
    }

    /// Checks every setting once, where the options are built or read; the error names the
    /// setting and the range that works.
    pub fn validate(&self) -> Result<()> {
        self.capture.validate()?;
        if let Some(size) = self.size {
            if !(2..=MAX_SIZE).contains(&size) {
                return Err(Error::parameter(
                    "size",
                    size,
                    format!("2 to {MAX_SIZE} texels"),
                ));
            }
        }
        match self.slices {
            SliceCount::Fixed(count) if !(MIN_SLICES..=MAX_SLICES).contains(&count) => {
                return Err(Error::parameter(
                    "slice count",
                    count,
                    format!(
                        "{MIN_SLICES} to {MAX_SLICES} (slice 0 is black, so 1 slice holds nothing)"
                    ),
                ));
            }
            SliceCount::Fixed(_) => {}
            SliceCount::FewestWithin { fewest_within } => {
                check_error_budget("max slice error", fewest_within, "the capture's radiance")?
            }
        }
        if let Some(rect) = self.crop {
            if rect.width == 0 || rect.height == 0 {
                return Err(Error::parameter(
                    "crop",
                    format!("{},{},{},{}", rect.x, rect.y, rect.width, rect.height),
                    "a width and height above 0",
                ));
            }
        }
        if self.preview_size > MAX_IMAGE_SIDE {
            return Err(Error::parameter(
                "preview size",
                self.preview_size,
                format!("0 (none) to {MAX_IMAGE_SIDE}"),
            ));
        }
        // Before the work, named as what it is (the render's own check would say "render").
        crate::memory_budget::check_fits(
            format_args!("the {0}x{0} preview (preview_size {0})", self.preview_size),
            crate::memory_budget::grid_bytes(self.preview_size, self.preview_size, 2, 16),
        )?;
        if let Some(tile) = &self.tile {
            tile.validate()?;
        }
        match self.azimuth_sectors {
            SectorCount::Fixed(count) if !(2..=MAX_SECTORS).contains(&count) => {
                return Err(Error::parameter(
                    "azimuth sectors",
                    count,
                    format!("1 (the paper's one map) to {MAX_SECTORS}"),
                ));
            }
            SectorCount::Auto if self.sector_fit != SectorFit::LeastSquares => {
                return Err(Error::parameter(
                    "sector fit",
                    self.sector_fit,
                    "least-squares to pick the sector count: its leave-one-out error is what \
                     picks it",
                ));
            }
            _ => {}
        }
        if self.makes_sectors() && self.capture.selection != LightSelection::All {
            return Err(Error::parameter(
                "light selection",
                "one arc",
                format!(
                    "every light above the horizon for {} azimuth sectors (--all-lights): one \
                     arc holds a single azimuth",
                    self.azimuth_sectors
                ),
            ));
        }
        Ok(())
    }
}
