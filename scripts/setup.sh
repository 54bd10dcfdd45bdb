#!/usr/bin/env bash
# One command from a fresh Debian 12 machine to a first image: installs the dependencies
# (apt), configures and builds viscache (Release, into build/), and renders the built-in
# Cornell box to out/cornell-box.exr and out/cornell-box.png.
set -euo pipefail
cd "$(dirname "$0")/.."

bash scripts/install-deps.sh
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release
cmake --build build --parallel "$(nproc)"
mkdir -p out
./build/apps/viscache/viscache render --spp 64 --out out/cornell-box.exr
echo "setup: built build/apps/viscache/viscache and rendered out/cornell-box.exr (.png)"
