#!/usr/bin/env bash
# Builds the libFuzzer harnesses with clang into FUZZ_BUILD_DIR (default build-fuzz/) and runs each
# for SECONDS (default 120) on its seed corpus. Findings land in $FUZZ_BUILD_DIR/fuzz/artifacts/<name>/.
# Usage: scripts/fuzz.sh [SECONDS] [HARNESS...]   (harnesses: nrrd metaimage vtk_legacy vti raw_sidecar hdf5 vdb ifc scene_json survey_json)
# Runs in fork mode past findings and triages them (scripts/fuzz-run.sh); FUZZ_FLAGS adds libFuzzer flags.
# See docs/fuzzing.md.
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-120}
shift || true
harnesses=("$@")
build_dir=${FUZZ_BUILD_DIR:-build-fuzz}
CC=clang CXX=clang++ cmake -S . -B "$build_dir" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DBAUVOX_FUZZ=ON -DBAUVOX_BUILD_TESTS=OFF > /dev/null
cmake --build "$build_dir" --target fuzzers --parallel "${JOBS:-2}"
exec bash scripts/fuzz-run.sh "$build_dir" "$seconds" "${harnesses[@]}"
