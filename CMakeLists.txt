cmake_minimum_required(VERSION 3.25)
project(facecap VERSION 0.1.0 LANGUAGES C CXX
        DESCRIPTION "Face-capture lab toolkit: rig calibration, structured-light scanning, base-face models, blending")

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

option(FACECAP_SANITIZE "Build everything with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(FACECAP_BUILD_TESTS "Build the test suite" ON)
option(FACECAP_BUILD_BENCHMARKS "Build the benchmarks under bench/" ON)
set(FACECAP_SHARED_DATA "${CMAKE_SOURCE_DIR}/../shared/data" CACHE PATH
    "The real captures with reference figures (read in place, never copied)")

# The executable lands at build/facecap, as CONTRACT.md promises.
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}")

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER "${CCACHE_PROGRAM}")
  set(CMAKE_C_COMPILER_LAUNCHER "${CCACHE_PROGRAM}")
endif()

list(APPEND CMAKE_MODULE_PATH "${CMAKE_SOURCE_DIR}/cmake")
include(FacecapTargets)
include(FacecapDependencies)

if(FACECAP_BUILD_TESTS)
  enable_testing()
endif()

# Layers, in dependency order: each may link only the ones before it (docs/architecture.md).
# Every layer's public headers live in LAYER/include/facecap/LAYER/, and that include directory
# reaches a target only by linking the layer, so the link graph is what enforces the direction.
add_subdirectory(core)
add_subdirectory(devices)
add_subdirectory(calib)
add_subdirectory(blend)
add_subdirectory(fusion)
add_subdirectory(capture)
add_subdirectory(sim)
add_subdirectory(app)

# The dependency direction, checked at configure time: a layer may link only layers listed before it.
set(FACECAP_LAYER_ORDER core devices calib blend fusion capture sim)
facecap_check_layer_order(${FACECAP_LAYER_ORDER})

if(FACECAP_BUILD_TESTS)
  add_subdirectory(tests)
endif()
if(FACECAP_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
