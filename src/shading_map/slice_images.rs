//! PNG pictures of the slices, for looking at: linear radiance times an exposure, sRGB-encoded.

use std::path::{Path, PathBuf};

use rayon::prelude::*;

use super::map::ShadingMap;
use super::sectors::AsSectors;
use crate::color::encode_srgb_u8;
use crate::error::{Error, Result};
use crate::io::atomic::{holds_only, is_numbered_name};
use crate::io::png_image::write_png_rgb8;

/// Writes `slice_00.png` ... of a material into `folder` (created if needed), in parallel: a
/// lone map's (one sector's) slices in `folder` itself, several sectors' in `sector_00/`,
/// `sector_01/` ...; returns the paths written.
/// `exposure` multiplies radiance before encoding: 1 shows an LDR capture as it was shot.
pub fn write_slice_pngs(
    material: &impl AsSectors<ShadingMap>,
    folder: &Path,
    exposure: f32,
) -> Result<Vec<PathBuf>> {
    match material.sector_maps() {
        [map] => write_map_slice_pngs(map, folder, exposure),
        maps => {
            let mut written = Vec::new();
            for (sector, map) in maps.iter().enumerate() {
                let sector_folder = folder.join(format!("sector_{sector:02}"));
                written.extend(write_map_slice_pngs(map, &sector_folder, exposure)?);
            }
            Ok(written)
        }
    }
}

/// One map's slices into `folder`.
fn write_map_slice_pngs(map: &ShadingMap, folder: &Path, exposure: f32) -> Result<Vec<PathBuf>> {
    std::fs::create_dir_all(folder).map_err(|e| Error::Write {
        path: folder.to_path_buf(),
        message: e.to_string(),
    })?;
    map.slices
        .par_iter()
        .enumerate()
        .map(|(index, slice)| {
            let path = folder.join(format!("slice_{index:02}.png"));
            let bytes: Vec<u8> = slice
                .pixels
                .iter()
                .flat_map(|p| (*p * exposure).to_array().map(encode_srgb_u8))
                .collect();
            write_png_rgb8(&path, slice.width, slice.height, &bytes)?;
            Ok(path)
        })
        .collect()
}

/// Whether every entry of `folder` is a slice PNG, or a sector's folder of them, as
/// [`write_slice_pngs`] names them: a folder of earlier slices, which a new set may replace.
pub fn holds_only_slice_pngs(folder: &Path) -> std::result::Result<(), String> {
    let slice_png = |name: &str| is_numbered_name(name, "slice_", ".png");
    holds_only(folder, |name| {
        slice_png(name) || is_numbered_name(name, "sector_", "") && folder.join(name).is_dir()
    })?;
    for sector in std::fs::read_dir(folder).into_iter().flatten().flatten() {
        if sector.path().is_dir() {
            holds_only(&sector.path(), slice_png)
                .map_err(|why| format!("{why} in {}", sector.file_name().to_string_lossy()))?;
        }
    }
    Ok(())
}
