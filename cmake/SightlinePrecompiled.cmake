# Precompiled headers for the project's own targets (option SIGHTLINE_PCH, default ON).
#
# Why: most of a translation unit's compile time here is parsing the same third-party headers
# (Eigen, nlohmann/json, CLI11, Catch2, pybind11); gcc's -ftime-report puts the parse phase at
# 50-85% of each file. A target precompiles its layer's set once and every file of the target
# starts from it. The sets follow the layers: core sees no json, CLI or test framework.
#
# Contract: every file still includes what it uses (the precompiled set only saves parsing);
# `-DSIGHTLINE_PCH=OFF` builds without it, which is how a missing include is caught.
# With ccache, set CCACHE_SLOPPINESS=pch_defines,time_macros,include_file_mtime,include_file_ctime
# (the ccache manual's precondition for precompiled headers), or build with the option OFF.

option(SIGHTLINE_PCH "Precompile the heavy third-party headers per target" ON)

set(SIGHTLINE_PCH_CORE <vector> <algorithm> <string> <optional> <functional> <chrono> <span>
    <cmath> <cstdint> <limits> <Eigen/Core>)
set(SIGHTLINE_PCH_FILES ${SIGHTLINE_PCH_CORE} <filesystem> <fstream> <sstream>
    <nlohmann/json.hpp>)

# sightline_precompile(TARGET LAYER): LAYER is core (geometry and algorithms only), files
# (io/ and render/: adds the file and json headers), front (app/ and tools/: adds CLI11),
# tests (adds Catch2) or python (adds pybind11).
function(sightline_precompile target layer)
  if(NOT SIGHTLINE_PCH)
    return()
  endif()
  if(layer STREQUAL "core")
    set(headers ${SIGHTLINE_PCH_CORE})
  elseif(layer STREQUAL "files")
    set(headers ${SIGHTLINE_PCH_FILES})
  elseif(layer STREQUAL "front")
    set(headers ${SIGHTLINE_PCH_FILES} <CLI/CLI.hpp>)
  elseif(layer STREQUAL "tests")
    set(headers ${SIGHTLINE_PCH_FILES} <catch2/catch.hpp>)
  elseif(layer STREQUAL "python")
    set(headers ${SIGHTLINE_PCH_FILES} <pybind11/pybind11.h> <pybind11/numpy.h>
        <pybind11/stl.h>)
  else()
    message(FATAL_ERROR "sightline_precompile: unknown layer '${layer}' for ${target}")
  endif()
  target_precompile_headers(${target} PRIVATE ${headers})
  # GCC 12 loses the system-header mark of the precompiled libstdc++ for its late (after
  # inlining) warnings, so the known false positives inside std::string's memcpy at -O3 become
  # errors in our files (seen in core/planner.cpp, io/atomic_file.cpp). Without the precompiled
  # headers they stay silent as system-header warnings; ASan checks real bounds in CI.
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    target_compile_options(${target} PRIVATE -Wno-array-bounds -Wno-stringop-overflow
                           -Wno-stringop-overread)
  endif()
endfunction()
