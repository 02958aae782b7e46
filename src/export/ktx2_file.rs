//! KTX 2.0 files (Khronos, "KTX File Format Specification", version 2.0), the container engines
//! load textures from. The `ktx2` crate reads them; writing is this module: the header, the
//! level index and the data format descriptor come from that crate's types, and the layout
//! around them follows the specification's section 3: header, level index (level 0 first),
//! DFD, key/value data sorted by key, then the levels smallest first, each aligned to
//! lcm(texel or block size, 4) bytes. Levels may be supercompressed with zstd (scheme 2,
//! section 3.9: each level alone, the level index giving both sizes, no alignment).

use std::path::Path;

use ktx2::dfd::{Basic, Block};
use ktx2::{Format, Header, Index, LevelIndex, SupercompressionScheme};

use crate::error::{Error, Result};
use crate::io::atomic::write_bytes_atomically;

/// How a file's levels are supercompressed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Supercompression {
    /// The levels as they are.
    #[default]
    None,
    /// Zstandard at a level from 1 to 22 (3 is zstd's own default).
    Zstd { level: i32 },
}

/// The zstd level `--supercompression zstd` uses unless told another: on the Loewenkopf map
/// (512x512x8, RGBA16F) level 9 writes 11.8 MB in 2.7 s, level 19 11.1 MB in 24 s, level 3
/// 12.5 MB in 1.4 s (`export --zstd-level`, this machine).
pub const DEFAULT_ZSTD_LEVEL: i32 = 9;

/// A 2D texture or texture array, every level in memory.
#[derive(Debug, Clone, PartialEq)]
pub struct Ktx2Texture {
    pub format: Format,
    /// Bytes per texel of `format` (8 for RGBA16F, 4 for RGBA8), or per block of
    /// `block_side` x `block_side` texels for a block-compressed one (16 for BC6H, BC7).
    pub texel_bytes: usize,
    /// 1 for uncompressed formats, 4 for BC6H and BC7.
    pub block_side: u32,
    pub width: u32,
    pub height: u32,
    /// Array layers; 0 for a plain 2D texture (KTX2's convention).
    pub layers: u32,
    /// Level 0 first; each level holds every layer in turn, rows top to bottom.
    pub levels: Vec<Vec<u8>>,
    /// Key/value data beside `KTXorientation` and `KTXwriter`, which the writer adds.
    pub key_values: Vec<(String, Vec<u8>)>,
}

/// `KTXorientation` of an image whose first row is its top: s to the right, t down.
const ORIENTATION: &[u8] = b"rd\0";

fn greatest_common_divisor(a: usize, b: usize) -> usize {
    if b == 0 {
        a
    } else {
        greatest_common_divisor(b, a % b)
    }
}

fn pad_to(bytes: &mut Vec<u8>, alignment: usize) {
    while !bytes.len().is_multiple_of(alignment) {
        bytes.push(0);
    }
}

impl Ktx2Texture {
    /// The expected byte length of `level`: its size times the layers times the texel.
    pub fn level_bytes(&self, level: usize) -> usize {
        let width = (self.width >> level).max(1).div_ceil(self.block_side) as usize;
        let height = (self.height >> level).max(1).div_ceil(self.block_side) as usize;
        width * height * self.layers.max(1) as usize * self.texel_bytes
    }

    /// The whole file, its levels supercompressed as asked.
    pub fn encode(&self, supercompression: Supercompression) -> Result<Vec<u8>> {
        let invalid = |what: String| Error::parameter("KTX2 texture", what, "a consistent texture");
        if self.width == 0 || self.height == 0 || self.levels.is_empty() {
            return Err(invalid(format!(
                "{}x{} with {} levels",
                self.width,
                self.height,
                self.levels.len()
            )));
        }
        for (level, data) in self.levels.iter().enumerate() {
            if data.len() != self.level_bytes(level) {
                return Err(invalid(format!(
                    "level {level} of {} bytes, where its size needs {}",
                    data.len(),
                    self.level_bytes(level)
                )));
            }
        }
        let (basic, type_size) = Basic::from_format(self.format)
            .map_err(|e| invalid(format!("format {:?}: {e:?}", self.format)))?;
        let block = Block::Basic(basic).to_vec();
        let mut dfd = ((block.len() + 4) as u32).to_le_bytes().to_vec();
        dfd.extend_from_slice(&block);

        let mut entries: Vec<(Vec<u8>, Vec<u8>)> = vec![
            (b"KTXorientation".to_vec(), ORIENTATION.to_vec()),
            (
                b"KTXwriter".to_vec(),
                format!("shadingmap {}\0", env!("CARGO_PKG_VERSION")).into_bytes(),
            ),
        ];
        entries.extend(
            self.key_values
                .iter()
                .map(|(key, value)| (key.as_bytes().to_vec(), value.clone())),
        );
        // The specification orders entries by their keys' bytes.
        entries.sort_by(|a, b| a.0.cmp(&b.0));
        let mut key_values = Vec::new();
        for (key, value) in &entries {
            key_values.extend_from_slice(&((key.len() + 1 + value.len()) as u32).to_le_bytes());
            key_values.extend_from_slice(key);
            key_values.push(0);
            key_values.extend_from_slice(value);
            pad_to(&mut key_values, 4);
        }

        let level_count = self.levels.len();
        let stored: Vec<std::borrow::Cow<[u8]>> = match supercompression {
            Supercompression::None => self.levels.iter().map(|l| l.as_slice().into()).collect(),
            Supercompression::Zstd { level } => {
                if !(1..=22).contains(&level) {
                    return Err(Error::parameter("zstd level", level, "1 to 22"));
                }
                self.levels
                    .iter()
                    .map(|data| {
                        zstd::bulk::compress(data, level)
                            .map(Into::into)
                            .map_err(|e| invalid(format!("zstd: {e}")))
                    })
                    .collect::<Result<_>>()?
            }
        };
        let dfd_offset = Header::LENGTH + level_count * LevelIndex::LENGTH;
        let kvd_offset = dfd_offset + dfd.len();
        // Supercompressed levels are byte streams: the specification asks no alignment.
        let alignment = match supercompression {
            Supercompression::None => {
                self.texel_bytes * 4 / greatest_common_divisor(self.texel_bytes, 4)
            }
            Supercompression::Zstd { .. } => 1,
        };
        let mut body = Vec::new();
        body.extend_from_slice(&dfd);
        body.extend_from_slice(&key_values);
        let mut offsets = vec![0u64; level_count];
        // The levels, smallest first, each on its alignment from the file's start.
        for level in (0..level_count).rev() {
            while !(dfd_offset + body.len()).is_multiple_of(alignment) {
                body.push(0);
            }
            offsets[level] = (dfd_offset + body.len()) as u64;
            body.extend_from_slice(&stored[level]);
        }
        let header = Header {
            format: Some(self.format),
            type_size,
            pixel_width: self.width,
            pixel_height: self.height,
            pixel_depth: 0,
            layer_count: self.layers,
            face_count: 1,
            level_count: level_count as u32,
            supercompression_scheme: match supercompression {
                Supercompression::None => None,
                Supercompression::Zstd { .. } => Some(SupercompressionScheme::Zstandard),
            },
            index: Index {
                dfd_byte_offset: dfd_offset as u32,
                dfd_byte_length: dfd.len() as u32,
                kvd_byte_offset: kvd_offset as u32,
                kvd_byte_length: key_values.len() as u32,
                sgd_byte_offset: 0,
                sgd_byte_length: 0,
            },
        };
        let mut file = header.as_bytes().to_vec();
        for (level, data) in self.levels.iter().enumerate() {
            let index = LevelIndex {
                byte_offset: offsets[level],
                byte_length: stored[level].len() as u64,
                uncompressed_byte_length: data.len() as u64,
            };
            file.extend_from_slice(&index.as_bytes());
        }
        file.extend_from_slice(&body);
        Ok(file)
    }

    /// Writes the file, whole or not at all.
    pub fn write(&self, path: &Path, supercompression: Supercompression) -> Result<()> {
        let bytes = self.encode(supercompression)?;
        write_bytes_atomically(path, &bytes)
    }
}
