#!/usr/bin/env bash
# Builds the room's page and tests it in Chromium: the page's whole check,
# one command.
#
#   bash web/check.sh [webgl2|webgpu] [PROFILE]   # default webgl2, release
#
# CI runs the WebGL2 page's check on every submission (the constrained path:
# uniform buffers, WebGL2's limits, one shadow cascade). The WebGPU page's
# check is not in CI: run `bash web/check.sh webgpu` after a change to a
# shader or to `web/`.
#
# It builds the page with web/build.sh, fails if its WebAssembly is over
# 13 000 000 bytes gzipped (what a visitor downloads), serves it on a free
# loopback port and runs web/test/room.mjs in Debian's Chromium (apt-get
# install chromium): the picture must settle and change when keys 2 and 5,
# then H, then I are pressed, no error may reach the console and the
# palette must hold every material's colour ramp. WebGPU runs in a
# headed Chromium: on the X display in DISPLAY, or on an Xvfb of its own
# (apt-get install xvfb) when DISPLAY is unset. The screenshots go to
# target/web/BACKEND-check/ (WEB_CHECK_OUT to choose); the page is opened at
# 1280x720 (ROOM_VIEWPORT=WxH for another: CI takes 640x360).
set -euo pipefail
cd "$(dirname "$0")/.."
backend=${1:-webgl2}
profile=${2:-release}
case "$backend" in
webgl2 | webgpu) ;;
*)
    echo "usage: bash web/check.sh [webgl2|webgpu] [PROFILE]" >&2
    exit 2
    ;;
esac
out=${WEB_CHECK_OUT:-$PWD/target/web/$backend-check}
for tool in chromium python3 curl node npm; do
    if ! command -v "$tool" >/dev/null; then
        echo "web/check.sh: $tool is missing (Debian: apt-get install chromium python3 curl nodejs npm)" >&2
        exit 1
    fi
done

pids=()
cleanup() {
    for pid in "${pids[@]}"; do kill "$pid" 2>/dev/null || true; done
}
trap cleanup EXIT

bash web/build.sh "$backend" "$profile"

wasm="target/web/$backend/pkg/room_bg.wasm"
gzipped=$(gzip -9 -c "$wasm" | wc -c)
if [ "$gzipped" -gt 13000000 ]; then
    echo "FAIL: the $backend page's WebAssembly is $gzipped bytes gzipped (at most 13000000)"
    exit 1
fi

(cd web/test && npm ci --no-audit --no-fund --loglevel=error)

# A free port on the loopback address.
port=$(python3 -c 'import socket; s = socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])')
python3 -m http.server "$port" --bind 127.0.0.1 --directory "target/web/$backend" \
    >"target/web/$backend-http.log" 2>&1 &
pids+=($!)
for _ in $(seq 1 40); do
    curl -fs "http://127.0.0.1:$port/" >/dev/null && break
    sleep 0.5
done

if [ "$backend" = webgpu ] && [ -z "${DISPLAY:-}" ]; then
    if ! command -v Xvfb >/dev/null; then
        echo "web/check.sh: the WebGPU page needs an X display: set DISPLAY or apt-get install xvfb" >&2
        exit 1
    fi
    # The first free display from :90 on.
    display=90
    while [ -e "/tmp/.X11-unix/X$display" ] || [ -e "/tmp/.X$display-lock" ]; do
        display=$((display + 1))
    done
    Xvfb ":$display" -screen 0 1280x720x24 >"target/web/$backend-xvfb.log" 2>&1 &
    pids+=($!)
    for _ in $(seq 1 40); do
        [ -S "/tmp/.X11-unix/X$display" ] && break
        sleep 0.5
    done
    export DISPLAY=":$display"
fi

started=$SECONDS
status=0
if [ "$backend" = webgpu ]; then
    ROOM_BACKEND=webgpu node web/test/room.mjs "http://127.0.0.1:$port/" "$out" || status=$?
else
    node web/test/room.mjs "http://127.0.0.1:$port/" "$out" || status=$?
fi
if [ "$status" -ne 0 ]; then
    echo "FAIL: the $backend page in Chromium (web/test/room.mjs exited with $status)"
    exit 1
fi
echo "web/check.sh: the $backend page passed in Chromium in $((SECONDS - started)) s; pictures in $out"
