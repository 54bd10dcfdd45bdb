#!/usr/bin/env bash
# CI stage 2: the whole test suite under AddressSanitizer (with LeakSanitizer) and
# UndefinedBehaviorSanitizer, built into build-asan/ next to the normal build/. Any report
# fails its test: UBSan does not recover and ASan/LSan exit non-zero.
# Usage: bash scripts/sanitize.sh            (after scripts/install-deps.sh)
set -euo pipefail
cd "$(dirname "$0")/.."

# -O3 (Release) keeps the instrumented suite fast; -g comes with the sanitizer flags.
# The benchmark binary is not a test, so it is not built here. Nor is the Python module: an
# instrumented extension cannot be loaded by an uninstrumented python3. Nor MPI: a program
# that only calls MPI_Init and MPI_Finalize leaves 121 KB in 3350 blocks to LeakSanitizer
# in every rank (Debian 12's OpenMPI 4.1); the ranks run viscache's own code, which this
# suite covers in one process.
cmake -S . -B build-asan -G Ninja -DCMAKE_BUILD_TYPE=Release -DVISCACHE_SANITIZE=ON \
    -DVISCACHE_BUILD_BENCH=OFF -DVISCACHE_BUILD_PYTHON=OFF -DVISCACHE_MPI=OFF
cmake --build build-asan --parallel "$(nproc)"

# No suppressions: TBB, Embree and OpenImageIO leave no leak or report behind (checked with
# the whole suite); add a suppressions file here only with a comment saying why.
export ASAN_OPTIONS="detect_leaks=1:strict_string_checks=1:detect_stack_use_after_return=1"
ASAN_OPTIONS+=":check_initialization_order=1"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
ctest --test-dir build-asan --output-on-failure
