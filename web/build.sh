#!/usr/bin/env bash
# Builds the room for the browser: a folder with index.html, the room as
# WebAssembly and its assets, which any static file server can serve.
#
#   bash web/build.sh [webgl2|webgpu|floor] [PROFILE]   # default webgl2, release
#   python3 -m http.server 8000 --bind 127.0.0.1 --directory target/web/webgl2
#
# then open http://127.0.0.1:8000/. The WebGL2 build lights through uniform
# buffers (the `uniform_buffers` feature: at most 128 lights); WebGPU's keeps
# the storage buffers. `floor` builds web/floor instead, a plain Bevy app
# with the WebGL2 page's Bevy features that draws one StandardMaterial cube:
# what Bevy alone costs a page (web/floor.sh compares the two). It adds the
# wasm32 target with rustup and installs wasm-bindgen-cli (at the version of
# the `wasm-bindgen` crate in Cargo.lock) into the target directory's
# web-tools/, if they are missing.
set -euo pipefail
cd "$(dirname "$0")/.."
backend=${1:-webgl2}
# Cargo's profile: `release` by default (what CI's browser tests check);
# `web` (Cargo.toml) makes a smaller page (33 MB of WebAssembly, 8.4 MB
# gzipped, against 61 and 12.7; the same pictures in the browser test) but
# builds for half an hour: the one to publish.
profile=${2:-release}
target_dir=${CARGO_TARGET_DIR:-$PWD/target}
# What cargo builds, and the WebAssembly it writes (under the target's
# wasm32 profile folder).
case "$backend" in
webgl2 | webgpu)
    features="bevy/$backend,bevy/web"
    [ "$backend" = webgl2 ] && features="uniform_buffers,$features"
    build=(--example room --features "$features")
    name=room
    built=examples/room.wasm
    ;;
floor)
    # Its own workspace (web/floor/Cargo.toml has the features), the room's
    # versions of every crate and the same target directory, so that the
    # Bevy crates the room's page built are not built again.
    cp Cargo.lock web/floor/Cargo.lock
    build=(--manifest-path web/floor/Cargo.toml)
    name=floor
    built=floor.wasm
    ;;
*)
    echo "usage: bash web/build.sh [webgl2|webgpu|floor] [PROFILE]" >&2
    exit 2
    ;;
esac
out="$PWD/target/web/$backend"

if ! rustup target list --installed | grep -qx wasm32-unknown-unknown; then
    rustup target add wasm32-unknown-unknown
fi
version=$(awk '/^name = "wasm-bindgen"$/ { getline; gsub(/version = |"/, ""); print; exit }' Cargo.lock)
tools="$target_dir/web-tools"
bindgen="$tools/bin/wasm-bindgen"
if ! "$bindgen" --version 2>/dev/null | grep -qF " $version"; then
    # Not --locked: the CLI's own lock file names versions the registry may not
    # hold (webpki-roots 1.0.11 once). No default features: they are TLS for
    # the test runner's downloads (rustls, ring's C), which this never uses
    # (130 s to install here without them).
    started=$SECONDS
    cargo install --quiet wasm-bindgen-cli --version "$version" --no-default-features --root "$tools"
    echo "web/build.sh: wasm-bindgen-cli $version installed in $((SECONDS - started)) s"
fi

# The WebAssembly.
started=$SECONDS
cargo build --profile "$profile" --target wasm32-unknown-unknown --target-dir "$target_dir" "${build[@]}"
echo "web/build.sh: the WebAssembly built ($profile profile) in $((SECONDS - started)) s"
# Cargo writes the dev profile's output to `debug`.
profile_dir=$profile
[ "$profile" = dev ] && profile_dir=debug
rm -rf "$out"
mkdir -p "$out"
"$bindgen" --target web --no-typescript --remove-name-section --remove-producers-section \
    --out-dir "$out/pkg" --out-name "$name" \
    "$target_dir/wasm32-unknown-unknown/$profile_dir/$built"
if [ "$backend" = floor ]; then
    cp web/floor/index.html "$out/index.html"
else
    sed "s/@BACKEND@/$backend/" web/index.html >"$out/index.html"
    cp -r assets "$out/assets"
    rm -f "$out/assets/scenes/room.edited.phong.ron"
fi
# Which profile made it (web/floor.sh compares pages of one profile).
echo "$profile" >"$out/PROFILE"
wasm="$out/pkg/${name}_bg.wasm"
echo "web/build.sh: $out ($(du -sh "$out" | cut -f1); the wasm $(stat -c %s "$wasm") bytes, $(gzip -9 -c "$wasm" | wc -c) gzipped)"
