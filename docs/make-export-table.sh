#!/usr/bin/env bash
# The export's GPU formats against the full map: bytes of shading_map.ktx2 with and without zstd
# and the RMS error each format adds (as `export` reports it), on the bundled weave sample and,
# where ../shared/data is, the Loewenkopf relief (MIT licence). Prints docs/export.md's table.
set -euo pipefail
cd "$(dirname "$0")/.."
cargo build --quiet --no-default-features --features cli
shadingmap=target/debug/shadingmap
scratch=$(mktemp -d)
trap 'rm -rf "$scratch"' EXIT

inputs=("weave sample:assets/captures/weave")
[ -d ../shared/data/loewenkopf ] && inputs+=("Loewenkopf:../shared/data/loewenkopf")
echo "| material | --gpu-format | bytes a texel a slice | zstd (level 9) | none | RMS error of a_max |"
echo "| --- | --- | --- | --- | --- | --- |"
for input in "${inputs[@]}"; do
  name=${input%%:*}
  capture=${input#*:}
  "$shadingmap" build "$capture" -o "$scratch/material" --size 512 > /dev/null 2>&1
  for format in rgba16f rgba8 rgba8-srgb bc6h bc7; do
    row=()
    for supercompression in zstd none; do
      line=$("$shadingmap" export "$scratch/material" -o "$scratch/export" --format ktx2 \
        --gpu-format "$format" --supercompression "$supercompression" | grep shading_map.ktx2)
      row+=("$(sed -E 's/.*\(([0-9]+) bytes\).*/\1/' <<< "$line")")
      error=$(sed -E 's/.*RMS error ([0-9.]+) of a_max.*/\1/' <<< "$line")
    done
    case $format in rgba16f) per=8 ;; rgba8|rgba8-srgb) per=4 ;; *) per=1 ;; esac
    echo "| $name | $format | $per | ${row[0]} | ${row[1]} | $error |"
  done
done
