# optimize: parameter sweeps (grids, lists, ranges, Latin hypercubes; OpenMP,
# shards, MPI) and optimization drivers (NLopt, Ipopt). One library,
# rover::optimize. Sources are picked up by glob: add a file, re-run cmake.
file(GLOB_RECURSE OPTIMIZE_SOURCES CONFIGURE_DEPENDS src/*.cpp)
if(NOT OPTIMIZE_SOURCES)
  return()
endif()
add_library(optimize ${OPTIMIZE_SOURCES})
add_library(rover::optimize ALIAS optimize)
set_target_properties(optimize PROPERTIES OUTPUT_NAME rover_optimize)
rover_unity_library(optimize)
target_include_directories(optimize PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_link_libraries(optimize
  PUBLIC engine OpenMP::OpenMP_CXX Boost::headers
  PRIVATE NLopt::nlopt PkgConfig::IPOPT Threads::Threads $<BUILD_INTERFACE:rover_warnings>)

rover_add_apps(optimize)
