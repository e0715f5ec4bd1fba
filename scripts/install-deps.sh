#!/usr/bin/env bash
# Installs every Debian package bauvox needs to build, test and run (Debian 12 "bookworm").
# Idempotent: packages already present are skipped by apt. Nothing is downloaded from elsewhere.
# With --bench it also installs what bench/compare_vtk.py needs (VTK 9.1's Python bindings, numpy).
set -euo pipefail

packages=(
  # toolchain
  build-essential cmake ninja-build pkg-config
  # core / render / app libraries
  libglm-dev libassimp-dev nlohmann-json3-dev libpng-dev zlib1g-dev
  libeigen3-dev libhdf5-dev libopenvdb-dev libpcl-dev libtbb-dev libboost-iostreams-dev
  libblosc-dev libimath-dev
  # IFC2X3 and IFC4 building models (IFC++ with its carve geometry kernel)
  libifcplusplus-dev
  # unstructured simulation results (OpenFOAM, VTK grids) through VTK 9.1's IO modules; also a
  # dependency of libpcl-dev, named here because importers links it directly
  libvtk9-dev
  # OpenGL 4.5 core through EGL (Mesa llvmpipe in software; a vendor driver where present)
  libegl-dev libgl-dev libgles-dev libegl-mesa0 libgl1-mesa-dri mesa-utils
  # Qt6 widgets + OpenGL widgets for the viewer
  qt6-base-dev qt6-base-dev-tools libqt6opengl6-dev libgl1-mesa-dev
  # `bauvox animate`: MP4 (H.264) through FFmpeg's libraries (libavcodec with libx264), and MPI
  # (optional at build time) to split the frames over ranks
  libavcodec-dev libavformat-dev libswscale-dev libavutil-dev libopenmpi-dev openmpi-bin
  # tests and benchmarks; ffmpeg for ffprobe (AnimateCommandTest checks the videos with it)
  ffmpeg
  libgtest-dev libgmock-dev libbenchmark-dev xvfb xauth
  # fuzzing (scripts/fuzz.sh, docs/fuzzing.md): clang with libFuzzer and the sanitizer runtimes
  clang libclang-rt-14-dev
)

if [ "${1:-}" = "--bench" ]; then
  packages+=(python3-vtk9 python3-numpy)
fi

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages already installed"
  exit 0
fi

SUDO=""
[ "$(id -u)" -ne 0 ] && SUDO="sudo"
echo "install-deps: installing ${#missing[@]} packages: ${missing[*]}"
$SUDO apt-get update -qq
DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
