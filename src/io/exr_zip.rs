//! OpenEXR's ZIP compression (16 scan lines a block; the format's own, which every EXR reader
//! decodes) with the deflate level chosen here. The exr crate writes the same blocks but always
//! deflates at level 4, the largest part of `synth --size 2048` on two cores (docs/tiling.md:
//! the command went from 6.8 s to 4.0 to 4.5 s with this writer at level 1, its file a quarter
//! larger; `tests/it/map_file.rs` has OpenEXR's own library decode it). Why by hand: the crate
//! has no setting for the level, and the block layout below is all of the format that it needs
//! (OpenEXR's ImfZip.cpp: bytes split into even and odd halves, then differences of successive
//! bytes, then zlib).

use std::io::{BufWriter, Write};

use exr::block::chunk::{Chunk, CompressedBlock, CompressedScanLineBlock};
use exr::block::writer::ChunksWriter;
use exr::prelude::*;
use rayon::prelude::*;

/// The deflate level of every block: the fastest, whose files are about a quarter larger than
/// level 4's on a synthesized map.
const DEFLATE_LEVEL: u8 = 1;
/// Scan lines per block of ZIP compression (OpenEXR's `ZIP_COMPRESSION`).
const LINES_PER_BLOCK: usize = 16;

/// Writes `image` (layers of flat channels, each with the ZIP16 scan-line encoding in
/// increasing y, full resolution) to `out`, compressing every layer's blocks in parallel and
/// writing them in increasing y. Anything else is refused before a byte is written.
pub fn write_zip16(
    out: impl Write + std::io::Seek,
    image: &Image<Layers<AnyChannels<FlatSamples>>>,
) -> std::result::Result<(), String> {
    for layer in &image.layer_data {
        let encoding = &layer.encoding;
        let texels = layer.size.area();
        let whole =
            layer.channel_data.list.iter().all(|channel| {
                channel.sampling == Vec2(1, 1) && channel.sample_data.len() == texels
            });
        if encoding.compression != Compression::ZIP16
            || encoding.blocks != Blocks::ScanLines
            || encoding.line_order != LineOrder::Increasing
            || !whole
        {
            return Err(format!(
                "layer {:?} is not full-resolution ZIP scan lines in increasing y with a sample \
                 per texel in every channel, which is all this writer makes",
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
    let bytes_per_texel: usize = channels
        .iter()
        .map(|samples| match samples {
            FlatSamples::F16(_) => 2,
            FlatSamples::F32(_) | FlatSamples::U32(_) => 4,
        })
        .sum();
    let mut bytes = Vec::with_capacity(lines.len() * width * bytes_per_texel);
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

    /// Blocks that do not deflate smaller are stored as they are, and the exr crate's reader
    /// (which tells them apart by their size) reads them back; a block count that is not a
    /// multiple of 16 lines and a second layer too.
    #[test]
    fn incompressible_blocks_are_stored_raw_and_read_back() {
        use rand::{Rng, SeedableRng};
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(5);
        let (width, height) = (61usize, 19usize);
        let noise: Vec<u32> = (0..width * height).map(|_| rng.random()).collect();
        let halves: Vec<f16> = (0..width * height)
            .map(|i| f16::from_f32((i % 7) as f32))
            .collect();
        let layer = |name: &str, samples: FlatSamples| {
            let channels: SmallVec<[AnyChannel<FlatSamples>; 4]> =
                [AnyChannel::new("Y", samples)].into_iter().collect();
            Layer::new(
                (width, height),
                LayerAttributes::named(name),
                Encoding::SMALL_LOSSLESS,
                AnyChannels::sort(channels),
            )
        };
        let image = Image::from_layers(
            ImageAttributes::new(IntegerBounds::from_dimensions((width, height))),
            vec![
                layer("noise", FlatSamples::U32(noise.clone())),
                layer("steps", FlatSamples::F16(halves.clone())),
            ],
        );
        let first_block = block_bytes(&[&FlatSamples::U32(noise.clone())], width, 0..16);
        assert_eq!(compress_block(&first_block), first_block, "stored raw");
        let mut bytes = std::io::Cursor::new(Vec::new());
        write_zip16(&mut bytes, &image).unwrap();
        let back = read()
            .no_deep_data()
            .largest_resolution_level()
            .all_channels()
            .all_layers()
            .all_attributes()
            .from_buffered(std::io::Cursor::new(bytes.into_inner()))
            .unwrap();
        match &back.layer_data[0].channel_data.list[0].sample_data {
            FlatSamples::U32(values) => assert_eq!(values, &noise),
            other => panic!("read {other:?}"),
        }
        match &back.layer_data[1].channel_data.list[0].sample_data {
            FlatSamples::F16(values) => assert_eq!(values, &halves),
            other => panic!("read {other:?}"),
        }
    }

    #[test]
    fn other_encodings_are_refused_before_anything_is_written() {
        let channels: SmallVec<[AnyChannel<FlatSamples>; 4]> =
            [AnyChannel::new("Y", FlatSamples::F32(vec![0.5; 16]))]
                .into_iter()
                .collect();
        let image = Image::from_layer(Layer::new(
            (4, 4),
            LayerAttributes::named("piz"),
            Encoding::SMALL_FAST_LOSSLESS,
            AnyChannels::sort(channels),
        ));
        let image = Image::from_layers(image.attributes.clone(), vec![image.layer_data]);
        let mut bytes = std::io::Cursor::new(Vec::new());
        let refused = write_zip16(&mut bytes, &image).unwrap_err();
        assert!(refused.contains("ZIP scan lines"), "{refused}");
        assert!(bytes.into_inner().is_empty());
    }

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
