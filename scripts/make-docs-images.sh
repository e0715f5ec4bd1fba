#!/usr/bin/env bash
# Regenerates the pictures in docs/images/ from the bundled samples with the built bauvox.
set -euo pipefail
cd "$(dirname "$0")/.."
build_dir=${BUILD_DIR:-build}
bauvox="$build_dir/bin/bauvox"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
"$bauvox" samples "$tmp" > /dev/null
mkdir -p docs/images
"$bauvox" render "$tmp/ventilated-room/scene.json" -o docs/images/ventilated-room.png --size 800x600
"$bauvox" render "$tmp/concrete-specimen/scene.json" -o docs/images/concrete-specimen.png --size 800x600
