//! Beyond the paper: shading maps that know where the light comes from. The paper's map depends
//! on the light only through r, so the mesostructure's shadows always fall as they fell along
//! the captured arc (section 7 names this limit). A dome holds the rest: K maps, one per sector
//! of light azimuth, each linearized by Eq. 1 from the images in its sector to the same slice
//! targets r_i = i * a_max / (N - 1) (a_max the whole capture's), so that two neighbouring
//! sectors blend as two slices do.

use glam::{Vec2, Vec3};

use super::linearize::linearize_to;
use super::ShadingMap;
use crate::capture::CapturedImage;
use crate::error::{Error, Result};
use crate::lookup::{lookup, AboveMax};

/// The most sectors a capture may be split into.
pub const MAX_SECTORS: usize = 64;

/// A sector takes at least this many images, the nearest by azimuth where fewer lie in it: a
/// hand-held capture leaves gaps, and Eq. 1 needs images to interpolate between.
pub const MIN_IMAGES_PER_SECTOR: usize = 3;

/// K shading maps of one size and slice count, the `k`-th made from the lights around azimuth
/// `first_deg + k * 360 / K`.
#[derive(Debug, Clone)]
pub struct AzimuthSectors {
    pub centres_deg: Vec<f32>,
    pub maps: Vec<ShadingMap>,
}

/// The signed difference `to - from` in degrees, in [-180, 180).
pub fn azimuth_difference(from_deg: f32, to_deg: f32) -> f32 {
    (to_deg - from_deg + 180.0).rem_euclid(360.0) - 180.0
}

/// The images of sector `centre_deg` (of width `width_deg`): those whose light lies in it, or,
/// where fewer than [`MIN_IMAGES_PER_SECTOR`] do, that many nearest by azimuth (with any that
/// tie with the last).
fn sector_members(images: &[&CapturedImage], centre_deg: f32, width_deg: f32) -> Vec<usize> {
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

/// Linearizes `images` (lit from above the horizon, of one size) into `count` sectors of
/// light azimuth, the first centred on `first_deg`, each with `slice_count` slices to the
/// whole capture's targets. One sector is the map of every image.
pub fn linearize_sectors(
    images: &[&CapturedImage],
    slice_count: usize,
    count: usize,
    first_deg: f32,
) -> Result<AzimuthSectors> {
    if !(1..=MAX_SECTORS).contains(&count) {
        return Err(Error::parameter(
            "azimuth sectors",
            count,
            format!("1 to {MAX_SECTORS}"),
        ));
    }
    if !first_deg.is_finite() {
        return Err(Error::parameter(
            "first sector's azimuth",
            first_deg,
            "a finite angle in degrees",
        ));
    }
    let a_max = images
        .iter()
        .map(|image| image.image.average_radiance())
        .fold(0.0, f64::max);
    let width_deg = 360.0 / count as f32;
    let centres_deg: Vec<f32> = (0..count)
        .map(|sector| (first_deg + sector as f32 * width_deg).rem_euclid(360.0))
        .collect();
    let maps = centres_deg
        .iter()
        .map(|&centre| {
            let members: Vec<&CapturedImage> = sector_members(images, centre, width_deg)
                .into_iter()
                .map(|index| images[index])
                .collect();
            linearize_to(&members, slice_count, Some(a_max)).map(|linearization| linearization.map)
        })
        .collect::<Result<_>>()?;
    Ok(AzimuthSectors { centres_deg, maps })
}

impl AzimuthSectors {
    /// The two sectors whose centres bracket `azimuth_deg` and the weight of the second.
    pub fn bracket(&self, azimuth_deg: f32) -> (usize, usize, f32) {
        let count = self.centres_deg.len();
        if count == 1 || !azimuth_deg.is_finite() {
            return (0, 0, 0.0);
        }
        let width = 360.0 / count as f32;
        let position =
            azimuth_difference(self.centres_deg[0], azimuth_deg).rem_euclid(360.0) / width;
        let lower = (position.floor() as usize).min(count - 1);
        let weight = (position - lower as f32).clamp(0.0, 1.0);
        (lower, (lower + 1) % count, weight)
    }

    /// The lookup S(s, t, r) with the light at `azimuth_deg` (in the map's frame): the two
    /// sectors around it, each read at r as the paper reads its one map, blended.
    pub fn lookup(&self, uv: Vec2, r: f32, azimuth_deg: f32, above: AboveMax) -> Vec3 {
        let (lower, upper, weight) = self.bracket(azimuth_deg);
        let below = lookup(&self.maps[lower], uv, r, above);
        if weight <= 0.0 || lower == upper {
            return below;
        }
        below.lerp(lookup(&self.maps[upper], uv, r, above), weight)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::capture::LightDirection;
    use crate::linear_image::LinearImage;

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
        let sectors = AzimuthSectors {
            centres_deg: vec![10.0, 100.0, 190.0, 280.0],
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
        let sectors = linearize_sectors(&references, 5, 2, 0.0).unwrap();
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
        let uv = Vec2::new(0.25, 0.5);
        let r = 0.3;
        let front = sectors.lookup(uv, r, 0.0, AboveMax::Scale);
        let back = sectors.lookup(uv, r, 180.0, AboveMax::Scale);
        let side = sectors.lookup(uv, r, 90.0, AboveMax::Scale);
        assert!((side - (front + back) / 2.0).abs().max_element() < 1e-6);
        let one = linearize_sectors(&references, 5, 1, 0.0).unwrap();
        assert_eq!(one.maps[0].metadata.source_radiances.len(), images.len());
        assert!(linearize_sectors(&references, 5, 0, 0.0).is_err());
        assert!(linearize_sectors(&references, 5, 2, f32::NAN).is_err());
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
