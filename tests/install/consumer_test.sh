#!/usr/bin/env bash
# Installs the built package into a fresh prefix, then builds examples/consumer against it
# twice, with find_package(viscache) and with pkg-config, and runs both. The CMake build's run
# leaves OUT_DIR/visibility.txt and OUT_DIR/cache.vcache for the Python tests to compare with.
# usage: consumer_test.sh BUILD_DIR SOURCE_DIR OUT_DIR
set -euo pipefail
build=$1 src=$2 out=$3
rm -rf "$out"
mkdir -p "$out/pkg-config"
prefix=$out/prefix

cmake --install "$build" --prefix "$prefix" > "$out/install.log"
# Only the public API is installed, not the library's internal headers.
test -f "$prefix/include/viscache/api/viscache.h"
if [ -n "$(find "$prefix/include" -name '*.h' ! -path '*/viscache/api/viscache.h')" ]; then
    echo "internal headers were installed:"; find "$prefix/include" -name '*.h'; exit 1
fi

cmake -S "$src/examples/consumer" -B "$out/build" -DCMAKE_PREFIX_PATH="$prefix" \
    -DCMAKE_BUILD_TYPE=Release > "$out/configure.log"
cmake --build "$out/build" > "$out/build.log"
"$out/build/consumer" "" "$out"

pc_dir=$(dirname "$(find "$prefix" -name viscache.pc)")
# shellcheck disable=SC2046  # pkg-config's flags are meant to split
g++ -std=c++20 -O1 "$src/examples/consumer/main.cpp" -o "$out/pkg-config/consumer" \
    $(PKG_CONFIG_PATH="$pc_dir" pkg-config --cflags --libs viscache)
"$out/pkg-config/consumer" "" "$out/pkg-config"
