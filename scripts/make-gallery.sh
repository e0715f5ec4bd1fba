#!/usr/bin/env bash
# Regenerates docs/modes/: one picture per render mode on the bundled sample scenes, with the
# built bauvox (headless). Usage: scripts/make-gallery.sh [SIZE], default 480x360.
set -euo pipefail
cd "$(dirname "$0")/.."
build_dir=${BUILD_DIR:-build}
bauvox="$build_dir/bin/bauvox"
size=${1:-480x360}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
"$bauvox" samples "$tmp" > /dev/null
room="$tmp/ventilated-room/scene.json"
# A variant without the temperature layer's Min/Max subset, for the modes that integrate along rays.
whole="$tmp/ventilated-room/whole.json"
python3 -c 'import json, sys; s = json.load(open(sys.argv[1])); [v.pop("subset", None) for v in s["volumes"]]; json.dump(s, open(sys.argv[2], "w"))' "$room" "$whole"
out=docs/modes
mkdir -p "$out"

shot() {  # shot NAME SCENE [overrides...]
    local name=$1 scene=$2
    shift 2
    "$bauvox" render "$scene" -o "$out/$name.png" --size "$size" "$@" > /dev/null
    echo "$out/$name.png"
}

velocity=(--only "air velocity" --layer "air velocity")
temperature=(--only temperature --layer temperature)
shot accumulation      "$room" "${velocity[@]}" --mode accumulation
shot maximum           "$room" "${velocity[@]}" --mode maximum
shot minimum           "$whole" "${temperature[@]}" --mode minimum
shot average           "$room" "${velocity[@]}" --mode average
shot boundary          "$room" "${velocity[@]}" --mode boundary
shot transparent-boundary "$room" "${velocity[@]}" --mode transparent-boundary
shot cross-section     "$room" "${temperature[@]}" --mode cross-section
shot transparent-opaque-boundary "$room" "${velocity[@]}" --mode transparent-opaque-boundary
shot cloud             "$room" "${velocity[@]}" --mode cloud
shot sample-default    "$room"
specimen="$tmp/concrete-specimen/scene.json"
shot concrete-specimen "$specimen"
shot concrete-georadar-cross-section "$specimen" --only georadar --layer georadar --mode cross-section --cut y,z
shot concrete-ultrasound-boundary "$specimen" --only ultrasound --layer ultrasound --mode boundary
shot concrete-ultrasound-cloud "$specimen" --only ultrasound --layer ultrasound --mode cloud
shot concrete-georadar-transparent-boundary "$specimen" --only georadar --layer georadar --mode transparent-boundary
house="$tmp/daylit-house/scene.json"
shot daylit-house "$house"
shot daylit-house-work-plane "$house" --only "work plane"
