#!/usr/bin/env bash
# README command (1): installs the Debian packages, builds bauvox, writes the bundled sample
# scenes and shows the ventilated room: in the viewer when a display is available and the viewer
# is built, otherwise rendered headless to a PNG whose path is printed.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
bash scripts/build.sh
build_dir=${BUILD_DIR:-build}
bauvox="$build_dir/bin/bauvox"
samples_dir="$build_dir/samples"
"$bauvox" samples "$samples_dir" > /dev/null
scene="$samples_dir/ventilated-room/scene.json"
if [ -n "${DISPLAY:-}${WAYLAND_DISPLAY:-}" ] && "$bauvox" --help | grep -q "^  view"; then
    exec "$bauvox" view "$scene"
fi
output="$build_dir/ventilated-room.png"
"$bauvox" render "$scene" -o "$output"
