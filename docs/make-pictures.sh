#!/usr/bin/env bash
# Makes every picture of the README and docs/ from the bundled samples: rerun after changing the renderer.
set -euo pipefail
cd "$(dirname "$0")/.."
cargo build --release --quiet --features gpu
export XDG_RUNTIME_DIR="${XDG_RUNTIME_DIR:-$(mktemp -d)}"
shadingmap=target/release/shadingmap
pictures=docs/pictures
material=out/weave

"$shadingmap" build assets/captures/weave -o "$material"
map="$material/shading_map.exr"

# The same data under two BRDFs (the paper's Figure 6, top rows: Phong exponents 5 and 60).
for exponent in 5 60; do
  "$shadingmap" render "$map" -o "$pictures/phong-$exponent.png" --size 256 \
    --brdf "phong:exponent=$exponent,diffuse=0.3,specular=0.7"
done
# The four lookup techniques under a low, raking light of intensity 2 (one stop darker
# exposure): with intensity 1, the lookup with L_i would equal the lookup with r.
for technique in lit li angular r; do
  "$shadingmap" render "$map" -o "$pictures/technique-$technique.png" --size 256 \
    --technique "$technique" --brdf phong:exponent=60,diffuse=0.3,specular=0.7 \
    --light-elevation 20 --light-azimuth -30 --light-intensity 2 --exposure -1
done
# The plane seen at an angle, with a perspective camera and two lights.
"$shadingmap" render "$map" -o "$pictures/plane.png" --scene plane --size 512x320 --fov 35 \
  --repeat 3 --light directional:25,40,0.8 --light point:-1.5,1.2,1,3
# Three of the eight slices.
for slice in 01 04 07; do cp "$material/slices/slice_$slice.png" "$pictures/slice_$slice.png"; done
echo "pictures written to $pictures"

# A tileable 512x512 map made from a 256x256 build of the sample, seen tiled 2x2 from above
# and on a sphere.
"$shadingmap" build assets/captures/weave -o out/weave-tile --size 256 --tile --tile-size 512
"$shadingmap" render out/weave-tile/shading_map.exr -o "$pictures/tiled-2x2.png" --scene plane \
  --view-elevation 90 --repeat 2 --size 512 --light-elevation 50 --light-azimuth -70
"$shadingmap" render out/weave-tile/shading_map.exr -o "$pictures/tiled-sphere.png" --size 256 \
  --repeat 4 --brdf phong:exponent=30,diffuse=0.5,specular=0.5
echo "tiled pictures written to $pictures"

# The same sphere from the CPU reference renderer and from the wgpu preview (needs an adapter,
# e.g. Mesa's lavapipe).
for renderer in cpu gpu; do
  flag=""
  [ "$renderer" = gpu ] && flag="--gpu"
  "$shadingmap" render "$map" -o "$pictures/renderer-$renderer.png" --size 256 $flag \
    --brdf ggx:roughness=0.3,f0=0.04,diffuse=0.8
done
echo "renderer pictures written to $pictures"

# A minified plane (the material repeated 24 times at a grazing view), one sample per pixel on
# the GPU, without and with the layers' mip chains.
for mode in plain mipmaps; do
  flag=""
  [ "$mode" = mipmaps ] && flag="--mipmaps"
  "$shadingmap" render "$map" -o "$pictures/minified-$mode.png" --gpu $flag --scene plane \
    --view-elevation 20 --repeat 24 --size 256 --spp 1 --light-elevation 60 --light-azimuth -70
done
echo "mipmap pictures written to $pictures"

# The leather sample (random cells, so tiling is not free): built at 256, made tileable at
# 512, seen tiled 2x2 from above.
"$shadingmap" build assets/captures/leather -o out/leather-tile --size 256 --tile --tile-size 512
"$shadingmap" render out/leather-tile/shading_map.exr -o "$pictures/leather-tiled-2x2.png" \
  --scene plane --view-elevation 90 --repeat 2 --size 512 --light-elevation 50 --light-azimuth -70
echo "leather pictures written to $pictures"
