cmake_minimum_required(VERSION 3.25)
project(roverkit VERSION 0.1.0 LANGUAGES CXX)

# Design-optimization and sweep toolkit for planetary rovers on soft soil.
# Modules: engine (multibody dynamics + terramechanics), optimize (sweeps and
# optimizers), identify (soil identification), studies (predefined studies).

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

# Every executable lands in <build>/bin: scripts outside the project rely on it.
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

option(ROVER_BUILD_TESTS "Build the GoogleTest suites" ON)
option(ROVER_BUILD_BENCH "Build the Google Benchmark executables" ON)
set(ROVER_WITH_MPI AUTO CACHE STRING "Build the MPI sweep runner (Open MPI from Debian): AUTO, ON or OFF")
option(ROVER_SANITIZE "Build with address and undefined-behaviour sanitizers" OFF)
option(ROVER_SANITIZE_THREAD "Build with the thread sanitizer (exclusive with ROVER_SANITIZE)" OFF)

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(RoverDependencies)
include(RoverVersion)
include(RoverModule)
include(RoverPch)
include(RoverUnity)

add_library(rover_warnings INTERFACE)
target_compile_options(rover_warnings INTERFACE -Wall -Wextra)
if(ROVER_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
if(ROVER_SANITIZE_THREAD)
  if(ROVER_SANITIZE)
    message(FATAL_ERROR "ROVER_SANITIZE and ROVER_SANITIZE_THREAD cannot be combined")
  endif()
  add_compile_options(-fsanitize=thread -fno-omit-frame-pointer)
  add_link_options(-fsanitize=thread)
endif()

# Build time (issue 18): Release compiles at -O2 instead of CMake's -O3 (about
# 8 % less compile CPU), except the engine modules of the stepping path
# (terramechanics, multibody, wheelsoil) and the quasi-static solver, which keep
# -O3 (engine/CMakeLists.txt): at -O2 everywhere rover_sim executes 12.7 % more
# instructions (README, Build time). Later flags win, so these options override CMAKE_CXX_FLAGS_RELEASE;
# -DROVER_RELEASE_O2=OFF keeps CMake's flags for every unit.
option(ROVER_RELEASE_O2 "Release: -O2 outside the engine's stepping-path modules" ON)
if(ROVER_RELEASE_O2)
  add_compile_options($<$<CONFIG:Release>:-O2>)
endif()

# Build time (issue 18): GCC's garbage collector runs later (ROVER_GCC_GC_HEAP).
include(RoverGccGcHeap)

add_subdirectory(engine)
add_subdirectory(optimize)
add_subdirectory(identify)
add_subdirectory(studies)

if(ROVER_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(ROVER_BUILD_BENCH)
  add_subdirectory(bench)
endif()

include(RoverInstall)
