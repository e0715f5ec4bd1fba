#!/usr/bin/env bash
# Builds the libFuzzer harnesses with clang into FUZZ_BUILD_DIR (default build-fuzz/) and runs each
# for SECONDS (default 120) on its seed corpus. Findings land in $FUZZ_BUILD_DIR/fuzz/artifacts/<name>/.
# Usage: scripts/fuzz.sh [SECONDS] [HARNESS...]   (harnesses: nrrd metaimage vtk_legacy vti raw_sidecar hdf5 vdb ifc)
# FUZZ_FLAGS adds libFuzzer flags, e.g. FUZZ_FLAGS="-fork=1 -ignore_crashes=1" to keep going past
# the known crashes inside libhdf5 and OpenVDB (docs/fuzzing.md).
# See docs/fuzzing.md.
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-120}
shift || true
harnesses=("$@")
[ ${#harnesses[@]} -eq 0 ] && harnesses=(nrrd metaimage vtk_legacy vti raw_sidecar hdf5 vdb ifc)
build_dir=${FUZZ_BUILD_DIR:-build-fuzz}
CC=clang CXX=clang++ cmake -S . -B "$build_dir" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DBAUVOX_FUZZ=ON -DBAUVOX_BUILD_TESTS=OFF > /dev/null
cmake --build "$build_dir" --target fuzzers --parallel "${JOBS:-2}"
work="$build_dir/fuzz"
"$build_dir/tests/fuzz/fuzz_make_seeds" "$work/seeds/hdf5" "$work/seeds/vdb"
# IFC seeds: the two small shared models (copied into the build folder, never into the repository).
mkdir -p "$work/seeds/ifc"
cp ../shared/data/ifc/IfcOpenHouse_IFC4.ifc ../shared/data/ifc/slab-openings.ifc "$work/seeds/ifc/"
for h in "${harnesses[@]}"; do
    seeds="tests/fuzz/corpus/$h"
    [ -d "$seeds" ] || seeds="$work/seeds/$h"
    dict=()
    [ -f "tests/fuzz/dict/$h.dict" ] && dict=(-dict="tests/fuzz/dict/$h.dict")
    mkdir -p "$work/corpus/$h" "$work/artifacts/$h"
    echo "fuzz: $h for ${seconds} s (seeds: $seeds)"
    # -timeout: one input taking 10 s is a hang; -rss_limit_mb: a huge allocation is a finding.
    "$build_dir/tests/fuzz/fuzz_$h" "$work/corpus/$h" "$seeds" "${dict[@]}" -max_total_time="$seconds" \
        -timeout=10 -rss_limit_mb=2048 -malloc_limit_mb=1024 -artifact_prefix="$work/artifacts/$h/" \
        -print_final_stats=1 ${FUZZ_FLAGS:-} 2>&1 | tail -n 25
done
