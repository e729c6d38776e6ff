# Generates BuildInfo.cpp with the `git describe` of the source tree and the
# versions of the dependencies, refreshed at every build (copied only when
# changed, so nothing recompiles unless the version moved).
set(ROVER_BUILDINFO_CPP ${CMAKE_BINARY_DIR}/generated/BuildInfo.cpp)
# "|"-separated: a ";" would split the -D argument into several.
set(_deps "Eigen ${Eigen3_VERSION}|Ceres ${Ceres_VERSION}|NLopt ${NLopt_VERSION}|Ipopt ${IPOPT_VERSION}|toml++ ${tomlplusplus_VERSION}|nlohmann_json ${nlohmann_json_VERSION}|CLI11 ${CLI11_VERSION}|OpenMP ${OpenMP_CXX_VERSION}|${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER_VERSION}")
add_custom_target(rover_buildinfo
  COMMAND ${CMAKE_COMMAND}
    -DSRC=${CMAKE_SOURCE_DIR} -DOUT=${ROVER_BUILDINFO_CPP}
    -DDEPS=${_deps} -DPROJECT_VERSION=${PROJECT_VERSION}
    -P ${CMAKE_SOURCE_DIR}/cmake/WriteBuildInfo.cmake
  BYPRODUCTS ${ROVER_BUILDINFO_CPP}
  COMMENT "Refreshing build info"
  VERBATIM)
