//! Where each output texel of a synthesis came from, as a picture an artist can open and a test
//! can read (issue 28, `synth --source-map`): a 16-bit RGB PNG of the output's size whose red
//! code is the source texel's x and green its y, exactly (blue 0). The repetition measure
//! ([`super::Repetition`]) is computed from the same indices; with this file anyone can
//! recompute it, or see which region of the photograph fills which part of the tile.

use std::path::Path;

use crate::error::{Error, Result};
use crate::io::png_image::write_png_rgb16;

/// Writes the `width` x `height` output's source map: output texel i was copied from exemplar
/// texel `source[i]` of an exemplar `exemplar_width` texels wide. Indices outside the exemplar
/// (none in a finished synthesis) are refused, as is an exemplar too wide for 16-bit codes.
pub fn write_source_map(
    path: &Path,
    source: &[u32],
    (width, height): (u32, u32),
    (exemplar_width, exemplar_height): (u32, u32),
) -> Result<()> {
    let refuse = |message: String| Error::Write {
        path: path.to_path_buf(),
        message,
    };
    if source.len() != width as usize * height as usize {
        return Err(refuse(format!(
            "{} source indices for a {width}x{height} output",
            source.len()
        )));
    }
    if exemplar_width > u16::MAX as u32 + 1 || exemplar_height > u16::MAX as u32 + 1 {
        return Err(refuse(format!(
            "a {exemplar_width}x{exemplar_height} exemplar's coordinates do not fit 16-bit codes \
             (at most 65536 texels a side)"
        )));
    }
    let texels = exemplar_width as u64 * exemplar_height as u64;
    let mut rgb = Vec::with_capacity(source.len() * 3);
    for (output, &index) in source.iter().enumerate() {
        if index as u64 >= texels {
            return Err(refuse(format!(
                "output texel {output} has no source texel in the \
                 {exemplar_width}x{exemplar_height} exemplar (index {index})"
            )));
        }
        rgb.extend([
            (index % exemplar_width) as u16,
            (index / exemplar_width) as u16,
            0,
        ]);
    }
    write_png_rgb16(path, width, height, rgb)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn codes_are_the_source_coordinates_exactly() {
        let folder = tempfile::tempdir().unwrap();
        let path = folder.path().join("source.png");
        // A 3x2 output from a 300x5 exemplar: the codes are x and y, past 8 bits too.
        let source = [0, 299, 300, 1499, 7, 1203];
        write_source_map(&path, &source, (3, 2), (300, 5)).unwrap();
        let read = image::open(&path).unwrap().into_rgb16();
        assert_eq!(read.dimensions(), (3, 2));
        let coordinates: Vec<[u16; 3]> = read.pixels().map(|p| p.0).collect();
        assert_eq!(
            coordinates,
            [
                [0, 0, 0],
                [299, 0, 0],
                [0, 1, 0],
                [299, 4, 0],
                [7, 0, 0],
                [3, 4, 0]
            ]
        );
    }

    #[test]
    fn an_index_outside_the_exemplar_is_refused_and_nothing_is_written() {
        let folder = tempfile::tempdir().unwrap();
        let path = folder.path().join("source.png");
        let error = write_source_map(&path, &[0, 6], (2, 1), (2, 3)).unwrap_err();
        assert!(error.to_string().contains("index 6"), "{error}");
        assert!(!path.exists());
        let error = write_source_map(&path, &[0], (2, 1), (2, 3)).unwrap_err();
        assert!(error.to_string().contains("1 source indices"), "{error}");
    }
}
