//! OpenEXR's ZIP compression (16 scan lines a block; the format's own, which every EXR reader
//! decodes) with the deflate level chosen here. The exr crate writes the same blocks but always
//! deflates at level 4, and that was most of `synth --size 2048`: 2.9 s of its 6.6 s on two
//! cores for a 2048x2048 map of 8 slices (issue 28). At level 1 the same file is written in
//! 0.9 s and is a quarter larger (`tests/it/map_file.rs` has OpenEXR's own library decode it;
//! docs/tiling.md has the timings). Why by hand: the crate has no setting for the level, and
//! the block layout below is all of the format that it needs (OpenEXR's ImfZip.cpp: bytes
//! split into even and odd halves, then differences of successive bytes, then zlib).

use std::io::{BufWriter, Write};

use exr::block::chunk::{Chunk, CompressedBlock, CompressedScanLineBlock};
use exr::block::writer::ChunksWriter;
use exr::prelude::*;
use rayon::prelude::*;

/// The deflate level of every block: the fastest, whose files are about a quarter larger than
/// level 4's on a synthesized map (and a tenth larger at level 2, at half the speed).
const DEFLATE_LEVEL: u8 = 1;
/// Scan lines per block of ZIP compression (OpenEXR's `ZIP_COMPRESSION`).
const LINES_PER_BLOCK: usize = 16;

/// Writes `image` (layers of flat channels, each with the ZIP16 scan-line encoding) to `out`,
/// compressing every layer's blocks in parallel and writing them in increasing y.
pub fn write_zip16(
    out: impl Write + std::io::Seek,
    image: &Image<Layers<AnyChannels<FlatSamples>>>,
) -> std::result::Result<(), String> {
    for layer in &image.layer_data {
        let encoding = &layer.encoding;
        if encoding.compression != Compression::ZIP16 || encoding.blocks != Blocks::ScanLines {
            return Err(format!(
                "layer {:?} is not encoded as ZIP scan lines, which is all this writer makes",
                layer.attributes.layer_name
            ));
        }
    }
    let headers = image.write().infer_meta_data();
    exr::block::write(BufWriter::new(out), headers, true, |meta, chunk_writer| {
        for (layer_index, layer) in image.layer_data.iter().enumerate() {
            let origin_y = meta.headers[layer_index].own_attributes.layer_position.y();
            let (width, height) = (layer.size.width(), layer.size.height());
            let channels: Vec<&FlatSamples> = layer
                .channel_data
                .list
                .iter()
                .map(|channel| &channel.sample_data)
                .collect();
            let blocks: Vec<Vec<u8>> = (0..height.div_ceil(LINES_PER_BLOCK))
                .into_par_iter()
                .map(|block| {
                    let lines =
                        block * LINES_PER_BLOCK..((block + 1) * LINES_PER_BLOCK).min(height);
                    compress_block(&block_bytes(&channels, width, lines))
                })
                .collect();
            for (block, compressed_pixels_le) in blocks.into_iter().enumerate() {
                let y = (block * LINES_PER_BLOCK) as i32 + origin_y;
                let chunk = Chunk {
                    layer_index,
                    compressed_block: CompressedBlock::ScanLine(CompressedScanLineBlock {
                        y_coordinate: y,
                        compressed_pixels_le,
                    }),
                };
                chunk_writer.write_chunk(block, chunk)?;
            }
        }
        Ok(())
    })
    .map_err(|e| e.to_string())
}

/// The uncompressed block: line by line, each channel's samples of the line in turn
/// (channels in the header's order), little-endian.
fn block_bytes(channels: &[&FlatSamples], width: usize, lines: std::ops::Range<usize>) -> Vec<u8> {
    let mut bytes = Vec::new();
    for y in lines {
        let row = y * width..(y + 1) * width;
        for samples in channels {
            match samples {
                FlatSamples::F16(values) => bytes.extend(
                    values[row.clone()]
                        .iter()
                        .flat_map(|v| v.to_bits().to_le_bytes()),
                ),
                FlatSamples::F32(values) => {
                    bytes.extend(values[row.clone()].iter().flat_map(|v| v.to_le_bytes()))
                }
                FlatSamples::U32(values) => {
                    bytes.extend(values[row.clone()].iter().flat_map(|v| v.to_le_bytes()))
                }
            }
        }
    }
    bytes
}

/// OpenEXR's ZIP block: the bytes split into their even and odd halves, each byte replaced by
/// its difference to the one before (plus 128), deflated with a zlib header; stored as they
/// are where that is not smaller (which is how readers tell the two apart).
fn compress_block(raw: &[u8]) -> Vec<u8> {
    let mut predicted = Vec::with_capacity(raw.len());
    predicted.extend(raw.iter().step_by(2));
    predicted.extend(raw.iter().skip(1).step_by(2));
    let mut previous = predicted.first().copied().unwrap_or(0);
    for byte in predicted.iter_mut().skip(1) {
        let value = *byte;
        *byte = value.wrapping_sub(previous).wrapping_add(128);
        previous = value;
    }
    let compressed = miniz_oxide::deflate::compress_to_vec_zlib(&predicted, DEFLATE_LEVEL);
    if compressed.len() < raw.len() {
        compressed
    } else {
        raw.to_vec()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_block_inflates_and_undoes_to_its_bytes_and_a_tiny_one_is_stored() {
        // Five bytes never deflate smaller: stored as they are, as readers expect.
        assert_eq!(compress_block(&[10, 20, 30, 40, 50]), [10, 20, 30, 40, 50]);
        let raw: Vec<u8> = (0..4097u32).map(|i| (i % 7 + i / 512) as u8).collect();
        let compressed = compress_block(&raw);
        assert!(compressed.len() < raw.len());
        // What a reader does: inflate, sum the differences back, interleave the halves.
        let mut undone = miniz_oxide::inflate::decompress_to_vec_zlib(&compressed).unwrap();
        for i in 1..undone.len() {
            undone[i] = undone[i].wrapping_add(undone[i - 1]).wrapping_sub(128);
        }
        let half = raw.len().div_ceil(2);
        let back: Vec<u8> = (0..raw.len())
            .map(|i| undone[if i % 2 == 0 { i / 2 } else { half + i / 2 }])
            .collect();
        assert_eq!(back, raw);
    }
}
