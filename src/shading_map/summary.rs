//! What `shadingmap info` and the editor show of a shading map: its size, slices, a_max, rho,
//! each slice's target radiance r_i (Eq. 1) beside the one measured, and the source images.

use serde::Serialize;

use super::sectors::AsSectors;
use super::ShadingMap;

/// A shading map described, as text or as JSON.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MapSummary {
    pub width: u32,
    pub height: u32,
    pub slices: usize,
    pub a_max: f64,
    pub rho: f32,
    /// The targets r_i = i * a_max / (N - 1).
    pub slice_radiances: Vec<f64>,
    /// Each slice's average radiance as stored.
    pub measured_slice_radiances: Vec<f64>,
    pub source_elevations_deg: Vec<f32>,
    pub source_radiances: Vec<f64>,
    /// Maps per sector of light azimuth: the sectors' centres (empty for the paper's one map,
    /// whose `measured_slice_radiances` are its own; for sectors they are the sectors' mean).
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub azimuth_sectors_deg: Vec<f32>,
    /// Each sector's measured slice radiances (empty for one map).
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub sector_measured_slice_radiances: Vec<Vec<f64>>,
}

impl MapSummary {
    /// A material of full maps, of any number of sectors (a lone map is one).
    pub fn of(material: &impl AsSectors<ShadingMap>) -> Self {
        let maps = material.sector_maps();
        let map = &maps[0];
        let mut summary = Self {
            width: map.width(),
            height: map.height(),
            slices: map.slice_count(),
            a_max: map.metadata.a_max,
            rho: map.metadata.rho,
            slice_radiances: map.metadata.slice_radiances.clone(),
            measured_slice_radiances: map.measured_slice_radiances(),
            source_elevations_deg: map.metadata.source_elevations_deg.clone(),
            source_radiances: map.metadata.source_radiances.clone(),
            azimuth_sectors_deg: Vec::new(),
            sector_measured_slice_radiances: Vec::new(),
        };
        if maps.len() == 1 {
            return summary;
        }
        let per_sector: Vec<Vec<f64>> = maps
            .iter()
            .map(ShadingMap::measured_slice_radiances)
            .collect();
        summary.measured_slice_radiances = (0..summary.slices)
            .map(|slice| {
                per_sector
                    .iter()
                    .map(|radiances| radiances[slice])
                    .sum::<f64>()
                    / per_sector.len() as f64
            })
            .collect();
        summary.azimuth_sectors_deg = material.sector_centres_deg().to_vec();
        summary.sector_measured_slice_radiances = per_sector;
        summary
    }

    /// Several lines for a terminal: the size line, a table of slices, the source elevations.
    pub fn describe(&self) -> String {
        let mut text = format!(
            "{}x{} texels, {} slices, a_max {:.6}, rho {:.5}\nslice  target r_i   measured\n",
            self.width, self.height, self.slices, self.a_max, self.rho
        );
        for (index, (target, measured)) in self
            .slice_radiances
            .iter()
            .zip(&self.measured_slice_radiances)
            .enumerate()
        {
            text.push_str(&format!("{index:5}  {target:10.6}  {measured:10.6}\n"));
        }
        let elevations: Vec<String> = self
            .source_elevations_deg
            .iter()
            .map(|e| format!("{e:.1}"))
            .collect();
        text.push_str(&format!(
            "source elevations (deg): {}",
            elevations.join(", ")
        ));
        if !self.azimuth_sectors_deg.is_empty() {
            let centres: Vec<String> = self
                .azimuth_sectors_deg
                .iter()
                .map(|c| format!("{c:.1}"))
                .collect();
            text.push_str(&format!(
                "\n{} azimuth sectors centred at (deg): {}; measured is their mean",
                centres.len(),
                centres.join(", ")
            ));
        }
        text
    }
}
