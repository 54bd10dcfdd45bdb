# A program that uses an installed viscache, as a researcher's own project would:
#   cmake -S examples/consumer -B build-consumer -DCMAKE_PREFIX_PATH=/where/viscache/is
cmake_minimum_required(VERSION 3.22)
project(viscache_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(viscache 0.1 REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE viscache::viscache)
