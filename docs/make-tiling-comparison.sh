#!/usr/bin/env bash
# The README's tiling comparison: the leather sample built at 256x256, its lit slice 5 laid out
# 4x4 as it is (what repeating the photograph gives), the same area from shadingmap's 512x512
# tile laid out 2x2 (all 8 slices synthesized jointly), and from Embark's texture-synthesis
# (its --tiling, on that one slice) laid out 2x2; each panel scaled to 384x384.
# Usage: docs/make-tiling-comparison.sh PATH_TO_texture-synthesis
# (cargo install --locked texture-synthesis-cli --version 0.8.3 --root /tmp/peer gives
# /tmp/peer/bin/texture-synthesis, the version the README's picture and timing are of).
# Needs ImageMagick's montage and convert.
set -euo pipefail
cd "$(dirname "$0")/.."
peer=${1:?usage: docs/make-tiling-comparison.sh PATH_TO_texture-synthesis}
cargo build --release --quiet --no-default-features --features cli
shadingmap=target/release/shadingmap
work=out/tiling-comparison
pictures=docs/pictures
rm -rf "$work" && mkdir -p "$work"

"$shadingmap" build assets/captures/leather -o "$work/leather" --size 256 -q
slice="$work/leather/slices/slice_05.png"
time "$shadingmap" synth "$work/leather/shading_map.exr" -o "$work/tile.exr" --size 512 \
  --tiled-preview "$work/tiled"
time "$peer" --out-size 512 --tiling --rand-init 1 -o "$work/peer.png" generate "$slice"

montage -mode concatenate -tile 4x4 $(for _ in $(seq 16); do echo "$slice"; done) "$work/before.png"
montage -mode concatenate -tile 2x2 $(for _ in 1 2 3 4; do echo "$work/peer.png"; done) "$work/peer-2x2.png"
for panel in before:"$work/before.png" ours:"$work/tiled/slice_05.png" peer:"$work/peer-2x2.png"; do
  convert "${panel#*:}" -resize 384x384 -strip "$pictures/tiling-${panel%%:*}.png"
done
echo "wrote $pictures/tiling-before.png, tiling-ours.png, tiling-peer.png"
