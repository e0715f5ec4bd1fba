#!/usr/bin/env bash
# README command (2): installs the Debian packages, builds everything and runs every test.
# GL tests run headless through EGL (Mesa llvmpipe without a GPU); the viewer tests, where built,
# run under their own Xvfb server (tests/support/run-with-xvfb.sh).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
bash scripts/build.sh
build_dir=${BUILD_DIR:-build}
cd "$build_dir"
ctest --output-on-failure --parallel "${JOBS:-$(nproc)}" --timeout 900
