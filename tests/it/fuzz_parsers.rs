//! Every parser of a file a user hands us, fuzzed: arbitrary bytes and mutations of a valid
//! file (bytes flipped, cut short, spliced). Whatever comes in, the reader returns a value or
//! an error, never a panic; and what it accepts is usable (finite, consistent).

use crate::common;

use std::path::Path;

use proptest::prelude::*;

use shadingmap::capture::description::read_capture_description;
use shadingmap::capture::light_file::parse_light_file;
use shadingmap::compress::{compress, read_compressed_map, write_compressed_map};
use shadingmap::compress::{CompressionModel, Precision};
use shadingmap::synth::SourceMask;
use shadingmap::{read_shading_map, write_shading_map, Project, SamplePrecision};

/// A valid file's bytes with mutations applied: (position, new byte) pairs, then a cut.
fn mutated(valid: &[u8], flips: &[(usize, u8)], keep: usize) -> Vec<u8> {
    let mut bytes = valid.to_vec();
    for &(position, byte) in flips {
        if !bytes.is_empty() {
            let index = position % bytes.len();
            bytes[index] = byte;
        }
    }
    bytes.truncate(keep.max(1).min(bytes.len()));
    bytes
}

/// Writes `bytes` as `name` in a fresh folder and hands the path to `read`.
fn with_file<T>(name: &str, bytes: &[u8], read: impl FnOnce(&Path) -> T) -> T {
    let folder = tempfile::tempdir().unwrap();
    let path = folder.path().join(name);
    std::fs::write(&path, bytes).unwrap();
    read(&path)
}

const LIGHT_FILE: &str = "3\nimage00.png 0.1 0.2 0.97\nimage01.png -0.5 0.5 0.707\n\
                          image02.png 0 0 1\n";
const CAPTURE_JSON: &str = "{\"material\": \"cloth\", \"images\": [{\"file\": \"a.png\", \
                            \"elevation_deg\": 30, \"azimuth_deg\": 10}, {\"file\": \"b.png\", \
                            \"elevation_deg\": 60}]}";
const MASK_JSON: &str = "[{\"points\": [[1, 1], [14, 2], [12, 13], [2, 11]], \"include\": true}, \
                         {\"points\": [[4, 4], [8, 4], [6, 9]], \"include\": false}]";

fn mutations() -> impl Strategy<Value = (Vec<(usize, u8)>, usize)> {
    (
        prop::collection::vec((any::<usize>(), any::<u8>()), 0..6),
        any::<usize>(),
    )
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 256, ..ProptestConfig::default() })]

    #[test]
    fn the_light_file_parser_never_panics(bytes in prop::collection::vec(any::<u8>(), 0..200),
                                          (flips, keep) in mutations()) {
        for input in [bytes.clone(), mutated(LIGHT_FILE.as_bytes(), &flips, keep)] {
            let text = String::from_utf8_lossy(&input);
            if let Ok(parsed) = parse_light_file(&text, Path::new("dirs.lp")) {
                for entry in parsed.entries {
                    prop_assert!(entry.light.elevation_deg.is_finite());
                    prop_assert!(entry.light.azimuth_deg.is_finite());
                }
            }
        }
    }

    #[test]
    fn the_capture_description_parser_never_panics(
        bytes in prop::collection::vec(any::<u8>(), 0..200),
        (flips, keep) in mutations(),
    ) {
        for input in [bytes.clone(), mutated(CAPTURE_JSON.as_bytes(), &flips, keep)] {
            if let Ok(description) = with_file("capture.json", &input, read_capture_description) {
                for image in description.images {
                    prop_assert!((0.0..=90.0).contains(&image.elevation_deg));
                    prop_assert!(image.azimuth_deg.is_finite());
                }
            }
        }
    }

    #[test]
    fn the_mask_parser_never_panics(bytes in prop::collection::vec(any::<u8>(), 0..200),
                                    (flips, keep) in mutations()) {
        for input in [bytes.clone(), mutated(MASK_JSON.as_bytes(), &flips, keep)] {
            if let Ok(mask) = with_file("mask.json", &input, |p| SourceMask::read(p, 16, 16)) {
                prop_assert_eq!(mask.allowed.len(), 256);
            }
        }
    }

    #[test]
    fn the_project_parser_never_panics(bytes in prop::collection::vec(any::<u8>(), 0..200),
                                       (flips, keep) in mutations()) {
        let valid = serde_json::to_vec_pretty(&Project::default()).unwrap();
        for input in [bytes.clone(), mutated(&valid, &flips, keep)] {
            if let Ok(project) = with_file("project.json", &input, Project::read) {
                prop_assert!(project.validate().is_ok());
            }
        }
    }
}

/// The map files are bigger: fewer cases, each a mutated real file (its metadata is JSON in an
/// EXR attribute; mutations land there, in the headers and in the pixel data).
fn map_files() -> (Vec<u8>, Vec<u8>) {
    let folder = tempfile::tempdir().unwrap();
    let capture = folder.path().join("capture");
    common::write_lp_capture(&capture, &common::ten_levels(), (8, 8));
    let capture = shadingmap::load_capture(&capture, &Default::default()).unwrap();
    let resampled = shadingmap::pipeline::resample_capture(&capture, None, Some(8)).unwrap();
    let map = shadingmap::shading_map::linearize::linearize(&resampled.images, 4)
        .unwrap()
        .map;
    let map_path = folder.path().join("map.exr");
    write_shading_map(&map_path, &map, SamplePrecision::Half).unwrap();
    let compressed =
        compress(&map, CompressionModel::Pca { components: 2 }, Precision::U8).unwrap();
    let compressed_path = folder.path().join("compressed.exr");
    write_compressed_map(&compressed_path, &compressed).unwrap();
    (
        std::fs::read(map_path).unwrap(),
        std::fs::read(compressed_path).unwrap(),
    )
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 96, ..ProptestConfig::default() })]

    #[test]
    fn the_map_readers_never_panic((flips, keep) in mutations(),
                                   bytes in prop::collection::vec(any::<u8>(), 0..400)) {
        let (map, compressed) = map_files();
        for input in [mutated(&map, &flips, keep), mutated(&compressed, &flips, keep), bytes] {
            if let Ok(read) = with_file("map.exr", &input, read_shading_map) {
                for map in read.maps() {
                    prop_assert!(map.metadata.check().is_ok());
                    prop_assert!(map.slices.iter().all(|s| s.pixels.iter().all(|p| p.is_finite())));
                }
            }
            if let Ok(read) = with_file("map.exr", &input, read_compressed_map) {
                for map in read.maps() {
                    prop_assert!(map.metadata.check().is_ok());
                    prop_assert!(map.planes.iter().flatten().all(|v| v.is_finite()));
                }
            }
        }
    }
}
