//! A material as renderers read it: a full shading map, a compressed one, or maps per sector of
//! light azimuth, from one file.

use std::path::Path;

use glam::{Vec2, Vec3};

use crate::compress::file::{is_compressed_map, read_compressed_sectors};
use crate::compress::CompressedMap;
use crate::error::Result;
use crate::shading_map::{read_azimuth_sectors, AzimuthSectors, ShadingMap, ShadingSource};

/// Any kind of map.
#[derive(Debug, Clone)]
pub enum Material {
    Full(ShadingMap),
    Compressed(CompressedMap),
    /// Two or more sectors of light azimuth (one sector is a `Full` map).
    Sectors(AzimuthSectors),
    /// Two or more compressed sectors (one is a `Compressed` map).
    CompressedSectors(AzimuthSectors<CompressedMap>),
}

/// Reads a shading map, a compressed map or a map per sector of light azimuth, whichever the
/// file holds.
pub fn read_material(path: &Path) -> Result<Material> {
    if is_compressed_map(path) {
        let sectors = read_compressed_sectors(path)?;
        return Ok(if sectors.count() == 1 {
            Material::Compressed(sectors.into_maps().1.remove(0))
        } else {
            Material::CompressedSectors(sectors)
        });
    }
    let sectors = read_azimuth_sectors(path)?;
    if sectors.count() == 1 {
        Ok(Material::Full(sectors.into_maps().1.remove(0)))
    } else {
        Ok(Material::Sectors(sectors))
    }
}

impl Material {
    fn source(&self) -> &dyn ShadingSource {
        match self {
            Material::Full(map) => map,
            Material::Compressed(map) => map,
            Material::Sectors(sectors) => sectors,
            Material::CompressedSectors(sectors) => sectors,
        }
    }

    /// Width and height in texels.
    pub fn size(&self) -> (u32, u32) {
        match self {
            Material::Full(map) => (map.width(), map.height()),
            Material::Compressed(map) => (map.metadata.width, map.metadata.height),
            Material::Sectors(sectors) => (sectors.maps()[0].width(), sectors.maps()[0].height()),
            Material::CompressedSectors(sectors) => {
                let metadata = &sectors.maps()[0].metadata;
                (metadata.width, metadata.height)
            }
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
