#!/usr/bin/env bash
# Regenerates the README's pictures from the committed scene file, with the
# render example (headless; needs a Vulkan adapter, e.g. mesa-vulkan-drivers).
#   bash docs/pictures.sh
set -euo pipefail
cd "$(dirname "$0")/.."
cargo build --release --example render
render="${CARGO_TARGET_DIR:-target}/release/examples/render"
scene=assets/scenes/room.phong.ron
size=640x360
out=docs/pictures
mkdir -p "$out"
"$render" "$scene" --size "$size" --out "$out/all_terms.png"
"$render" "$scene" --size "$size" --terms ambient --out "$out/ambient_only.png"
"$render" "$scene" --size "$size" --terms diffuse --out "$out/diffuse_only.png"
"$render" "$scene" --size "$size" --terms specular --out "$out/specular_only.png"
for light in point directional spot; do
    "$render" "$scene" --size "$size" --lights "$light" --out "$out/${light}_alone.png"
done
for mode in flat gouraud phong; do
    "$render" "$scene" --size "$size" --shading "$mode" --out "$out/${mode}.png"
done
