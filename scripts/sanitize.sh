#!/usr/bin/env bash
# CI's second job (issue 15): one clang build with AddressSanitizer + UndefinedBehaviorSanitizer
# (-O1 -g -fno-omit-frame-pointer, leak checking on) of the suites that need neither OpenGL nor the
# viewer, and of the parsers' libFuzzer harnesses; runs the suites, then each harness for
# FUZZ_SECONDS (default 15) on its seeds (scripts/fuzz-run.sh triages what they find).
# Usage: scripts/sanitize.sh            (SANITIZE_BUILD_DIR, default build-sanitize/; JOBS)
#        FUZZ_SECONDS=0 scripts/sanitize.sh   skips the fuzz runs
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
build_dir=${SANITIZE_BUILD_DIR:-build-sanitize}
jobs=${JOBS:-$(nproc)}
suites=(core_tests importers_tests measurement_tests unstructured_tests samples_tests registration_tests render_tests)
# Debug with -O1: assertions stay on, and the tests run at a usable speed.
CC=clang CXX=clang++ cmake -S . -B "$build_dir" -G Ninja -DCMAKE_BUILD_TYPE=Debug \
    -DCMAKE_C_FLAGS_DEBUG=-O1 -DCMAKE_CXX_FLAGS_DEBUG=-O1 -DBAUVOX_SANITIZE=ON -DBAUVOX_FUZZ=ON > /dev/null
cmake --build "$build_dir" --parallel "$jobs" --target "${suites[@]}" fuzzers

# allocator_may_return_null: the memory-cap tests expect std::bad_alloc, not an ASan abort.
# Leaks are checked; tests/sanitizers/lsan.supp lists the library leaks (each one documented there).
export ASAN_OPTIONS=detect_leaks=1:allocator_may_return_null=1:strict_string_checks=1:detect_stack_use_after_return=1
export LSAN_OPTIONS="suppressions=$(pwd)/tests/sanitizers/lsan.supp:print_suppressions=0"
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
(cd "$build_dir" && ctest --output-on-failure --parallel "$jobs" --timeout 900 \
    -L '^(core|importers|registration|samples|render)$' -LE '^(gl|viewer)$')

seconds=${FUZZ_SECONDS:-15}
if [ "$seconds" -gt 0 ]; then
    bash scripts/fuzz-run.sh "$build_dir" "$seconds"
fi
