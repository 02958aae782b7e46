//! A material as renderers read it: K >= 1 sectors of light azimuth (one is the paper's map,
//! section 3), each a full shading map or a compressed one (section 5). The two are independent
//! axes: every stage takes a material of any number of sectors, full or compressed.

use std::path::Path;

use glam::{Vec2, Vec3};

use crate::compress::file::{is_compressed_map, read_compressed_map};
use crate::compress::CompressedMap;
use crate::error::Result;
use crate::shading_map::{read_shading_map, AzimuthSectors, ShadingSource};

/// Sectors of full maps or of compressed ones.
#[derive(Debug, Clone)]
pub enum Material {
    Full(AzimuthSectors),
    Compressed(AzimuthSectors<CompressedMap>),
}

/// Reads a shading map or a compressed map, of one sector or several, whichever the file holds.
pub fn read_material(path: &Path) -> Result<Material> {
    if is_compressed_map(path) {
        Ok(Material::Compressed(read_compressed_map(path)?))
    } else {
        Ok(Material::Full(read_shading_map(path)?))
    }
}

impl Material {
    fn source(&self) -> &dyn ShadingSource {
        match self {
            Material::Full(sectors) => sectors,
            Material::Compressed(sectors) => sectors,
        }
    }

    /// Width and height in texels.
    pub fn size(&self) -> (u32, u32) {
        match self {
            Material::Full(sectors) => sectors.size(),
            Material::Compressed(sectors) => sectors.size(),
        }
    }

    /// Sectors of light azimuth (1: the paper's one map).
    pub fn sector_count(&self) -> usize {
        match self {
            Material::Full(sectors) => sectors.count(),
            Material::Compressed(sectors) => sectors.count(),
        }
    }

    /// The full maps, where the material is not compressed.
    pub fn full(&self) -> Option<&AzimuthSectors> {
        match self {
            Material::Full(sectors) => Some(sectors),
            Material::Compressed(_) => None,
        }
    }

    /// The compressed maps, where the material is compressed.
    pub fn compressed(&self) -> Option<&AzimuthSectors<CompressedMap>> {
        match self {
            Material::Full(_) => None,
            Material::Compressed(sectors) => Some(sectors),
        }
    }
}

impl ShadingSource for Material {
    fn slice_count(&self) -> usize {
        self.source().slice_count()
    }
    fn a_max(&self) -> f32 {
        self.source().a_max()
    }
    fn rho(&self) -> f32 {
        self.source().rho()
    }
    fn capture_brdf(&self) -> Option<crate::brdf::CaptureBrdf> {
        self.source().capture_brdf()
    }
    fn sample_layer(&self, uv: Vec2, layer: f32) -> Vec3 {
        self.source().sample_layer(uv, layer)
    }
    fn sample_layer_toward(&self, uv: Vec2, layer: f32, azimuth_deg: f32) -> Vec3 {
        self.source().sample_layer_toward(uv, layer, azimuth_deg)
    }
    fn reads_azimuth(&self) -> bool {
        self.source().reads_azimuth()
    }
}
