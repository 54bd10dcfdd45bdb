# Google Benchmark binary: rates (rays/s, lookups/s) as counters.
find_package(benchmark REQUIRED)
add_executable(viscache_bench
    map_sees_bench.cpp
    rays_bench.cpp
    texture_bench.cpp
)
target_link_libraries(viscache_bench PRIVATE viscache_lib benchmark::benchmark PkgConfig::OIIO)
