#!/usr/bin/env bash
# CI stage 3: builds the libFuzzer targets of fuzz/ with clang (ASan + UBSan) into build-fuzz/
# and runs each from its committed seed corpus for a bounded time; any crash, sanitizer
# report, leak, timeout or out-of-memory fails the script. See docs/fuzzing.md.
# Usage: bash scripts/fuzz.sh [SECONDS_PER_TARGET=60] [TARGET...]
set -euo pipefail
cd "$(dirname "$0")/.."

seconds="${1:-60}"
shift || true
targets=("$@")
if ((${#targets[@]} == 0)); then targets=(fuzz_pbrt fuzz_ply fuzz_cache_file); fi

cmake -S . -B build-fuzz -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DCMAKE_CXX_COMPILER=clang++ -DVISCACHE_FUZZ=ON \
    -DVISCACHE_BUILD_TESTS=OFF -DVISCACHE_BUILD_BENCH=OFF
cmake --build build-fuzz --parallel "$(nproc)" --target "${targets[@]}"

export ASAN_OPTIONS="detect_leaks=1:allocator_may_return_null=0"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
for t in "${targets[@]}"; do
    # Inputs that libFuzzer finds new coverage with go to a scratch corpus (the committed
    # seeds stay as they are); crash-*, leak-*, timeout-* and oom-* files go to artifacts/.
    work="build-fuzz/corpus/$t" artifacts="build-fuzz/artifacts/$t"
    mkdir -p "$work" "$artifacts"
    echo "fuzz: $t for ${seconds}s"
    # -close_fd_mask=2: the readers' warnings (stderr) would drown the output and slow
    # the run; libFuzzer's and the sanitizers' own reports still come through.
    nice ./build-fuzz/fuzz/"$t" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 \
        -malloc_limit_mb=1024 -max_len=65536 -print_final_stats=1 -close_fd_mask=2 \
        -artifact_prefix="$artifacts/" "$work" "fuzz/corpus/$t"
done
echo "fuzz: ${#targets[@]} targets ran ${seconds}s each without a crash"
