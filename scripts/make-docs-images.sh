#!/usr/bin/env bash
# Regenerates the pictures in docs/images/ from the bundled samples with the built bauvox (and
# the viewer's, with the built tests' viewer_tour).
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
"$bauvox" render "$tmp/daylit-house/scene.json" -o docs/images/daylit-house.png --size 800x600
# The viewer's pictures (docs/viewer.md): the viewer_tour program drives the window through the
# tasks there and saves it after each, under its own virtual X server.
if [ -x "$build_dir/tests/viewer_tour" ]; then
    bash tests/support/run-with-xvfb.sh "$build_dir/tests/viewer_tour" docs/images > /dev/null
fi
