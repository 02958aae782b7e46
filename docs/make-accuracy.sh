#!/usr/bin/env bash
# Makes docs/accuracy.md's numbers and pictures: the ground-truth comparison (JSON and contact sheet), the
# held-out photographs of the shared captures (tables printed; JSON kept only for loewenkopf,
# the MIT-licensed set), and the loewenkopf pictures. Needs ../shared/data for the real captures.
set -euo pipefail
cd "$(dirname "$0")/.."
cargo build --release --quiet
shadingmap=target/release/shadingmap
pictures=docs/pictures
data=../shared/data

"$shadingmap" eval --json=docs/eval-ground-truth.json --out "$pictures"
mv "$pictures/contact-sheet.png" "$pictures/eval-contact-sheet.png"

# The sector tables take 1 to 24 sectors, each made by least squares and by Eq. 1 per sector.
sectors=1,2,4,8,16,24
"$shadingmap" eval --holdout "$data/loewenkopf" --azimuth-sectors "$sectors" \
  --json=docs/eval-holdout-loewenkopf.json
# RealRTI: the numbers go into docs/accuracy.md's tables; nothing derived from them is committed.
for item in realrti-item1 realrti-item4; do
  "$shadingmap" eval --holdout "$data/$item" --azimuth-sectors "$sectors"
done

# The loewenkopf relief (NeuralRTI, MIT): its shading map and the four lookups on the plane seen
# from 70 degrees, under a light from 30 degrees of intensity 2.
material=out/loewenkopf
"$shadingmap" build "$data/loewenkopf" -o "$material" --size 43
for slice in 01 03 05 07; do
  cp "$material/slices/slice_$slice.png" "$pictures/loewenkopf-slice_$slice.png"
done
for technique in lit li angular r; do
  "$shadingmap" render "$material/shading_map.exr" -o "$pictures/loewenkopf-$technique.png" \
    --scene plane --view-elevation 70 --repeat 1 --size 192 --technique "$technique" \
    --brdf phong:exponent=20,diffuse=0.6,specular=0.4 --light-elevation 30 --light-azimuth 110 \
    --light-intensity 2
done
# A light turning around the relief made tileable (86x86 from its 43x43 crop), seen from above:
# the paper's map of one arc, then 8 sectors of light azimuth from the whole dome.
"$shadingmap" build "$data/loewenkopf" -o out/loewenkopf-turn-arc --size 43 --tile --tile-size 86
"$shadingmap" build "$data/loewenkopf" -o out/loewenkopf-turn-sectors --size 43 \
  --azimuth-sectors 8 --tile --tile-size 86
for maps in arc sectors; do
  for azimuth in 0 90 180 270; do
    "$shadingmap" render "out/loewenkopf-turn-$maps/shading_map.exr" \
      -o "$pictures/loewenkopf-turn-$maps-$azimuth.png" --scene plane --view-elevation 90 \
      --repeat 1 --size 192 --brdf lambert --light-elevation 25 --light-azimuth "$azimuth"
  done
done
# Relit as photographed: 8 sectors from the dome without photograph 155 (light 30 degrees high
# at azimuth 88.7, from the top), rendered from above under its light with the capture's BRDF,
# and under the light turned by 90 degrees; between them the photograph, cropped as the build
# crops it (ImageMagick, for this picture only).
held_out=jpg/Loewenkopf_klein_0155.jpg
"$shadingmap" build "$data/loewenkopf" -o out/loewenkopf-relit --azimuth-sectors 8 --exclude "$held_out"
for azimuth in 88.69 178.69; do
  "$shadingmap" render out/loewenkopf-relit/shading_map.exr -o "out/loewenkopf-relit-$azimuth.png" \
    --scene plane --view-elevation 90 --repeat 1 --size 256 --brdf capture \
    --light-elevation 30.35 --light-azimuth "$azimuth" --tone clamp
done
convert "$data/loewenkopf/$held_out" -gravity center -crop 43x43+0+0 +repage -filter point \
  -resize 256x256 out/loewenkopf-photograph-155.png
convert out/loewenkopf-relit-88.69.png out/loewenkopf-photograph-155.png \
  out/loewenkopf-relit-178.69.png +append "$pictures/loewenkopf-relit-as-photographed.png"
# Maps per sector against the procedural BTF lit between a dome's lamps.
"$shadingmap" eval --sectors --azimuth-sectors 1,2,4,8,16 --json=docs/eval-sectors-ground-truth.json
echo "accuracy pictures written to $pictures"
