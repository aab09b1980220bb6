#!/usr/bin/env bash
# Regenerates every picture of the README from the committed scene file: the
# table with the render example (headless; needs a Vulkan adapter, e.g.
# mesa-vulkan-drivers), the others with the room example in a window (needs a
# display: with no X server, Xvfb is started on :99).
#   bash docs/pictures.sh
set -euo pipefail
cd "$(dirname "$0")/.."
cargo build --release --example render --example room --example plots
render="${CARGO_TARGET_DIR:-target}/release/examples/render"
room="${CARGO_TARGET_DIR:-target}/release/examples/room"
scene=assets/scenes/room.phong.ron
size=640x360
out=docs/pictures
mkdir -p "$out"
"$render" "$scene" --size "$size" --out "$out/all_terms.png"
"$render" "$scene" --size "$size" --terms ambient --out "$out/ambient_only.png"
"$render" "$scene" --size "$size" --terms diffuse --out "$out/diffuse_only.png"
"$render" "$scene" --size "$size" --terms specular --out "$out/specular_only.png"
"$render" "$scene" --size "$size" --terms specular --viewer infinite --out "$out/specular_infinite_viewer.png"
for light in point directional spot; do
    "$render" "$scene" --size "$size" --lights "$light" --out "$out/${light}_alone.png"
done
for mode in flat gouraud phong; do
    "$render" "$scene" --size "$size" --shading "$mode" --out "$out/${mode}.png"
done
"$render" assets/scenes/many_lights.phong.ron --size "$size" --out "$out/many_lights.png"
# Shadows (the bulb's, the desk lamp's and the sun's), then the room with H
# pressed; the visibility S; the point-light shadow scene, GPU against CPU.
"$render" "$scene" --size "$size" --out docs/shadows.png
"$render" "$scene" --size "$size" --shadows off --out docs/no_shadows.png
"$render" "$scene" --size "$size" --debug-view visibility --out "$out/debug_visibility.png"
"$render" assets/scenes/shadows/point.phong.ron --size "$size" --out "$out/shadows_point.png"
"$render" assets/scenes/fog.phong.ron --size "$size" --out "$out/fog.png"
# OpenGL's colour-index lighting next to RGBA: the room, and the scene made for it.
"$render" "$scene" --size "$size" --color-mode index --out "$out/room_color_index.png"
"$render" assets/scenes/color_index.phong.ron --size "$size" --color-mode rgba --out "$out/color_index_rgba.png"
"$render" assets/scenes/color_index.phong.ron --size "$size" --out "$out/color_index.png"
# The debug views (key V): the room's normals, N.L of the sun alone, attenuation
# x spot of the bulbs and the lamp, the specular factor; the lights walked per
# pixel over the many-lights scene's grid.
"$render" "$scene" --size "$size" --debug-view normals --out "$out/debug_normals.png"
"$render" "$scene" --size "$size" --debug-view ndotl --lights directional --out "$out/debug_ndotl.png"
"$render" "$scene" --size "$size" --debug-view attenuation --out "$out/debug_attenuation.png"
"$render" "$scene" --size "$size" --debug-view specular --out "$out/debug_specular.png"
"$render" assets/scenes/many_lights.phong.ron --size "$size" --debug-view lights --out "$out/debug_lights.png"
"$render" assets/models/khronos/Duck.gltf --size 480x360 --out "$out/duck.png"
# glTF's metallic-roughness texture: the props drawn with PhongMaterial and
# with Bevy's StandardMaterial under the same lights, and the metalness x
# roughness grid.
props=$(mktemp -d)
"$render" assets/models/metal_rough/TexturedProps.gltf --size 480x240 --compare-standard "$props"
cp "$props/phong.png" "$out/props_phong.png"
cp "$props/standard.png" "$out/props_standard.png"
"$render" assets/models/metal_rough/MetalRoughGrid.gltf --size 360x360 --out "$out/metal_rough_grid.png"
# Attenuation curves of the room's lights and the specular lobe.
"${CARGO_TARGET_DIR:-target}/release/examples/plots" "$scene" --out "$out"
# The exercise scenes (docs/EXERCISES.md), in each shading mode.
mkdir -p "$out/exercises"
for exercise in floor_lamp coarse_sphere spot_edge mach_bands; do
    for mode in flat gouraud phong; do
        "$render" "assets/scenes/exercises/$exercise.phong.ron" --shading "$mode" \
            --out "$out/exercises/${exercise}_$mode.png"
    done
done
# The GPU against the CPU scan-line renderer, and their difference.
compare=$(mktemp -d)
"$render" "$scene" --size "$size" --compare "$compare" | tee "$out/compare.txt"
for picture in gpu cpu diff; do
    cp "$compare/$picture.png" "$out/compare_$picture.png"
done

# The room example's views (a window; Xvfb when there is no display).
if [ -z "${DISPLAY:-}" ]; then
    Xvfb :99 -screen 0 1280x720x24 >/dev/null 2>&1 &
    xvfb=$!
    trap 'kill $xvfb 2>/dev/null || true' EXIT
    export DISPLAY=:99
    sleep 2
fi
"$room" --screenshot docs/room.png
"$room" --gizmos --screenshot "$out/room_gizmos.png"
"$room" --probe 780,480 --screenshot "$out/room_probe.png"
"$room" --view spheres --side-by-side gouraud-phong --screenshot "$out/side_by_side.png"
"$room" --view spheres --side-by-side local-infinite --screenshot "$out/side_by_side_viewer.png"
"$room" --view floor --shading gouraud --side-by-side linear-perspective --screenshot "$out/side_by_side_perspective.png"
"$room" --side-by-side phong-standard --screenshot "$out/side_by_side_standard.png"
"$room" --view spheres --screenshot docs/shading_modes.png
"$room" --view floor --shading gouraud --interpolation linear --screenshot "$out/floor_gouraud_linear.png"
"$room" --view floor --shading gouraud --interpolation perspective --screenshot "$out/floor_gouraud_perspective.png"
"$room" --view floor --shading phong --screenshot "$out/floor_phong.png"
