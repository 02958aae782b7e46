//! Beyond the paper: shading maps that know where the light comes from. The paper's map depends
//! on the light only through r, so the mesostructure's shadows always fall as they fell along
//! the captured arc (section 7 names this limit). A dome holds the rest: K maps, one per sector
//! of light azimuth, each linearized by Eq. 1 from the images in its sector to the same slice
//! targets r_i = i * a_max / (N - 1) (a_max the whole capture's), so that two neighbouring
//! sectors blend as two slices do.

use glam::{Vec2, Vec3};

use super::linearize::{default_rho, linearize_to};
use super::sector_fit::{fit_sectors, SectorFit};
use super::{ShadingMap, ShadingMapMetadata, ShadingSource};
use crate::capture::CapturedImage;
use crate::error::{Error, Result};

/// The most sectors a capture may be split into.
pub const MAX_SECTORS: usize = 64;

/// A sector takes at least this many images, the nearest by azimuth where fewer lie in it: a
/// hand-held capture leaves gaps, and Eq. 1 needs images to interpolate between.
pub const MIN_IMAGES_PER_SECTOR: usize = 3;

/// K shading maps of one size, slice count and metadata (one a_max, one rho, the whole
/// capture's sources), the `k`-th made from the lights around azimuth `first + k * 360 / K`.
/// Azimuths are the capture's: counter-clockwise from the image's +x (the map's +u) toward its
/// top (the map's -v), which is the tangent frame's x toward y in the renderers.
/// The maps may be full shading maps or compressed ones (`AzimuthSectors<CompressedMap>`).
#[derive(Debug, Clone, PartialEq)]
pub struct AzimuthSectors<M = ShadingMap> {
    centres_deg: Vec<f32>,
    maps: Vec<M>,
}

/// What one sector's map must share with the others so that two blend as two slices do.
pub trait SectorMap: ShadingSource {
    /// Width and height in texels.
    fn size(&self) -> (u32, u32);
    /// Whether `other` has the same slice targets, shade factor and (for a full map) sources.
    fn agrees_with(&self, other: &Self) -> bool;
}

impl SectorMap for ShadingMap {
    fn size(&self) -> (u32, u32) {
        (self.width(), self.height())
    }

    fn agrees_with(&self, other: &Self) -> bool {
        self.metadata == other.metadata
    }
}

/// Maps of type `M` seen as sectors of light azimuth: a lone map is the paper's material of one
/// sector, so every stage takes either without a copy.
pub trait AsSectors<M> {
    /// The maps, sector by sector.
    fn sector_maps(&self) -> &[M];
    /// The sectors' centres in degrees (a lone map's: 0).
    fn sector_centres_deg(&self) -> &[f32];

    /// The centres a file records: none for one sector, whose file is the paper's one map
    /// (the shading map's file and the compressed one's alike).
    fn recorded_centres_deg(&self) -> Vec<f32> {
        match self.sector_maps() {
            [_] => Vec::new(),
            _ => self.sector_centres_deg().to_vec(),
        }
    }
}

impl<M: SectorMap> AsSectors<M> for M {
    fn sector_maps(&self) -> &[M] {
        std::slice::from_ref(self)
    }
    fn sector_centres_deg(&self) -> &[f32] {
        &[0.0]
    }
}

impl<M: SectorMap> AsSectors<M> for AzimuthSectors<M> {
    fn sector_maps(&self) -> &[M] {
        &self.maps
    }
    fn sector_centres_deg(&self) -> &[f32] {
        &self.centres_deg
    }
}

/// The signed difference `to - from` in degrees, in [-180, 180).
pub fn azimuth_difference(from_deg: f32, to_deg: f32) -> f32 {
    (to_deg - from_deg + 180.0).rem_euclid(360.0) - 180.0
}

/// The images of sector `centre_deg` (of width `width_deg`): those whose light lies in it, or,
/// where fewer than [`MIN_IMAGES_PER_SECTOR`] do, that many nearest by azimuth (with any that
/// tie with the last).
pub fn sector_members(images: &[&CapturedImage], centre_deg: f32, width_deg: f32) -> Vec<usize> {
    let distance =
        |index: usize| azimuth_difference(centre_deg, images[index].light.azimuth_deg).abs();
    let inside: Vec<usize> = (0..images.len())
        .filter(|&index| distance(index) <= width_deg / 2.0)
        .collect();
    if inside.len() >= MIN_IMAGES_PER_SECTOR.min(images.len()) {
        return inside;
    }
    // The nearest, and every image as near as the last of them: along one arc every light
    // ties, and the sector takes the whole arc rather than its first few images.
    let mut distances: Vec<f32> = (0..images.len()).map(distance).collect();
    distances.sort_by(f32::total_cmp);
    let reach = distances[MIN_IMAGES_PER_SECTOR.min(images.len()) - 1] + 1e-3;
    (0..images.len())
        .filter(|&index| distance(index) <= reach)
        .collect()
}

/// Checks sector counts asked for (an evaluation's list): each 1 to [`MAX_SECTORS`].
pub fn check_sector_counts(counts: &[usize]) -> Result<()> {
    match counts
        .iter()
        .find(|&&count| !(1..=MAX_SECTORS).contains(&count))
    {
        Some(&count) => Err(Error::parameter(
            "azimuth sectors",
            count,
            format!("1 to {MAX_SECTORS} sectors"),
        )),
        None => Ok(()),
    }
}

/// Linearizes `images` (lit from above the horizon, of one size) into `count` sectors of
/// light azimuth, the first centred on `first_deg`, each with `slice_count` slices to the
/// whole capture's targets, made as `fit` says. One sector is the paper's map of every image,
/// whatever the fit.
pub fn linearize_sectors(
    images: &[&CapturedImage],
    slice_count: usize,
    count: usize,
    first_deg: f32,
    fit: SectorFit,
) -> Result<AzimuthSectors> {
    check_sector_counts(&[count])?;
    if !first_deg.is_finite() {
        return Err(Error::parameter(
            "first sector's azimuth",
            first_deg,
            "a finite angle in degrees",
        ));
    }
    match fit {
        SectorFit::LeastSquares if count > 1 => fit_sectors(images, slice_count, count, first_deg),
        _ => linearize_each_sector(images, slice_count, count, first_deg),
    }
}

/// Eq. 1 within each sector, from the images of [`sector_members`].
fn linearize_each_sector(
    images: &[&CapturedImage],
    slice_count: usize,
    count: usize,
    first_deg: f32,
) -> Result<AzimuthSectors> {
    let radiances: Vec<f64> = images
        .iter()
        .map(|image| image.image.average_radiance())
        .collect();
    let a_max = radiances.iter().cloned().fold(0.0, f64::max);
    let width_deg = 360.0 / count as f32;
    let centres_deg = evenly_spaced_centres(first_deg, count);
    let mut maps: Vec<ShadingMap> = centres_deg
        .iter()
        .map(|&centre| {
            let members: Vec<&CapturedImage> = sector_members(images, centre, width_deg)
                .into_iter()
                .map(|index| images[index])
                .collect();
            linearize_to(&members, slice_count, Some(a_max)).map(|linearization| linearization.map)
        })
        .collect::<Result<_>>()?;
    // One metadata for all: the targets already agree; rho and the sources are the capture's.
    let metadata = dome_metadata(images, radiances, a_max, slice_count);
    for map in &mut maps {
        map.metadata = metadata.clone();
    }
    AzimuthSectors::new(centres_deg, maps)
}

/// The metadata every sector of a dome shares, however the sectors are made: the slice
/// targets of `a_max` (the brightest of `radiances`, the images' averages), and rho and the
/// sources of the whole capture, so that each sector shades as brightly as the dome's one
/// map would.
pub(super) fn dome_metadata(
    images: &[&CapturedImage],
    radiances: Vec<f64>,
    a_max: f64,
    slice_count: usize,
) -> ShadingMapMetadata {
    let brightest = (0..images.len())
        .max_by(|&a, &b| radiances[a].total_cmp(&radiances[b]).then(b.cmp(&a)))
        .expect("an empty capture is refused before its sectors are made");
    ShadingMapMetadata {
        a_max,
        slice_radiances: (0..slice_count)
            .map(|slice| slice as f64 * a_max / (slice_count - 1) as f64)
            .collect(),
        source_elevations_deg: images.iter().map(|i| i.light.elevation_deg).collect(),

        source_azimuths_deg: images.iter().map(|i| i.light.azimuth_deg).collect(),
        source_radiances: radiances,
        rho: default_rho(a_max, images[brightest].light.elevation_deg),
    }
}

/// Of evenly spaced `centres_deg`, the two that bracket `azimuth_deg` and the weight of the
/// second: how every renderer blends two sectors.
pub fn bracket_azimuth(centres_deg: &[f32], azimuth_deg: f32) -> (usize, usize, f32) {
    let count = centres_deg.len();
    if count <= 1 || !azimuth_deg.is_finite() {
        return (0, 0, 0.0);
    }
    let width = 360.0 / count as f32;
    let position = azimuth_difference(centres_deg[0], azimuth_deg).rem_euclid(360.0) / width;
    let lower = (position.floor() as usize).min(count - 1);
    let weight = (position - lower as f32).clamp(0.0, 1.0);
    (lower, (lower + 1) % count, weight)
}

/// `count` centres 360 / count apart, the first at `first_deg`, in [0, 360).
pub fn evenly_spaced_centres(first_deg: f32, count: usize) -> Vec<f32> {
    let width_deg = 360.0 / count as f32;
    (0..count)
        .map(|sector| (first_deg + sector as f32 * width_deg).rem_euclid(360.0))
        .collect()
}

impl<M: SectorMap> AzimuthSectors<M> {
    /// Sectors from their maps, checked: 1 to [`MAX_SECTORS`] evenly spaced finite centres, one
    /// map each, all of one size, slice count and metadata (what blending two of them needs).
    pub fn new(centres_deg: Vec<f32>, maps: Vec<M>) -> Result<Self> {
        let count = centres_deg.len();
        if !(1..=MAX_SECTORS).contains(&count) || maps.len() != count {
            return Err(Error::parameter(
                "azimuth sectors",
                format!("{count} centres and {} maps", maps.len()),
                format!("1 to {MAX_SECTORS} sectors, one map each"),
            ));
        }
        let expected = evenly_spaced_centres(centres_deg[0], count);
        let spaced = centres_deg.iter().zip(&expected).all(|(&centre, &wanted)| {
            centre.is_finite() && azimuth_difference(centre, wanted).abs() < 1e-2
        });
        if !spaced {
            return Err(Error::parameter(
                "azimuth sector centres",
                format!("{centres_deg:?}"),
                format!("{count} finite angles 360/{count} degrees apart, rising"),
            ));
        }
        let first = &maps[0];
        for (sector, map) in maps.iter().enumerate().skip(1) {
            let same_shape = (map.size(), map.slice_count()) == (first.size(), first.slice_count());
            if !same_shape || !map.agrees_with(first) {
                let ((width, height), (first_width, first_height)) = (map.size(), first.size());
                return Err(Error::parameter(
                    "azimuth sector",
                    format!(
                        "sector {sector}: {width}x{height} texels, {} slices",
                        map.slice_count()
                    ),
                    format!(
                        "sector 0's {first_width}x{first_height} texels, {} slices and metadata",
                        first.slice_count()
                    ),
                ));
            }
        }
        Ok(Self { centres_deg, maps })
    }

    /// Sectors as a file records them: no centres for a file of one map.
    pub fn from_file(centres_deg: Vec<f32>, mut maps: Vec<M>) -> Result<Self> {
        if centres_deg.is_empty() && maps.len() == 1 {
            return Ok(Self::one(maps.remove(0)));
        }
        Self::new(centres_deg, maps)
    }

    /// The paper's map: one sector, which every light azimuth reads.
    pub fn one(map: M) -> Self {
        Self {
            centres_deg: vec![0.0],
            maps: vec![map],
        }
    }

    /// Each sector's map made by `make`, at the same centres (tiling, storage, compression).
    pub fn map_each<N: SectorMap>(
        &self,
        make: impl FnMut(&M) -> Result<N>,
    ) -> Result<AzimuthSectors<N>> {
        let maps = self.maps.iter().map(make).collect::<Result<Vec<_>>>()?;
        self.with_maps(maps)
    }

    /// The one map of a material of one sector. This is where a feature that cannot serve
    /// several sectors refuses them: `feature` says which, and the refusal says why.
    pub fn into_one(self, feature: &'static str) -> Result<M> {
        if self.maps.len() != 1 {
            return Err(Error::parameter(
                feature,
                format!("{} azimuth sectors", self.maps.len()),
                "a material of one sector (the paper's one map): rebuild without \
                 --azimuth-sectors (Azimuth sectors 1 in the editor)",
            ));
        }
        Ok(self.maps.into_iter().next().expect("one map"))
    }

    /// The first sector's map, the paper's one map where there is one sector: what the
    /// records describe (size, slice count, a_max and rho are every sector's).
    pub fn first(&self) -> &M {
        &self.maps[0]
    }

    /// Width and height in texels, every sector's.
    pub fn size(&self) -> (u32, u32) {
        self.maps[0].size()
    }

    pub fn centres_deg(&self) -> &[f32] {
        &self.centres_deg
    }

    pub fn maps(&self) -> &[M] {
        &self.maps
    }

    pub fn count(&self) -> usize {
        self.maps.len()
    }

    /// The maps, sector by sector, to change each alike (tiling, precision); see
    /// [`Self::with_maps`].
    pub fn into_maps(self) -> (Vec<f32>, Vec<M>) {
        (self.centres_deg, self.maps)
    }

    /// The same centres with new maps (each sector's map transformed alike, perhaps into
    /// another kind), checked again.
    pub fn with_maps<N: SectorMap>(&self, maps: Vec<N>) -> Result<AzimuthSectors<N>> {
        AzimuthSectors::new(self.centres_deg.clone(), maps)
    }

    /// The two sectors whose centres bracket `azimuth_deg` and the weight of the second.
    pub fn bracket(&self, azimuth_deg: f32) -> (usize, usize, f32) {
        bracket_azimuth(&self.centres_deg, azimuth_deg)
    }
}

impl<M: SectorMap> From<M> for AzimuthSectors<M> {
    /// The paper's map: one sector.
    fn from(map: M) -> Self {
        Self::one(map)
    }
}

impl<M: SectorMap> ShadingSource for AzimuthSectors<M> {
    fn slice_count(&self) -> usize {
        self.maps[0].slice_count()
    }

    fn a_max(&self) -> f32 {
        self.maps[0].a_max()
    }

    fn rho(&self) -> f32 {
        self.maps[0].rho()
    }

    /// Every sector is made from the same photographs: the first one's.
    fn capture_brdf(&self) -> Option<crate::brdf::CaptureBrdf> {
        self.maps[0].capture_brdf()
    }

    /// Without a light azimuth: the mean of the sectors, the map a light circling the
    /// surface would average to.
    fn sample_layer(&self, uv: Vec2, layer: f32) -> Vec3 {
        let sum: Vec3 = self
            .maps
            .iter()
            .map(|map| map.sample_layer(uv, layer))
            .sum();
        sum / self.maps.len() as f32
    }

    fn reads_azimuth(&self) -> bool {
        self.maps.len() > 1
    }

    /// The two sectors whose centres bracket the light, blended as two slices are.
    fn sample_layer_toward(&self, uv: Vec2, layer: f32, azimuth_deg: f32) -> Vec3 {
        let (lower, upper, weight) = self.bracket(azimuth_deg);
        let below = self.maps[lower].sample_layer(uv, layer);
        if weight <= 0.0 || lower == upper {
            return below;
        }
        below.lerp(self.maps[upper].sample_layer(uv, layer), weight)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::capture::LightDirection;
    use crate::linear_image::LinearImage;
    use crate::lookup::{lookup_toward, AboveMax};

    fn image(azimuth_deg: f32, elevation_deg: f32, value: f32) -> CapturedImage {
        CapturedImage {
            path: format!("{azimuth_deg}-{elevation_deg}.png").into(),
            light: LightDirection {
                elevation_deg,
                azimuth_deg,
            },
            image: LinearImage {
                width: 2,
                height: 1,
                pixels: vec![Vec3::splat(value), Vec3::splat(value * 0.5)],
            },
        }
    }

    #[test]
    fn the_bracket_wraps_around_the_circle() {
        let sectors: AzimuthSectors = AzimuthSectors {
            centres_deg: evenly_spaced_centres(10.0, 4),
            maps: Vec::new(),
        };
        assert_eq!(sectors.bracket(10.0), (0, 1, 0.0));
        assert_eq!(sectors.bracket(55.0), (0, 1, 0.5));
        let (lower, upper, weight) = sectors.bracket(-35.0);
        assert_eq!((lower, upper), (3, 0));
        assert!((weight - 0.5).abs() < 1e-5);
        assert_eq!(sectors.bracket(f32::NAN), (0, 0, 0.0));
    }

    /// Each sector reads its own lights, reaches the shared targets (a dim sector's top slices
    /// are its brightest image scaled), and a light between two centres blends them.
    #[test]
    fn sectors_share_the_targets_and_blend_between_centres() {
        let images = [
            image(0.0, 30.0, 0.2),
            image(0.0, 60.0, 0.4),
            image(0.0, 80.0, 0.5),
            image(180.0, 30.0, 0.1),
            image(180.0, 60.0, 0.2),
            image(180.0, 80.0, 0.25),
        ];
        let references: Vec<&CapturedImage> = images.iter().collect();
        for fit in SectorFit::ALL {
            let sectors = linearize_sectors(&references, 5, 2, 0.0, fit).unwrap();
            sectors_share_the_targets(&images, &sectors);
        }
        let sectors = linearize_sectors(&references, 5, 2, 0.0, SectorFit::PerSector).unwrap();
        let uv = Vec2::new(0.25, 0.5);
        let r = 0.3;
        let front = lookup_toward(&sectors, uv, r, 0.0, AboveMax::Scale);
        let back = lookup_toward(&sectors, uv, r, 180.0, AboveMax::Scale);
        let side = lookup_toward(&sectors, uv, r, 90.0, AboveMax::Scale);
        assert!((side - (front + back) / 2.0).abs().max_element() < 1e-6);
        let one = linearize_sectors(&references, 5, 1, 0.0, SectorFit::PerSector).unwrap();
        assert_eq!(one.maps[0].metadata.source_radiances.len(), images.len());
        assert!(linearize_sectors(&references, 5, 0, 0.0, SectorFit::PerSector).is_err());
        assert!(linearize_sectors(&references, 5, 2, f32::NAN, SectorFit::PerSector).is_err());
    }

    fn sectors_share_the_targets(images: &[CapturedImage], sectors: &AzimuthSectors) {
        assert_eq!(sectors.centres_deg, vec![0.0, 180.0]);
        let a_max = images[2].image.average_radiance();
        for map in &sectors.maps {
            assert_eq!(map.metadata.a_max, a_max);
            for (measured, target) in map
                .measured_slice_radiances()
                .iter()
                .zip(&map.metadata.slice_radiances)
            {
                assert!(
                    (measured - target).abs() < 1e-6,
                    "{measured} against {target}"
                );
            }
        }
    }

    #[test]
    fn a_sparse_sector_takes_the_nearest_lights() {
        let images = [
            image(0.0, 30.0, 0.2),
            image(10.0, 60.0, 0.4),
            image(20.0, 80.0, 0.5),
            image(200.0, 50.0, 0.3),
        ];
        let references: Vec<&CapturedImage> = images.iter().collect();
        assert_eq!(sector_members(&references, 180.0, 90.0), vec![1, 2, 3]);
        assert_eq!(sector_members(&references, 10.0, 90.0), vec![0, 1, 2]);
        // One arc: every light ties, and a sector across from it takes them all.
        let arc = [
            image(0.0, 20.0, 0.1),
            image(0.0, 40.0, 0.2),
            image(0.0, 60.0, 0.3),
        ];
        let mut arc: Vec<CapturedImage> = arc.to_vec();
        arc.push(image(0.0, 80.0, 0.35));
        let references: Vec<&CapturedImage> = arc.iter().collect();
        assert_eq!(sector_members(&references, 180.0, 45.0), vec![0, 1, 2, 3]);
    }
}
