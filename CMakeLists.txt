# SPDX-License-Identifier: Apache-2.0
cmake_minimum_required(VERSION 3.20)
project(hairmesh VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
    set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

# Everything lands in build/bin and build/lib so the CLI is at build/bin/hairmesh.
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)

option(HAIRMESH_BUILD_TESTS "Build the test suite" ON)
option(HAIRMESH_BUILD_BENCH "Build the benchmarks" ON)
option(HAIRMESH_BUILD_PLUGINS "Build the bundled plugins" ON)
# The clang-14 tree of scripts/build-clang.sh (docs/testing.md): ASan + UBSan over everything
# it builds (library, plugins, tests), and the fuzz targets linked with libFuzzer, the library
# carrying the fuzzer's coverage instrumentation.
option(HAIRMESH_SANITIZE "Build everything with -fsanitize=address,undefined" OFF)
option(HAIRMESH_FUZZ_ENGINE "Link the fuzz targets with libFuzzer (clang)" OFF)
if(HAIRMESH_SANITIZE)
    add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined
                        -fno-omit-frame-pointer)
    add_link_options(-fsanitize=address,undefined)
endif()
if(HAIRMESH_FUZZ_ENGINE)
    add_compile_options(-fsanitize=fuzzer-no-link)
endif()

include(GNUInstallDirs)
find_package(Threads REQUIRED)
find_package(TBB REQUIRED)
find_package(glm REQUIRED)

add_subdirectory(libhairmesh)
# hairmesh::plugin_sdk and hairmesh_add_plugin(), with or without the bundled plugins.
include(hairmeshPluginSdk)
add_subdirectory(fixtures)  # grid meshes for the examples, benchmarks and tests
if(HAIRMESH_BUILD_PLUGINS AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/plugins/CMakeLists.txt)
    add_subdirectory(plugins)
endif()
add_subdirectory(examples)
if(HAIRMESH_BUILD_BENCH)
    add_subdirectory(bench)
endif()
if(HAIRMESH_BUILD_TESTS)
    enable_testing()
    add_subdirectory(tests)
endif()
