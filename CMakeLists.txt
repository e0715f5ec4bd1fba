cmake_minimum_required(VERSION 3.25)
project(bauvox VERSION 0.1.0
        DESCRIPTION "Building models with registered volume data, ray-cast in OpenGL"
        LANGUAGES C CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
    set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
list(APPEND CMAKE_MODULE_PATH "${PROJECT_SOURCE_DIR}/cmake")

option(BAUVOX_BUILD_TESTS "Build the GoogleTest suites" ON)
option(BAUVOX_FUZZ "Build the libFuzzer harnesses in tests/fuzz (needs clang; instruments every target)" OFF)
option(BAUVOX_SANITIZE "Instrument every target with AddressSanitizer + UndefinedBehaviorSanitizer (scripts/sanitize.sh)" OFF)
option(BAUVOX_SHADERS_FROM_DISK
       "Developer switch: read shaders from the source tree at run time instead of the embedded copy" OFF)

if(BAUVOX_FUZZ AND NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "BAUVOX_FUZZ needs clang (libFuzzer): configure with CC=clang CXX=clang++")
endif()
if(BAUVOX_FUZZ OR BAUVOX_SANITIZE)
    # AddressSanitizer and UndefinedBehaviorSanitizer on everything built here (plus libFuzzer's
    # coverage when fuzzing); UB aborts so that a test fails and the fuzzer records it. One
    # instrumented build serves both the sanitized test suites and the fuzzers (scripts/sanitize.sh).
    set(bauvox_sanitizers address,undefined)
    if(BAUVOX_FUZZ)
        set(bauvox_sanitizers fuzzer-no-link,${bauvox_sanitizers})
    endif()
    add_compile_options(-fsanitize=${bauvox_sanitizers} -fno-sanitize-recover=undefined
                        -fno-omit-frame-pointer -g)
    if(CMAKE_CXX_COMPILER_ID MATCHES "Clang")
        add_compile_options(-fsanitize-ignorelist=${PROJECT_SOURCE_DIR}/tests/fuzz/sanitizer-ignorelist.txt)
    endif()
    add_link_options(-fsanitize=address,undefined)
endif()

# Warnings apply to our targets only (third-party headers are included as SYSTEM by their imported targets).
add_library(bauvox_warnings INTERFACE)
# -Wswitch-enum as an error: a switch over an enum lists every enumerator (no default: catch-all), so
# a new render mode, kernel or scalar type that a switch forgets does not compile.
target_compile_options(bauvox_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor -Werror=switch-enum)

find_package(glm REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(PNG REQUIRED)
find_package(ZLIB REQUIRED)
find_package(HDF5 REQUIRED COMPONENTS C)
find_package(OpenGL REQUIRED COMPONENTS OpenGL EGL)
find_package(assimp REQUIRED)
find_package(Threads REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
list(APPEND CMAKE_MODULE_PATH "/usr/lib/x86_64-linux-gnu/cmake/OpenVDB" "/usr/lib/cmake/OpenVDB")
# VTK (importers/src/vtk/ only) before OpenVDB: both find TBB, and VTK's FindTBB refuses a TBB
# that OpenVDB's module defined partly.
find_package(VTK 9.1 REQUIRED COMPONENTS CommonCore CommonDataModel CommonExecutionModel IOLegacy IOXML IOGeometry IOParallel ParallelCore)
find_package(OpenVDB REQUIRED)
# FindOpenVDB switches BUILD_SHARED_LIBS on for everyone; our libraries are static (declared so).

include(EmbedShaders)

# Layers: each folder is one library; the target_link_libraries calls are the only allowed arrows
# (docs/design.md). Only app/ links Qt.
add_subdirectory(core)
add_subdirectory(importers)
add_subdirectory(registration)
add_subdirectory(render)
add_subdirectory(samples)
add_subdirectory(app)

if(BAUVOX_BUILD_TESTS)
    enable_testing()
    add_subdirectory(tests)
endif()
if(BAUVOX_FUZZ)
    add_subdirectory(tests/fuzz)
endif()
