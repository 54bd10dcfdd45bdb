cmake_minimum_required(VERSION 3.22)
project(viscache VERSION 0.1.0 LANGUAGES CXX)

# Sources are listed, never globbed (STYLE.md).
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
    set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_FLAGS_RELEASE "-O3 -DNDEBUG")

option(VISCACHE_NATIVE "Optimise for this machine's CPU (-march=native); off keeps binaries portable" OFF)
option(VISCACHE_BUILD_TESTS "Build the GoogleTest suite" ON)
option(VISCACHE_BUILD_BENCH "Build the Google Benchmark binary" ON)
option(VISCACHE_SANITIZE
    "Instrument everything with AddressSanitizer + UndefinedBehaviorSanitizer (scripts/sanitize.sh)" OFF)
option(VISCACHE_FUZZ "Build the libFuzzer targets in fuzz/ (needs clang; scripts/fuzz.sh)" OFF)
option(VISCACHE_BUILD_PYTHON "Build the Python module (build/python; needs pybind11-dev)" ON)
option(VISCACHE_MPI
    "mpirun -np N viscache render: passes shared by MPI ranks (where libopenmpi-dev is found)" ON)
option(VISCACHE_BUILD_VIEWER
    "Build `viscache view` (needs libglfw3-dev, libepoxy-dev, libimgui-dev, libstb-dev)" ON)

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

find_package(embree 3 REQUIRED)
find_package(TBB REQUIRED)
# Debian 12's OpenImageIOConfig.cmake references /usr/include/opencv4 and PyImath files that
# its package does not install, so the imported target fails to generate; its pkg-config file
# is correct, so OpenImageIO comes through pkg-config.
find_package(PkgConfig REQUIRED)
pkg_check_modules(OIIO REQUIRED IMPORTED_TARGET OpenImageIO)
# Imath (half floats of the cache's maps) comes with OpenImageIO; same reason for pkg-config.
pkg_check_modules(IMATH REQUIRED IMPORTED_TARGET Imath)
find_package(assimp REQUIRED)
find_package(nanoflann REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(fmt REQUIRED)
find_package(Threads REQUIRED)
# SIMD kernels with runtime dispatch: compiled for every x86-64 target, the best one picked
# on the user's CPU, so the portable default build runs AVX2 or AVX-512 code where it can.
find_package(hwy REQUIRED)
# MPI: where it is found, `render` can run as the ranks of an MPI job; elsewhere (or with
# VISCACHE_MPI off) the program is the same without it.
set(VISCACHE_WITH_MPI OFF)
if(VISCACHE_MPI)
    # MPI's C interface, called from C++ (not the deprecated C++ bindings).
    set(MPI_CXX_SKIP_MPICXX ON)
    find_package(MPI COMPONENTS CXX)
    if(MPI_CXX_FOUND)
        set(VISCACHE_WITH_MPI ON)
    else()
        message(STATUS "MPI not found (libopenmpi-dev): viscache is built without mpirun support")
    endif()
endif()
if(VISCACHE_BUILD_VIEWER)
    # Debian's libimgui-dev is a static library with the GLFW and OpenGL 3 backends; its
    # pkg-config file brings stb.
    pkg_check_modules(VIEWER_GUI IMPORTED_TARGET glfw3 epoxy imgui)
    if(NOT VIEWER_GUI_FOUND)
        message(FATAL_ERROR "viscache view needs libglfw3-dev, libepoxy-dev, libimgui-dev and "
            "libstb-dev (scripts/install-deps.sh installs them); configure with "
            "-DVISCACHE_BUILD_VIEWER=OFF to build everything else without it")
    endif()
endif()

add_compile_options(-Wall -Wextra)
# Math functions need not set errno (nothing reads it): lets sqrt and friends vectorise.
add_compile_options(-fno-math-errno)
if(VISCACHE_NATIVE)
    add_compile_options(-march=native)
endif()
# Sanitizers: every report is fatal (-fno-sanitize-recover), so a UB report fails its test as
# an ASan one does; frame pointers and -g keep the stacks readable.
set(VISCACHE_SANITIZER_FLAGS -fsanitize=address,undefined -fno-omit-frame-pointer
    -fno-sanitize-recover=undefined -g)
if(VISCACHE_SANITIZE OR VISCACHE_FUZZ)
    add_compile_options(${VISCACHE_SANITIZER_FLAGS})
    add_link_options(-fsanitize=address,undefined)
endif()
if(VISCACHE_FUZZ)
    if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
        message(FATAL_ERROR "VISCACHE_FUZZ needs clang (libFuzzer): -DCMAKE_CXX_COMPILER=clang++")
    endif()
    # Coverage instrumentation for the library; the fuzz targets link libFuzzer's main.
    add_compile_options(-fsanitize=fuzzer-no-link)
endif()

add_subdirectory(src/viscache)
add_subdirectory(apps/viewer)
add_subdirectory(apps/viscache)
if(VISCACHE_BUILD_PYTHON)
    add_subdirectory(python)
endif()
if(VISCACHE_BUILD_TESTS)
    enable_testing()
    add_subdirectory(tests)
endif()
if(VISCACHE_BUILD_BENCH)
    add_subdirectory(bench)
endif()
if(VISCACHE_FUZZ)
    add_subdirectory(fuzz)
endif()

# `cmake --install build [--prefix P]`: the library, its public API header, the command-line
# program, the CMake package (find_package(viscache), target viscache::viscache) and a
# pkg-config file. Internal headers stay out: only api/viscache.h is the stable interface.
install(TARGETS viscache_lib EXPORT viscacheTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(TARGETS viscache RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(FILES src/viscache/api/viscache.h DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/viscache/api)
set(VISCACHE_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/viscache)
install(EXPORT viscacheTargets NAMESPACE viscache:: DESTINATION ${VISCACHE_CMAKE_DIR})
configure_package_config_file(cmake/viscacheConfig.cmake.in
    ${CMAKE_CURRENT_BINARY_DIR}/viscacheConfig.cmake INSTALL_DESTINATION ${VISCACHE_CMAKE_DIR})
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/viscacheConfigVersion.cmake
    COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/viscacheConfig.cmake
    ${CMAKE_CURRENT_BINARY_DIR}/viscacheConfigVersion.cmake DESTINATION ${VISCACHE_CMAKE_DIR})
# The .pc file finds its prefix from where it lies, so `--prefix` at install time holds.
file(RELATIVE_PATH VISCACHE_PC_PREFIX_FROM_PCDIR
    ${CMAKE_INSTALL_FULL_LIBDIR}/pkgconfig ${CMAKE_INSTALL_PREFIX})
configure_file(cmake/viscache.pc.in ${CMAKE_CURRENT_BINARY_DIR}/viscache.pc @ONLY)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/viscache.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
