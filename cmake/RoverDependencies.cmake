# Finds every dependency the CMake way and stops at configure time with the
# name of the Debian 12 package that provides a missing one.
# scripts/setup.sh installs all of them.

macro(rover_require found_var what debian_package)
  if(NOT ${found_var})
    message(FATAL_ERROR
      "${what} not found: install the Debian package '${debian_package}' "
      "(scripts/setup.sh does it: apt-get install -y ${debian_package})")
  endif()
endmacro()

find_package(Eigen3 3.4 QUIET NO_MODULE)
rover_require(Eigen3_FOUND "Eigen 3.4" libeigen3-dev)

find_package(tomlplusplus 3 QUIET)
rover_require(tomlplusplus_FOUND "toml++" libtomlplusplus-dev)

find_package(nlohmann_json 3.11 QUIET)
rover_require(nlohmann_json_FOUND "nlohmann-json" nlohmann-json3-dev)

find_package(CLI11 2 QUIET CONFIG)
rover_require(CLI11_FOUND "CLI11" libcli11-dev)

find_package(NLopt 2.7 QUIET)
rover_require(NLopt_FOUND "NLopt" libnlopt-cxx-dev)

find_package(PkgConfig QUIET)
rover_require(PkgConfig_FOUND "pkg-config" pkg-config)
pkg_check_modules(IPOPT QUIET IMPORTED_TARGET ipopt>=3.11)
rover_require(IPOPT_FOUND "Ipopt" coinor-libipopt-dev)

find_package(Ceres 2.1 QUIET)
rover_require(Ceres_FOUND "Ceres Solver" libceres-dev)

# Boost.Math (header-only): Student t quantiles and Brent's minimizer, in place
# of hand-written numerics (README, Dependencies).
find_package(Boost 1.74 QUIET CONFIG)
if(Boost_FOUND)
  find_path(ROVER_BOOST_MATH_INCLUDE boost/math/distributions/students_t.hpp
    HINTS ${Boost_INCLUDE_DIRS} NO_DEFAULT_PATH)
endif()
if(NOT ROVER_BOOST_MATH_INCLUDE)
  set(ROVER_BOOST_MATH_FOUND OFF)
else()
  set(ROVER_BOOST_MATH_FOUND ON)
endif()
rover_require(ROVER_BOOST_MATH_FOUND "Boost.Math 1.74 (boost/math/distributions/students_t.hpp)" libboost-math-dev)

# kainjow/mustache (header-only): the templates of the HTML study report
# (studies/framework/src/StudyReport.cpp), in place of hand-written HTML
# assembly with its own escaping.
find_path(ROVER_MUSTACHE_INCLUDE kainjow/mustache.hpp)
if(ROVER_MUSTACHE_INCLUDE)
  set(ROVER_MUSTACHE_FOUND ON)
else()
  set(ROVER_MUSTACHE_FOUND OFF)
endif()
rover_require(ROVER_MUSTACHE_FOUND "kainjow Mustache (kainjow/mustache.hpp)" libkainjow-mustache-dev)

find_package(OpenMP QUIET COMPONENTS CXX)
rover_require(OpenMP_CXX_FOUND "OpenMP (GCC libgomp)" g++)

find_package(Threads REQUIRED)

if(ROVER_BUILD_TESTS)
  find_package(GTest QUIET)
  rover_require(GTest_FOUND "GoogleTest" "libgtest-dev libgmock-dev")
  include(GoogleTest)
endif()
if(ROVER_BUILD_BENCH)
  find_package(benchmark QUIET)
  rover_require(benchmark_FOUND "Google Benchmark" libbenchmark-dev)
endif()

# MPI is optional: AUTO builds the MPI runner when Open MPI is installed.
set(ROVER_HAVE_MPI OFF)
if(NOT ROVER_WITH_MPI STREQUAL "OFF")
  find_package(MPI QUIET COMPONENTS CXX)
  if(MPI_CXX_FOUND)
    set(ROVER_HAVE_MPI ON)
  elseif(ROVER_WITH_MPI STREQUAL "ON")
    rover_require(MPI_CXX_FOUND "Open MPI" "libopenmpi-dev openmpi-bin")
  endif()
endif()

find_program(ROVER_GNUPLOT gnuplot)
