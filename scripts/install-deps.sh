#!/usr/bin/env bash
# Installs viscache's build and test dependencies from Debian 12 (bookworm) packages.
# Run as root (or through sudo). Safe to run again: apt skips what is already installed.
set -euo pipefail

packages=(
    build-essential cmake ninja-build pkg-config
    libembree-dev          # Embree 3: ray tracing
    libtbb-dev             # oneTBB: parallelism
    libopenimageio-dev openimageio-tools  # EXR/PNG/TGA/PFM I/O, idiff
    libimath-dev           # half floats (the cache stores distances as halves)
    libassimp-dev          # OBJ/PLY/glTF meshes
    libnanoflann-dev       # kd-trees
    libhwy-dev             # Google Highway: SIMD kernels with runtime dispatch
    libcli11-dev nlohmann-json3-dev libfmt-dev
    libgtest-dev libgmock-dev libbenchmark-dev
    clang libclang-rt-14-dev  # clang++ and libFuzzer + its sanitizer runtimes (scripts/fuzz.sh)
    python3-matplotlib     # scripts/plot_bench.py: the benches' plots
    pybind11-dev python3-dev python3-numpy python3-pytest  # the Python module and its tests
    libglfw3-dev libepoxy-dev libimgui-dev libstb-dev  # viscache view: window, OpenGL, panel
    xvfb xauth libgl1-mesa-dri  # the viewer's scripted test: a virtual display, Mesa's llvmpipe
    libopenmpi-dev openmpi-bin  # mpirun -np N viscache render (docs/distributed.md)
)

sudo_cmd=()
if [ "$(id -u)" -ne 0 ]; then sudo_cmd=(sudo); fi

export DEBIAN_FRONTEND=noninteractive
missing=()
for p in "${packages[@]}"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
    "${sudo_cmd[@]}" apt-get update -q
    "${sudo_cmd[@]}" apt-get install -y -q --no-install-recommends "${missing[@]}"
else
    echo "install-deps: all packages already installed"
fi
