//! Tileable materials: joint patch-based synthesis of the whole N-slice stack (DESIGN section
//! 2; the paper's section 6 notes its data suits synthesis "with higher-dimensional sample
//! data"). Matching runs in an appearance space of all slices at once; output texels are whole
//! N-slice vectors copied from the input, so every slice stays consistent with the others and
//! the slices' average radiances stay linear. The output wraps.

pub mod appearance;
mod balance;
pub mod border;
mod candidate_scores;
pub mod cut_seams;
pub mod graph_cut;
pub mod mask;
pub mod metrics;
mod near_best;
mod occurrence;
pub mod quilting;
pub mod repetition;
pub mod seam;
pub mod search;
pub mod search_audit;
pub mod source_map;

use std::borrow::Cow;
use std::sync::atomic::{AtomicBool, Ordering};

use crate::error::{Error, Result};
use crate::linear_image::LinearImage;
use crate::shading_map::{AsSectors, AzimuthSectors, ShadingMap};
pub use mask::{MaskPolygon, MaskSource, SourceMask};
pub use metrics::SynthesisMetrics;
pub use repetition::Repetition;
pub use search::{PatchSearch, SearchBreadth};
pub use search_audit::{SearchAudit, SearchAuditSummary};
pub use source_map::write_source_map;

/// Principal components used for matching: enough for the ~10 degrees of freedom of a stack
/// of 8 slices, few enough to keep the search fast.
pub const APPEARANCE_DIMENSIONS: usize = 6;

/// What to synthesize.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SynthesisOptions {
    pub width: u32,
    pub height: u32,
    /// Side of the square patches copied from the exemplar (shrunk to fit a small exemplar).
    pub patch: u32,
    /// Width of the overlap between neighbouring patches, where boundary cuts run.
    pub overlap: u32,
    pub seed: u64,
    /// How each patch is cut into what is written.
    pub seams: SeamCut,
    /// How each patch's origin is searched.
    pub search: PatchSearch,
    /// Each patch is drawn, with the seed, among the candidates whose score is within this
    /// share of the best one's (0, the default: the best match; Efros and Freeman 2001 take
    /// 0.1). More variety on irregular materials; on regular ones a near-best patch can land
    /// off the period.
    pub choice_tolerance: f64,
}

/// How a new patch's overlap is cut.
///
/// Dynamic programming is the default: on the bench's four inputs graph cuts took up to 65%
/// longer and gave an equal or higher coherence energy (`bench synth`), so they do not pay off
/// there; they stay an option for exemplars where the corner of the L-shaped overlap matters.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
#[cfg_attr(feature = "cli", derive(clap::ValueEnum))]
pub enum SeamCut {
    /// Minimum-error boundary paths by dynamic programming, one per overlap strip (image
    /// quilting).
    #[default]
    #[serde(rename = "dp", alias = "dynamic-programming")]
    #[cfg_attr(feature = "cli", value(name = "dp", alias = "dynamic-programming"))]
    DynamicProgramming,
    /// A minimum s-t cut through the whole overlap (graph-cut textures).
    GraphCut,
}

impl SynthesisOptions {
    /// Defaults for an output size: patches of 64 texels with 16 of overlap.
    pub fn new(width: u32, height: u32) -> Self {
        Self {
            width,
            height,
            patch: 64,
            overlap: 16,
            seed: 1,
            seams: SeamCut::default(),
            search: PatchSearch::default(),
            choice_tolerance: near_best::DEFAULT_CHOICE_TOLERANCE,
        }
    }

    /// Checks the sizes, patch and overlap once, where the options are built or read.
    pub fn validate(&self) -> Result<()> {
        if !(8..=16384).contains(&self.width) || !(8..=16384).contains(&self.height) {
            return Err(Error::parameter(
                "output size",
                format!("{}x{}", self.width, self.height),
                "each side in 8..=16384",
            ));
        }
        if self.patch < 4 || self.overlap == 0 || self.overlap * 2 > self.patch {
            return Err(Error::parameter(
                "patch and overlap",
                format!("{} and {}", self.patch, self.overlap),
                "a patch of at least 4 texels and an overlap from 1 to half the patch",
            ));
        }
        if !(0.0..=1.0).contains(&self.choice_tolerance) {
            return Err(Error::parameter(
                "choice tolerance",
                self.choice_tolerance,
                "a share of the best match's score from 0 (the best only) to 1",
            ));
        }
        Ok(())
    }
}

impl Default for SynthesisOptions {
    /// A 512x512 tile, the paper's working size.
    fn default() -> Self {
        Self::new(512, 512)
    }
}

/// Where each texel of a synthesis comes from, before any slice is gathered: what a file of
/// the output can be written from without holding the output (`write_gathered_map`).
#[derive(Debug, Clone)]
pub struct SynthesisPlan {
    pub width: u32,
    pub height: u32,
    /// Output texel -> exemplar texel index, row-major.
    pub source: Vec<u32>,
    /// The patch and overlap used after fitting them to the exemplar.
    pub patch: u32,
    pub overlap: u32,
}

impl SynthesisPlan {
    /// The output material: every slice of every sector of `exemplar` gathered through the
    /// plan, at the exemplar's sector centres.
    pub fn gather(&self, exemplar: &impl AsSectors<ShadingMap>) -> Result<AzimuthSectors> {
        let maps = exemplar
            .sector_maps()
            .iter()
            .map(|map| self.gather_map(map))
            .collect();
        AzimuthSectors::new(exemplar.sector_centres_deg().to_vec(), maps)
    }

    /// One sector's map gathered through the plan.
    fn gather_map(&self, exemplar: &ShadingMap) -> ShadingMap {
        ShadingMap {
            slices: exemplar
                .slices
                .iter()
                .map(|slice| LinearImage {
                    width: self.width,
                    height: self.height,
                    pixels: self
                        .source
                        .iter()
                        .map(|&s| slice.pixels[s as usize])
                        .collect(),
                })
                .collect(),
            metadata: exemplar.metadata.clone(),
        }
    }
}

/// A synthesized material (every sector of light azimuth tiled alike) and where each texel
/// came from.
pub struct Synthesis {
    pub material: AzimuthSectors,
    /// Output texel -> exemplar texel index, row-major.
    pub source: Vec<u32>,
    /// The patch and overlap used after fitting them to the exemplar.
    pub patch: u32,
    pub overlap: u32,
}

/// A flag another thread sets to stop a synthesis between patches.
#[derive(Debug, Default)]
pub struct CancelToken(AtomicBool);

impl CancelToken {
    pub fn cancel(&self) {
        self.0.store(true, Ordering::Relaxed);
    }
    pub fn is_cancelled(&self) -> bool {
        self.0.load(Ordering::Relaxed)
    }
}

/// [`synthesize`] as a script wants it: patches from anywhere in the exemplar, no progress and
/// no cancel.
pub fn make_tileable(
    exemplar: &impl AsSectors<ShadingMap>,
    options: &SynthesisOptions,
) -> Result<Synthesis> {
    synthesize(exemplar, options, None, &|_, _| {}, &CancelToken::default())
}

/// Synthesizes a tileable material of `options.width` x `options.height` from `exemplar` (a
/// lone map is one sector), taking patches only where `mask` allows. Of several sectors of
/// light azimuth (beyond the paper), a texel is the vector of every sector's slices, matched
/// in the appearance space of all of them, and each output texel takes one exemplar texel in
/// every sector; patches are only moved, never turned, so the sectors' azimuth frame holds
/// across the tile. `progress(done, total)` hears each placed patch.
pub fn synthesize(
    exemplar: &impl AsSectors<ShadingMap>,
    options: &SynthesisOptions,
    mask: Option<&SourceMask>,
    progress: &dyn Fn(usize, usize),
    cancel: &CancelToken,
) -> Result<Synthesis> {
    options.validate()?;
    let maps = exemplar.sector_maps();
    let slices = maps.len() * maps[0].slice_count();
    // The output maps as floats, beside the plan.
    crate::memory_budget::check_fits(
        format_args!(
            "a {}x{} synthesis of {} sector(s) of {} slices",
            options.width,
            options.height,
            maps.len(),
            maps[0].slice_count()
        ),
        crate::memory_budget::grid_bytes(options.width, options.height, slices, 12).saturating_add(
            crate::memory_budget::grid_bytes(options.width, options.height, 1, 4),
        ),
    )?;
    let plan = plan_synthesis(exemplar, options, mask, progress, cancel)?;
    Ok(Synthesis {
        material: plan.gather(exemplar)?,
        source: plan.source,
        patch: plan.patch,
        overlap: plan.overlap,
    })
}

/// [`synthesize`] without gathering the output: where each output texel comes from. It holds
/// an index per output texel, not the output's slices.
pub fn plan_synthesis(
    exemplar: &impl AsSectors<ShadingMap>,
    options: &SynthesisOptions,
    mask: Option<&SourceMask>,
    progress: &dyn Fn(usize, usize),
    cancel: &CancelToken,
) -> Result<SynthesisPlan> {
    // Refused options cost nothing: the stack and the brightness are made after the check.
    options.validate()?;
    plan_audited(
        &matching_stack(exemplar.sector_maps()),
        lit_brightness(exemplar.sector_maps()),
        options,
        mask,
        progress,
        cancel,
        SearchBreadth::default(),
        None,
    )
}

/// The slices a synthesis matches: a lone map's, or every sector's one after another. Only
/// for matching: its metadata is sector 0's, and nothing reads a slice's radiance from it.
fn matching_stack(maps: &[ShadingMap]) -> Cow<'_, ShadingMap> {
    match maps {
        [map] => Cow::Borrowed(map),
        _ => Cow::Owned(ShadingMap {
            slices: maps
                .iter()
                .flat_map(|map| map.slices.iter().cloned())
                .collect(),
            metadata: maps[0].metadata.clone(),
        }),
    }
}

/// [`plan_synthesis`] with `options.search`, scoring at every placement the exhaustive
/// search's best against the same overlap as well (see [`SearchAudit`]): as slow as an
/// exhaustive synthesis, for the bench and tests.
pub fn audit_search(
    exemplar: &ShadingMap,
    options: &SynthesisOptions,
    breadth: SearchBreadth,
) -> Result<(SynthesisPlan, SearchAuditSummary)> {
    let audit = SearchAudit::default();
    let plan = plan_synthesis_with_breadth(exemplar, options, breadth, Some(&audit))?;
    Ok((plan, audit.summary()))
}

/// [`plan_synthesis`] with the coarse-to-fine search as wide as `breadth` says, and each
/// placement scored into `audit` where one is given: for the bench's sweep of speed against
/// the search's loss.
pub fn plan_synthesis_with_breadth(
    exemplar: &ShadingMap,
    options: &SynthesisOptions,
    breadth: SearchBreadth,
    audit: Option<&SearchAudit>,
) -> Result<SynthesisPlan> {
    plan_audited(
        exemplar,
        lit_brightness(std::slice::from_ref(exemplar)),
        options,
        None,
        &|_, _| {},
        &CancelToken::default(),
        breadth,
        audit,
    )
}

/// `exemplar` is what is matched (every sector's slices), `brightness` what is balanced.
#[allow(clippy::too_many_arguments)]
fn plan_audited(
    exemplar: &ShadingMap,
    brightness: Vec<Vec<f32>>,
    options: &SynthesisOptions,
    mask: Option<&SourceMask>,
    progress: &dyn Fn(usize, usize),
    cancel: &CancelToken,
    breadth: SearchBreadth,
    audit: Option<&SearchAudit>,
) -> Result<SynthesisPlan> {
    options.validate()?;
    crate::memory_budget::check_fits(
        format_args!("a {}x{} synthesis", options.width, options.height),
        crate::memory_budget::grid_bytes(options.width, options.height, 1, 4),
    )?;
    let (src_w, src_h) = (exemplar.width(), exemplar.height());
    // An exemplar smaller than the patch: shrink the patch (and the overlap with it).
    let smallest_side = src_w
        .min(src_h)
        .min(options.width.min(options.height) / 2 + options.overlap);
    let patch = options.patch.min(smallest_side).max(4);
    let overlap = (options.overlap * patch / options.patch).clamp(1, patch / 2);
    if src_w < 4 || src_h < 4 {
        return Err(Error::parameter(
            "exemplar size",
            format!("{src_w}x{src_h}"),
            "at least 4x4 texels",
        ));
    }
    let mask = match mask {
        Some(mask) if (mask.width, mask.height) != (src_w, src_h) => {
            return Err(Error::parameter(
                "mask size",
                format!("{}x{}", mask.width, mask.height),
                format!("the exemplar's {src_w}x{src_h}"),
            ))
        }
        Some(mask) => mask.clone(),
        None => SourceMask::full(src_w, src_h),
    };
    // Patch origins whose whole patch lies in the mask, from the summed-area table.
    let sums = mask.summed_area();
    let stride = src_w as usize + 1;
    let origins_w = src_w - patch + 1;
    let allowed_origins: Vec<bool> = (0..(src_h - patch + 1))
        .flat_map(|y| (0..origins_w).map(move |x| (x, y)))
        .map(|(x, y)| {
            let (x0, y0, x1, y1) = (
                x as usize,
                y as usize,
                (x + patch) as usize,
                (y + patch) as usize,
            );
            let inside = sums[y1 * stride + x1] + sums[y0 * stride + x0]
                - sums[y0 * stride + x1]
                - sums[y1 * stride + x0];
            inside == patch * patch
        })
        .collect();

    let appearance = appearance::appearance_space(exemplar, APPEARANCE_DIMENSIONS);
    let quilt = quilting::quilt(
        &appearance,
        &brightness,
        &allowed_origins,
        options,
        patch,
        overlap,
        progress,
        &|| cancel.is_cancelled(),
        breadth,
        audit,
    )?;
    let shift = border::quietest_border(&brightness, &quilt.source, quilt.width, quilt.height);
    let source = border::shift_source(&quilt.source, quilt.width, quilt.height, shift);
    Ok(SynthesisPlan {
        width: quilt.width,
        height: quilt.height,
        source,
        patch,
        overlap,
    })
}

/// The map repeated `across` x `down` times: to look at a tileable map's seams.
pub fn tile_map(map: &ShadingMap, across: u32, down: u32) -> ShadingMap {
    ShadingMap {
        slices: map
            .slices
            .iter()
            .map(|slice| slice.repeated(across, down))
            .collect(),
        metadata: map.metadata.clone(),
    }
}

/// Each lit slice's luminance per texel, of every sector (their black slice 0 left out): what
/// the slices' average radiances are made of, and what the synthesis keeps balanced. Balancing
/// only the sectors' mean of each slice is faster, but lets one sector drift while the others
/// make up for it (`tests/it/sectors/tiling.rs` measures each sector), so every sector is
/// balanced.
fn lit_brightness(maps: &[ShadingMap]) -> Vec<Vec<f32>> {
    maps.iter()
        .flat_map(|map| map.slices[1..].iter())
        .map(|slice| {
            slice
                .pixels
                .iter()
                .map(|p| p.dot(crate::linear_image::LUMINANCE_WEIGHTS))
                .collect()
        })
        .collect()
}
