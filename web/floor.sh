#!/usr/bin/env bash
# The room's page against its floor: builds web/floor (a plain Bevy app with
# the WebGL2 page's Bevy features that draws one StandardMaterial cube) with
# PROFILE, and prints both pages' WebAssembly, plain and gzipped, and the
# room's over the floor's. The room's WebGL2 page must have been built with
# the same profile (`bash web/build.sh webgl2 PROFILE`).
#
#   bash web/floor.sh [PROFILE]        # default release; `web`: the published page
set -euo pipefail
cd "$(dirname "$0")/.."
profile=${1:-release}
room=target/web/webgl2
if [ "$(cat "$room/PROFILE" 2>/dev/null)" != "$profile" ]; then
    echo "web/floor.sh: no WebGL2 page of the $profile profile in $room: run bash web/build.sh webgl2 $profile" >&2
    exit 1
fi
bash web/build.sh floor "$profile"
sizes() {
    local wasm=$1
    printf '%s %s' "$(stat -c %s "$wasm")" "$(gzip -9 -c "$wasm" | wc -c)"
}
read -r floor_bytes floor_gz <<<"$(sizes target/web/floor/pkg/floor_bg.wasm)"
read -r room_bytes room_gz <<<"$(sizes "$room/pkg/room_bg.wasm")"
echo "floor ($profile): $floor_bytes bytes, $floor_gz gzipped"
echo "room ($profile):  $room_bytes bytes, $room_gz gzipped"
awk -v rb="$room_bytes" -v fb="$floor_bytes" -v rg="$room_gz" -v fg="$floor_gz" \
    'BEGIN { printf "room / floor: %.3f bytes, %.3f gzipped\n", rb / fb, rg / fg }'
