# Curbside: pedestrian crossing-intent prediction served over DDS.
# This file only holds options and the list of components; each folder builds itself.
cmake_minimum_required(VERSION 3.25)
project(curbside VERSION 0.1.0 LANGUAGES CXX C)

option(CURBSIDE_BUILD_TRAINING "Build the LibTorch trainer, the reference learners (XGBoost) and the parity tests" ON)
option(CURBSIDE_BUILD_TESTS "Build the GoogleTest suites" ON)
option(CURBSIDE_BUILD_BENCH "Build the Google Benchmark programs" ON)
option(CURBSIDE_BUILD_VIZ "Build curbside-viz (OpenCV); off with TRAINING off is the serving-only build" ON)
set(CURBSIDE_SANITIZE "" CACHE STRING "Instrument the whole tree: address, thread, undefined or address+undefined")
set_property(CACHE CURBSIDE_SANITIZE PROPERTY STRINGS "" address thread undefined address+undefined)
set(CURBSIDE_ARCH "native" CACHE STRING "Target ISA for project code: native, x86-64-v3 or x86-64")
set_property(CACHE CURBSIDE_ARCH PROPERTY STRINGS native x86-64-v3 x86-64)

# Unity builds: CMake compiles up to 8 of a target's sources as one file, so their headers
# (Eigen, Fast DDS, LibTorch, GoogleTest) are parsed once per batch instead of once per file
# (docs/notes/build-times.md). The ThreadSanitizer tree turns it off (./curbside), so every file
# still compiles on its own in each test run.
set(CMAKE_UNITY_BUILD ON CACHE BOOL "Compile each target's sources in batches of 8 (unity build)")
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)

list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")
include(CurbsideCompiler)   # warnings, ISA, sanitizers
include(CurbsideDependencies)
include(CurbsideTesting)
if(CURBSIDE_BUILD_TESTS)
  enable_testing()
endif()

# In layer order (docs/architecture.md): each folder links only folders above it in this list.
add_subdirectory(base)
add_subdirectory(idl)
add_subdirectory(model)
add_subdirectory(eval)
add_subdirectory(data)
add_subdirectory(synth)
if(CURBSIDE_BUILD_TRAINING)
  add_subdirectory(baselines)
  add_subdirectory(train)
endif()
add_subdirectory(dds)
add_subdirectory(service)
add_subdirectory(clients)
add_subdirectory(planning)
add_subdirectory(tools)
add_subdirectory(deploy)
if(CURBSIDE_BUILD_TESTS)
  add_subdirectory(tests)
endif()
if(CURBSIDE_BUILD_BENCH)
  add_subdirectory(bench)
endif()
include(CurbsideInstall)
