//! Procedural samples: the ground-truth materials ([`crate::ground_truth`]) "photographed" as
//! the paper captures a material, so the bundled sample needs no outside data and its truth is
//! known.

use std::path::{Path, PathBuf};

use crate::capture::description::{CaptureDescription, DescribedImage};
use crate::capture::LightDirection;
use crate::color::encode_srgb_u8;
use crate::error::{Error, Result};
pub use crate::ground_truth::photograph::arc_elevations_deg as capture_elevations_deg;
use crate::ground_truth::photograph::{dome_lights, photograph};
pub use crate::ground_truth::SampleKind;
use crate::io::atomic::{
    holds_only, is_numbered_name, replace_folder_atomically, write_bytes_atomically,
};
use crate::io::png_image::write_png_rgb8;

/// Whether every entry of `folder` is a file a generated sample holds (`light_NN.png`,
/// `capture.json`): a folder [`write_sample_capture`] may replace. A real capture, with its
/// photographs, is never one.
fn holds_only_a_generated_sample(folder: &Path) -> std::result::Result<(), String> {
    holds_only(folder, |name| {
        name == "capture.json" || is_numbered_name(name, "light_", ".png")
    })
}

/// Where a generated capture's lights are.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum SampleLighting {
    /// One arc at azimuth 0, ten elevations from 10 to 90 degrees: the paper's capture.
    #[default]
    Arc,
    /// The arc and a dome around it: six rings of twelve lights, 10 to 80 degrees, every other
    /// ring turned by half a step, as RTI domes place their lamps.
    Dome,
}

impl SampleLighting {
    /// The lights, the arc's first (by elevation).
    pub fn lights(self) -> Vec<LightDirection> {
        let arc = capture_elevations_deg()
            .into_iter()
            .map(|elevation_deg| LightDirection {
                elevation_deg,
                azimuth_deg: 0.0,
            });
        match self {
            SampleLighting::Arc => arc.collect(),
            SampleLighting::Dome => arc.chain(dome_lights(6, 12)).collect(),
        }
    }
}

/// Writes a capture of the sample into `folder`, as a whole or not at all: 8-bit sRGB PNGs and
/// `capture.json`. Returns the files' paths.
pub fn write_sample_capture(
    kind: SampleKind,
    size: u32,
    lighting: SampleLighting,
    folder: &Path,
) -> Result<Vec<PathBuf>> {
    if !(8..=4096).contains(&size) {
        return Err(Error::parameter("sample size", size, "8 to 4096 texels"));
    }
    let names = replace_folder_atomically(
        folder,
        (&holds_only_a_generated_sample, "a generated sample"),
        |temporary| fill_sample_capture(kind, size, lighting, temporary),
    )?;
    Ok(names.iter().map(|name| folder.join(name)).collect())
}

/// Writes the sample's files into `folder`; returns their names.
fn fill_sample_capture(
    kind: SampleKind,
    size: u32,
    lighting: SampleLighting,
    folder: &Path,
) -> Result<Vec<PathBuf>> {
    let material = kind.material(size);
    // A white Lambertian texel under normal light would read 0.9: bright, rarely clipped.
    let intensity = 0.9 * std::f32::consts::PI;
    let mut images = Vec::new();
    let mut written = Vec::new();
    for (index, light) in lighting.lights().into_iter().enumerate() {
        let photo = photograph(&material, light, intensity);
        let bytes: Vec<u8> = photo
            .pixels
            .iter()
            .flat_map(|p| p.to_array().map(encode_srgb_u8))
            .collect();
        let file = PathBuf::from(format!("light_{index:02}.png"));
        write_png_rgb8(&folder.join(&file), size, size, &bytes)?;
        written.push(file.clone());
        images.push(DescribedImage {
            file,
            elevation_deg: light.elevation_deg,
            azimuth_deg: light.azimuth_deg,
        });
    }
    let description = CaptureDescription {
        material: format!("procedural {} (shadingmap generate)", kind.name()),
        linear: false,
        images,
    };
    let json = serde_json::to_string_pretty(&description).expect("plain data serializes");
    write_bytes_atomically(&folder.join("capture.json"), json.as_bytes())?;
    written.push("capture.json".into());
    Ok(written)
}

/// The bundled sample capture (`assets/captures/weave`), found from the repository the binary
/// was built in, or else from the working directory; where neither holds it (a binary from
/// `cargo install`, its source tree gone), the same capture generated once into the user's
/// cache folder (`$XDG_CACHE_HOME/shadingmap/weave`, else `~/.cache/...`): it is this module's
/// weave at 512, byte for byte the bundled one.
pub fn bundled_sample() -> std::path::PathBuf {
    let in_repository =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("assets/captures/weave");
    let in_working_folder = PathBuf::from("assets/captures/weave");
    for folder in [in_repository, in_working_folder] {
        if folder.join("capture.json").is_file() {
            return folder;
        }
    }
    cached_sample(&cache_folder())
}

/// The bundled sample as made in `cache` (`CACHE/shadingmap/weave`), made there if it is not.
fn cached_sample(cache: &Path) -> PathBuf {
    let cached = cache.join("shadingmap").join("weave");
    if !cached.join("capture.json").is_file() {
        // A failure here (a read-only home) shows later, where the sample is read, with why.
        let _ = std::fs::create_dir_all(cached.parent().unwrap_or(&cached));
        let _ = write_sample_capture(SampleKind::Weave, 512, SampleLighting::Arc, &cached);
    }
    cached
}

/// Where a user's programs keep what they can make again (XDG's cache folder).
fn cache_folder() -> PathBuf {
    let absolute = |value: Option<std::ffi::OsString>| {
        value.map(PathBuf::from).filter(|path| path.is_absolute())
    };
    absolute(std::env::var_os("XDG_CACHE_HOME"))
        .or_else(|| absolute(std::env::var_os("HOME")).map(|home| home.join(".cache")))
        .unwrap_or_else(std::env::temp_dir)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn without_the_repository_the_sample_is_made_byte_for_byte_as_bundled() {
        let cache = tempfile::tempdir().unwrap();
        let made = cached_sample(cache.path());
        let bundled = Path::new(env!("CARGO_MANIFEST_DIR")).join("assets/captures/weave");
        let mut names: Vec<_> = std::fs::read_dir(&bundled)
            .unwrap()
            .map(|entry| entry.unwrap().file_name())
            .collect();
        names.sort();
        assert_eq!(names.len(), 11);
        for name in names {
            assert_eq!(
                std::fs::read(made.join(&name)).unwrap(),
                std::fs::read(bundled.join(&name)).unwrap(),
                "{name:?}"
            );
        }
    }
}
