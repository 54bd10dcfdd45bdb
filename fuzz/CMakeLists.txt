# libFuzzer targets (VISCACHE_FUZZ=ON, clang): one per reader of untrusted input. Each links
# libFuzzer's main; the library is built with coverage instrumentation and ASan + UBSan
# (top-level CMakeLists.txt). scripts/fuzz.sh builds and runs them; see docs/fuzzing.md.
foreach(target fuzz_pbrt fuzz_ply fuzz_cache_file)
    add_executable(${target} ${target}.cpp)
    target_link_libraries(${target} PRIVATE viscache_lib)
    target_link_options(${target} PRIVATE -fsanitize=fuzzer)
endforeach()

# Writes fuzz/corpus/fuzz_cache_file/cornell.vcache (not run by CI; see docs/fuzzing.md).
add_executable(make_cache_seed make_cache_seed.cpp)
target_link_libraries(make_cache_seed PRIVATE viscache_lib)
