#!/usr/bin/env bash
# Builds the room for the browser: a folder with index.html, the room as
# WebAssembly and its assets, which any static file server can serve.
#
#   bash web/build.sh [webgl2|webgpu] [PROFILE]   # default webgl2, release
#   python3 -m http.server 8000 --bind 127.0.0.1 --directory target/web/webgl2
#
# then open http://127.0.0.1:8000/. The WebGL2 build lights through uniform
# buffers (the `uniform_buffers` feature: at most 128 lights); WebGPU's keeps
# the storage buffers. It adds the wasm32 target with rustup and installs
# wasm-bindgen-cli (at the version of the `wasm-bindgen` crate in
# Cargo.lock) into the target directory's web-tools/, if they are missing.
set -euo pipefail
cd "$(dirname "$0")/.."
backend=${1:-webgl2}
# Cargo's profile: `release` by default (what CI's browser tests check);
# `web` (Cargo.toml) makes a smaller page (33 MB of WebAssembly, 8.4 MB
# gzipped, against 61 and 12.7; the same pictures in the browser test) but
# builds for half an hour: the one to publish.
profile=${2:-release}
case "$backend" in
webgl2) features="uniform_buffers,bevy/webgl2,bevy/web" ;;
webgpu) features="bevy/webgpu,bevy/web" ;;
*)
    echo "usage: bash web/build.sh [webgl2|webgpu] [PROFILE]" >&2
    exit 2
    ;;
esac
target_dir=${CARGO_TARGET_DIR:-$PWD/target}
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

# The WebAssembly of the room example.
started=$SECONDS
cargo build --profile "$profile" --example room --target wasm32-unknown-unknown --features "$features"
echo "web/build.sh: the WebAssembly built ($profile profile) in $((SECONDS - started)) s"
# Cargo writes the dev profile's output to `debug`.
profile_dir=$profile
[ "$profile" = dev ] && profile_dir=debug
rm -rf "$out"
mkdir -p "$out"
"$bindgen" --target web --no-typescript --remove-name-section --remove-producers-section \
    --out-dir "$out/pkg" --out-name room \
    "$target_dir/wasm32-unknown-unknown/$profile_dir/examples/room.wasm"
sed "s/@BACKEND@/$backend/" web/index.html >"$out/index.html"
cp -r assets "$out/assets"
rm -f "$out/assets/scenes/room.edited.phong.ron"
wasm="$out/pkg/room_bg.wasm"
echo "web/build.sh: $out ($(du -sh "$out" | cut -f1); the wasm $(stat -c %s "$wasm") bytes, $(gzip -9 -c "$wasm" | wc -c) gzipped)"
