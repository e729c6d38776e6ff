# Precompiled headers (issue 18, build time; README "Build, install and build time").
#
# ROVER_PCH (default: ON unless the compiler launcher is ccache) precompiles the
# third-party and widely included headers once and force-includes them:
#   - the studies: one PCH (target rover_pch_studies) reused by every study
#     object library (REUSE_FROM: the studies have identical compile flags);
#   - the test suites of many compiled units: one PCH per suite (the suites
#     differ in flags, e.g. -fopenmp, so a PCH cannot be shared).
# A PCH costs 10-12 CPU s to build and saves 1-2.5 s per unit that uses it
# (measured, README "Build, install and build time"): the tools (2-3 per
# module) have none, it would cost more than it saves.
# ccache 4.7 (Debian 12) does not cache a compile that uses a PCH unless its
# sloppiness settings are changed, so the development worktrees, which share a
# ccache, keep it off; a fresh clone (no launcher) gets it.
if(CMAKE_CXX_COMPILER_LAUNCHER MATCHES "ccache")
  set(_rover_pch_default OFF)
else()
  set(_rover_pch_default ON)
endif()
option(ROVER_PCH "Precompiled headers for the studies, tools and test suites" ${_rover_pch_default})

# Headers every consumer may see force-included: standard library, Eigen and
# the given extra ones. Project headers are kept few (they are include-guarded,
# so force-including them changes nothing but the parse cost).
set(ROVER_PCH_STD_HEADERS
  <algorithm> <cmath> <cstdio> <filesystem> <fstream> <functional> <iostream> <limits>
  <map> <memory> <optional> <set> <sstream> <string> <string_view> <utility> <vector>)
set(ROVER_PCH_COMMON_HEADERS ${ROVER_PCH_STD_HEADERS} <Eigen/Core> <Eigen/Geometry>)

set(_rover_pch_src ${CMAKE_BINARY_DIR}/rover_pch.cpp)
file(CONFIGURE OUTPUT ${_rover_pch_src} CONTENT "// translation unit that only builds a precompiled header\n")

# rover_pch_target(<name> HEADERS <h>... LINK <lib>... [DEFINITIONS <d>...]):
# an object library whose only job is to build the PCH that others reuse; it
# links what the consumers link, so its flags are theirs.
function(rover_pch_target name)
  if(NOT ROVER_PCH)
    return()
  endif()
  cmake_parse_arguments(P "" "" "HEADERS;LINK;DEFINITIONS" ${ARGN})
  add_library(${name} OBJECT ${_rover_pch_src})
  target_link_libraries(${name} PRIVATE ${P_LINK})
  if(P_DEFINITIONS)
    target_compile_definitions(${name} PRIVATE ${P_DEFINITIONS})
  endif()
  target_precompile_headers(${name} PRIVATE ${ROVER_PCH_COMMON_HEADERS} ${P_HEADERS})
endfunction()

# rover_pch_reuse(<target> <pch target>)
function(rover_pch_reuse target pch_target)
  if(ROVER_PCH)
    target_precompile_headers(${target} REUSE_FROM ${pch_target})
  endif()
endfunction()
