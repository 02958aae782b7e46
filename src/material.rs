//! A material as renderers read it: a full shading map or a compressed one, from one file.

use std::path::Path;

use glam::{Vec2, Vec3};

use crate::compress::file::{is_compressed_map, read_compressed_map};
use crate::compress::CompressedMap;
use crate::error::Result;
use crate::shading_map::{read_shading_map, ShadingMap, ShadingSource};

/// Either kind of map.
#[derive(Debug, Clone)]
pub enum Material {
    Full(ShadingMap),
    Compressed(CompressedMap),
}

/// Reads a shading map or a compressed map, whichever the file holds.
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
            Material::Full(map) => map,
            Material::Compressed(map) => map,
        }
    }

    /// Width and height in texels.
    pub fn size(&self) -> (u32, u32) {
        match self {
            Material::Full(map) => (map.width(), map.height()),
            Material::Compressed(map) => (map.metadata.width, map.metadata.height),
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
}
