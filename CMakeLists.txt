cmake_minimum_required(VERSION 3.25)
project(sightline VERSION 0.1.0 LANGUAGES C CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(SIGHTLINE_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(SIGHTLINE_BUILD_TESTS "Build the Catch2 test suite" ON)
option(SIGHTLINE_BUILD_BENCHMARKS "Build the benchmark programs and generators" ON)
option(SIGHTLINE_FUZZ "Build the libFuzzer targets in fuzz/ (clang only; implies ASan+UBSan)" OFF)
option(SIGHTLINE_TSAN "Build with ThreadSanitizer (docs/hardening.md; not with the options above)" OFF)
option(SIGHTLINE_PYTHON "Build the Python module in python/ (pybind11-dev, python3-dev, python3-numpy)" ON)

include(cmake/SightlineWarnings.cmake)
include(cmake/SightlinePrecompiled.cmake)

if(SIGHTLINE_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

if(SIGHTLINE_TSAN)
  if(SIGHTLINE_SANITIZE OR SIGHTLINE_FUZZ)
    message(FATAL_ERROR "SIGHTLINE_TSAN cannot be combined with SIGHTLINE_SANITIZE or SIGHTLINE_FUZZ")
  endif()
  add_compile_options(-fsanitize=thread -fno-omit-frame-pointer)
  add_link_options(-fsanitize=thread)
endif()

if(SIGHTLINE_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "SIGHTLINE_FUZZ needs clang (libFuzzer): -DCMAKE_CXX_COMPILER=clang++")
  endif()
  # Coverage instrumentation everywhere, the libFuzzer main only in the fuzz targets.
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(embree 3 REQUIRED)
find_package(TBB REQUIRED)
find_package(assimp REQUIRED)
find_package(nanoflann REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(PNG REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
# Missions: exact WGS84 <-> local ENU conversion (Debian libgeographiclib-dev).
pkg_check_modules(GEOGRAPHICLIB REQUIRED IMPORTED_TARGET geographiclib)
# Guard lower bound: the LP relaxation of set cover (Debian coinor-libclp-dev).
pkg_check_modules(CLP REQUIRED IMPORTED_TARGET clp)

# Version string baked into outputs (plan.json "version").
configure_file(cmake/version.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/generated/sightline_version.hpp @ONLY)

add_subdirectory(core)
add_subdirectory(io)
add_subdirectory(render)
add_subdirectory(app)
add_subdirectory(tools)
sightline_precompile(sightline_core core)
sightline_precompile(sightline_io files)
sightline_precompile(sightline_render files)
sightline_precompile(sightline_app front)
sightline_precompile(sightline_tool_objects front)
if(SIGHTLINE_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()
if(SIGHTLINE_FUZZ)
  add_subdirectory(fuzz)
endif()

if(SIGHTLINE_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
  foreach(layer unit cli regress)
    sightline_precompile(sightline_${layer}_tests tests)
  endforeach()
endif()

if(SIGHTLINE_TSAN)
  add_subdirectory(tests/tsan)
endif()
# Not under the sanitizers: an ASan-built extension only loads into a python started with the
# ASan runtime in LD_PRELOAD, and then the interpreter's own allocations drown the reports
# (leak checks on CPython's arenas). The Release suite tests the module; the libraries it
# wraps run under the sanitizers through the Catch2 suite.
if(SIGHTLINE_PYTHON AND NOT SIGHTLINE_SANITIZE AND NOT SIGHTLINE_FUZZ AND NOT SIGHTLINE_TSAN)
  add_subdirectory(python)
  sightline_precompile(sightline_python python)
endif()

# Unity build (option SIGHTLINE_UNITY; scripts/setup.sh turns it on for a fresh build folder):
# each target compiles its files in batches of 16, so a batch parses the third-party headers and
# emits their inline code (CLI11's validators, json's parser, Catch2's) once instead of once per
# file: about a third of the compiler time of a clean file-by-file build. An edit then
# recompiles its whole batch, so turn it off for incremental work. Files must therefore not
# clash at namespace scope, anonymous namespaces included.
option(SIGHTLINE_UNITY "Compile each target in batches of files" OFF)
if(SIGHTLINE_UNITY)
  foreach(target sightline_core sightline_io sightline_render sightline_app sightline_tool_objects
                 sightline_unit_tests sightline_cli_tests sightline_regress_tests sightline_python)
    if(TARGET ${target})
      set_target_properties(${target} PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 16)
    endif()
  endforeach()
endif()
